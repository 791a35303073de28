#!/usr/bin/env python3
"""Writes the resource-bound inputs of issue 9 (standard library only): tiny files whose headers claim
huge grids or counts. Every reader must refuse them before allocating what the header claims.
Run from anywhere:  python3 tests/data/regress_issue9/make_bound_files.py   (outputs are checked in)
The fuzzer findings in this folder are the inputs libFuzzer wrote, checked in unchanged."""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def out(name, data):
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)


def npy(descr, shape, data):
    text = "{'descr': '%s', 'fortran_order': False, 'shape': (%s), }" % (descr, ", ".join(map(str, shape)))
    text = text.encode("latin1")
    text += b" " * ((64 - (10 + len(text) + 1) % 64) % 64) + b"\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(text)) + text + data


def vti(extent, values):
    e = " ".join(map(str, extent))
    return ('<?xml version="1.0"?>\n<VTKFile type="ImageData" version="0.1" byte_order="LittleEndian">\n'
            '  <ImageData WholeExtent="%s" Origin="0 0 0" Spacing="1 1 1">\n    <Piece Extent="%s">\n'
            '      <PointData Scalars="sdf">\n        <DataArray type="%s" Name="sdf" format="ascii">%s</DataArray>\n'
            '      </PointData>\n    </Piece>\n  </ImageData>\n</VTKFile>\n' % (e, e, values[0], values[1])).encode()


# 100000^3 and 512^3 grids claimed by files of a few bytes.
out("bound_npy_100000_cubed.npy", npy("<f4", (100000, 100000, 100000), b"\0" * 64))
out("bound_npy_512_cubed_f8.npy", npy("<f8", (512, 512, 512), b"\0" * 64))
out("bound_binvox_100000_cubed.binvox", b"#binvox 1\ndim 100000 100000 100000\ntranslate 0 0 0\nscale 1\ndata\n\x00\xff")
out("bound_binvox_512_cubed.binvox", b"#binvox 1\ndim 512 512 512\ntranslate 0 0 0\nscale 1\ndata\n\x00\xff\x01\x05")
out("bound_vti_100000_cubed.vti", vti((0, 99999, 0, 99999, 0, 99999), ("Float32", "-1 1 1 1")))
out("bound_vti_512_cubed_f8.vti", vti((0, 511, 0, 511, 0, 511), ("Float64", "-1 1 1 1")))
# An extent whose length overflows a 32-bit int.
out("bound_vti_extent_overflow.vti", vti((-2147483648, 2147483647, 0, 1, 0, 1), ("Float32", "-1 1 1 1")))
# A billion triangles: binary STL header count, ASCII and binary PLY element counts.
out("bound_stl_billion_triangles.stl", b"prismcad issue 9".ljust(80, b" ") + struct.pack("<I", 1000000000))
out("bound_ply_ascii_billion_vertices.ply",
    b"ply\nformat ascii 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\nproperty float z\n"
    b"element face 1000000000\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
out("bound_ply_binary_billion_faces.ply",
    b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    b"element face 1000000000\nproperty list uchar int vertex_indices\nend_header\n" + b"\0" * 36 +
    b"\x03" + struct.pack("<3i", 0, 1, 2))
out("bound_ply_binary_50m_faces.ply",
    b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    b"element face 50000000\nproperty list uchar int vertex_indices\nend_header\n" + b"\0" * 36 +
    b"\x03" + struct.pack("<3i", 0, 1, 2))
# An OBJ face pointing at vertex 10^12.
out("bound_obj_huge_index.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 1000000000000\n")
