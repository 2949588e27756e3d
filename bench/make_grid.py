#!/usr/bin/env python3
"""Writes a binary PLY grid of about N triangles (a wavy height field), for load scenarios.
   bench/make_grid.py TRIANGLES OUT.ply"""
import math
import struct
import sys

triangles, out = int(sys.argv[1]), sys.argv[2]
side = max(1, int(math.sqrt(triangles / 2)))  # side x side quads, two triangles each
n = side + 1
with open(out, "wb") as f:
    f.write(b"ply\nformat binary_little_endian 1.0\n")
    f.write(b"element vertex %d\nproperty float x\nproperty float y\nproperty float z\n" % (n * n))
    f.write(b"element face %d\nproperty list uchar int vertex_indices\nend_header\n" % (2 * side * side))
    row = bytearray()
    for j in range(n):
        row.clear()
        for i in range(n):
            x, z = i / side - 0.5, j / side - 0.5
            row += struct.pack("<fff", x, 0.05 * math.sin(40 * x) * math.cos(40 * z), z)
        f.write(row)
    for j in range(side):
        faces = bytearray()
        for i in range(side):
            a = j * n + i
            faces += struct.pack("<Biii", 3, a, a + 1, a + n + 1)
            faces += struct.pack("<Biii", 3, a, a + n + 1, a + n)
        f.write(faces)
