#!/usr/bin/env python3
"""Writes the "untidy" mesh fixtures: simple parts of known volume, saved the way scanners and
exporters write them (duplicated vertices, flipped triangles, cracks, several shells, non-manifold
edges, OBJ n-gons with vt/vn and groups, PLY with colour properties). Standard library only.

Run from anywhere:  python3 tests/data/mesh/make_untidy_meshes.py
The outputs are checked in; rerun only to change them. README.md (next to this script) says what
each file covers; tests/mesh/test_untidy_meshes.cpp loads them through load_input and checks the
voxelized volume and inside against the analytic values printed here.

Every part is checked here before it is written: closed (each edge used once in each direction,
except where a case breaks that on purpose) and its signed volume equal to the analytic volume.
"""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

# --- parts ---------------------------------------------------------------------------------------


class Mesh:
    """Vertices (x, y, z) and polygonal faces (vertex index lists, counter-clockwise seen from
    outside)."""

    def __init__(self):
        self.v = []
        self.f = []
        self._index = {}

    def vid(self, p):
        p = tuple(float(c) for c in p)
        if p not in self._index:
            self._index[p] = len(self.v)
            self.v.append(p)
        return self._index[p]

    def add_face(self, pts):
        self.f.append([self.vid(p) for p in pts])

    def triangles(self):
        """Fan triangulation: only used on convex faces (quads of the lattice parts)."""
        out = []
        for f in self.f:
            for c in range(1, len(f) - 1):
                out.append((f[0], f[c], f[c + 1]))
        return out


def lattice_part(xs, ys, zs, cells):
    """The union of lattice cells (i, j, k) of the grid with lines xs, ys, zs: one quad per cell face
    between an occupied and an empty cell, normal towards the empty one. Faces are split at every
    lattice line, so no T-junctions; vertices are shared (welded)."""
    m = Mesh()
    lines = (xs, ys, zs)
    occ = set(cells)
    for c in sorted(occ):
        for a in range(3):
            u, v = (a + 1) % 3, (a + 2) % 3
            for side in (0, 1):
                n = list(c)
                n[a] += 1 if side else -1
                if tuple(n) in occ:
                    continue
                at = lines[a][c[a] + side]
                u0, u1 = lines[u][c[u]], lines[u][c[u] + 1]
                v0, v1 = lines[v][c[v]], lines[v][c[v] + 1]
                quad = []
                for (pu, pv) in ((u0, v0), (u1, v0), (u1, v1), (u0, v1)):
                    p = [0.0, 0.0, 0.0]
                    p[a], p[u], p[v] = at, pu, pv
                    quad.append(p)
                if not side:
                    quad.reverse()
                m.add_face(quad)
    return m


def holed_box():
    """40 x 30 x 20 box with a 10 x 10 square hole through it along z: 24000 - 2000 = 22000."""
    cells = [(i, j, 0) for i in range(3) for j in range(3) if (i, j) != (1, 1)]
    return lattice_part([0, 15, 25, 40], [0, 10, 20, 30], [0, 20], cells)


def box(lo, hi):
    return lattice_part([lo[0], hi[0]], [lo[1], hi[1]], [lo[2], hi[2]], [(0, 0, 0)])


# The L-bracket's profile in the xy plane (counter-clockwise), extruded over z in [0, 20]:
# 40 x 10 foot plus a 10 x 20 upright, area 600, volume 12000. Its kernel (the points that see the
# whole profile) is the square [0, 10]²: a fan from a vertex outside it, e.g. (40, 0), overlaps.
L_PROFILE = [(40, 0), (40, 10), (10, 10), (10, 30), (0, 30), (0, 0)]
L_HEIGHT = 20.0


def l_bracket_ngon():
    """The L-bracket with its two caps as single 6-gons, starting at (40, 0), and 6 quad walls."""
    m = Mesh()
    n = len(L_PROFILE)
    bottom = [(x, y, 0.0) for (x, y) in L_PROFILE]
    top = [(x, y, L_HEIGHT) for (x, y) in L_PROFILE]
    m.add_face(top)                   # counter-clockwise seen from +z
    m.add_face(list(reversed(bottom)))  # seen from -z
    for i in range(n):
        j = (i + 1) % n
        m.add_face([bottom[i], bottom[j], top[j], top[i]])
    return m


def l_bracket_lattice():
    return lattice_part([0, 10, 40], [0, 10, 30], [0, 20], [(0, 0, 0), (1, 0, 0), (0, 1, 0)])


# --- checks --------------------------------------------------------------------------------------


def signed_volume(verts, tris):
    s = 0.0
    for a, b, c in tris:
        (ax, ay, az), (bx, by, bz), (cx, cy, cz) = verts[a], verts[b], verts[c]
        s += ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)
    return s / 6.0


def polygon_volume(verts, faces):
    """Signed volume of polygonal faces (each face's signed area is fan-independent)."""
    tris = []
    for f in faces:
        for c in range(1, len(f) - 1):
            tris.append((f[0], f[c], f[c + 1]))
    return signed_volume(verts, tris)


def edge_uses(faces):
    uses = {}
    for f in faces:
        for i in range(len(f)):
            a, b = f[i], f[(i + 1) % len(f)]
            uses[(a, b)] = uses.get((a, b), 0) + 1
    return uses


def check_closed(name, faces, allow_nonmanifold=False):
    uses = edge_uses(faces)
    for (a, b), n in uses.items():
        back = uses.get((b, a), 0)
        ok = n == back and (n == 1 or allow_nonmanifold)
        assert ok, "%s: edge %d-%d used %d times forward, %d back" % (name, a, b, n, back)


def check_volume(name, got, want):
    assert abs(got - want) < 1e-9 * max(1.0, abs(want)), "%s: volume %r, expected %r" % (name, got, want)


# --- writers -------------------------------------------------------------------------------------


def write(name, data):
    if isinstance(data, str):
        data = data.encode("ascii")
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)
    print("wrote %-28s %6d bytes" % (name, len(data)))


def normal(p0, p1, p2):
    ux, uy, uz = (p1[i] - p0[i] for i in range(3))
    vx, vy, vz = (p2[i] - p0[i] for i in range(3))
    n = (uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx)
    length = sum(c * c for c in n) ** 0.5
    return tuple(c / length for c in n) if length > 0 else (0.0, 0.0, 0.0)


def stl_binary(tri_points, header):
    """tri_points: [(p0, p1, p2, facet_normal)], every triangle with its own three vertices."""
    h = header.encode("ascii")[:80].ljust(80, b" ")
    out = [h, struct.pack("<I", len(tri_points))]
    for p0, p1, p2, n in tri_points:
        out.append(struct.pack("<12fH", *n, *p0, *p1, *p2, 0))
    return b"".join(out)


def fmt(x):
    return ("%.6e" % x)  # the way most ASCII STL exporters print


def stl_ascii_solid(name, tri_points):
    s = ["solid %s" % name]
    for p0, p1, p2, n in tri_points:
        s.append("  facet normal %s %s %s" % tuple(fmt(c) for c in n))
        s.append("    outer loop")
        for p in (p0, p1, p2):
            s.append("      vertex %s %s %s" % tuple(fmt(c) for c in p))
        s.append("    endloop")
        s.append("  endfacet")
    s.append("endsolid %s" % name)
    return "\n".join(s) + "\n"


def tri_points(m, flip=lambda t: False, normal_from_original=False):
    out = []
    for t, (a, b, c) in enumerate(m.triangles()):
        p0, p1, p2 = m.v[a], m.v[b], m.v[c]
        n = normal(p0, p1, p2)
        if flip(t):
            p1, p2 = p2, p1
            if not normal_from_original:
                n = normal(p0, p1, p2)
        out.append((p0, p1, p2, n))
    return out


def num(x):
    """Shortest text for the coordinates used here (all exact in binary)."""
    return ("%.6f" % x).rstrip("0").rstrip(".") if x != int(x) else "%d" % x


# --- the fixtures --------------------------------------------------------------------------------


def make_dup_vertices():
    m = holed_box()
    check_closed("holed box", m.f)
    check_volume("holed box", polygon_volume(m.v, m.f), 22000.0)
    # Binary STL: every triangle carries its own three corners (the format has no sharing).
    write("dup_vertices_holed_box.stl", stl_binary(tri_points(m), "prismcad fixture: holed box, 40x30x20, hole 10x10"))
    # OBJ as exporters that split vertices per normal write it: each quad face has its own four `v`
    # lines (coincident duplicates of its neighbours' corners) and its own `vn`.
    s = ["# holed box 40 x 30 x 20 with a 10 x 10 through hole; volume 22000",
         "# every face has its own vertices (duplicates of its neighbours' corners)",
         "o holed_box"]
    face_lines = []
    nv = 0
    for fi, f in enumerate(m.f):
        pts = [m.v[i] for i in f]
        n = normal(pts[0], pts[1], pts[2])
        for p in pts:
            s.append("v %s %s %s" % tuple(num(c) for c in p))
        s.append("vn %s %s %s" % tuple(num(c) for c in n))
        face_lines.append("f " + " ".join("%d//%d" % (nv + k + 1, fi + 1) for k in range(len(f))))
        nv += len(f)
    s += face_lines
    write("dup_vertices_holed_box.obj", "\n".join(s) + "\n")


def make_flipped():
    m = l_bracket_lattice()
    check_closed("L-bracket", m.f)
    check_volume("L-bracket", polygon_volume(m.v, m.f), 12000.0)
    # Every third triangle reversed; its facet normal still points outward (the exporter computed
    # the normals before the winding went wrong), so the file contradicts itself.
    tp = tri_points(m, flip=lambda t: t % 3 == 1, normal_from_original=True)
    flipped = [(p0, p1, p2, n) for (p0, p1, p2, n) in tp]
    write("flipped_l_bracket.stl", stl_ascii_solid("l_bracket_flipped", flipped))


CRACK_X = 25.0
CRACK_WIDTH = 0.004  # 1e-4 of the part's 40-unit length


def make_crack():
    m = holed_box()
    # The top face (z = 20) is cut along x = 25 (a lattice line, and a plane of voxel centres of the
    # default 64³ canonical frame: x = 25 is centre 39 there), and the two sides are pulled apart
    # so that a sliver [25 - w/2, 25 + w/2] of the top is missing; no vertex is welded across it.
    half = CRACK_WIDTH / 2
    tris = []
    for (p0, p1, p2, _) in tri_points(m):
        pts = [list(p0), list(p1), list(p2)]
        if all(p[2] == 20.0 for p in pts):
            left = all(p[0] <= CRACK_X for p in pts)
            for p in pts:
                if p[0] == CRACK_X:
                    p[0] = CRACK_X - half if left else CRACK_X + half
        tris.append((tuple(pts[0]), tuple(pts[1]), tuple(pts[2]), normal(*pts)))
    # The analytic volume is the intended part (22000); the missing sliver has no volume.
    write("crack_holed_box.stl", stl_binary(tris, "prismcad fixture: holed box, sliver of the top missing at x=25"))


def make_two_bodies():
    a = box((0, 0, 0), (20, 20, 20))
    b = box((30, 0, 0), (40, 10, 10))
    for name, m, vol in (("cube 20", a, 8000.0), ("cube 10", b, 1000.0)):
        check_closed(name, m.f)
        check_volume(name, polygon_volume(m.v, m.f), vol)
    # One `solid ... endsolid` block per body, as CAD exporters write assemblies.
    write("two_bodies.stl", stl_ascii_solid("cube_20", tri_points(a)) + stl_ascii_solid("cube_10", tri_points(b)))


def make_internal_void():
    outer = box((0, 0, 0), (30, 30, 30))
    inner = box((10, 10, 10), (20, 20, 20))
    inner.f = [list(reversed(f)) for f in inner.f]  # the void's surface faces into the void
    verts = outer.v + inner.v
    off = len(outer.v)
    faces = outer.f + [[i + off for i in f] for f in inner.f]
    check_closed("box with void", faces)
    check_volume("box with void", polygon_volume(verts, faces), 26000.0)
    s = ["# 30 x 30 x 30 box with a closed 10 x 10 x 10 void at its centre; volume 26000",
         "# two shells: the outer surface and the void's surface (facing into the void)",
         "o outer"]
    s += ["v %s %s %s" % tuple(num(c) for c in p) for p in outer.v]
    s += ["f " + " ".join(str(i + 1) for i in f) for f in outer.f]
    s += ["o void"]
    s += ["v %s %s %s" % tuple(num(c) for c in p) for p in inner.v]
    s += ["f " + " ".join(str(i + 1 + off) for i in f) for f in inner.f]
    write("internal_void.obj", "\n".join(s) + "\n")


def make_nonmanifold():
    # Two 20-unit cubes touching along the edge x = y = 20: that edge is used by four triangles.
    m = lattice_part([0, 20, 40], [0, 20, 40], [0, 20], [(0, 0, 0), (1, 1, 0)])
    check_closed("edge-sharing cubes", m.f, allow_nonmanifold=True)
    check_volume("edge-sharing cubes", polygon_volume(m.v, m.f), 16000.0)
    uses = edge_uses(m.f)
    e = (m.vid((20, 20, 0)), m.vid((20, 20, 20)))
    assert uses.get(e, 0) + uses.get(e[::-1], 0) == 4
    write("nonmanifold_edge.stl", stl_binary(tri_points(m), "prismcad fixture: two cubes sharing an edge"))


def make_ngon_obj():
    m = l_bracket_ngon()
    check_closed("n-gon L-bracket", m.f)
    check_volume("n-gon L-bracket", polygon_volume(m.v, m.f), 12000.0)
    n = len(L_PROFILE)
    s = ["# L-bracket: 40 x 10 foot and 10 x 20 upright, extruded 20; volume 12000",
         "# caps are single 6-gons starting at (40, 0), a vertex a fan cannot triangulate from",
         "mtllib bracket.mtl",
         "o l_bracket",
         "g body"]
    s += ["v %s %s %s" % tuple(num(c) for c in p) for p in m.v]
    s += ["vt %s %s" % (num(p[0] / 40.0), num(p[1] / 30.0)) for p in m.v]
    s += ["vn 0 0 1", "vn 0 0 -1"]
    for i in range(n):
        nx, ny, _ = normal((*L_PROFILE[i], 0), (*L_PROFILE[(i + 1) % n], 0), (*L_PROFILE[i], 1))
        s.append("vn %s %s 0" % (num(nx), num(ny)))
    top, bottom, walls = m.f[0], m.f[1], m.f[2:]
    s += ["usemtl steel", "s off", "g caps"]
    s.append("f " + " ".join("%d/%d/1" % (i + 1, i + 1) for i in top))
    s.append("f " + " ".join("%d//2" % (i + 1) for i in bottom))
    s += ["g walls", "usemtl painted", "s 1"]
    nvert = len(m.v)
    for w, f in enumerate(walls):
        # Negative (relative) indices: -1 is the last vertex defined so far.
        s.append("f " + " ".join("%d/%d/%d" % (i - nvert, i - nvert, w + 3) for i in f))
    write("ngon_l_bracket.obj", "\n".join(s) + "\n")


def colour(p):
    return (int(p[0] * 6) % 256, int(p[1] * 8) % 256, int(p[2] * 12) % 256, 255)


def make_ply():
    # Binary little endian: the holed box as quads, vertex RGBA, face flags before and colour after
    # the index list.
    m = holed_box()
    head = ["ply", "format binary_little_endian 1.0",
            "comment holed box 40 x 30 x 20 with a 10 x 10 through hole; volume 22000",
            "obj_info written by make_untidy_meshes.py",
            "element vertex %d" % len(m.v),
            "property float x", "property float y", "property float z",
            "property uchar red", "property uchar green", "property uchar blue", "property uchar alpha",
            "element face %d" % len(m.f),
            "property uchar flags",
            "property list uchar int vertex_indices",
            "property uchar red", "property uchar green", "property uchar blue",
            "property float quality",
            "end_header"]
    body = [("\n".join(head) + "\n").encode("ascii")]
    for p in m.v:
        body.append(struct.pack("<3f4B", *p, *colour(p)))
    for k, f in enumerate(m.f):
        body.append(struct.pack("<BB%di" % len(f), k % 4, len(f), *f))
        body.append(struct.pack("<3Bf", 200, 100 + k % 50, 50, 0.5 + k))
    write("color_holed_box_binary.ply", b"".join(body))

    # ASCII: the L-bracket with 6-gon caps (starting at (40, 0)) and quad walls, vertex RGBA, face
    # colour and an int after the list.
    m = l_bracket_ngon()
    head = ["ply", "format ascii 1.0",
            "comment L-bracket 40 x 10 foot and 10 x 20 upright, extruded 20; volume 12000",
            "element vertex %d" % len(m.v),
            "property float x", "property float y", "property float z",
            "property uchar red", "property uchar green", "property uchar blue", "property uchar alpha",
            "element face %d" % len(m.f),
            "property list uchar int vertex_indices",
            "property uchar red", "property uchar green", "property uchar blue",
            "property int segment",
            "end_header"]
    s = head[:]
    for p in m.v:
        s.append("%s %s %s %d %d %d %d" % (num(p[0]), num(p[1]), num(p[2]), *colour(p)))
    for k, f in enumerate(m.f):
        s.append("%d %s %d %d %d %d" % (len(f), " ".join(str(i) for i in f), 10 * k % 256, 128, 255 - k, k // 2))
    write("color_l_bracket_ascii.ply", "\n".join(s) + "\n")


def make_doubled():
    # The same L-bracket written twice (an assembly placing the part twice at the same spot): every
    # triangle appears twice, in two `solid` blocks.
    m = l_bracket_lattice()
    tp = tri_points(m)
    write("doubled_l_bracket.stl", stl_ascii_solid("l_bracket", tp) + stl_ascii_solid("l_bracket_copy", tp))


def make_windows():
    # As some Windows exporters write text: a UTF-8 byte order mark, CRLF line ends, tabs.
    bom = "\ufeff".encode("utf-8")
    m = l_bracket_lattice()
    s = ["# L-bracket 40 x 10 foot and 10 x 20 upright, extruded 20; volume 12000", "o\tl_bracket"]
    s += ["v\t%s\t%s\t%s" % tuple(num(c) for c in p) for p in m.v]
    s += ["f\t" + "\t".join(str(i + 1) for i in f) for f in m.f]
    write("bom_crlf_l_bracket.obj", bom + ("\r\n".join(s) + "\r\n").encode("ascii"))
    m = holed_box()
    text = stl_ascii_solid("holed_box", tri_points(m)).replace("\n", "\r\n")
    write("bom_crlf_holed_box.stl", bom + text.encode("ascii"))


if __name__ == "__main__":
    make_dup_vertices()
    make_flipped()
    make_crack()
    make_two_bodies()
    make_internal_void()
    make_nonmanifold()
    make_ngon_obj()
    make_ply()
    make_windows()
    make_doubled()
