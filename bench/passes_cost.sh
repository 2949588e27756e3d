#!/usr/bin/env bash
# What the passes cost on the catalogue of bench/batch_catalogue.sh (assimp-testmodels' OBJ,
# glTF2, FBX, PLY and Collada files x front, iso, left, top at 512x512, phong), as PAIRS (5)
# alternated pairs of batches: the beauty alone, then all five passes beside every image.
# Prints each pair's wall and CPU (user + sys) seconds and the median wall cost; the bound
# (issue 25) is +30%.
#   bench/passes_cost.sh [BUILD_DIR]        KV=FILE appends "name value" lines for report.py
set -euo pipefail
build=${1:-build}
pairs=${PAIRS:-5}
corpus=/usr/share/assimp/models
atelier=$(realpath "$build/cli/atelier")
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
models=()
while IFS= read -r f; do models+=(--models "$f"); done < <(
  find "$corpus/OBJ" "$corpus/glTF2" "$corpus/FBX" "$corpus/PLY" "$corpus/Collada" -type f \
    \( -iname '*.obj' -o -iname '*.gltf' -o -iname '*.glb' -o -iname '*.fbx' -o -iname '*.ply' \
       -o -iname '*.dae' \) | sort)
batch() {  # extra flags... -> "wall cpu" seconds of one batch
  rm -rf "$out/o"
  local s e
  s=$(date +%s.%N)
  # Exit 7: the catalogue holds files Assimp cannot read (their jobs fail, and count).
  /usr/bin/time -o "$out/cpu" -f "%U %S" "$atelier" batch "${models[@]}" --styles phong \
    --views front,iso,left,top --size 512x512 -o "$out/o/{index}-{name}/{style}-{view}.png" \
    -q "$@" >/dev/null 2>&1 || true
  e=$(date +%s.%N)
  echo "$(echo "$e - $s" | bc -l) $(tail -1 "$out/cpu" | awk '{print $1 + $2}')"
}
costs=()
for i in $(seq "$pairs"); do
  read -r bw bc < <(batch)
  read -r pw pc < <(batch --passes depth,normal,mask,id,material)
  cost=$(echo "100 * ($pw / $bw - 1)" | bc -l)
  costs+=("$cost")
  printf "pair %d: beauty %.2f s (cpu %.2f), all five passes %.2f s (cpu %.2f): %+.0f%% wall, %+.0f%% cpu\n" \
    "$i" "$bw" "$bc" "$pw" "$pc" "$cost" "$(echo "100 * ($pc / $bc - 1)" | bc -l)"
done
median=$(printf "%s\n" "${costs[@]}" | sort -n | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}')
printf "median cost of the passes over %d pairs: %+.1f%% (bound +30%%)\n" "$pairs" "$median"
if [ -n "${KV:-}" ]; then echo "passes.median_cost_pct $median" >> "$KV"; fi
