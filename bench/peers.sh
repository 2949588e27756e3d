#!/usr/bin/env bash
# Peers side by side in one run: whole-process time for one 800x600 image of the same model.
#   f3d --output (under xvfb-run: f3d 1.3.1 needs X), Blender EEVEE toon + Freestyle (when
#   installed), `atelier render` (a cold process), and one request to a warm `atelier serve`.
# Medians of RUNS (default 5). Peers that are not installed are reported as such.
#   bench/peers.sh [BUILD_DIR] [MODEL]   (images and logs: $PEERS_OUT, default BUILD_DIR/bench-output/peers)
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
model=${2:-/usr/share/assimp/models/OBJ/WusonOBJ.obj}
runs=${RUNS:-5}
images=${PEERS_OUT:-$build/bench-output/peers}  # every peer's image, kept to be looked at
mkdir -p "$images"
trap '[ -n "${pid:-}" ] && kill $pid 2>/dev/null; [ -n "${xvfb:-}" ] && kill $xvfb 2>/dev/null' EXIT

# KV=FILE appends "name value" lines for bench/report.py.
kv() { if [ -n "${KV:-}" ]; then echo "$1 $2" >> "$KV"; fi; }
median() { sort -n | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
# measure OUTPUT command...: median seconds of RUNS runs. A run that fails or writes no OUTPUT
# stops the script: a crashed peer must not be timed (Blender once was, before its script set a
# line style). The last run's output is in $images/*.log.
measure() {
  local output=$1; shift
  local times=() s e rc log="${output%.png}.log"
  for _ in $(seq "$runs"); do
    rm -f "$output"
    s=$(date +%s.%N); "$@" >"$log" 2>&1; rc=$?; e=$(date +%s.%N)
    if [ $rc -ne 0 ] || [ ! -s "$output" ]; then
      echo "FAILED: $* (exit $rc, output ${output}: $([ -s "$output" ] && echo present || echo missing)); see $log" >&2
      exit 1
    fi
    times+=("$(echo "$e - $s" | bc -l)")
  done
  printf "%s\n" "${times[@]}" | median
}

echo "model: $model, 800x600, median of $runs whole-process runs"
atelier=$(measure "$images/atelier-cel.png" "$build/cli/atelier" render "$model" -o "$images/atelier-cel.png" --style cel --size 800x600) || exit 1
printf "%-44s %8.3f s\n" "atelier render --style cel (cold process)" "$atelier"
kv peers.atelier_cold_s "$atelier"

port=$((20000 + RANDOM % 20000))
"$build/cli/atelier" serve --models "$(dirname "$model")" --port "$port" --quiet >/dev/null 2>&1 &
pid=$!
for _ in $(seq 100); do curl -sf "http://127.0.0.1:$port/api/v1/health" >/dev/null && break; sleep 0.1; done
id=$(basename "$model")
# One request to warm each style's programs, then 20 misses (a new seed each) per style.
warmRequest() {  # style -> median seconds of a cache miss
  curl -sf -o /dev/null "http://127.0.0.1:$port/api/v1/render?model=$id&style=$1&width=800&height=600&seed=0"
  for i in $(seq 20); do curl -sf -o /dev/null -w '%{time_total}\n' "http://127.0.0.1:$port/api/v1/render?model=$id&style=$1&width=800&height=600&seed=$i"; done | median
}
warm=$(warmRequest cel)
printf "%-44s %8.3f s\n" "warm atelier serve, one cel request (miss)" "$warm"
kv peers.warm_cel_s "$warm"
warmPhong=$(warmRequest phong)
printf "%-44s %8.3f s\n" "warm atelier serve, one phong request (miss)" "$warmPhong"
kv peers.warm_phong_s "$warmPhong"
hit=$(for i in $(seq 20); do curl -sf -o /dev/null -w '%{time_total}\n' "http://127.0.0.1:$port/api/v1/render?model=$id&style=cel&width=800&height=600&seed=1"; done | median)
printf "%-44s %8.3f s\n" "warm atelier serve, repeated request (hit)" "$hit"
kv peers.warm_hit_s "$hit"

if command -v f3d >/dev/null && command -v Xvfb >/dev/null; then
  # One X server for every run, started beforehand: f3d's own time, not Xvfb's start-up.
  Xvfb :97 -screen 0 1024x768x24 >/dev/null 2>&1 &
  xvfb=$!
  sleep 1
  f3d=$(DISPLAY=:97 measure "$images/f3d.png" f3d --output "$images/f3d.png" --resolution 800,600 "$model") || exit 1
  kill $xvfb 2>/dev/null
  printf "%-44s %8.3f s\n" "f3d --output (running Xvfb)" "$f3d"
  kv peers.f3d_s "$f3d"
  printf "  ratios: atelier cold / f3d = %.2f; f3d / warm cel request = %.1fx; f3d / warm phong request (f3d's own look) = %.1fx\n" \
    "$(echo "$atelier / $f3d" | bc -l)" "$(echo "$f3d / $warm" | bc -l)" "$(echo "$f3d / $warmPhong" | bc -l)"
else
  echo "f3d: not installed (apt-get install f3d xvfb)"
fi
if command -v blender >/dev/null; then
  bl=$(measure "$images/blender.png" blender -b --factory-startup -P "$here/blender_toon.py" -- "$model" "$images/blender.png") || exit 1
  printf "%-44s %8.3f s\n" "Blender EEVEE toon + Freestyle" "$bl"
  kv peers.blender_s "$bl"
  printf "  ratio: Blender / atelier cold = %.1fx\n" "$(echo "$bl / $atelier" | bc -l)"
else
  echo "blender: not installed (apt-get install blender)"
fi
