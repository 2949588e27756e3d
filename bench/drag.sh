#!/usr/bin/env bash
# Renders executed by one simulated drag: VIEWS (30) preview requests, one every GAP_MS (33 ms,
# a 1-s drag), of MODEL at 224x168 to one worker, each client waiting for its answer (no
# aborts): once without and once with X-Atelier-Stream, where each request supersedes the one
# before and those still queued are dropped before a GL worker sees them.
#   bench/drag.sh [BUILD_DIR] [MODEL under /usr/share/assimp/models]
set -uo pipefail
build=${1:-build}
model=${2:-glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb}
views=${VIEWS:-30}
gap=${GAP_MS:-33}
atelier=$(realpath "$build/cli/atelier")
port=$((20000 + RANDOM % 20000))
"$atelier" serve --models /usr/share/assimp/models --port "$port" --workers 1 --quiet >/dev/null 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null' EXIT
for _ in $(seq 300); do curl -sf "localhost:$port/api/v1/health/ready" >/dev/null && break; sleep 0.1; done
curl -s -o /dev/null "localhost:$port/api/v1/render?model=$model&width=224&height=168"  # imported
metric() { curl -s "localhost:$port/metrics" | awk -v k="$1" '$1 == k {print $2}'; }
for mode in plain stream; do
  before=$(metric 'atelier_renders_dropped_total{reason="superseded"}')
  start=$(date +%s.%N)
  for i in $(seq 1 "$views"); do
    header=()
    [ $mode = stream ] && header=(-H "X-Atelier-Stream: drag-$mode")
    curl -s -o /dev/null "${header[@]}" \
      "localhost:$port/api/v1/render?model=$model&width=224&height=168&samples=1&azimuth=$((i * 3 + RANDOM % 2))&seed=$RANDOM" &
    sleep "$(echo "$gap / 1000" | bc -l)"
  done
  wait $(jobs -p | grep -v "^$pid$") 2>/dev/null
  end=$(date +%s.%N)
  after=$(metric 'atelier_renders_dropped_total{reason="superseded"}')
  dropped=$((${after%.*} - ${before%.*}))
  printf "%-7s %d views: %d rendered, %d dropped as superseded, the last answered %.2f s after the first was sent\n" \
    "$mode" "$views" $((views - dropped)) "$dropped" "$(echo "$end - $start" | bc -l)"
done
