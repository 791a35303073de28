#!/usr/bin/env python3
"""Writes the screenshot-test fixtures of this folder (plain Python, no numpy):
  block16.npy       a 16^3 float32 signed distance grid (voxel units, negative inside) of a block with
                    a step, for the file-browser scenario (small, so the fixture stays small);
  not_a_model.npy   a file named like a model whose content is not an .npy array (the error scenario);
  parts/            a subdirectory, so the browser shows one;
  turned_bracket.stl an L-bracket prism (40 x 24 x 16 mm) turned 25 degrees about (1, 2, 3), an ASCII
                    STL for the frame scenario (the alignment finds its frame and the viewer shows it).
"""
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def box_sdf(p, lo, hi):
    q = [max(lo[i] - p[i], p[i] - hi[i]) for i in range(3)]
    outside = math.sqrt(sum(max(v, 0.0) ** 2 for v in q))
    return outside + min(max(q), 0.0)


def write_npy(path, n, values):
    header = "{'descr': '<f4', 'fortran_order': False, 'shape': (%d, %d, %d), }" % (n, n, n)
    pad = 64 - (10 + len(header) + 1) % 64
    header = header + " " * pad + "\n"
    with open(path, "wb") as f:
        f.write(b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode("latin1"))
        f.write(struct.pack("<%df" % len(values), *values))


def main():
    n = 16
    vals = []
    for i in range(n):
        for j in range(n):
            for k in range(n):
                p = (i + 0.5, j + 0.5, k + 0.5)
                base = box_sdf(p, (2, 2, 2), (14, 14, 7))
                step = box_sdf(p, (2, 2, 2), (8, 14, 12))
                vals.append(min(base, step))
    write_npy(os.path.join(HERE, "block16.npy"), n, vals)
    with open(os.path.join(HERE, "not_a_model.npy"), "wb") as f:
        f.write(b"this is a text file, not a NumPy array\n")
    os.makedirs(os.path.join(HERE, "parts"), exist_ok=True)
    with open(os.path.join(HERE, "parts", "README.md"), "w") as f:
        f.write("An empty folder for the file-browser screenshot (it lists directories).\n")
    turned_bracket(os.path.join(HERE, "turned_bracket.stl"))


def rotate(p, axis, degrees):
    n = math.sqrt(sum(a * a for a in axis))
    u = [a / n for a in axis]
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    t = 1 - c
    m = [[t * u[0] * u[0] + c, t * u[0] * u[1] - s * u[2], t * u[0] * u[2] + s * u[1]],
         [t * u[0] * u[1] + s * u[2], t * u[1] * u[1] + c, t * u[1] * u[2] - s * u[0]],
         [t * u[0] * u[2] - s * u[1], t * u[1] * u[2] + s * u[0], t * u[2] * u[2] + c]]
    return [sum(m[r][k] * p[k] for k in range(3)) for r in range(3)]


def turned_bracket(path):
    poly = [(0, 0), (40, 0), (40, 8), (10, 8), (10, 24), (0, 24)]  # counter-clockwise
    depth = 16
    tris = []
    for i in range(1, len(poly) - 1):  # a fan from vertex 0 stays inside this L
        a, b, c = poly[0], poly[i], poly[i + 1]
        tris.append(((a[0], a[1], 0), (c[0], c[1], 0), (b[0], b[1], 0)))  # bottom faces -z
        tris.append(((a[0], a[1], depth), (b[0], b[1], depth), (c[0], c[1], depth)))
    for i in range(len(poly)):
        a, b = poly[i], poly[(i + 1) % len(poly)]
        p0, p1, p2, p3 = (a[0], a[1], 0), (b[0], b[1], 0), (b[0], b[1], depth), (a[0], a[1], depth)
        tris.append((p0, p1, p2))
        tris.append((p0, p2, p3))
    with open(path, "w") as f:
        f.write("solid turned_bracket\n")
        for t in tris:
            q = [rotate(v, (1, 2, 3), 25.0) for v in t]
            q = [[v[0] + 5, v[1] - 3, v[2] + 2] for v in q]
            e1 = [q[1][k] - q[0][k] for k in range(3)]
            e2 = [q[2][k] - q[0][k] for k in range(3)]
            n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]]
            ln = math.sqrt(sum(x * x for x in n))
            f.write("  facet normal %.6f %.6f %.6f\n    outer loop\n" % tuple(x / ln for x in n))
            for v in q:
                f.write("      vertex %.6f %.6f %.6f\n" % tuple(v))
            f.write("    endloop\n  endfacet\n")
        f.write("endsolid turned_bracket\n")


if __name__ == "__main__":
    main()
