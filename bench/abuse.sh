#!/usr/bin/env bash
# Issue 11's starvation scenario against a fresh server with default flags: a generated
# 2M-triangle mesh, HEAVY (8) concurrent 4096x4096 renders of it, and a small 320x240 render
# asked a second later. Prints each answer's status and time, the small render's wait, the
# server's CPU use after the last answer (work that goes on after a 504 shows here) and its RSS
# before, at peak and 10 s after. SERVER_ARGS adds serve flags; STYLE picks the heavy style.
#   bench/abuse.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
heavy=${HEAVY:-8}
style=${STYLE:-phong}
dir=$(mktemp -d)
port=$((20000 + RANDOM % 20000))
python3 "$here/make_grid.py" 2000000 "$dir/grid2m.ply"
cp "$here/../samples/knot.obj" "$dir/"
"$build/cli/atelier" serve --models "$dir" --port "$port" --quiet ${SERVER_ARGS:-} >"$dir/server.log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null || true; rm -rf "$dir"' EXIT
url="http://127.0.0.1:$port/api/v1"
for _ in $(seq 600); do curl -sf "$url/health" | grep -q '"ready":true' && break; sleep 0.1; done
kb() { awk -v k="$1:" '$1 == k {print $2}' /proc/$pid/status; }
cpu() { awk '{print $14 + $15}' /proc/$pid/stat; }  # utime + stime, clock ticks
ask() {  # $1 = name, $2 = query; prints "name status seconds"
  curl -s -o /dev/null -w "$1 %{http_code} %{time_total}\n" "$url/render?$2"
}
curl -s -o /dev/null "$url/render?model=knot.obj&width=64&height=64"
start_rss=$(kb VmRSS)
t0=$(date +%s.%N)
curl -s -o /dev/null -w "import of grid2m.ply (first small render) %{http_code} %{time_total} s\n" \
  "$url/render?model=grid2m.ply&width=64&height=64"
imported_rss=$(kb VmRSS)
for i in $(seq "$heavy"); do
  ask "heavy-$i" "model=grid2m.ply&style=$style&width=4096&height=4096&azimuth=$i" > "$dir/heavy-$i" &
done
sleep 1
ask small "model=knot.obj&width=320&height=240" > "$dir/small" &
wait $(jobs -p | grep -v "^$pid$") 2>/dev/null || true
while [ "$(ls "$dir"/heavy-* "$dir/small" | xargs cat | wc -l)" -lt $((heavy + 1)) ]; do sleep 0.2; done
done_at=$(date +%s.%N)
cat "$dir"/heavy-* "$dir/small"
c0=$(cpu); sleep 3; c1=$(cpu)
echo "server CPU in the 3 s after the last answer: $(( (c1 - c0) * 100 / $(getconf CLK_TCK) / 3 ))% of a core"
echo "all answered after $(echo "$done_at - $t0" | bc) s"
sleep 7
echo "RSS: ${start_rss} kB at start, ${imported_rss} kB with grid2m imported, peak $(kb VmHWM) kB, 10 s after $(kb VmRSS) kB"
