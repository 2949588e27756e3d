#!/usr/bin/env bash
# Issue 13's turntable figure: a FRAMES (36) frame SIZE (512x512) cel turntable of MODEL to
# animated WebP, MP4 and GIF (`atelier turntable --timings`: render and encode times), against
# the same 36 azimuths as stills in one process (`atelier batch` on a manifest). Target: encoding
# costs at most a fifth of the total.
#   bench/turntable.sh [BUILD_DIR] [MODEL]      KV=FILE appends "name value" lines for report.py
set -euo pipefail
build=${1:-build}
model=$(realpath "${2:-samples/knot.obj}")
frames=${FRAMES:-36}
size=${SIZE:-512x512}
style=${STYLE:-cel}
atelier=$(realpath "$build/cli/atelier")
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
kv() { if [ -n "${KV:-}" ]; then echo "$1 $2" >> "$KV"; fi; }

echo "$(basename "$model"), $frames frames, $style, $size"
for ext in webp mp4 gif; do
  line=$("$atelier" turntable "$model" -o "$out/spin.$ext" --frames "$frames" --style "$style" \
    --size "$size" --timings 2>&1 | grep '^timings:')
  bytes=$(stat -c %s "$out/spin.$ext")
  printf "%-5s %s; %d KB\n" "$ext" "${line#timings: }" $((bytes / 1024))
  read -r total encode share < <(echo "$line" | sed -E 's/.*encoded in ([0-9.]+) ms \(([0-9]+)% .*total ([0-9.]+) ms/\3 \1 \2/')
  kv "turntable.${ext}_total_ms" "$total"
  kv "turntable.${ext}_encode_ms" "$encode"
  kv "turntable.${ext}_encode_share" "$share"
done
w=${size%x*}
h=${size#*x}
python3 -c '
import json, sys
model, style, w, h, frames, out = sys.argv[1:]
for i in range(int(frames)):
    print(json.dumps({"model": model, "style": style, "width": int(w), "height": int(h),
                      "camera": {"azimuth": 360.0 * i / int(frames), "fit": "sphere"},
                      "output": f"{out}/stills/{i:03}.png"}))' "$model" "$style" "$w" "$h" "$frames" "$out" > "$out/stills.jsonl"
start=$(date +%s.%N)
"$atelier" batch "$out/stills.jsonl" -q
end=$(date +%s.%N)
stills=$(echo "1000 * ($end - $start)" | bc -l)
printf "%d stills (PNG) in one atelier batch process: %.0f ms\n" "$frames" "$stills"
kv turntable.stills_ms "$stills"
