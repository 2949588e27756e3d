#!/usr/bin/env bash
# The cost of sandboxed imports against in-process ones: for each model, the import time a
# fresh server reports in Server-Timing (import;dur) for its first render, with
# --isolate-imports (the default) and --in-process-imports, alternating, RUNS times each.
#   bench/import_cost.sh [BUILD_DIR] MODELS_DIR MODEL...
set -euo pipefail
build=${1:-build}; dir=$2; shift 2
runs=${RUNS:-3}
printf "%-24s %14s %14s %10s\n" model "in-process ms" "isolated ms" "added"
for model in "$@"; do
  declare -A sum=([in]=0 [iso]=0)
  for _ in $(seq "$runs"); do
    for mode in in iso; do
      flag=--in-process-imports; [ "$mode" = iso ] && flag=--isolate-imports
      port=$((20000 + RANDOM % 20000))
      "$build/cli/atelier" serve --models "$dir" --port "$port" --no-warmup -q $flag --max-triangles 5000000 >/dev/null 2>&1 &
      pid=$!
      for _ in $(seq 100); do curl -sf "http://127.0.0.1:$port/api/v1/health" >/dev/null && break; sleep 0.05; done
      ms=$(curl -s -D - -o /dev/null "http://127.0.0.1:$port/api/v1/render?model=$model&width=16&height=16" |
           tr -d '\r' | sed -n 's/.*import;dur=\([0-9.]*\).*/\1/p')
      kill "$pid"; wait "$pid" 2>/dev/null || true
      sum[$mode]=$(echo "${sum[$mode]} + ${ms:-0}" | bc -l)
    done
  done
  in=$(echo "${sum[in]} / $runs" | bc -l); iso=$(echo "${sum[iso]} / $runs" | bc -l)
  printf "%-24s %14.1f %14.1f %9.1f%%\n" "$model" "$in" "$iso" "$(echo "($iso - $in) * 100 / $in" | bc -l)"
done
