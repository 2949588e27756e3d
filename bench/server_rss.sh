#!/usr/bin/env bash
# The server's resident memory after 100 and after 10,000 requests (all cache misses, small
# renders): growth beyond the caches (--cache-mb, --response-cache-mb) means a leak.
# SERVER_ARGS adds serve flags, e.g. SERVER_ARGS="--response-cache-mb 0".
#   bench/server_rss.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
port=$((20000 + RANDOM % 20000))
"$build/cli/atelier" serve --models "$here/../samples" --port "$port" --quiet ${SERVER_ARGS:-} > /dev/null 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null || true' EXIT
for _ in $(seq 100); do curl -sf "http://127.0.0.1:$port/api/v1/health" >/dev/null && break; sleep 0.1; done
styles=(phong cel pencil watercolor gooch)
models=(knot.obj gear.obj crate.gltf)
run() {  # $1 = first request index, $2 = count; 4 curl clients, each one keep-alive connection
  local from=$1 count=$2 pids=()
  for w in 0 1 2 3; do
    (
      config=$(mktemp)
      for ((i = from + w; i < from + count; i += 4)); do
        printf 'url = "http://127.0.0.1:%s/api/v1/render?model=%s&style=%s&width=128&height=128&azimuth=%s&seed=%s"\noutput = "/dev/null"\n' \
          "$port" "${models[i % 3]}" "${styles[i % 5]}" $((i % 360)) "$i" >> "$config"
      done
      curl -s --config "$config" || true
      rm -f "$config"
    ) &
    pids+=($!)
  done
  wait "${pids[@]}"  # not a bare wait: the server is a background child too
}
rss() { awk '/VmRSS/ {print $2}' /proc/$pid/status; }
run 0 100
after100=$(rss)
run 100 9900
after10k=$(rss)
peak=$(awk '/VmHWM/ {print $2}' /proc/$pid/status)
echo "RSS after 100 requests: ${after100} kB; after 10,000: ${after10k} kB; peak ${peak} kB (${SERVER_ARGS:-default flags})"
if [ -n "${KV:-}" ]; then  # KV=FILE: "rss.NAME.* value" lines for bench/report.py
  name=${RSS_NAME:-default}
  printf "rss.%s.after100_kb %s\nrss.%s.after10k_kb %s\nrss.%s.peak_kb %s\n" "$name" "$after100" "$name" "$after10k" "$name" "$peak" >> "$KV"
fi
