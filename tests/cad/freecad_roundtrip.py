# FreeCAD round trip of prismcad's exported scripts (run by tests/cad/test_freecad_roundtrip.sh).
#
#   PRISMCAD_ROUNDTRIP_LIST=parts.tsv freecadcmd tests/cad/freecad_roundtrip.py
#
# parts.tsv: one part a line, "name<TAB>script.py<TAB>solid.step" (the script and the STEP file that
# one `prismcad reconstruct --freecad` or `prismcad build --freecad` run wrote). One FreeCAD process
# checks every part (starting FreeCAD costs seconds):
#   (a) the script runs; every sketch solves (SketchObject.solve() == 0: no conflicting, redundant or
#       malformed constraints) and no object of the document is invalid; the result is a valid shape;
#   (b) the rebuilt solid equals the STEP solid: exact Boolean IoU, volume(common) / volume(fuse),
#       at least PRISMCAD_ROUNDTRIP_MIN_IOU (default 0.999), and as many solids;
#   (c) one named dimension edited (+10%, setDatum on the named constraint: the first named length of
#       the first sketch that is not a hole's or the anchor's, else any named length) recomputes to a
#       valid solid: every sketch still solves, no object invalid, the result valid with volume > 0.
# Prints one line per part ("PASS name ..." or "FAIL name: why") and a summary; exits 1 on any
# failure, 2 when the list is missing or empty.

import os
import sys
import time
import traceback

import FreeCAD as App
import Part

MIN_IOU = float(os.environ.get("PRISMCAD_ROUNDTRIP_MIN_IOU", "0.999"))
LENGTHS = ("Distance", "DistanceX", "DistanceY", "Radius", "Diameter")


def sketches(doc):
    return [o for o in doc.Objects if o.TypeId == "Sketcher::SketchObject"]


def problems(doc):
    """Sketches that do not solve cleanly and objects in an invalid state."""
    out = []
    for sk in sketches(doc):
        r = sk.solve()
        if r != 0:
            out.append("sketch %s: solve() = %d (-1 solver failure, -2 redundant, -3 conflicting, -4 over-constrained)"
                       % (sk.Name, r))
    for o in doc.Objects:
        st = o.State
        if "Invalid" in st or "Error" in st:
            out.append("object %s (%s) is %s" % (o.Name, o.TypeId, "/".join(st)))
    return out


def followers(sk):
    """Indices of constraints driven by an expression."""
    out = set()
    for path, _ in sk.ExpressionEngine:
        if path.startswith("Constraints["):
            out.add(int(path[len("Constraints["):path.index("]")]))
    return out


def pick_dimension(doc):
    """(sketch, constraint name, value) of the dimension to edit, or None."""
    anyone = None
    for sk in sketches(doc):
        driven = followers(sk)
        for i, c in enumerate(sk.Constraints):
            if not c.Name or c.Type not in LENGTHS or i in driven or not c.Driving:
                continue
            if c.Name.endswith("anchor_x") or c.Name.endswith("anchor_y"):
                continue
            if anyone is None:
                anyone = (sk, c.Name, c.Value)
            base = c.Name.split("_", 1)[1] if c.Name.startswith("s") and "_" in c.Name and c.Name[1:2].isdigit() else c.Name
            if not base.startswith("hole"):
                return (sk, c.Name, c.Value)
    return anyone


def volume(shape):
    return shape.Volume if shape is not None and not shape.isNull() else 0.0


def check(name, script, step):
    """None when the part passes, else why it fails; `info` collects what was measured."""
    info = {}
    t0 = time.time()
    ns = {"__name__": "__main__", "__file__": script}
    before = set(App.listDocuments().keys())
    saved = os.environ.pop("PRISMCAD_FCSTD", None)
    try:
        with open(script) as f:
            code = compile(f.read(), script, "exec")
        exec(code, ns)
    finally:
        if saved is not None:
            os.environ["PRISMCAD_FCSTD"] = saved
    doc = ns.get("doc")
    result = ns.get("result")
    try:
        if doc is None or result is None:
            return "the script defines no 'doc' or 'result'", info
        doc.recompute()
        # (a) sketches and features
        bad = problems(doc)
        if bad:
            return "; ".join(bad), info
        rebuilt = result.Shape
        if rebuilt.isNull() or not rebuilt.isValid():
            return "the rebuilt shape is null or invalid", info
        info["sketches"] = len(sketches(doc))
        # (b) the rebuilt solid against the STEP solid
        ref = Part.read(step)
        if ref.isNull() or not ref.isValid():
            return "the STEP solid %s does not read as a valid shape" % step, info
        inter = volume(rebuilt.common(ref))
        union = volume(rebuilt.fuse(ref))
        iou = inter / union if union > 0 else 0.0
        info["iou"] = iou
        info["volume"] = rebuilt.Volume
        if not iou >= MIN_IOU:
            return "IoU %.6f < %.3f (rebuilt volume %.6g, STEP volume %.6g)" % (iou, MIN_IOU, rebuilt.Volume, ref.Volume), info
        if len(rebuilt.Solids) != len(ref.Solids):
            return "%d solids rebuilt, %d in the STEP file" % (len(rebuilt.Solids), len(ref.Solids)), info
        # (c) one named dimension edited by +10%
        pick = pick_dimension(doc)
        if pick is None:
            return "no named length dimension to edit", info
        sk, dim, value = pick
        new = value * 1.1
        sk.setDatum(dim, App.Units.Quantity("%.17g mm" % new))
        doc.recompute()
        info["edit"] = "%s.%s %.4g -> %.4g" % (sk.Name, dim, value, new)
        got = sk.getDatum(dim).Value
        if abs(got - new) > 1e-9 * max(1.0, abs(new)):
            return "edit %s: the datum reads %.9g after setDatum" % (info["edit"], got), info
        bad = problems(doc)
        if bad:
            return "edit %s: %s" % (info["edit"], "; ".join(bad)), info
        edited = result.Shape
        if edited.isNull() or not edited.isValid() or not edited.Volume > 0:
            return "edit %s: the result is null, invalid or empty" % info["edit"], info
        info["edited_volume"] = edited.Volume
        return None, info
    finally:
        info["seconds"] = time.time() - t0
        for d in list(App.listDocuments().keys()):
            if d not in before:
                App.closeDocument(d)


def main():
    path = os.environ.get("PRISMCAD_ROUNDTRIP_LIST", "")
    if not path or not os.path.isfile(path):
        print("prismcad roundtrip: set PRISMCAD_ROUNDTRIP_LIST to a list of parts (name, script, STEP)")
        return 2
    parts = []
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if line.strip():
                parts.append(line.split("\t"))
    if not parts:
        print("prismcad roundtrip: %s lists no part" % path)
        return 2
    failed = []
    worst = 1.0
    t0 = time.time()
    for p in parts:
        if len(p) != 3:
            failed.append(p[0])
            print("FAIL %s: the list line has %d fields, not 3" % (p[0], len(p)))
            continue
        name, script, step = p
        try:
            why, info = check(name, script, step)
        except Exception:
            why, info = "exception: " + traceback.format_exc().strip().replace("\n", " | "), {}
        if "iou" in info:
            worst = min(worst, info["iou"])
        detail = "sketches %s, IoU %s, edit %s, %.1f s" % (
            info.get("sketches", "?"), "%.7f" % info["iou"] if "iou" in info else "?", info.get("edit", "-"),
            info.get("seconds", 0.0))
        if why is None:
            print("PASS %s: %s" % (name, detail))
        else:
            failed.append(name)
            print("FAIL %s: %s (%s)" % (name, why, detail))
        sys.stdout.flush()
    print("prismcad roundtrip: %d parts, %d passed, %d failed, lowest IoU %.7f, %.1f s"
          % (len(parts), len(parts) - len(failed), len(failed), worst, time.time() - t0))
    if failed:
        print("prismcad roundtrip: failed: " + " ".join(failed))
    return 1 if failed else 0


sys.exit(main())
