#!/usr/bin/env bash
# docs/images/views.png: the eight named views (camera.cpp's one table) of the Collada duck,
# which looks along +X in its own file, so each label can be checked against the picture.
# Needs ImageMagick's montage (apt-get install imagemagick; not a build or test dependency).
#   docs/tools/views_picture.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
views=front,back,left,right,top,bottom,iso,iso-back
"$build/cli/atelier" batch --models /usr/share/assimp/models/Collada/duck.dae --styles cel \
  --views "$views" --size 220x220 -o "$out/{view}.png" -q
args=()
for v in ${views//,/ }; do args+=(-label "$v" "$out/$v.png"); done
montage "${args[@]}" -tile 4x2 -geometry +6+6 -font DejaVu-Sans -pointsize 16 "$(dirname "$0")/../images/views.png"
