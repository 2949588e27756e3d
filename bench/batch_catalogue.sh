#!/usr/bin/env bash
# Issue 13's catalogue figures, side by side in one run. The jobs: every model of
# assimp-testmodels in the OBJ, glTF2, FBX, PLY and Collada folders x 4 views (front, iso, left,
# top) at SIZE (512x512), for each of STYLES (phong,cel,pencil). Per style:
#   (1) one `atelier batch` (images/s, peak RSS);
#   (2) a warm `atelier serve` given the same jobs (the ones the batch rendered) as GET requests,
#       CLIENTS (4) at a time so its workers never wait for a request; target: batch >= 90% of it.
# Then, on PER_PROCESS (60) of the phong jobs, every k-th one so they span the catalogue:
#   (3) one `atelier render` process per image;
#   (4) one f3d process per image under a running Xvfb (when f3d and Xvfb are installed; f3d's
#       own default view of each model): target: batch phong >= 20x f3d.
# And (5) the first style's batch again with all five passes beside every image (PASSES=0 skips
# it), right after one more beauty-only batch, so the pair is measured side by side: target:
# the passes cost at most 30%.
#   bench/batch_catalogue.sh [BUILD_DIR]        KV=FILE appends "name value" lines for report.py
set -euo pipefail
build=${1:-build}
styles=${STYLES:-phong,cel,pencil}
size=${SIZE:-512x512}
per=${PER_PROCESS:-60}
clients=${CLIENTS:-4}
corpus=/usr/share/assimp/models
atelier=$(realpath "$build/cli/atelier")
out=$(mktemp -d)
trap '[ -n "${pid:-}" ] && kill $pid 2>/dev/null; [ -n "${xvfb:-}" ] && kill $xvfb 2>/dev/null; rm -rf "$out"' EXIT
kv() { if [ -n "${KV:-}" ]; then echo "$1 $2" >> "$KV"; fi; }
now() { date +%s.%N; }
rate() { echo "$1 / ($3 - $2)" | bc -l; }  # count start end -> per second

models=()
while IFS= read -r f; do models+=(--models "$f"); done < <(
  find "$corpus/OBJ" "$corpus/glTF2" "$corpus/FBX" "$corpus/PLY" "$corpus/Collada" -type f \
    \( -iname '*.obj' -o -iname '*.gltf' -o -iname '*.glb' -o -iname '*.fbx' -o -iname '*.ply' \
       -o -iname '*.dae' \) | sort)
w=${size%x*}
h=${size#*x}
echo "catalogue: $((${#models[@]} / 2)) model files x 4 views at $size; server: $clients requests at a time"

port=$((20000 + RANDOM % 20000))
"$atelier" serve --models "$corpus" --port "$port" --quiet >"$out/server.log" 2>&1 &
pid=$!
# Ready means warmed up too: the warm-up renders every style and would slow the first batch.
for _ in $(seq 300); do curl -sf "http://127.0.0.1:$port/api/v1/health" | grep -q '"ready": true' && break; sleep 0.1; done

declare -A batch_rates
total_done=0
total_s=0
for style in ${styles//,/ }; do
  start=$(now)
  /usr/bin/time -f "%M" -o "$out/rss" "$atelier" batch "${models[@]}" --styles "$style" \
    --views front,iso,left,top --size "$size" -o "$out/b/{index}-{name}/{style}-{view}.png" \
    --json -q > "$out/events-$style" || true  # exit 7: some models Assimp cannot read
  end=$(now)
  done=$(grep -c '"status":"done"' "$out/events-$style" || true)
  failed=$(grep -c '"status":"failed"' "$out/events-$style" || true)
  batch_rate=$(rate "$done" "$start" "$end")
  batch_rates[$style]=$batch_rate
  total_done=$((total_done + done))
  total_s=$(echo "$total_s + $end - $start" | bc -l)
  # The same jobs as requests to the warm server: model ids are paths under the corpus.
  grep '"status":"done"' "$out/events-$style" | python3 -c '
import json, sys, urllib.parse
corpus, port, w, h = sys.argv[1:]
for line in sys.stdin:
    e = json.loads(line)
    model = e["model"][len(corpus) + 1:]
    q = urllib.parse.urlencode({"model": model, "style": e["style"], "view": e["view"], "width": w, "height": h})
    print(f"http://127.0.0.1:{port}/api/v1/render?{q}")' "$corpus" "$port" "$w" "$h" > "$out/urls-$style"
  curl -sf -o /dev/null "$(head -1 "$out/urls-$style")" || true  # the style's programs are warm
  start=$(now)
  xargs -P "$clients" -n 1 curl -s -o /dev/null -w '%{http_code}\n' < "$out/urls-$style" > "$out/codes-$style" || true
  end=$(now)
  served=$(grep -c '^200$' "$out/codes-$style" || true)
  server_rate=$(rate "$served" "$start" "$end")
  printf "%-7s batch: %4d images (%d jobs failed: models Assimp cannot read) = %6.2f images/s, peak RSS %4d MB | warm server: %4d of them = %6.2f images/s | batch / server = %3.0f%%\n" \
    "$style" "$done" "$failed" "$batch_rate" $(($(tail -1 "$out/rss") / 1024)) "$served" "$server_rate" \
    "$(echo "100 * $batch_rate / $server_rate" | bc -l)"
  kv "catalogue.batch_${style}_per_s" "$batch_rate"
  kv "catalogue.server_${style}_per_s" "$server_rate"
  kv "catalogue.batch_${style}_rss_mb" $(($(tail -1 "$out/rss") / 1024))
done
kill $pid && wait $pid 2>/dev/null || true
pid=
printf "all styles: %d images in %.1f s of batch = %.2f images/s\n" "$total_done" "$total_s" "$(echo "$total_done / $total_s" | bc -l)"

first=$(echo "$styles" | cut -d, -f1)
# Every k-th rendered job, so the sample spans the catalogue (small and large models alike).
mapfile -t jobs < <(grep '"status":"done"' "$out/events-$first" |
  python3 -c 'import json,sys
lines=sys.stdin.readlines(); per=int(sys.argv[1]); k=max(1, len(lines)//per)
for l in lines[::k][:per]:
  e=json.loads(l); print(e["model"], e["view"])' "$per")
start=$(now)
for j in "${jobs[@]}"; do
  read -r model view <<< "$j"
  "$atelier" render "$model" -o "$out/p.png" --style "$first" --view "$view" --size "$size" -q || true
done
end=$(now)
proc_rate=$(rate "${#jobs[@]}" "$start" "$end")
printf "one atelier render process per image (%s): %d images = %.2f images/s\n" "$first" "${#jobs[@]}" "$proc_rate"
kv catalogue.per_process_per_s "$proc_rate"

if command -v f3d >/dev/null && command -v Xvfb >/dev/null; then
  # One X server for every run, started beforehand: f3d's own time, not Xvfb's start-up.
  Xvfb :98 -screen 0 1024x768x24 >/dev/null 2>&1 &
  xvfb=$!
  sleep 1
  ok=0
  start=$(now)
  for j in "${jobs[@]}"; do
    read -r model view <<< "$j"
    rm -f "$out/f.png"
    # f3d 1.3.1 segfaults on a few corpus models: counted as images it did not make.
    # `|| true`: under set -e a subshell would stop at f3d's failure, before a `; true`.
    (DISPLAY=:98 f3d --output "$out/f.png" --resolution "$w,$h" "$model" >/dev/null 2>&1 || true) 2>/dev/null
    [ -s "$out/f.png" ] && ok=$((ok + 1))
  done
  end=$(now)
  kill $xvfb 2>/dev/null || true
  xvfb=
  f3d_rate=$(rate "$ok" "$start" "$end")
  printf "one f3d process per image (running Xvfb): %d of %d images = %.2f images/s\n" "$ok" "${#jobs[@]}" "$f3d_rate"
  kv catalogue.f3d_per_s "$f3d_rate"
fi
if [ "${PASSES:-1}" != 0 ]; then
  timedBatch() {  # extra batch flags... -> seconds of one batch of the first style
    local s e
    rm -rf "$out/pb"
    s=$(now)
    "$atelier" batch "${models[@]}" --styles "$first" --views front,iso,left,top --size "$size" \
      -o "$out/pb/{index}-{name}/{style}-{view}.png" -q "$@" > /dev/null 2>&1 || true
    e=$(now)
    echo "$e - $s" | bc -l
  }
  beauty_s=$(timedBatch)
  passes_s=$(timedBatch --passes depth,normal,mask,id,material)
  printf "batch %s with all five passes: %.2f s against %.2f s for the beauty alone = %+.0f%%\n" \
    "$first" "$passes_s" "$beauty_s" "$(echo "100 * ($passes_s / $beauty_s - 1)" | bc -l)"
  kv catalogue.passes_cost_pct "$(echo "100 * ($passes_s / $beauty_s - 1)" | bc -l)"
fi
printf "batch %s / one process per image = %.1fx\n" "$first" "$(echo "${batch_rates[$first]} / $proc_rate" | bc -l)"
[ -n "${f3d_rate:-}" ] && printf "batch %s / f3d = %.1fx\n" "$first" "$(echo "${batch_rates[$first]} / $f3d_rate" | bc -l)"
exit 0
