#!/usr/bin/env bash
# docs/images/styles-on-six-models.jpg: the five default styles (columns) on six models of
# Debian's assimp-testmodels (rows): Wuson, the Collada duck, the spider with its textures, the
# two-cylinder engine, the textured box and a human figure with fingers and a face.
# Needs ImageMagick's montage (apt-get install imagemagick; not a build or test dependency).
#   docs/tools/gallery.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
m=/usr/share/assimp/models
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
models=("$m/OBJ/WusonOBJ.obj" "$m/Collada/duck.dae" "$m/OBJ/spider.obj"
  "$m/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb"
  "$m/glTF2/BoxTextured-glTF/BoxTextured.gltf" "$m/Collada/human.zae")
styles=(phong cel pencil watercolor gooch)
model_args=()
for f in "${models[@]}"; do model_args+=(--models "$f"); done
styles_csv=$(IFS=,; echo "${styles[*]}")
"$build/cli/atelier" batch "${model_args[@]}" --styles "$styles_csv" --size 320x320 \
  -o "$out/{name}-{style}.png" -q
args=()
for f in "${models[@]}"; do
  name=$(basename "$f")
  name=${name%.*}
  for s in "${styles[@]}"; do args+=(-label "$s" "$out/$name-$s.png"); done
done
montage "${args[@]}" -tile 5x6 -geometry 240x240+4+4 -font DejaVu-Sans -pointsize 14 -quality 82 \
  "$(dirname "$0")/../images/styles-on-six-models.jpg"
