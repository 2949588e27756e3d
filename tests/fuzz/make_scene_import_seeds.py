#!/usr/bin/env python3
"""Writes corpus/scene_import/: small models from Debian's assimp-testmodels, each prefixed with
the byte that selects its extension in fuzz_scene_import.cpp (kExtensions). Rerun after
changing the list below; the seeds are committed, so make test does not need the package."""
import pathlib
import re
import struct
import sys

MODELS = pathlib.Path("/usr/share/assimp/models")
HERE = pathlib.Path(__file__).resolve().parent
OUT = HERE / "corpus" / "scene_import"

# (extension, file under MODELS): one or two small files per format Assimp reads.
SEEDS = [
    ("obj", "OBJ/box.obj"),
    ("obj", "OBJ/cube_with_vertexcolors.obj"),
    ("obj", "invalid/malformed.obj"),
    ("gltf", "glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf"),
    ("gltf", "glTF2/RecursiveNodes/RecursiveNodes.gltf"),
    ("gltf", "glTF2/simple_skin/simple_skin.gltf"),
    ("glb", "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"),
    ("glb", "glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb"),
    ("fbx", "FBX/boxWithCompressedCTypeArray.FBX"),
    ("fbx", "FBX/maxPbrMaterial_metalRough.fbx"),
    ("ply", "PLY/cube.ply"),
    ("ply", "PLY/cube_binary.ply"),
    ("stl", "STL/triangle.stl"),
    ("stl", "STL/Spider_binary.stl"),
    ("3ds", "3DS/fels.3ds"),
    ("3ds", "3DS/cubes_with_alpha.3DS"),
    ("dae", "Collada/cube_triangulate.dae"),
    ("dae", "Collada/cube_tristrips.dae"),
    ("off", "OFF/Cube.off"),
    ("off", "invalid/OutOfMemory.off"),
    ("md2", "MD2/sydney.md2"),  # trimmed to its first frame (300 KB otherwise)
    ("md5mesh", "MD5/SimpleCube.md5mesh"),
    ("mdl", "MDL/MDL (HL1)/blend_additive.mdl"),
    ("mdl", "MDL/MDL7 (3DGS A7)/Sphere_DiffPinkBlueSpec_Alpha90.mdl"),
    ("hmp", "HMP/terrain.hmp"),
    ("ms3d", "MS3D/twospheres.ms3d"),
    ("lwo", "LWO/LWO2/boxuv.lwo"),
    ("lwo", "LWO/LWOB/ConcavePolygon.lwo"),
    ("lws", "LWS/move_x_oldformat_56.lws"),
    ("ac", "AC/sample_subdiv.ac"),
    ("ac", "AC/SphereWithLight.ac"),
    ("x", "X/test_cube_text.x"),
    ("x", "X/test_cube_compressed.x"),
    ("smd", "SMD/triangle.smd"),
    ("ase", "ASE/ThreeCubesGreen.ASE"),
    ("irrmesh", "IRRMesh/testFormatDetection.xml"),
    ("xgl", "XGL/sample_official.xgl"),
    ("zgl", "XGL/cubes_with_alpha.zgl"),
    ("ogex", "OpenGEX/Example.ogex"),
    ("3mf", "3MF/box.3mf"),
    ("blend", "BLEND/BlenderDefault_250_Compressed.blend"),
    ("nff", "NFF/NFF/spheres.nff"),
    ("enff", "NFF/NFF/ManyEarthsNotJustOne.nff"),
    ("raw", "RAW/WithColor.raw"),
    ("cob", "COB/molecule.cob"),
    ("dxf", "DXF/PinkEggFromLW.dxf"),
    ("3d", "3D/box_d.3d"),
    ("uc", "3D/box.uc"),
    ("amf", "AMF/test_with_mat.amf"),
    ("irr", "IRR/box.irr"),
    ("lxo", "LWO/LXOB_Modo/sphereWithVertMap.lxo"),
    ("sib", "SIB/heffalump.sib"),
    ("x3d", "X3D/HelloX3dTrademark.x3d"),
]


def extensions():
    source = (HERE / "fuzz_scene_import.cpp").read_text()
    body = re.search(r"kExtensions = \{(.*?)\};", source, re.S).group(1)
    return re.findall(r'"([^"]+)"', body)


def md2_first_frame(data):
    """The model with its first animation frame only."""
    h = list(struct.unpack("<4s16i", data[:68]))
    framesize, skins, st, tris, glcmds = h[4], h[5], h[7], h[8], h[9]
    ofs = h[11:16]  # skins, st, tris, frames, glcmds
    sizes = [64 * skins, 4 * st, 12 * tris, framesize, 4 * glcmds]
    parts = [data[o:o + n] for o, n in zip(ofs, sizes)]
    h[10] = 1  # num_frames
    offset = 68
    for i, part in enumerate(parts):
        h[11 + i] = offset
        offset += len(part)
    h[16] = offset  # ofs_end
    return struct.pack("<4s16i", *h) + b"".join(parts)


def main():
    index = {e: i for i, e in enumerate(extensions())}
    OUT.mkdir(parents=True, exist_ok=True)
    for old in OUT.iterdir():
        old.unlink()
    total = 0
    for ext, rel in SEEDS:
        data = (MODELS / rel).read_bytes()
        if ext == "md2":
            data = md2_first_frame(data)
        if len(data) > 72 * 1024:
            sys.exit(f"{rel}: {len(data)} bytes, too large for a seed")
        name = OUT / (ext + "-" + re.sub(r"[^A-Za-z0-9-]+", "_", str(pathlib.Path(rel).with_suffix(""))))
        if name.exists():
            sys.exit(f"{name}: two seeds of that name")
        name.write_bytes(bytes([index[ext]]) + data)
        total += len(data) + 1
    print(f"{len(SEEDS)} seeds, {total} bytes in {OUT}")


if __name__ == "__main__":
    main()
