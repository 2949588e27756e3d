#!/usr/bin/env bash
# Issue 13's memory figure: the resident memory of one `atelier batch` over COUNT (1000) models
# must stay flat, since each model is released once its jobs are done. The models are COUNT
# distinct paths cycling over the assimp-testmodels catalogue (OBJ, glTF2, FBX, PLY, Collada):
# each is a folder of hard links to the files of the model's own folder, so its .mtl, .bin and
# textures resolve, and the batch (which folds paths to one file) imports every one anew. One style and view at SIZE (256x256) so the run
# measures the import-render-release cycle; RSS (the batch's and its import workers', summed) is
# sampled five times a second.
#   bench/batch_rss_curve.sh [BUILD_DIR]        KV=FILE appends "name value" lines for report.py
set -euo pipefail
build=${1:-build}
count=${COUNT:-1000}
style=${STYLE:-cel}
size=${SIZE:-256x256}
corpus=/usr/share/assimp/models
atelier=$(realpath "$build/cli/atelier")
out=$(mktemp -d -p "${TMPDIR:-/tmp}")  # hard links: on the corpus's file system
trap '[ -n "${pid:-}" ] && kill $pid 2>/dev/null; rm -rf "$out"' EXIT
kv() { if [ -n "${KV:-}" ]; then echo "$1 $2" >> "$KV"; fi; }

mapfile -t files < <(find "$corpus/OBJ" "$corpus/glTF2" "$corpus/FBX" "$corpus/PLY" "$corpus/Collada" \
  -type f \( -iname '*.obj' -o -iname '*.gltf' -o -iname '*.glb' -o -iname '*.fbx' -o -iname '*.ply' \
  -o -iname '*.dae' \) | sort)
args=()
for i in $(seq 0 $((count - 1))); do
  f=${files[$((i % ${#files[@]}))]}
  mkdir "$out/m$i"
  cp -l "$(dirname "$f")"/* "$out/m$i/" 2>/dev/null || true  # files only, not subfolders
  [ -e "$out/m$i/$(basename "$f")" ] || { echo "cannot hard-link $f into $out (set TMPDIR to a folder on its file system)" >&2; exit 1; }
  args+=(--models "$out/m$i/$(basename "$f")")
done

"$atelier" batch "${args[@]}" --styles "$style" --views iso --size "$size" \
  -o "$out/img/{index}.png" --json -q > "$out/events" 2>"$out/stderr" &
pid=$!
: > "$out/samples"
while kill -0 $pid 2>/dev/null; do
  # The batch and its sandboxed import workers (children, and theirs): every byte it holds.
  children=$(pgrep -P $pid 2>/dev/null || true)
  procs="$pid $children"
  for c in $children; do procs="$procs $(pgrep -P $c 2>/dev/null || true)"; done
  rss=$(for q in $procs; do awk '/^VmRSS/ {print $2}' /proc/$q/status 2>/dev/null || true; done | awk '{s += $1} END {if (NR) print int(s / 1024)}')
  [ -n "$rss" ] && echo "$(grep -c '"index"' "$out/events" 2>/dev/null || true) $rss" >> "$out/samples"
  sleep 0.2
done
wait $pid || true  # exit 7: some models Assimp cannot read
pid=
done=$(grep -c '"status":"done"' "$out/events" || true)
failed=$(grep -c '"status":"failed"' "$out/events" || true)
echo "$count models ($done rendered, $failed failed: models Assimp cannot read), $style at $size, one batch"
# RSS when the batch had finished about 10%, 50% and 90% of its jobs, and the highest sample.
[ -n "${SAMPLES_TO:-}" ] && cp "$out/samples" "$SAMPLES_TO"
python3 - "$out/samples" "$count" "${KV:-}" <<'EOF'
import sys
samples = [tuple(map(int, l.split())) for l in open(sys.argv[1]) if len(l.split()) == 2]
count, kv = int(sys.argv[2]), sys.argv[3]
def at(fraction):
    return min(samples, key=lambda s: abs(s[0] - fraction * count))
points = [("start (10%)", at(0.1)), ("middle (50%)", at(0.5)), ("end (90%)", at(0.9))]
peak = max(samples, key=lambda s: s[1])
for name, (jobs, rss) in points:
    print(f"  {name:13} after {jobs:4} jobs: RSS {rss} MB")
print(f"  peak sample   after {peak[0]:4} jobs: RSS {peak[1]} MB")
if kv:
    with open(kv, "a") as f:
        for key, (_, (jobs, rss)) in zip(["start", "middle", "end"], points):
            f.write(f"batch_rss.{key}_mb {rss}\n")
        f.write(f"batch_rss.peak_mb {peak[1]}\n")
EOF
