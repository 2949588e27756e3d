#!/usr/bin/env bash
# Issue 13's catalogue figure: every model of assimp-testmodels in the OBJ, glTF2, FBX, PLY and
# Collada folders x STYLES (phong,cel,pencil) x 4 views at SIZE (512x512), as one
# `atelier batch` (images/s, peak RSS) and, side by side in the same run, one `atelier render`
# process per image for the first PER_PROCESS (60) of the same jobs.
#   bench/batch_catalogue.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
styles=${STYLES:-phong,cel,pencil}
size=${SIZE:-512x512}
per=${PER_PROCESS:-60}
corpus=/usr/share/assimp/models
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
kept=()
while IFS= read -r f; do kept+=(--models "$f"); done < <(
  find "$corpus/OBJ" "$corpus/glTF2" "$corpus/FBX" "$corpus/PLY" "$corpus/Collada" -type f \
    \( -iname '*.obj' -o -iname '*.gltf' -o -iname '*.glb' -o -iname '*.fbx' -o -iname '*.ply' \
       -o -iname '*.dae' \) | sort)
echo "models: $((${#kept[@]} / 2))"
start=$(date +%s.%N)
/usr/bin/time -f "%M" -o "$out/rss" "$build/cli/atelier" batch "${kept[@]}" --styles "$styles" \
  --views front,iso,left,top --size "$size" -o "$out/b/{index}-{name}/{style}-{view}.png" --json -q \
  > "$out/events" || true
end=$(date +%s.%N)
done=$(grep -c '"status":"done"' "$out/events" || true)
failed=$(grep -c '"status":"failed"' "$out/events" || true)
batch_rate=$(echo "$done / ($end - $start)" | bc -l)
printf "batch: %d images (%d jobs failed: models Assimp cannot read) in %.1f s = %.2f images/s, peak RSS %d MB\n" \
  "$done" "$failed" "$(echo "$end - $start" | bc -l)" "$batch_rate" $(($(tail -1 "$out/rss") / 1024))
# The same jobs, one process each (the first $per that the batch rendered).
mapfile -t jobs < <(grep '"status":"done"' "$out/events" | head -n "$per" |
  python3 -c 'import json,sys
for l in sys.stdin:
  e=json.loads(l); print(e["model"], e["style"], e["view"])')
start=$(date +%s.%N)
for j in "${jobs[@]}"; do
  read -r model style view <<< "$j"
  "$build/cli/atelier" render "$model" -o "$out/p.png" --style "$style" --view "$view" --size "$size" -q || true
done
end=$(date +%s.%N)
proc_rate=$(echo "${#jobs[@]} / ($end - $start)" | bc -l)
printf "one process per image: %d images in %.1f s = %.2f images/s; batch / per-process = %.1fx\n" \
  "${#jobs[@]}" "$(echo "$end - $start" | bc -l)" "$proc_rate" "$(echo "$batch_rate / $proc_rate" | bc -l)"
