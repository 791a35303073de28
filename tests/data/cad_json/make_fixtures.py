#!/usr/bin/env python3
"""Writes the hand-designed DeepCAD and Fusion 360 Gallery JSON fixtures of this folder.

    python3 tests/data/cad_json/make_fixtures.py

Python standard library only. It also copies them as the fuzzers' seeds (tests/fuzz/corpus/deepcad_json
and fusion_json). The outputs are checked in (tests read them through PRISMCAD_SOURCE_DIR);
rerun the script only to change them, and update the analytic values in the tests and in README.md
of this folder with it. Every part is made of boxes, prisms of triangles and cylinders, so its volume,
area and bounding box have closed forms (given next to each part below and checked by the tests).

Format notes (DeepCAD: lengths in metres, `sequence` order, every loop's is_outer true, arcs given by
centre, reference_vector and a counter-clockwise sweep end_angle; Fusion 360 Gallery: lengths in cm,
`timeline` order, is_outer meaningful, symmetric extents with is_full_length) are summarised in
core/data/import_cad_json.h.
"""

import json
import math
import os
import shutil

HERE = os.path.dirname(os.path.abspath(__file__))


# --- shared pieces -----------------------------------------------------------------------------------

def p3(x, y, z=0.0, fusion=False):
    d = {"x": float(x), "y": float(y), "z": float(z)}
    if fusion:
        d = {"type": "Point3D", **d}
    return d


def v3(x, y, z, fusion=False):
    d = {"x": float(x), "y": float(y), "z": float(z)}
    if fusion:
        d = {"type": "Vector3D", **d, "length": 1.0}
    return d


def frame(origin, x, y, z, fusion=False):
    return {"origin": p3(*origin, fusion=fusion), "x_axis": v3(*x, fusion=fusion),
            "y_axis": v3(*y, fusion=fusion), "z_axis": v3(*z, fusion=fusion)}


def line(a, b, curve, fusion=False):
    return {"type": "Line3D", "start_point": p3(*a, fusion=fusion), "end_point": p3(*b, fusion=fusion),
            "curve": curve}


def circle(c, r, curve, normal_z=1.0, fusion=False):
    return {"type": "Circle3D", "center_point": p3(*c, fusion=fusion), "radius": float(r),
            "normal": v3(0, 0, normal_z, fusion=fusion), "curve": curve}


def deepcad_arc(c, r, ref, sweep, start, end, curve, normal_z):
    """DeepCAD Arc3D: counter-clockwise from c + r * ref through `sweep`; start/end as the file lists them."""
    return {"type": "Arc3D", "start_point": p3(*start), "end_point": p3(*end), "center_point": p3(*c),
            "radius": float(r), "normal": v3(0, 0, normal_z), "start_angle": 0.0, "end_angle": float(sweep),
            "reference_vector": v3(ref[0], ref[1], 0.0), "curve": curve}


def polygon(points, ids, flip=(), fusion=False):
    """Lines around `points` in order; the lines whose index is in `flip` are written end to start."""
    out = []
    for i, a in enumerate(points):
        b = points[(i + 1) % len(points)]
        out.append(line(b, a, ids[i], fusion) if i in flip else line(a, b, ids[i], fusion))
    return out


def deepcad_distance(value, role):
    return {"type": "ModelParameter", "role": role, "name": "none", "value": float(value)}


def deepcad_extrude(name, profiles, operation, extent, d1, d2=0.0):
    return {"type": "ExtrudeFeature", "name": name,
            "profiles": [{"sketch": s, "profile": p} for s, p in profiles],
            "operation": operation + "FeatureOperation", "extent_type": extent + "FeatureExtentType",
            "start_extent": {"type": "ProfilePlaneStartDefinition"},
            "extent_one": {"type": "DistanceExtentDefinition", "distance": deepcad_distance(d1, "AlongDistance"),
                           "taper_angle": {"role": "TaperAngle", "value": 0.0}},
            "extent_two": {"type": "DistanceExtentDefinition", "distance": deepcad_distance(d2, "AgainstDistance"),
                           "taper_angle": {"role": "Side2TaperAngle", "value": 0.0}}}


def deepcad_sketch(name, fr, profiles):
    """profiles: {id: [loop curves, ...]}; DeepCAD marks every loop is_outer (the parser hard-codes it)."""
    return {"type": "Sketch", "name": name, "transform": frame(*fr), "reference_plane": {},
            "profiles": {pid: {"loops": [{"is_outer": True, "profile_curves": c} for c in loops], "properties": {}}
                         for pid, loops in profiles.items()}}


def deepcad_file(entities, order, box):
    return {"entities": entities,
            "properties": {"bounding_box": {"type": "BoundingBox3D", "min_point": p3(*box[0]),
                                            "max_point": p3(*box[1])}},
            "sequence": [{"index": i, "type": entities[e]["type"], "entity": e} for i, e in enumerate(order)]}


XY = ((0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1))
FRONT = ((0, 0, 0), (1, 0, 0), (0, 0, 1), (0, -1, 0))  # Onshape's "Front": normal -y
RIGHT = ((0, 0, 0), (0, 1, 0), (0, 0, 1), (1, 0, 0))   # Onshape's "Right": normal +x


def write(name, data):
    with open(os.path.join(HERE, name), "w", encoding="utf-8", newline="\n") as f:
        json.dump(data, f, indent=1)
        f.write("\n")


# --- DeepCAD: bushing ----------------------------------------------------------------------------------
# One sketch on XY with three concentric circles r = 0.010, 0.014, 0.020 m. Onshape writes its regions as
# separate profiles: the disk r < 0.010 ("bore"), the ring 0.010..0.014 ("wall", its hole listed first)
# and the ring 0.014..0.020 ("flange"). Extrude 1 (new body, 0.030) takes the disk and the wall together;
# Extrude 2 joins the flange (0.003); Extrude 3 cuts the disk again from z = 0 to 0.024, a blind bore.
#   volume = pi * (0.014^2 * 0.030 + (0.020^2 - 0.014^2) * 0.003 - 0.010^2 * 0.024) = pi * 4.092e-6 m^3
#   box    = [-0.02, 0.02] x [-0.02, 0.02] x [0, 0.03]
def bushing():
    sk = "FbushSk1_0"
    c_bore, c_wall, c_flange = (circle((0, 0), r, cid) for r, cid in ((0.010, "JBC"), (0.014, "JBG"), (0.020, "JBK")))
    ents = {
        "FbushCut_0": deepcad_extrude("Extrude 3", [(sk, "bore")], "Cut", "OneSide", 0.024),
        sk: deepcad_sketch("Sketch 1", XY, {"bore": [[c_bore]], "wall": [[c_bore], [c_wall]],
                                            "flange": [[c_flange], [c_wall]]}),
        "FbushJoin_0": deepcad_extrude("Extrude 2", [(sk, "flange")], "Join", "OneSide", 0.003),
        "FbushBody_0": deepcad_extrude("Extrude 1", [(sk, "bore"), (sk, "wall")], "NewBody", "OneSide", 0.030),
    }
    write("deepcad_bushing.json",
          deepcad_file(ents, [sk, "FbushBody_0", "FbushJoin_0", "FbushCut_0"], ((-0.02, -0.02, 0), (0.02, 0.02, 0.03))))


# --- DeepCAD: lug ----------------------------------------------------------------------------------------
# Extrude 1 (new body, symmetric d1 = 0.005, so |y| <= 0.005): a rib, the triangle (-0.008, 0), (0.008, 0),
# (0, 0.024) on the Front plane (x, z). Extrude 2 (join, 0.010 along +z) on XY: the plate
# [-0.02, 0.02] x [-0.02, 0.02] with a half-disk notch of r = 0.01 at each end (centres (+-0.02, 0)); the
# notch arcs bulge inward (normal (0, 0, -1); the right one lists its points against its
# counter-clockwise order), and the two rings 0.005..0.010 around the notch centres (the disks r < 0.005
# inside them are profiles of their own and stay out: holes). Extrude 3 (cut, symmetric d1 = -0.002, so
# |x| <= 0.002) on the Right plane (y, z): the rectangle |y| <= 0.01, 0.014 <= z <= 0.04 takes the tip of
# the rib off, leaving two horns that end at z = 0.018. (Every size is a whole number of millimetres, and
# the part's 60 mm length is the 60 voxels of the canonical grid: the grid resolves it well.)
#   plate layer  = (0.04 * 0.04 - pi * 0.01^2 + 2 * pi * (0.01^2 - 0.005^2)) * 0.01 = 1.6e-5 + pi * 5e-7
#   rib          = 0.5 * 0.016 * 0.024 * 0.01 = 1.92e-6, of which (0.016 * 0.01 - 0.01^2 / 3) * 0.01 inside the plate
#   cut          = (0.004 * 0.004 + 0.5 * 0.004 * 0.006) * 0.01 = 2.8e-7
#   volume       = 1.6e-5 + 1.92e-6 - 1.2666...e-6 - 2.8e-7 + pi * 5e-7 m^3;  box = [-0.03, 0.03] x [-0.02, 0.02] x [0, 0.018]
def lug():
    sk_plate, sk_rib, sk_cut = "FlugSkPlate_0", "FlugSkRib_0", "FlugSkCut_0"
    ring_r, ring_l = circle((0.02, 0), 0.01, "JLR"), circle((-0.02, 0), 0.01, "JLL")
    disk_r, disk_l = circle((0.02, 0), 0.005, "JLr"), circle((-0.02, 0), 0.005, "JLl")
    # Counter-clockwise outline; the notch arcs run clockwise about their centres (they bulge inward).
    notch_r = deepcad_arc((0.02, 0), 0.01, (0, 1), math.pi, (0.02, -0.01), (0.02, 0.01), "JLR", -1.0)
    notch_l = deepcad_arc((-0.02, 0), 0.01, (0, -1), math.pi, (-0.02, -0.01), (-0.02, 0.01), "JLL", -1.0)
    plate = [line((-0.02, -0.02), (0.02, -0.02), "JLa"), line((0.02, -0.01), (0.02, -0.02), "JLb"), notch_r,
             line((0.02, 0.01), (0.02, 0.02), "JLc"), line((-0.02, 0.02), (0.02, 0.02), "JLd"),
             line((-0.02, 0.02), (-0.02, 0.01), "JLe"), notch_l, line((-0.02, -0.02), (-0.02, -0.01), "JLf")]
    ents = {
        "FlugCut_0": deepcad_extrude("Extrude 3", [(sk_cut, "slot")], "Cut", "Symmetric", -0.002),
        sk_plate: deepcad_sketch("Sketch 2", XY, {"disk_right": [[disk_r]], "plate": [plate],
                                                  "ring_right": [[disk_r], [ring_r]], "ring_left": [[ring_l], [disk_l]],
                                                  "disk_left": [[disk_l]]}),
        "FlugPlate_0": deepcad_extrude("Extrude 2", [(sk_plate, "ring_right"), (sk_plate, "plate"), (sk_plate, "ring_left")],
                                       "Join", "OneSide", 0.010),
        sk_cut: deepcad_sketch("Sketch 3", RIGHT, {"slot": [polygon([(-0.01, 0.014), (0.01, 0.014), (0.01, 0.04), (-0.01, 0.04)],
                                                                  ["JSa", "JSb", "JSc", "JSd"], flip=(1,))]}),
        "FlugRib_0": deepcad_extrude("Extrude 1", [(sk_rib, "rib")], "NewBody", "Symmetric", 0.005),
        sk_rib: deepcad_sketch("Sketch 1", FRONT, {"rib": [polygon([(-0.008, 0), (0.008, 0), (0, 0.024)],
                                                                 ["JRa", "JRb", "JRc"], flip=(2,))]}),
    }
    write("deepcad_lug.json",
          deepcad_file(ents, [sk_rib, "FlugRib_0", sk_plate, "FlugPlate_0", sk_cut, "FlugCut_0"],
                       ((-0.03, -0.02, 0), (0.03, 0.02, 0.018))))


# --- DeepCAD: keyhole, with empty features ---------------------------------------------------------------
# Sketch 1 holds a square that nothing extrudes; Extrude 1 (new body) has "profiles": [] and Sketch 3 has
# "profiles": {} (both skipped with a warning, or errors when strict). Extrude 2 (two sides: d1 = 0.003
# along +z, d2 = 0.002 against it) builds the keyhole of Sketch 2: the circle r = 0.01 about the origin
# united with the tab [-0.006, 0.006] x [-0.02, -0.008]. Its arc runs counter-clockwise the long way,
# from (0.006, -0.008) over the top to (-0.006, -0.008), a sweep of 2 pi - 2 atan(0.75) = 4.996 rad (the
# short way would end the part at y = -0.008); the file lists its points the other way round.
#   area   = pi * 0.01^2 - (0.01^2 * acos(0.8) - 0.008 * 0.006) + 0.012 * 0.012
#   volume = area * 0.005;  box = [-0.01, 0.01] x [-0.02, 0.01] x [-0.002, 0.003]
def keyhole():
    sweep = 2 * math.pi - 2 * math.atan2(0.6, 0.8)
    arc = deepcad_arc((0, 0), 0.01, (0.6, -0.8), sweep, (-0.006, -0.008), (0.006, -0.008), "JKA", 1.0)
    tab = [line((-0.006, -0.008), (-0.006, -0.02), "JKb"), line((0.006, -0.02), (-0.006, -0.02), "JKc"),
           line((0.006, -0.02), (0.006, -0.008), "JKd")]
    ents = {
        "FkeySkEmpty_0": deepcad_sketch("Sketch 3", XY, {}),
        "FkeyExtrude_0": deepcad_extrude("Extrude 2", [("FkeySkKey_0", "keyhole")], "NewBody", "TwoSides", 0.003, 0.002),
        "FkeySkSquare_0": deepcad_sketch("Sketch 1", XY, {"square": [polygon([(0, 0), (0.01, 0), (0.01, 0.01), (0, 0.01)],
                                                                            ["JQa", "JQb", "JQc", "JQd"])]}),
        "FkeyExtEmpty_0": deepcad_extrude("Extrude 1", [], "NewBody", "OneSide", 0.005),
        "FkeySkKey_0": deepcad_sketch("Sketch 2", XY, {"keyhole": [[arc] + tab]}),
    }
    write("deepcad_keyhole.json",
          deepcad_file(ents, ["FkeySkSquare_0", "FkeySkKey_0", "FkeySkEmpty_0", "FkeyExtEmpty_0", "FkeyExtrude_0"],
                       ((-0.01, -0.02, -0.002), (0.01, 0.01, 0.003))))


# --- DeepCAD: thin plate -------------------------------------------------------------------------------
# A sheet thinner than a voxel at 64³: a 0.060 x 0.040 m plate 0.0006 m thick (0.6 canonical voxels:
# the longest side spans 60) on XY, with a round hole r = 0.008 m at (0.015, 0) cut through it.
#   volume = (0.060 * 0.040 - pi * 0.008^2) * 0.0006 m^3
#   box    = [-0.03, 0.03] x [-0.02, 0.02] x [0, 0.0006]
def thin_plate():
    ents = {
        "FthinSkPlate_0": deepcad_sketch("Sketch 1", XY, {"plate": [
            polygon([(-0.03, -0.02), (0.03, -0.02), (0.03, 0.02), (-0.03, 0.02)], ["JTa", "JTb", "JTc", "JTd"]),
            [circle((0.015, 0), 0.008, "JTh")]]}),
        "FthinExtrude_0": deepcad_extrude("Extrude 1", [("FthinSkPlate_0", "plate")], "NewBody", "OneSide", 0.0006),
    }
    write("deepcad_thin_plate.json",
          deepcad_file(ents, ["FthinSkPlate_0", "FthinExtrude_0"], ((-0.03, -0.02, 0), (0.03, 0.02, 0.0006))))


# --- DeepCAD: plate with two holes --------------------------------------------------------------------
# The design-intent score's fixture (core/eval/intent_score.h, tests/eval/test_intent_score.cpp): one
# sketch on XY, the plate [0, 0.070] x [0, 0.035] with two equal holes r = 0.005 at (0.015, 0.0175) and
# (0.055, 0.0175) as inner loops of one profile (the second hole's circle listed clockwise), extruded
# once (new body, 0.010). Two circles (one equal pair), two cylindrical faces, one extrusion, two through
# holes (genus 2): what the template plate_with_two_holes (width 70, height 35, hole diameter 10,
# spacing 40, in mm) rebuilds exactly.
#   volume = (0.070 * 0.035 - 2 * pi * 0.005^2) * 0.010 = 2.45e-5 - pi * 5e-7 m^3
#   box    = [0, 0.07] x [0, 0.035] x [0, 0.01]
def plate_holes():
    sk = "FplateSk_0"
    outline = polygon([(0, 0), (0.07, 0), (0.07, 0.035), (0, 0.035)], ["JPa", "JPb", "JPc", "JPd"])
    holes = [[circle((0.015, 0.0175), 0.005, "JPh")], [circle((0.055, 0.0175), 0.005, "JPk", normal_z=-1.0)]]
    ents = {
        sk: deepcad_sketch("Sketch 1", XY, {"plate": [outline] + holes}),
        "FplateBody_0": deepcad_extrude("Extrude 1", [(sk, "plate")], "NewBody", "OneSide", 0.010),
    }
    write("deepcad_plate_holes.json", deepcad_file(ents, [sk, "FplateBody_0"], ((0, 0, 0), (0.07, 0.035, 0.01))))


# --- DeepCAD: filled hole -----------------------------------------------------------------------------
# A circle the solid does not show: on XY the square [-0.02, 0.02]^2 with a hole r = 0.01 ("frame") and
# the disk inside it ("disk"), extruded one after the other by 0.010 (new body, then join): a plain
# box, no cylindrical face, so the design-intent score has no circle to look for.
#   volume = 0.04^2 * 0.01 = 1.6e-5 m^3;  box = [-0.02, 0.02]^2 x [0, 0.01]
def filled_hole():
    sk = "FfillSk_0"
    disk = circle((0, 0), 0.01, "JFc")
    square = polygon([(-0.02, -0.02), (0.02, -0.02), (0.02, 0.02), (-0.02, 0.02)], ["JFa", "JFb", "JFd", "JFe"])
    ents = {
        sk: deepcad_sketch("Sketch 1", XY, {"frame": [[disk], square], "disk": [[disk]]}),
        "FfillFrame_0": deepcad_extrude("Extrude 1", [(sk, "frame")], "NewBody", "OneSide", 0.010),
        "FfillDisk_0": deepcad_extrude("Extrude 2", [(sk, "disk")], "Join", "OneSide", 0.010),
    }
    write("deepcad_filled_hole.json",
          deepcad_file(ents, [sk, "FfillFrame_0", "FfillDisk_0"], ((-0.02, -0.02, 0), (0.02, 0.02, 0.01))))


# --- Fusion 360 Gallery ---------------------------------------------------------------------------------

def uid(n):
    """Hand-made UUID-shaped ids (version 4 layout, counter in the last group)."""
    return "%08x-0000-4000-8000-%012x" % (0xc0ad0000 + n, n)


class FusionSketch:
    """A Fusion sketch: points, curves and constraints of the sketch graph, and its profiles."""

    def __init__(self, name, fr, plane, ids):
        self.name, self.frame, self.plane, self.ids = name, fr, plane, ids
        self.points, self.curves, self.constraints, self.profiles = {}, {}, {}, {}

    def point(self, p):
        for k, v in self.points.items():
            if (v["x"], v["y"]) == (float(p[0]), float(p[1])):
                return k
        k = next(self.ids)
        self.points[k] = p3(*p, fusion=True)
        return k

    def rect(self, lo, hi):
        """Four SketchLines (counter-clockwise) with horizontal/vertical constraints; returns Line3D curves."""
        c = [(lo[0], lo[1]), (hi[0], lo[1]), (hi[0], hi[1]), (lo[0], hi[1])]
        out = []
        for i in range(4):
            a, b = c[i], c[(i + 1) % 4]
            k = next(self.ids)
            self.curves[k] = {"type": "SketchLine", "construction_geom": False, "fixed": False, "fully_constrained": True,
                              "reference": False, "visible": True, "start_point": self.point(a), "end_point": self.point(b)}
            self.constraints[next(self.ids)] = {"type": "HorizontalConstraint" if i % 2 == 0 else "VerticalConstraint",
                                                "line": k}
            out.append(line(a, b, k, fusion=True))
        return out

    def circle(self, c, r):
        k = next(self.ids)
        self.curves[k] = {"type": "SketchCircle", "construction_geom": False, "fixed": False, "fully_constrained": True,
                          "reference": False, "visible": True, "center_point": self.point(c), "radius": float(r)}
        return [circle(c, r, k, fusion=True)]

    def profile(self, loops):
        """loops: [(is_outer, curves)]; returns the profile id."""
        k = next(self.ids)
        self.profiles[k] = {"loops": [{"is_outer": o, "profile_curves": c} for o, c in loops], "properties": {}}
        return k

    def entity(self, with_plane=True):
        e = {"name": self.name, "type": "Sketch", "points": self.points, "curves": self.curves,
             "constraints": self.constraints, "profiles": self.profiles, "transform": frame(*self.frame, fusion=True)}
        if with_plane:
            e["reference_plane"] = self.plane
        return e


def construction_plane(name, normal):
    return {"type": "ConstructionPlane", "name": name,
            "plane": {"type": "Plane", "origin": p3(0, 0, 0, fusion=True), "normal": v3(*normal, fusion=True)}}


def face_plane(point, normal):
    return {"type": "BRepFace", "point_on_face": p3(*point, fusion=True),
            "plane": {"type": "Plane", "origin": p3(*point, fusion=True), "normal": v3(*normal, fusion=True)}}


def fusion_extrude(name, sketch, profile, operation, extent, value, param, full_length=None):
    dist = {"type": "ModelParameter", "value": float(value), "name": param, "role": "AlongDistance"}
    if full_length is not None:
        dist["is_full_length"] = full_length
    return {"name": name, "type": "ExtrudeFeature", "profiles": [{"profile": profile, "sketch": sketch}],
            "operation": operation + "FeatureOperation", "start_extent": {"type": "ProfilePlaneStartDefinition"},
            "extent_type": extent + "FeatureExtentType",
            "extent_one": {"distance": dist, "taper_angle": {"type": "ModelParameter", "value": 0.0, "name": param + "t",
                                                             "role": "TaperAngle"},
                           "type": "DistanceExtentDefinition"}}


def fusion_properties(box, volume, area, faces):
    return {"bounding_box": {"type": "BoundingBox3D", "max_point": p3(*box[1], fusion=True),
                             "min_point": p3(*box[0], fusion=True)},
            "body_count": 1, "face_count": faces, "area": area, "volume": volume}


def fusion_sequence(timeline, entities, stem):
    """Fusion's "sequence": one entry per sketch curve, then one per extrude (the importer uses "timeline")."""
    seq = []
    for t, e in enumerate(timeline):
        ent = entities[e]
        if ent["type"] == "Sketch":
            for c in ent["curves"]:
                seq.append({"index": len(seq), "type": "Sketch", "entity": e, "curve": c, "timeline": t})
        else:
            seq.append({"index": len(seq), "type": "ExtrudeFeature", "entity": e, "timeline": t,
                        "step": "%s_%04d.step" % (stem, t)})
    return seq


def ids_from(n):
    while True:
        yield uid(n)
        n += 1


# XZ construction plane as Fusion writes it: x = (1, 0, 0), normal (0, 1, 0), so y = (0, 0, -1).
FUSION_XZ = ((0, 0, 0), (1, 0, 0), (0, 0, -1), (0, 1, 0))


# --- Fusion: block (symmetric, full length) and its invalid twin -----------------------------------------
# The rectangle 0 <= u <= 4, -2 <= v <= 0 on the XZ plane (world x in [0, 4], z in [0, 2]), extruded
# symmetrically with is_full_length: distance 3 cm in total, y in [-1.5, 1.5].
#   volume = 24 cm^3, area = 52 cm^2, 6 faces, box [0, -1.5, 0] .. [4, 1.5, 2]
# The invalid twin: the same rectangle extruded 1 cm along +y (one side), its sketch without
# reference_plane, no metadata and no sequence (as Fusion's invalid test file); with the plane check
# off it is a 4 x 1 x 2 box (8 cm^3).
def block():
    ids = ids_from(0x100)
    sk = FusionSketch("Sketch1", FUSION_XZ, construction_plane("XZ", (0, 1, 0)), ids)
    prof = sk.profile([(True, sk.rect((0, -2), (4, 0)))])
    sid, eid = uid(0xb10), uid(0xa10)  # the extrude's id sorts before the sketch's
    ents = {eid: fusion_extrude("Extrude1", sid, prof, "NewBody", "Symmetric", 3.0, "d1", full_length=True),
            sid: sk.entity()}
    timeline = [sid, eid]
    write("fusion_block_symmetric.json",
          {"metadata": {"parent_project": "prismcad_fixture_block", "component_name": "Block", "component_index": 0,
                        "identifier": "prismcad_fixture_block"},
           "timeline": [{"index": i, "entity": e} for i, e in enumerate(timeline)], "entities": ents,
           "properties": fusion_properties(((0, -1.5, 0), (4, 1.5, 2)), 24.0, 52.0, 6),
           "sequence": fusion_sequence(timeline, ents, "prismcad_fixture_block")})

    ids = ids_from(0x200)
    sk = FusionSketch("Sketch1", FUSION_XZ, None, ids)
    prof = sk.profile([(True, sk.rect((0, -2), (4, 0)))])
    sid, eid = uid(0xb20), uid(0xa20)
    ents = {sid: sk.entity(with_plane=False),
            eid: fusion_extrude("Extrude1", sid, prof, "NewBody", "OneSide", 1.0, "d1")}
    write("fusion_block_invalid.json",
          {"timeline": [{"index": 0, "entity": sid}, {"index": 1, "entity": eid}], "entities": ents,
           "properties": fusion_properties(((0, 0, 0), (4, 1, 2)), 8.0, 28.0, 6)})


# --- Fusion: bracket ---------------------------------------------------------------------------------------
# Extrude1 (new body, 2 cm along +z) on XY: the plate [0, 5.5] x [0, 4] with a bore r = 1 about (1.5, 2)
# (the hole loop is listed first, is_outer false). Extrude2 (cut, -1 cm) on the plate's top face, in a
# sketch whose x axis is (-1, 0, 0) (origin (0, 0, 2), normal +z, so local (u, v) = (-x, -y)): the pocket
# x in [3.5, 5], y in [1, 3], z in [1, 2]; that sketch also holds the face around the pocket as a
# profile with an is_outer false loop, not extruded. Extrude3 (join, 0.5 cm along +x) on the plate's
# end face x = 5.5: the boss y in [1, 3], z in [0.5, 1.5]. The entities are keyed in neither timeline
# order nor sorted timeline order (the cut's id sorts first: building in key order would fail).
# (Every size is a multiple of 1 mm, and the part's 6 cm length is the 60 voxels of the canonical grid.)
#   volume = 44 - 2 pi - 3 + 1 = 42 - 2 pi cm^3
#   area   = 82 + 2 pi (bore) + 7 (pocket walls) + 3 (boss sides) = 92 + 2 pi cm^2
#   faces  = 6 (plate) + 1 (bore) + 5 (pocket) + 5 (boss) = 17; box [0, 0, 0] .. [6, 4, 2]
def bracket():
    ids = ids_from(0x300)
    s1 = FusionSketch("Sketch1", ((0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)), construction_plane("XY", (0, 0, 1)), ids)
    bore = s1.circle((1.5, 2), 1.0)
    plate = s1.profile([(False, bore), (True, s1.rect((0, 0), (5.5, 4)))])
    s1.profile([(True, bore)])  # the disk inside the bore circle: a profile nothing extrudes

    s2 = FusionSketch("Sketch2", ((0, 0, 2), (-1, 0, 0), (0, -1, 0), (0, 0, 1)), face_plane((3, 2, 2), (0, 0, 1)), ids)
    pocket_curves = s2.rect((-5, -3), (-3.5, -1))
    pocket = s2.profile([(True, pocket_curves)])
    s2.profile([(False, [dict(c, start_point=c["end_point"], end_point=c["start_point"]) for c in reversed(pocket_curves)]),
                (True, s2.rect((-5.5, -4), (0, 0)))])

    s3 = FusionSketch("Sketch3", ((5.5, 0, 0), (0, 1, 0), (0, 0, 1), (1, 0, 0)), face_plane((5.5, 2, 1), (1, 0, 0)), ids)
    boss = s3.profile([(True, s3.rect((1, 0.5), (3, 1.5)))])

    sk1, ex1, sk2, ex2, sk3, ex3 = uid(0x6001), uid(0x4001), uid(0x5001), uid(0x1001), uid(0x3001), uid(0x2001)
    ents = {ex2: fusion_extrude("Extrude2", sk2, pocket, "Cut", "OneSide", -1.0, "d3"),
            sk3: s3.entity(),
            ex1: fusion_extrude("Extrude1", sk1, plate, "NewBody", "OneSide", 2.0, "d1"),
            sk1: s1.entity(),
            ex3: fusion_extrude("Extrude3", sk3, boss, "Join", "OneSide", 0.5, "d5"),
            sk2: s2.entity()}
    timeline = [sk1, ex1, sk2, ex2, sk3, ex3]
    write("fusion_bracket.json",
          {"metadata": {"parent_project": "prismcad_fixture_bracket", "component_name": "Bracket", "component_index": 0,
                        "identifier": "prismcad_fixture_bracket"},
           "timeline": [{"index": i, "entity": e} for i, e in enumerate(timeline)], "entities": ents,
           "properties": fusion_properties(((0, 0, 0), (6, 4, 2)), 42 - 2 * math.pi, 92 + 2 * math.pi, 17),
           "sequence": fusion_sequence(timeline, ents, "prismcad_fixture_bracket")})


def copy_fuzz_seeds():
    corpus = os.path.join(HERE, "..", "..", "fuzz", "corpus")
    for name in sorted(os.listdir(HERE)):
        target = "deepcad_json" if name.startswith("deepcad_") else "fusion_json" if name.startswith("fusion_") else None
        if target and name.endswith(".json"):
            os.makedirs(os.path.join(corpus, target), exist_ok=True)
            shutil.copyfile(os.path.join(HERE, name), os.path.join(corpus, target, name))


if __name__ == "__main__":
    bushing()
    lug()
    keyhole()
    thin_plate()
    plate_holes()
    filled_hole()
    block()
    bracket()
    copy_fuzz_seeds()
