#!/usr/bin/env python3
"""Writes the screenshot-test fixtures of this folder (plain Python, no numpy):
  block16.npy       a 16^3 float32 signed distance grid (voxel units, negative inside) of a block with
                    a step, for the file-browser scenario (small, so the fixture stays small);
  not_a_model.npy   a file named like a model whose content is not an .npy array (the error scenario);
  parts/            a subdirectory, so the browser shows one.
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


if __name__ == "__main__":
    main()
