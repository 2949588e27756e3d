#!/usr/bin/env bash
# Peers side by side in one run: whole-process time for one 800x600 image of the same model.
#   f3d --output (under xvfb-run: f3d 1.3.1 needs X), Blender EEVEE toon + Freestyle (when
#   installed), `atelier render` (a cold process), and one request to a warm `atelier serve`.
# Medians of RUNS (default 5). Peers that are not installed are reported as such.
#   bench/peers.sh [BUILD_DIR] [MODEL]
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
model=${2:-/usr/share/assimp/models/OBJ/WusonOBJ.obj}
runs=${RUNS:-5}
out=$(mktemp -d)
trap 'rm -rf "$out"; [ -n "${pid:-}" ] && kill $pid 2>/dev/null' EXIT

median() { sort -n | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
timeit() {  # prints seconds for one run of "$@"
  local s e
  s=$(date +%s.%N); "$@" >/dev/null 2>&1; e=$(date +%s.%N)
  echo "$e - $s" | bc -l
}
measure() {  # name, command...
  local name=$1; shift
  local times=()
  for _ in $(seq "$runs"); do times+=("$(timeit "$@")"); done
  printf "%s\n" "${times[@]}" | median
}

echo "model: $model, 800x600, median of $runs whole-process runs"
atelier=$(measure atelier "$build/cli/atelier" render "$model" -o "$out/a.png" --style cel --size 800x600)
printf "%-44s %8.3f s\n" "atelier render --style cel (cold process)" "$atelier"

port=$((20000 + RANDOM % 20000))
"$build/cli/atelier" serve --models "$(dirname "$model")" --port "$port" --quiet >/dev/null 2>&1 &
pid=$!
for _ in $(seq 100); do curl -sf "http://127.0.0.1:$port/api/v1/health" >/dev/null && break; sleep 0.1; done
id=$(basename "$model")
curl -sf -o /dev/null "http://127.0.0.1:$port/api/v1/render?model=$id&style=cel&width=800&height=600&seed=0"  # warm
warm=$(for i in $(seq 20); do curl -sf -o /dev/null -w '%{time_total}\n' "http://127.0.0.1:$port/api/v1/render?model=$id&style=cel&width=800&height=600&seed=$i"; done | median)
printf "%-44s %8.3f s\n" "warm atelier serve, one cel request (miss)" "$warm"
hit=$(for i in $(seq 20); do curl -sf -o /dev/null -w '%{time_total}\n' "http://127.0.0.1:$port/api/v1/render?model=$id&style=cel&width=800&height=600&seed=1"; done | median)
printf "%-44s %8.3f s\n" "warm atelier serve, repeated request (hit)" "$hit"

if command -v f3d >/dev/null && command -v Xvfb >/dev/null; then
  # One X server for every run, started beforehand: f3d's own time, not Xvfb's start-up.
  Xvfb :97 -screen 0 1024x768x24 >/dev/null 2>&1 &
  xvfb=$!
  sleep 1
  f3d=$(DISPLAY=:97 measure f3d f3d --output "$out/f.png" --resolution 800,600 "$model")
  kill $xvfb 2>/dev/null
  printf "%-44s %8.3f s\n" "f3d --output (running Xvfb)" "$f3d"
  printf "  ratios: atelier cold / f3d = %.2f; f3d / warm request = %.1fx\n" "$(echo "$atelier / $f3d" | bc -l)" "$(echo "$f3d / $warm" | bc -l)"
else
  echo "f3d: not installed (apt-get install f3d xvfb)"
fi
if command -v blender >/dev/null; then
  cat > "$out/toon.py" <<'PY'
import bpy, sys
model = sys.argv[sys.argv.index("--") + 1]; out = sys.argv[sys.argv.index("--") + 2]
bpy.ops.wm.read_factory_settings(use_empty=True)
ext = model.rsplit(".", 1)[-1].lower()
{"obj": lambda: bpy.ops.import_scene.obj(filepath=model), "glb": lambda: bpy.ops.import_scene.gltf(filepath=model),
 "gltf": lambda: bpy.ops.import_scene.gltf(filepath=model)}[ext]()
scene = bpy.context.scene
scene.render.engine = "BLENDER_EEVEE"; scene.render.resolution_x = 800; scene.render.resolution_y = 600
scene.render.use_freestyle = True
mat = bpy.data.materials.new("toon"); mat.use_nodes = True
nodes = mat.node_tree.nodes; links = mat.node_tree.links
bsdf = nodes["Principled BSDF"]; s2rgb = nodes.new("ShaderNodeShaderToRGB"); ramp = nodes.new("ShaderNodeValToRGB")
ramp.color_ramp.interpolation = "CONSTANT"; out_node = nodes["Material Output"]
links.new(bsdf.outputs[0], s2rgb.inputs[0]); links.new(s2rgb.outputs[0], ramp.inputs[0]); links.new(ramp.outputs[0], out_node.inputs[0])
for o in scene.objects:
    if o.type == "MESH": o.data.materials.clear(); o.data.materials.append(mat)
bpy.ops.object.camera_add(); cam = bpy.context.object; scene.camera = cam
bpy.ops.object.select_all(action="DESELECT")
for o in scene.objects:
    if o.type == "MESH": o.select_set(True)
bpy.ops.view3d.camera_to_view_selected() if False else None
bpy.ops.object.light_add(type="SUN")
import mathutils
meshes = [o for o in scene.objects if o.type == "MESH"]
pts = [o.matrix_world @ mathutils.Vector(c) for o in meshes for c in o.bound_box]
centre = sum(pts, mathutils.Vector()) / len(pts); radius = max((p - centre).length for p in pts)
cam.location = centre + mathutils.Vector((1.5, -2.5, 1.2)).normalized() * radius * 3.2
cam.rotation_euler = (centre - cam.location).to_track_quat("-Z", "Y").to_euler()
scene.render.filepath = out; bpy.ops.render.render(write_still=True)
PY
  bl=$(measure blender blender -b --factory-startup -P "$out/toon.py" -- "$model" "$out/b.png")
  printf "%-44s %8.3f s\n" "Blender EEVEE toon + Freestyle" "$bl"
  printf "  ratio: Blender / atelier cold = %.1fx\n" "$(echo "$bl / $atelier" | bc -l)"
else
  echo "blender: not installed (apt-get install blender)"
fi
