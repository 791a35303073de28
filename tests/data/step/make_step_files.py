#!/usr/bin/env python3
"""Writes the STEP fixtures of tests/data/step (standard library only; ISO-10303-21 text written here,
entity by entity, no CAD system involved).

Run from anywhere:  python3 tests/data/step/make_step_files.py
The outputs are checked in; rerun only to change them. README.md says what each file covers; the
volumes the tests expect are the analytic volumes printed here (mm³).

Every part is a box with through holes along z: planar faces (outer loop counter-clockwise seen from
outside, holes clockwise), one cylindrical face per hole (a seam line and two circles), a closed
shell, a MANIFOLD_SOLID_BREP. The variants differ in what surrounds the geometry: the Fusion 360
style block (SURFACE_STYLE_RENDERING_WITH_PROPERTIES($,...)), a presentation entity with a parameter
of an illegal type, an AP242 header, inch units, two bodies, an assembly with one part placed twice.
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
INCH = 25.4


def real(v):
    """A STEP REAL: always with a decimal point (1. 0.5 -2.5 1.E-07)."""
    if v == 0:
        return "0."
    s = "%.12G" % v
    if "E" in s:
        mant, exp = s.split("E")
        if "." not in mant:
            mant += "."
        return mant + "E" + exp
    return s if "." in s else s + "."


def vec(v):
    return "(" + ",".join(real(c) for c in v) + ")"


class Step:
    """A DATA section under construction: add() returns the new entity's number."""

    def __init__(self):
        self.lines = []

    def add(self, text):
        self.lines.append(text)
        return len(self.lines)

    def text(self, schema, description, name):
        head = [
            "ISO-10303-21;",
            "HEADER;",
            "FILE_DESCRIPTION(('%s'),'2;1');" % description,
            "FILE_NAME('%s','2026-12-23T12:00:00',('prismcad tests'),('prismcad'),"
            "'tests/data/step/make_step_files.py','prismcad','');" % name,
            "FILE_SCHEMA(('%s'));" % schema,
            "ENDSEC;",
            "DATA;",
        ]
        body = ["#%d=%s;" % (i + 1, t) for i, t in enumerate(self.lines)]
        return "\n".join(head + body + ["ENDSEC;", "END-ISO-10303-21;", ""])

    # geometry
    def point(self, p):
        return self.add("CARTESIAN_POINT('',%s)" % vec(p))

    def direction(self, d):
        return self.add("DIRECTION('',%s)" % vec(d))

    def axis(self, origin, z=(0, 0, 1), x=(1, 0, 0)):
        return self.add("AXIS2_PLACEMENT_3D('',#%d,#%d,#%d)" % (self.point(origin), self.direction(z), self.direction(x)))


def newell(poly):
    n = [0.0, 0.0, 0.0]
    for i, a in enumerate(poly):
        b = poly[(i + 1) % len(poly)]
        n[0] += (a[1] - b[1]) * (a[2] + b[2])
        n[1] += (a[2] - b[2]) * (a[0] + b[0])
        n[2] += (a[0] - b[0]) * (a[1] + b[1])
    return n


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


class Brep:
    """Vertices and edges shared between the faces of one solid."""

    def __init__(self, s):
        self.s = s
        self.vertices = {}
        self.edges = {}
        self.faces = []

    def vertex(self, p):
        key = tuple(round(c, 9) for c in p)
        if key not in self.vertices:
            self.vertices[key] = self.s.add("VERTEX_POINT('',#%d)" % self.s.point(p))
        return self.vertices[key]

    def line(self, a, b):
        """The edge a-b (one entity for both directions) as (edge, orientation of a -> b)."""
        ka, kb = tuple(round(c, 9) for c in a), tuple(round(c, 9) for c in b)
        key = ("line",) + tuple(sorted([ka, kb]))
        if key not in self.edges:
            d = [bb - aa for aa, bb in zip(a, b)]
            length = math.sqrt(dot(d, d))
            u = [c / length for c in d]
            s = self.s
            curve = s.add("LINE('',#%d,#%d)" % (s.point(a), s.add("VECTOR('',#%d,%s)" % (s.direction(u), real(length)))))
            self.edges[key] = (s.add("EDGE_CURVE('',#%d,#%d,#%d,.T.)" % (self.vertex(a), self.vertex(b), curve)), ka)
        edge, start = self.edges[key]
        return edge, start == ka

    def circle(self, c, r):
        """A full circle about +z through c + (r, 0, 0), traversed counter-clockwise seen from +z."""
        key = ("circle", tuple(round(v, 9) for v in c), round(r, 9))
        if key not in self.edges:
            s = self.s
            curve = s.add("CIRCLE('',#%d,%s)" % (s.axis(c), real(r)))
            v = self.vertex((c[0] + r, c[1], c[2]))
            self.edges[key] = (s.add("EDGE_CURVE('',#%d,#%d,#%d,.T.)" % (v, v, curve)), None)
        return self.edges[key][0]

    def loop(self, oriented):
        s = self.s
        oe = ",".join("#%d" % s.add("ORIENTED_EDGE('',*,*,#%d,%s)" % (e, ".T." if o else ".F.")) for e, o in oriented)
        return s.add("EDGE_LOOP('',(%s))" % oe)

    def polygon(self, poly, normal):
        """The oriented edges of a polygon, counter-clockwise about `normal`."""
        if dot(newell(poly), normal) < 0:
            poly = list(reversed(poly))
        return [self.line(poly[i], poly[(i + 1) % len(poly)]) for i in range(len(poly))]

    def plane_face(self, origin, normal, xdir, loops):
        s = self.s
        bounds = []
        for i, lp in enumerate(loops):
            kind = "FACE_OUTER_BOUND" if i == 0 else "FACE_BOUND"
            bounds.append(s.add("%s('',#%d,.T.)" % (kind, self.loop(lp))))
        plane = s.add("PLANE('',#%d)" % s.axis(origin, normal, xdir))
        self.faces.append(s.add("ADVANCED_FACE('',(%s),#%d,.T.)" % (",".join("#%d" % b for b in bounds), plane)))
        return self.faces[-1]

    def solid(self, name):
        s = self.s
        shell = s.add("CLOSED_SHELL('',(%s))" % ",".join("#%d" % f for f in self.faces))
        return s.add("MANIFOLD_SOLID_BREP('%s',#%d)" % (name, shell))


def block(s, name, lo, hi, holes=()):
    """A MANIFOLD_SOLID_BREP: the box lo..hi with through holes (cx, cy, r) along z. Returns
    (solid, first face, analytic volume in file units³)."""
    b = Brep(s)
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    top = b.polygon([(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)], (0, 0, 1))
    top_holes = [[(b.circle((cx, cy, z1), r), False)] for cx, cy, r in holes]  # clockwise seen from +z
    first = b.plane_face((x0, y0, z1), (0, 0, 1), (1, 0, 0), [top] + top_holes)
    bottom = b.polygon([(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0)], (0, 0, -1))
    bottom_holes = [[(b.circle((cx, cy, z0), r), True)] for cx, cy, r in holes]  # clockwise seen from -z
    b.plane_face((x0, y0, z0), (0, 0, -1), (1, 0, 0), [bottom] + bottom_holes)
    for normal, corners in [
        ((0, -1, 0), [(x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1)]),
        ((1, 0, 0), [(x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1)]),
        ((0, 1, 0), [(x1, y1, z0), (x0, y1, z0), (x0, y1, z1), (x1, y1, z1)]),
        ((-1, 0, 0), [(x0, y1, z0), (x0, y0, z0), (x0, y0, z1), (x0, y1, z1)]),
    ]:
        xdir = (1, 0, 0) if normal[0] == 0 else (0, 1, 0)
        b.plane_face(corners[0], normal, xdir, [b.polygon(corners, normal)])
    for cx, cy, r in holes:
        # The wall of a hole faces its axis: the cylinder's natural normal points away from the axis,
        # so the face is reversed (.F.) and its loop runs clockwise in (angle, z): the top circle
        # forward, the seam down, the bottom circle backward, the seam up.
        seam, seam_up = b.line((cx + r, cy, z0), (cx + r, cy, z1))
        loop = [(b.circle((cx, cy, z1), r), True), (seam, not seam_up), (b.circle((cx, cy, z0), r), False), (seam, seam_up)]
        surface = s.add("CYLINDRICAL_SURFACE('',#%d,%s)" % (s.axis((cx, cy, z0)), real(r)))
        bound = s.add("FACE_BOUND('',#%d,.T.)" % b.loop(loop))
        b.faces.append(s.add("ADVANCED_FACE('',(#%d),#%d,.F.)" % (bound, surface)))
    volume = (x1 - x0) * (y1 - y0) * (z1 - z0) - sum(math.pi * r * r * (z1 - z0) for _, _, r in holes)
    return b.solid(name), first, volume


def length_units(s, unit):
    """(length unit, representation context) for 'mm' or 'inch'."""
    mm = s.add("(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.))")
    if unit == "inch":
        dims = s.add("DIMENSIONAL_EXPONENTS(1.,0.,0.,0.,0.,0.,0.)")
        factor = s.add("LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE(25.4),#%d)" % mm)
        length = s.add("(CONVERSION_BASED_UNIT('INCH',#%d)LENGTH_UNIT()NAMED_UNIT(#%d))" % (factor, dims))
    else:
        length = mm
    rad = s.add("(NAMED_UNIT(*)PLANE_ANGLE_UNIT()SI_UNIT($,.RADIAN.))")
    ster = s.add("(NAMED_UNIT(*)SI_UNIT($,.STERADIAN.)SOLID_ANGLE_UNIT())")
    unc = s.add("UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-07),#%d,'distance_accuracy_value',"
                "'confusion accuracy')" % length)
    ctx = s.add("(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#%d))"
                "GLOBAL_UNIT_ASSIGNED_CONTEXT((#%d,#%d,#%d))REPRESENTATION_CONTEXT('',''))" % (unc, length, rad, ster))
    return length, ctx


class Products:
    """PRODUCT / PRODUCT_DEFINITION / PRODUCT_DEFINITION_SHAPE of each part, under one application context."""

    def __init__(self, s, ap242=False):
        self.s = s
        if ap242:
            self.app = s.add("APPLICATION_CONTEXT('managed model based 3d engineering')")
            s.add("APPLICATION_PROTOCOL_DEFINITION('international standard',"
                  "'ap242_managed_model_based_3d_engineering',2011,#%d)" % self.app)
        else:
            self.app = s.add("APPLICATION_CONTEXT('core data for automotive mechanical design processes')")
            s.add("APPLICATION_PROTOCOL_DEFINITION('international standard','automotive_design',2000,#%d)" % self.app)
        self.pc = s.add("PRODUCT_CONTEXT('',#%d,'mechanical')" % self.app)
        self.pdc = s.add("PRODUCT_DEFINITION_CONTEXT('part definition',#%d,'design')" % self.app)

    def product(self, name):
        s = self.s
        prod = s.add("PRODUCT('%s','%s','',(#%d))" % (name, name, self.pc))
        s.add("PRODUCT_RELATED_PRODUCT_CATEGORY('part',$,(#%d))" % prod)
        pdf = s.add("PRODUCT_DEFINITION_FORMATION('','',#%d)" % prod)
        pd = s.add("PRODUCT_DEFINITION('design','',#%d,#%d)" % (pdf, self.pdc))
        pds = s.add("PRODUCT_DEFINITION_SHAPE('','',#%d)" % pd)
        return pd, pds


def simple_part(s, products, ctx, name, solids, fusion_style=False):
    """A product whose shape is the given solids. Fusion 360 style: SHAPE_REPRESENTATION (the part's
    axes) -> SHAPE_REPRESENTATION_RELATIONSHIP -> ADVANCED_BREP_SHAPE_REPRESENTATION; otherwise the
    SHAPE_DEFINITION_REPRESENTATION uses the ADVANCED_BREP_SHAPE_REPRESENTATION directly. Returns
    (PRODUCT_DEFINITION, ADVANCED_BREP_SHAPE_REPRESENTATION, the latter's origin axis)."""
    pd, pds = products.product(name)
    items = ",".join("#%d" % x for x in solids)
    origin = s.axis((0, 0, 0))
    if fusion_style:
        sr = s.add("SHAPE_REPRESENTATION('%s',(#%d),#%d)" % (name, s.axis((0, 0, 0)), ctx))
        s.add("SHAPE_DEFINITION_REPRESENTATION(#%d,#%d)" % (pds, sr))
        absr = s.add("ADVANCED_BREP_SHAPE_REPRESENTATION('%s',(%s,#%d),#%d)" % (name, items, origin, ctx))
        s.add("SHAPE_REPRESENTATION_RELATIONSHIP('','',#%d,#%d)" % (sr, absr))
    else:
        absr = s.add("ADVANCED_BREP_SHAPE_REPRESENTATION('%s',(%s,#%d),#%d)" % (name, items, origin, ctx))
        s.add("SHAPE_DEFINITION_REPRESENTATION(#%d,#%d)" % (pds, absr))
    return pd, absr, origin


def surface_style(s, item, rgb, method):
    """STYLED_ITEM on `item` with a SURFACE_STYLE_RENDERING_WITH_PROPERTIES whose rendering method is
    `method` ('$' leaves it unset, as Fusion 360 writes it). Returns the STYLED_ITEM."""
    colour = s.add("COLOUR_RGB('',%s,%s,%s)" % tuple(real(c) for c in rgb))
    transparent = s.add("SURFACE_STYLE_TRANSPARENT(0.)")
    rendering = s.add("SURFACE_STYLE_RENDERING_WITH_PROPERTIES(%s,#%d,(#%d))" % (method, colour, transparent))
    side = s.add("SURFACE_SIDE_STYLE('',(#%d))" % rendering)
    usage = s.add("SURFACE_STYLE_USAGE(.BOTH.,#%d)" % side)
    psa = s.add("PRESENTATION_STYLE_ASSIGNMENT((#%d))" % usage)
    return s.add("STYLED_ITEM('',(#%d),#%d)" % (psa, item))


AP214 = "AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }"
AP242 = "AP242_MANAGED_MODEL_BASED_3D_ENGINEERING_MIM_LF { 1 0 10303 442 1 1 4 }"
AP203 = "CONFIG_CONTROL_DESIGN"

written = []


def write(name, s, schema, description, volume_mm3):
    path = os.path.join(HERE, name)
    with open(path, "w", newline="\n") as f:
        f.write(s.text(schema, description, name))
    written.append((name, volume_mm3, os.path.getsize(path)))


# The plate that replaces the CAx-IF plate in the required tests: 180 x 150 x 20 mm, four holes of
# diameter 20 near the corners and one of diameter 40 in the middle. Plain AP214, no styling.
PLATE_HOLES = [(30, 30, 10), (150, 30, 10), (30, 120, 10), (150, 120, 10), (90, 75, 20)]
s = Step()
p = Products(s)
_, ctx = length_units(s, "mm")
solid, _, v = block(s, "plate", (0, 0, 0), (180, 150, 20), PLATE_HOLES)
simple_part(s, p, ctx, "plate", [solid])
write("plate_holes.step", s, AP214, "plate 180 x 150 x 20 mm with five through holes", v)

# Fusion 360: SHAPE_REPRESENTATION + SRR + ADVANCED_BREP_SHAPE_REPRESENTATION, a colour on the body
# and one on its top face, each through SURFACE_STYLE_RENDERING_WITH_PROPERTIES($,...), collected by a
# MECHANICAL_DESIGN_GEOMETRIC_PRESENTATION_REPRESENTATION; a layer. OCCT fails to load both renderings.
s = Step()
p = Products(s)
_, ctx = length_units(s, "mm")
solid, top, v = block(s, "Body1", (0, 0, 0), (60, 40, 10), [(30, 20, 8)])
simple_part(s, p, ctx, "bracket", [solid], fusion_style=True)
styled = [surface_style(s, solid, (0.62, 0.62, 0.65), "$"), surface_style(s, top, (0.9, 0.2, 0.1), "$")]
s.add("MECHANICAL_DESIGN_GEOMETRIC_PRESENTATION_REPRESENTATION('',(%s),#%d)" % (",".join("#%d" % x for x in styled), ctx))
s.add("PRESENTATION_LAYER_ASSIGNMENT('Layer0','',(#%d))" % solid)
write("fusion_style_unset_rendering.step", s, AP214,
      "60 x 40 x 10 mm block with a hole; Fusion 360 style block with unset rendering methods", v)

# A presentation entity with a parameter of an illegal type: a POINT_STYLE whose marker is an entity
# (a colour) where OCCT expects a marker type; the part's origin point is styled with it, next to a
# well-formed surface style on the body.
s = Step()
p = Products(s)
_, ctx = length_units(s, "mm")
solid, _, v = block(s, "block", (-25, -15, 0), (25, 15, 12), [(-12, 0, 4), (12, 0, 4)])
simple_part(s, p, ctx, "block", [solid])
styled = [surface_style(s, solid, (0.3, 0.5, 0.7), ".NORMAL_SHADING.")]
marker_colour = s.add("COLOUR_RGB('',1.,1.,0.)")
point_style = s.add("POINT_STYLE('',#%d,POSITIVE_LENGTH_MEASURE(2.),#%d)" % (marker_colour, marker_colour))
psa = s.add("PRESENTATION_STYLE_ASSIGNMENT((#%d))" % point_style)
origin = s.point((0, 0, 0))
styled.append(s.add("STYLED_ITEM('',(#%d),#%d)" % (psa, origin)))
s.add("MECHANICAL_DESIGN_GEOMETRIC_PRESENTATION_REPRESENTATION('',(%s),#%d)" % (",".join("#%d" % x for x in styled), ctx))
write("presentation_illegal_type.step", s, AP214,
      "50 x 30 x 12 mm block with two holes; a POINT_STYLE whose marker has an illegal type", v)

# AP242 header and application protocol.
s = Step()
p = Products(s, ap242=True)
_, ctx = length_units(s, "mm")
solid, _, v = block(s, "Body1", (0, 0, 0), (80, 50, 15), [(20, 25, 6), (60, 25, 6)])
simple_part(s, p, ctx, "ap242 part", [solid], fusion_style=True)
write("ap242_header.step", s, AP242, "80 x 50 x 15 mm block with two holes, AP242 schema", v)

# Inches: a 4 x 3 x 1 in block with a hole of diameter 1 in; OCCT scales to mm.
s = Step()
p = Products(s)
_, ctx = length_units(s, "inch")
solid, _, v = block(s, "block", (0, 0, 0), (4, 3, 1), [(2, 1.5, 0.5)])
simple_part(s, p, ctx, "inch block", [solid])
write("inch_units.step", s, AP214, "4 x 3 x 1 in block with a hole of diameter 1 in, length unit INCH", v * INCH ** 3)

# Two bodies in one representation (as Fusion 360 writes a multi-body design).
s = Step()
p = Products(s)
_, ctx = length_units(s, "mm")
a, _, va = block(s, "Body1", (0, 0, 0), (50, 40, 10))
b, _, vb = block(s, "Body2", (70, 0, 0), (130, 30, 25), [(100, 15, 7)])
simple_part(s, p, ctx, "two bodies", [a, b])
write("two_bodies.step", s, AP203, "two bodies: a 50 x 40 x 10 mm box, a 60 x 30 x 25 mm block with a hole", va + vb)

# An assembly: one part (a 40 x 30 x 10 mm block with a hole) placed twice by two
# NEXT_ASSEMBLY_USAGE_OCCURRENCEs, the second rotated 90 degrees about z and raised.
s = Step()
p = Products(s)
_, ctx = length_units(s, "mm")
part_solid, _, v = block(s, "Body1", (0, 0, 0), (40, 30, 10), [(20, 15, 5)])
part_pd, part_rep, part_origin = simple_part(s, p, ctx, "block", [part_solid])
asm_pd, asm_pds = p.product("assembly")
placements = [s.axis((0, 0, 0)), s.axis((100, 20, 5), (0, 0, 1), (0, 1, 0))]
asm_rep = s.add("SHAPE_REPRESENTATION('assembly',(%s,#%d),#%d)" % (",".join("#%d" % x for x in placements), s.axis((0, 0, 0)), ctx))
s.add("SHAPE_DEFINITION_REPRESENTATION(#%d,#%d)" % (asm_pds, asm_rep))
for i, place in enumerate(placements):
    nauo = s.add("NEXT_ASSEMBLY_USAGE_OCCURRENCE('%d','block:%d','',#%d,#%d,$)" % (i + 1, i + 1, asm_pd, part_pd))
    transform = s.add("ITEM_DEFINED_TRANSFORMATION('','',#%d,#%d)" % (part_origin, place))
    rel = s.add("(REPRESENTATION_RELATIONSHIP('','',#%d,#%d)REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION(#%d)"
                "SHAPE_REPRESENTATION_RELATIONSHIP())" % (part_rep, asm_rep, transform))
    s.add("CONTEXT_DEPENDENT_SHAPE_REPRESENTATION(#%d,#%d)" % (rel, s.add("PRODUCT_DEFINITION_SHAPE('','',#%d)" % nauo)))
write("assembly_two_instances.step", s, AP214, "assembly: a 40 x 30 x 10 mm block with a hole, placed twice", 2 * v)

for name, vol, size in written:
    print("%-36s %10d bytes  volume %.6f mm3" % (name, size, vol))
