#!/usr/bin/env python3
"""Makes a scan-like copy of a mesh (Python standard library only), for trying the alignment and the
reconstruction on input like a scanner's:

  1. the part turned by a rotation you give (axis and degrees, about its bounding-box centre);
  2. every vertex moved by Gaussian noise, sigma = --noise times the longest side of its box (0.005);
  3. --drop of the triangles removed at random (0.02), as a scan leaves holes.

Vertices shared by triangles move together (the mesh is welded by exact coordinates first), so the
surface is jittered, not torn. Give it a dense surface: the marching cubes of a fine grid, e.g.

  prismcad voxelize part.step -o g.npy --res 128 && prismcad mesh g.npy -o g.stl
  scripts/scan_like.py g.stl -o scan.stl --rotate 1,2,0.5,30 --seed 1

Reads ASCII or binary STL, writes binary STL. Deterministic for a seed.
"""
import argparse
import math
import random
import struct
import sys


def read_stl(path):
    data = open(path, "rb").read()
    tris = []
    if len(data) >= 84:
        n = struct.unpack_from("<I", data, 80)[0]
        if 84 + 50 * n == len(data):
            for i in range(n):
                v = struct.unpack_from("<12f", data, 84 + 50 * i)
                tris.append((v[3:6], v[6:9], v[9:12]))
            return tris
    text = data.decode("latin1")
    if not text.lstrip().startswith("solid"):
        raise ValueError("%s: not an STL file (neither binary nor ASCII)" % path)
    verts = []
    for line in text.splitlines():
        w = line.split()
        if len(w) == 4 and w[0] == "vertex":
            verts.append(tuple(float(x) for x in w[1:]))
    if len(verts) % 3 or not verts:
        raise ValueError("%s: an ASCII STL without whole triangles" % path)
    return [tuple(verts[i:i + 3]) for i in range(0, len(verts), 3)]


def write_stl(path, vertices, tris):
    with open(path, "wb") as f:
        f.write(b"scan_like".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            a, b, c = (vertices[i] for i in t)
            e1 = [b[k] - a[k] for k in range(3)]
            e2 = [c[k] - a[k] for k in range(3)]
            n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]]
            ln = math.sqrt(sum(x * x for x in n)) or 1.0
            f.write(struct.pack("<12fH", *(x / ln for x in n), *a, *b, *c, 0))


def rotation(axis, degrees):
    n = math.sqrt(sum(a * a for a in axis))
    if n == 0:
        raise ValueError("--rotate: the axis is zero")
    u = [a / n for a in axis]
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    t = 1 - c
    return [[t * u[0] * u[0] + c, t * u[0] * u[1] - s * u[2], t * u[0] * u[2] + s * u[1]],
            [t * u[0] * u[1] + s * u[2], t * u[1] * u[1] + c, t * u[1] * u[2] - s * u[0]],
            [t * u[0] * u[2] - s * u[1], t * u[1] * u[2] + s * u[0], t * u[2] * u[2] + c]]


def main(argv):
    ap = argparse.ArgumentParser(description="Scan-like copy of a mesh: rotation, vertex noise, triangles removed")
    ap.add_argument("input")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--rotate", default="0,0,1,0", help="ax,ay,az,degrees (default: none)")
    ap.add_argument("--noise", type=float, default=0.005, help="sigma as a share of the longest side (0.005)")
    ap.add_argument("--drop", type=float, default=0.02, help="share of the triangles removed (0.02)")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args(argv)
    try:
        r = [float(x) for x in a.rotate.replace(" ", ",").split(",") if x]
        if len(r) != 4:
            raise ValueError("--rotate: expected ax,ay,az,degrees, got '%s'" % a.rotate)
        if not (0 <= a.noise < 1 and 0 <= a.drop < 1):
            raise ValueError("--noise and --drop must be in [0, 1)")
        m = rotation(r[:3], r[3])
        tris = read_stl(a.input)
    except (OSError, ValueError) as e:
        print("scan_like: %s" % e, file=sys.stderr)
        return 2
    index, vertices, faces = {}, [], []
    for t in tris:
        f = []
        for v in t:
            key = tuple(v)
            if key not in index:
                index[key] = len(vertices)
                vertices.append(list(v))
            f.append(index[key])
        faces.append(f)
    lo = [min(v[k] for v in vertices) for k in range(3)]
    hi = [max(v[k] for v in vertices) for k in range(3)]
    c = [(lo[k] + hi[k]) / 2 for k in range(3)]
    sigma = a.noise * max(hi[k] - lo[k] for k in range(3))
    rng = random.Random(a.seed)
    out = []
    for v in vertices:
        p = [v[k] - c[k] for k in range(3)]
        q = [c[r_] + sum(m[r_][k] * p[k] for k in range(3)) for r_ in range(3)]
        out.append(tuple(q[k] + rng.gauss(0.0, sigma) for k in range(3)))
    kept = [f for f in faces if rng.random() >= a.drop]
    write_stl(a.output, out, kept)
    print("scan_like: %d of %d triangles, %d vertices, sigma %.4g" % (len(kept), len(faces), len(out), sigma))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
