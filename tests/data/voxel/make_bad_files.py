#!/usr/bin/env python3
"""Writes the malformed and sample voxel files used by tests/voxel (standard library only).

Run from anywhere:  python3 tests/data/voxel/make_bad_files.py
The outputs are checked in; rerun only to change them. See README.md for what each file is.
"""
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def out(name, data):
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)


def npy_header(descr, shape, fortran=False, version=1, raw_text=None):
    if raw_text is None:
        shp = "(" + ", ".join(str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"
        raw_text = "{'descr': '%s', 'fortran_order': %s, 'shape': %s, }" % (descr, "True" if fortran else "False", shp)
    prefix = 10 if version == 1 else 12
    text = raw_text.encode("latin1")
    pad = (64 - (prefix + len(text) + 1) % 64) % 64
    text = text + b" " * pad + b"\n"
    head = b"\x93NUMPY" + bytes([version, 0])
    head += struct.pack("<H", len(text)) if version == 1 else struct.pack("<I", len(text))
    return head + text


def cells(shape, fortran):
    """Voxel indices in file order."""
    nx, ny, nz = shape
    if fortran:
        return [(i, j, k) for k in range(nz) for j in range(ny) for i in range(nx)]
    return [(i, j, k) for i in range(nx) for j in range(ny) for k in range(nz)]


def sample_value(i, j, k):
    # Distinct per axis so a transposed read is caught; both signs present.
    return i * 100.0 + j * 10.0 + k - 300.5


def sample_inside(i, j, k):
    return (i + 2 * j + 3 * k) % 5 == 0


def npy_float(shape, fmt, descr, fortran=False, version=1, value=sample_value):
    data = b"".join(struct.pack(fmt, value(*c)) for c in cells(shape, fortran))
    return npy_header(descr, shape, fortran, version) + data


def npy_occ(shape, descr, fortran=False, inside=sample_inside):
    data = bytes(1 if inside(*c) else 0 for c in cells(shape, fortran))
    return npy_header(descr, shape, fortran) + data


S = (5, 6, 7)

# ---- valid samples written as NumPy writes them -------------------------------------------------
out("sample_c_f4.npy", npy_float(S, "<f", "<f4"))
out("sample_fortran_f8.npy", npy_float(S, "<d", "<f8", fortran=True))
out("sample_bigendian_f4.npy", npy_float(S, ">f", ">f4"))
out("sample_v2_f4.npy", npy_float(S, "<f", "<f4", version=2))
out("sample_v3_f8.npy", npy_float(S, "<d", "<f8", version=3))
out("sample_c_u1.npy", npy_occ(S, "|u1"))
out("sample_fortran_b1.npy", npy_occ(S, "|b1", fortran=True))
out("sample_sidecar.npy", npy_float(S, "<f", "<f4"))
out("sample_sidecar.json", b'{"origin": [1.5, -2.0, 0.25], "voxel_size": [0.5, 0.25, 2.0], "units": "mm"}\n')
out("sample_image_2d.npy", npy_header("<f4", (3, 4)) + b"".join(struct.pack("<f", i * 4 + j) for i in range(3) for j in range(4)))


def binvox(dims, translate, scale, occ_fn, version=1, extra_header=b""):
    d0, d1, d2 = dims  # nx, ny, nz; stored order: x slowest, then z, then y fastest
    head = b"#binvox %d\ndim %d %d %d\ntranslate %g %g %g\nscale %g\n" % (version, d0, d1, d2, *translate, scale)
    head += extra_header + b"data\n"
    vals = [1 if occ_fn(x, y, z) else 0 for x in range(d0) for z in range(d2) for y in range(d1)]
    rle = bytearray()
    i = 0
    while i < len(vals):
        j = i
        while j < len(vals) and vals[j] == vals[i] and j - i < 255:
            j += 1
        rle += bytes([vals[i], j - i])
        i = j
    return head + bytes(rle)


out("sample.binvox", binvox(S, (1.5, -2.0, 0.25), 3.5, sample_inside))

# ---- malformed .npy ------------------------------------------------------------------------------
good = npy_float((4, 4, 4), "<f", "<f4")
out("bad_magic.npy", b"\x93NUMPX" + good[6:])
out("bad_truncated_header.npy", good[:40])
out("bad_truncated_data.npy", good[: len(good) - 100])
out("bad_size_mismatch.npy", good + b"\0" * 40)
out("bad_dtype.npy", npy_header("<i4", (4, 4, 4)) + b"\0" * 256)
out("bad_not_3d.npy", npy_header("<f4", (16, 16)) + b"\0" * 1024)
out("bad_4d.npy", npy_header("<f4", (2, 2, 2, 2)) + b"\0" * 64)
out("bad_absurd_dims.npy", npy_header("<f4", (100000, 100000, 100000)) + b"\0" * 64)
out("bad_empty_dims.npy", npy_header("<f4", (0, 4, 4)))
out("bad_header_syntax.npy", npy_header(None, None, raw_text="{'descr': '<f4', 'fortran_order': Maybe, 'shape': (4, 4, 4), }") + b"\0" * 256)
out("bad_version.npy", b"\x93NUMPY\x07\x00" + good[8:])


def with_value(special, at):
    def f(i, j, k):
        return special if (i, j, k) == at else sample_value(i, j, k)
    return f


out("bad_nan.npy", npy_float((4, 4, 4), "<f", "<f4", value=with_value(float("nan"), (1, 2, 3))))
out("bad_inf.npy", npy_float((4, 4, 4), "<f", "<f4", value=with_value(float("inf"), (0, 0, 1))))
out("bad_nothing_inside.npy", npy_float((4, 4, 4), "<f", "<f4", value=lambda i, j, k: 1.0 + i))
out("bad_all_inside.npy", npy_float((4, 4, 4), "<f", "<f4", value=lambda i, j, k: -1.0 - k))
out("bad_nothing_inside_u1.npy", npy_occ((4, 4, 4), "|u1", inside=lambda i, j, k: False))
out("bad_all_inside_b1.npy", npy_occ((4, 4, 4), "|b1", inside=lambda i, j, k: True))
out("bad_sidecar.npy", npy_float((4, 4, 4), "<f", "<f4"))
out("bad_sidecar.json", b'{"origin": [0, 0, 0], "voxel_size": -1}\n')
out("bad_empty.npy", b"")
out("bad_unknown.vox", b"VOX \x96\x00\x00\x00 this is a MagicaVoxel file, not a supported format")

# ---- malformed .binvox ---------------------------------------------------------------------------
gb = binvox((4, 4, 4), (0, 0, 0), 1.0, lambda x, y, z: x < 2)
out("bad_magic.binvox", b"#voxbin" + gb[7:])
out("bad_truncated_header.binvox", b"#binvox 1\ndim 4 4 4\ntransl")
out("bad_truncated_data.binvox", gb[:-2])
out("bad_odd_data.binvox", gb + b"\x01")
out("bad_size_mismatch.binvox", gb + b"\x01\x05")
out("bad_absurd_dims.binvox", b"#binvox 1\ndim 100000 100000 100000\ntranslate 0 0 0\nscale 1\ndata\n\x00\xff")
out("bad_version.binvox", binvox((4, 4, 4), (0, 0, 0), 1.0, lambda x, y, z: x < 2, version=2))
out("bad_dim_syntax.binvox", b"#binvox 1\ndim 4 x 4\ntranslate 0 0 0\nscale 1\ndata\n\x00\x40")
out("bad_no_dim.binvox", b"#binvox 1\ntranslate 0 0 0\nscale 1\ndata\n\x00\x40")
out("bad_nothing_inside.binvox", binvox((4, 4, 4), (0, 0, 0), 1.0, lambda x, y, z: False))
out("bad_all_inside.binvox", binvox((4, 4, 4), (0, 0, 0), 1.0, lambda x, y, z: True))
out("bad_keyword.binvox", binvox((4, 4, 4), (0, 0, 0), 1.0, lambda x, y, z: x < 2, extra_header=b"colour red\n"))
