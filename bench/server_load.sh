#!/usr/bin/env bash
# Server load: throughput and latency percentiles over HTTP keep-alive with wrk, at several
# concurrencies, every request a cache miss (bench/vary.lua), plus the server's RSS after N
# requests. Needs wrk (apt-get install wrk; scripts/install-bench-deps.sh).
#
#   bench/server_load.sh [BUILD_DIR] [CONNECTIONS...]      e.g. bench/server_load.sh build 1 4 16 64
# Environment: MODELS (directory served, default samples/), ATELIER_QUERY (default
#              "model=knot.obj&style=cel&width=512&height=512"),
#              DURATION (seconds per run, default 15), WORKERS (default: the server's default),
#              KV (a file to append "load.C.rps/p50_ms/p99_ms value" lines to, for bench/report.py).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
shift || true
connections=("$@")
[ ${#connections[@]} -gt 0 ] || connections=(1 4 16 64)
duration=${DURATION:-15}
command -v wrk >/dev/null || { echo "server_load: wrk is not installed (scripts/install-bench-deps.sh)" >&2; exit 1; }

port=$((20000 + RANDOM % 20000))
args=(serve --models "${MODELS:-$here/../samples}" --port "$port" --quiet)
[ -n "${WORKERS:-}" ] && args+=(--workers "$WORKERS")
"$build/cli/atelier" "${args[@]}" > /tmp/atelier-load-$port.log 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null || true' EXIT
for _ in $(seq 100); do curl -sf "http://127.0.0.1:$port/api/v1/health" >/dev/null && break; sleep 0.1; done
query=${ATELIER_QUERY:-model=knot.obj&style=cel&width=512&height=512}
curl -sf -o /dev/null "http://127.0.0.1:$port/api/v1/render?$query&seed=999999999"  # warm: import, compile

echo "query: $query; $duration s per run; $(nproc) cores"
printf "%-12s %10s %10s %10s %10s %10s\n" connections "req/s" "p50 ms" "p90 ms" "p99 ms" "errors"
for c in "${connections[@]}"; do
  t=$(( c < 2 ? 1 : 2 ))
  out=$(ATELIER_SEED_BASE=$((c * 100000000)) ATELIER_QUERY="$query" wrk -t"$t" -c"$c" -d"${duration}s" --latency --timeout 30s -s "$here/vary.lua" "http://127.0.0.1:$port" 2>&1)
  rps=$(awk '/Requests\/sec/ {print $2}' <<<"$out")
  ms() { awk -v p="$1" '$1==p {v=$2; if (v ~ /us$/) {sub(/us/,"",v); v/=1000} else if (v ~ /ms$/) {sub(/ms/,"",v)} else if (v ~ /s$/) {sub(/s/,"",v); v*=1000}; printf "%.1f", v}' <<<"$out"; }
  errors=$(awk '/Non-2xx|Socket errors/ {print}' <<<"$out" | tr '\n' ' ')
  printf "%-12s %10s %10s %10s %10s %10s\n" "$c" "$rps" "$(ms 50%)" "$(ms 90%)" "$(ms 99%)" "${errors:-0}"
  if [ -n "${KV:-}" ]; then
    printf "load.%s.rps %s\nload.%s.p50_ms %s\nload.%s.p90_ms %s\nload.%s.p99_ms %s\nload.%s.errors %s\n" \
      "$c" "$rps" "$c" "$(ms 50%)" "$c" "$(ms 90%)" "$c" "$(ms 99%)" "$c" "$(tr ' ' '_' <<<"${errors:-0}")" >> "$KV"
  fi
done
[ -n "${KV:-}" ] && echo "load.query $query" >> "$KV"
echo "server RSS after the runs: $(awk '/VmRSS/ {print $2, $3}' /proc/$pid/status), peak $(awk '/VmHWM/ {print $2, $3}' /proc/$pid/status)"
