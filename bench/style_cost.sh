#!/usr/bin/env bash
# A style's cost as a warm server renders it: the median of 9 Server-Timing render times for
# the knot at SIZE (1024x1024), each request a new seed (a cache miss). With a second build
# directory, the two binaries are measured alternately in one run (before/after a change).
#   bench/style_cost.sh BUILD_DIR [OTHER_BUILD_DIR] -- STYLE...
set -euo pipefail
builds=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do builds+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
styles=("${@:-pencil}")
size=${SIZE:-1024x1024}
here=$(cd "$(dirname "$0")/.." && pwd)
measure() {  # binary style -> median ms
  local bin=$1 style=$2 port=$((30000 + RANDOM % 5000))
  "$bin" serve --models "$here/samples" --port "$port" --quiet >/dev/null 2>&1 &
  local pid=$!
  for _ in $(seq 200); do curl -sf "localhost:$port/api/v1/health/ready" >/dev/null && break; sleep 0.1; done
  local q="model=knot.obj&style=$style&width=${size%x*}&height=${size#*x}"
  curl -s -o /dev/null "localhost:$port/api/v1/render?$q&seed=100"  # its programs warm
  for i in $(seq 1 9); do
    curl -s -D - -o /dev/null "localhost:$port/api/v1/render?$q&seed=$i" | grep -i server-timing |
      sed -E 's/.*render;dur=([0-9.]+).*/\1/'
  done | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'
  kill $pid; wait $pid 2>/dev/null || true
}
for style in "${styles[@]}"; do
  for b in "${builds[@]}"; do
    printf "%-20s %-28s %8.1f ms\n" "$style" "$b" "$(measure "$(realpath "$b")/cli/atelier" "$style")"
  done
done
