#!/usr/bin/env bash
# What the warm-up buys: the first requests of a style after the server starts, at a size the
# warm-up did not draw (the web client asks for its box times the device pixel ratio), with
# and without the warm-up (--no-warmup). Two workers: the first two requests of a style land
# on one each. Server-Timing's render figure per request, in ms.
#   bench/first_request.sh [BUILD_DIR] [WIDTHxHEIGHT]
set -euo pipefail
build=${1:-build}
size=${2:-640x480}
models=/usr/share/assimp/models/OBJ
[ -f "$models/WusonOBJ.obj" ] || { echo "needs Debian's assimp-testmodels" >&2; exit 1; }
w=${size%x*} h=${size#*x}
one() {  # $1 = serve flags
  local port=$((20000 + RANDOM % 20000))
  "$build/cli/atelier" serve --models "$models" --port "$port" --quiet $1 > /dev/null 2>&1 &
  local pid=$!
  for _ in $(seq 600); do
    curl -sf "http://127.0.0.1:$port/api/v1/health/ready" > /dev/null && break
    sleep 0.1
  done
  curl -sf "http://127.0.0.1:$port/api/v1/render?model=WusonOBJ.obj&width=16&height=16" > /dev/null  # import it
  for style in cel phong; do
    printf '%-12s %-6s' "${1:-warm-up}" "$style"
    for i in 1 2 3 4; do
      t=$(curl -sf -D - -o /dev/null "http://127.0.0.1:$port/api/v1/render?model=WusonOBJ.obj&style=$style&width=$w&height=$h&azimuth=$((30 + i))" |
        tr -d '\r' | sed -n 's/^[Ss]erver-[Tt]iming:.*render;dur=\([0-9.]*\).*/\1/p')
      printf ' %6s' "$t"
    done
    echo
  done
  kill "$pid"
  wait "$pid" 2> /dev/null || true
}
echo "first four $size requests per style, render ms (Server-Timing)"
one "--no-warmup"
one ""
