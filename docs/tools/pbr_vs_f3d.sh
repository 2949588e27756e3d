#!/usr/bin/env bash
# docs/images/pbr-vs-f3d.jpg: Atelier's pbr style (left of each pair) beside f3d 1.3's own PBR
# render (right) of the same real glTF files, from the same camera (eye, target and vertical
# field of view computed here from `atelier info --json`'s bounding sphere and passed to both).
# Needs f3d and Xvfb (f3d 1.3 needs X) and ImageMagick's montage; none is a build or test
# dependency (make bench installs f3d).
#   docs/tools/pbr_vs_f3d.sh [BUILD_DIR] [DRACO_TESTDATA]
# DRACO_TESTDATA: google/draco's testdata folder (CesiumMilkTruck, SpecGlossVsMetalRough).
set -euo pipefail
build=${1:-build}
draco=${2:-}
m=/usr/share/assimp/models/glTF2
out=$(mktemp -d)
trap 'rm -rf "$out"; [ -n "${xvfb:-}" ] && kill "$xvfb" 2>/dev/null; true' EXIT
models=("$m/2CylinderEngine-glTF-Binary/2CylinderEngine.glb" "$m/BoxTextured-glTF/BoxTextured.gltf"
  "$m/BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf")
if [ -n "$draco" ]; then
  models+=("$draco/CesiumMilkTruck/glTF/CesiumMilkTruck.gltf"
    "$draco/KhronosSampleModels/SpecGlossVsMetalRough/glTF/SpecGlossVsMetalRough.gltf"
    "$draco/KhronosSampleModels/Duck/glTF_Binary/Duck.glb")
fi
size=360
Xvfb :95 -screen 0 1280x1024x24 >/dev/null 2>&1 &
xvfb=$!
sleep 1
args=()
i=0
for f in "${models[@]}"; do
  # The camera: 30 degrees round, 20 up, the bounding sphere filling the height (fov 35).
  read -r eye target < <("$build/cli/atelier" info --json "$f" | python3 -c '
import json, math, sys
b = json.load(sys.stdin)["bounds"]; c = b["center"]; r = b["radius"]
az, el, fov = math.radians(30), math.radians(20), math.radians(35)
d = r / math.sin(fov / 2) * 1.02
e = [c[0] + d * math.cos(el) * math.sin(az), c[1] + d * math.sin(el), c[2] + d * math.cos(el) * math.cos(az)]
print(",".join("%.6g" % v for v in e), ",".join("%.6g" % v for v in c))')
  name=$(basename "${f%.*}")-$i
  "$build/cli/atelier" render "$f" --style pbr --eye "$eye" --target "$target" --fov 35 \
    --size "${size}x$size" -o "$out/$name-atelier.png" -q
  DISPLAY=:95 f3d --output "$out/$name-f3d.png" --resolution "$size,$size" -t -a \
    --bg-color 1,1,1 --camera-position "$eye" --camera-focal-point "$target" \
    --camera-view-up 0,1,0 --camera-view-angle 35 "$f" >/dev/null 2>&1 || true
  args+=(-label "$(basename "$f"): atelier pbr" "$out/$name-atelier.png"
    -label "f3d 1.3" "$out/$name-f3d.png")
  i=$((i + 1))
done
montage "${args[@]}" -tile 4x -geometry +4+4 -font DejaVu-Sans -pointsize 13 -quality 85 \
  "$(dirname "$0")/../images/pbr-vs-f3d.jpg"
