# Blender 3.4 peer for bench/peers.sh: EEVEE toon shading (Shader to RGB -> constant two-tone
# ramp) + Freestyle lines, camera framing the model's bounding sphere, 800x600, EEVEE's default
# 64 samples. Usage: blender -b --factory-startup -P blender_toon.py -- MODEL OUT.png
import bpy, sys
model = sys.argv[sys.argv.index("--") + 1]; out = sys.argv[sys.argv.index("--") + 2]
bpy.ops.wm.read_factory_settings(use_empty=True)
ext = model.rsplit(".", 1)[-1].lower()
{"obj": lambda: bpy.ops.import_scene.obj(filepath=model), "glb": lambda: bpy.ops.import_scene.gltf(filepath=model),
 "gltf": lambda: bpy.ops.import_scene.gltf(filepath=model)}[ext]()
scene = bpy.context.scene
scene.render.engine = "BLENDER_EEVEE"; scene.render.resolution_x = 800; scene.render.resolution_y = 600
scene.render.use_freestyle = True
# The empty factory scene has no line style: Freestyle would fail at stroke rendering.
linesets = scene.view_layers[0].freestyle_settings.linesets
lineset = linesets[0] if len(linesets) else linesets.new("lines")
if lineset.linestyle is None: lineset.linestyle = bpy.data.linestyles.new("lines")
mat = bpy.data.materials.new("toon"); mat.use_nodes = True
nodes = mat.node_tree.nodes; links = mat.node_tree.links
bsdf = nodes["Principled BSDF"]; s2rgb = nodes.new("ShaderNodeShaderToRGB"); ramp = nodes.new("ShaderNodeValToRGB")
ramp.color_ramp.interpolation = "CONSTANT"; out_node = nodes["Material Output"]
# Two tones: shadow below half the light, lit above (the default ramp would be black below 1).
ramp.color_ramp.elements[0].color = (0.25, 0.25, 0.32, 1.0)
ramp.color_ramp.elements[1].position = 0.5; ramp.color_ramp.elements[1].color = (0.9, 0.9, 0.9, 1.0)
world = bpy.data.worlds.new("dim"); world.color = (0.05, 0.05, 0.05); scene.world = world
scene.render.film_transparent = True; scene.view_settings.view_transform = "Standard"
links.new(bsdf.outputs[0], s2rgb.inputs[0]); links.new(s2rgb.outputs[0], ramp.inputs[0]); links.new(ramp.outputs[0], out_node.inputs[0])
for o in scene.objects:
    if o.type == "MESH": o.data.materials.clear(); o.data.materials.append(mat)
bpy.ops.object.camera_add(); cam = bpy.context.object; scene.camera = cam
bpy.ops.object.select_all(action="DESELECT")
for o in scene.objects:
    if o.type == "MESH": o.select_set(True)
bpy.ops.view3d.camera_to_view_selected() if False else None
bpy.ops.object.light_add(type="SUN", rotation=(0.6, 0.3, 0.8)); bpy.context.object.data.energy = 4.0
import mathutils
meshes = [o for o in scene.objects if o.type == "MESH"]
pts = [o.matrix_world @ mathutils.Vector(c) for o in meshes for c in o.bound_box]
centre = sum(pts, mathutils.Vector()) / len(pts); radius = max((p - centre).length for p in pts)
cam.location = centre + mathutils.Vector((1.5, -2.5, 1.2)).normalized() * radius * 3.2
cam.rotation_euler = (centre - cam.location).to_track_quat("-Z", "Y").to_euler()
scene.render.filepath = out; bpy.ops.render.render(write_still=True)
