// OpenCASCADE solids from a ParametricModel. See cad_solid.h.

#include "core/cad/cad_solid.h"

#include <BRepAlgoAPI_BooleanOperation.hxx>
#include <BRepAlgoAPI_Common.hxx>
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepCheck.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepCheck_ListOfStatus.hxx>
#include <BRepCheck_Result.hxx>
#include <BRepGProp.hxx>
#include <BRep_Tool.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <Bnd_Box.hxx>
#include <GC_MakeArcOfCircle.hxx>
#include <GProp_GProps.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <Message_Report.hxx>
#include <ShapeFix_Shape.hxx>
#include <ShapeUpgrade_UnifySameDomain.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopExp.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <TopoDS_Wire.hxx>
#include <gp_Ax2.hxx>
#include <gp_Circ.hxx>
#include <gp_Pln.hxx>
#include <gp_Trsf.hxx>

#include <chrono>
#include <cmath>
#include <sstream>

#include "core/cad/occt_ops.h"
#include "core/cad/occt_shape.h"
#include "core/model/model_repair.h"

namespace prismcad {

struct CadSolid::Impl {
  TopoDS_Shape shape;
  double volume = 0, area = 0;
  Box3d bounds;
  CadValidity validity;
  CadTimings timings;
};

CadSolid::CadSolid(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
double CadSolid::volume() const { return impl_ ? impl_->volume : 0.0; }
double CadSolid::area() const { return impl_ ? impl_->area : 0.0; }
const Box3d& CadSolid::bounds() const {
  static const Box3d kEmpty;
  return impl_ ? impl_->bounds : kEmpty;
}
const CadValidity& CadSolid::validity() const {
  static const CadValidity kNone;
  return impl_ ? impl_->validity : kNone;
}
const CadTimings& CadSolid::timings() const {
  static const CadTimings kNone;
  return impl_ ? impl_->timings : kNone;
}
const TopoDS_Shape& cad_shape(const CadSolid& solid) { return solid.impl()->shape; }

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string occt_message(const Standard_Failure& e) { return "OpenCASCADE " + occt_failure_text(e); }

Error geom(const std::string& msg) { return Error(ErrorKind::Geometry, msg); }

gp_Pnt to_pnt(const Vec3d& p) { return gp_Pnt(p.x, p.y, p.z); }

gp_Dir axis_dir(Axis a) {
  return a == Axis::X ? gp_Dir(1, 0, 0) : a == Axis::Y ? gp_Dir(0, 1, 0) : gp_Dir(0, 0, 1);
}

const char* make_edge_error(BRepBuilderAPI_EdgeError e) {
  switch (e) {
    case BRepBuilderAPI_EdgeDone: return "done";
    case BRepBuilderAPI_PointProjectionFailed: return "point projection failed";
    case BRepBuilderAPI_ParameterOutOfRange: return "parameter out of range";
    case BRepBuilderAPI_DifferentPointsOnClosedCurve: return "different points on a closed curve";
    case BRepBuilderAPI_PointWithInfiniteParameter: return "point with infinite parameter";
    case BRepBuilderAPI_DifferentsPointAndParameter: return "point and parameter differ";
    case BRepBuilderAPI_LineThroughIdenticPoints: return "line through identical points (zero length)";
  }
  return "unknown";
}

const char* make_wire_error(BRepBuilderAPI_WireError e) {
  switch (e) {
    case BRepBuilderAPI_WireDone: return "done";
    case BRepBuilderAPI_EmptyWire: return "empty wire";
    case BRepBuilderAPI_DisconnectedWire: return "disconnected wire (the loop does not close)";
    case BRepBuilderAPI_NonManifoldWire: return "non-manifold wire";
  }
  return "unknown";
}

const char* make_face_error(BRepBuilderAPI_FaceError e) {
  switch (e) {
    case BRepBuilderAPI_FaceDone: return "done";
    case BRepBuilderAPI_NoFace: return "no face";
    case BRepBuilderAPI_NotPlanar: return "wire not planar";
    case BRepBuilderAPI_CurveProjectionFailed: return "curve projection failed";
    case BRepBuilderAPI_ParametersOutOfRange: return "parameters out of range";
  }
  return "unknown";
}

// One loop (voxel units, profile plane at height w) -> a wire in the recipe frame.
Expected<TopoDS_Wire> loop_wire(const Loop2& loop, Axis axis, double w, const std::string& where) {
  BRepBuilderAPI_MakeWire mw;
  const gp_Dir n = axis_dir(axis);
  const auto [au, av] = profile_axes(axis);
  const gp_Dir xdir = axis_dir(au);
  for (size_t i = 0; i < loop.size(); ++i) {
    const Curve2& c = loop[i];
    const std::string at = where + " curve " + std::to_string(i);
    TopoDS_Edge edge;
    if (c.kind == CurveKind::Line) {
      const gp_Pnt a = to_pnt(profile_point(axis, c.a, w)), b = to_pnt(profile_point(axis, c.b, w));
      if (a.Distance(b) <= 1e-9) return geom(at + ": zero-length line");
      BRepBuilderAPI_MakeEdge me(a, b);
      if (!me.IsDone()) return geom(at + ": line edge: " + make_edge_error(me.Error()));
      edge = me.Edge();
    } else if (c.kind == CurveKind::Circle) {
      if (!(c.radius > 1e-9)) return geom(at + ": circle of zero radius");
      gp_Circ circ(gp_Ax2(to_pnt(profile_point(axis, c.center, w)), n, xdir), c.radius);
      BRepBuilderAPI_MakeEdge me(circ);
      if (!me.IsDone()) return geom(at + ": circle edge: " + make_edge_error(me.Error()));
      edge = me.Edge();
      if (c.sweep < 0) edge.Reverse();  // clockwise hole: traverse the circle backwards
    } else {
      if (!(c.radius > 1e-9) || std::fabs(c.sweep) < 1e-12) return geom(at + ": degenerate arc");
      GC_MakeArcOfCircle ma(to_pnt(profile_point(axis, c.at(0.0), w)), to_pnt(profile_point(axis, c.at(0.5), w)),
                            to_pnt(profile_point(axis, c.at(1.0), w)));
      if (!ma.IsDone()) return geom(at + ": arc through three points failed");
      BRepBuilderAPI_MakeEdge me(ma.Value());
      if (!me.IsDone()) return geom(at + ": arc edge: " + make_edge_error(me.Error()));
      edge = me.Edge();
    }
    mw.Add(edge);
    if (!mw.IsDone()) return geom(at + ": adding the edge to the wire: " + make_wire_error(mw.Error()));
  }
  if (!mw.IsDone()) return geom(where + ": wire: " + make_wire_error(mw.Error()));
  TopoDS_Wire wire = mw.Wire();
  if (!wire.Closed() && !BRep_Tool::IsClosed(wire)) return geom(where + ": the wire is not closed");
  return wire;
}

double shape_area(const TopoDS_Shape& s) {
  GProp_GProps p;
  BRepGProp::SurfaceProperties(s, p);
  return p.Mass();
}

// One sketch -> a planar face with holes at height `w`.
Expected<TopoDS_Face> sketch_face(const ModelSketch& s, Axis axis, double w, const std::string& where,
                                  const CadBuildOptions& opt) {
  const Profile placed = s.placed_profile();
  if (placed.loops.empty()) return geom(where + ": no loop");
  if (opt.loop_contact_tolerance > 0) {
    const std::string contact = profile_contact(placed, opt.loop_contact_tolerance);
    if (!contact.empty()) return geom(where + ": " + contact);
  }
  gp_Pln plane(to_pnt(profile_point(axis, {0, 0}, w)), axis_dir(axis));
  Expected<TopoDS_Wire> outer = loop_wire(placed.loops[0], axis, w, where + " loop 0");
  if (!outer) return outer.error();
  BRepBuilderAPI_MakeFace mf(plane, *outer, /*Inside=*/true);
  if (!mf.IsDone()) return geom(where + " loop 0: face: " + make_face_error(mf.Error()));
  for (size_t l = 1; l < placed.loops.size(); ++l) {
    Expected<TopoDS_Wire> hole = loop_wire(placed.loops[l], axis, w, where + " loop " + std::to_string(l));
    if (!hole) return hole.error();
    mf.Add(*hole);
    if (!mf.IsDone()) return geom(where + " loop " + std::to_string(l) + ": adding the hole: " + make_face_error(mf.Error()));
  }
  TopoDS_Face face = mf.Face();
  const double want = profile_area(placed);
  const double got = shape_area(face);
  if (!(want > 0) || !(std::fabs(got - want) <= opt.face_area_tolerance * std::max(1.0, want)))
    return geom(where + ": face area " + std::to_string(got) + " differs from the profile's " + std::to_string(want) +
                " (a loop is mis-oriented or self-intersecting)");
  return face;
}

template <typename Op>
Expected<TopoDS_Shape> run_boolean(const TopoDS_Shape& a, const TopoDS_Shape& b, const char* name,
                                   const std::string& where, const CadBuildOptions& opt) {
  auto r = occt_boolean<Op>(a, b, name, where + ": ", opt.parallel, opt.fuzzy_value);
  if (!r) return r.error();
  if (r->IsNull()) return geom(where + ": " + name + " gave an empty shape");
  return r;
}

// Orientation (recipe -> input canonical) then transform (canonical -> world), as one gp_Trsf.
gp_Trsf recipe_to_world(const ParametricModel& m) {
  double R[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  double t[3] = {0, 0, 0};
  for (int r = 0; r < 3; ++r) {
    const int s = m.orientation.src[size_t(r)];
    const bool f = m.orientation.flip[size_t(r)];
    R[s][r] = f ? -1.0 : 1.0;
    t[s] = f ? m.grid_size : 0.0;
  }
  gp_Trsf orient;
  orient.SetValues(R[0][0], R[0][1], R[0][2], t[0], R[1][0], R[1][1], R[1][2], t[1], R[2][0], R[2][1], R[2][2], t[2]);
  gp_Trsf scale;
  scale.SetScale(gp_Pnt(0, 0, 0), m.transform.scale);
  gp_Trsf move;
  move.SetTranslation(gp_Vec(m.transform.offset.x, m.transform.offset.y, m.transform.offset.z));
  if (m.transform.axis_aligned()) return move * scale * orient;  // applied right to left
  // An aligned input: the canonical frame is turned back into the input's pose (about the origin,
  // after the scale, before the move), so the solid comes out where the input lay.
  const Mat3d& q = m.transform.rotation;
  gp_Trsf rot;
  rot.SetValues(q(0, 0), q(0, 1), q(0, 2), 0, q(1, 0), q(1, 1), q(1, 2), 0, q(2, 0), q(2, 1), q(2, 2), 0);
  return move * rot * scale * orient;
}

int count(const TopoDS_Shape& s, TopAbs_ShapeEnum what) {
  TopTools_IndexedMapOfShape map;
  TopExp::MapShapes(s, what, map);
  return map.Extent();
}

// First failing check of an invalid shape: "face 3: BRepCheck_NotClosed".
std::string first_failure(const BRepCheck_Analyzer& ana, const TopoDS_Shape& shape) {
  const std::pair<TopAbs_ShapeEnum, const char*> kinds[] = {{TopAbs_SOLID, "solid"}, {TopAbs_SHELL, "shell"},
                                                            {TopAbs_FACE, "face"},   {TopAbs_WIRE, "wire"},
                                                            {TopAbs_EDGE, "edge"},   {TopAbs_VERTEX, "vertex"}};
  for (const auto& [kind, name] : kinds) {
    TopTools_IndexedMapOfShape map;
    TopExp::MapShapes(shape, kind, map);
    for (int i = 1; i <= map.Extent(); ++i) {
      const Handle(BRepCheck_Result) res = ana.Result(map(i));
      if (res.IsNull()) continue;
      for (BRepCheck_ListIteratorOfListOfStatus it(res->Status()); it.More(); it.Next()) {
        if (it.Value() == BRepCheck_NoError) continue;
        std::ostringstream os;
        BRepCheck::Print(it.Value(), os);
        std::string st = os.str();
        while (!st.empty() && (st.back() == '\n' || st.back() == ' ')) st.pop_back();
        return std::string(name) + " " + std::to_string(i) + ": " + st;
      }
    }
  }
  return "BRepCheck_Analyzer reports the shape invalid";
}

void check(CadSolid::Impl& out, const CadBuildOptions& opt) {
  CadValidity& v = out.validity;
  auto analyse = [&]() {
    v.solids = count(out.shape, TopAbs_SOLID);
    v.shells = count(out.shape, TopAbs_SHELL);
    v.faces = count(out.shape, TopAbs_FACE);
    v.edges = count(out.shape, TopAbs_EDGE);
    if (v.solids == 0) {
      v.valid = false;
      v.failed_check = "empty result: no solid";
      return;
    }
    BRepCheck_Analyzer ana(out.shape);
    v.valid = ana.IsValid();
    v.failed_check = v.valid ? std::string() : first_failure(ana, out.shape);
  };
  analyse();
  auto volume_of = [](const TopoDS_Shape& s) {
    GProp_GProps vp;
    BRepGProp::VolumeProperties(s, vp);
    return vp.Mass();
  };
  if (!v.valid && opt.shape_fix_invalid && v.solids > 0) {
    const std::string before = v.failed_check;
    const double vol_before = volume_of(out.shape);
    ShapeFix_Shape fix(out.shape);
    fix.Perform();
    const TopoDS_Shape original = out.shape;
    out.shape = fix.Shape();
    v.shape_fixed = true;
    analyse();
    const double vol_after = volume_of(out.shape);
    if (!v.valid) {
      v.failed_check = before + " (still invalid after ShapeFix: " + v.failed_check + ")";
    } else if (!(std::fabs(vol_after - vol_before) <= opt.fix_volume_tolerance * std::fabs(vol_before))) {
      // ShapeFix made it valid by changing what it is: keep the original and report it invalid.
      out.shape = original;
      v.valid = false;
      v.shape_fixed = false;
      v.failed_check = before + " (ShapeFix changed the volume from " + std::to_string(vol_before) + " to " +
                       std::to_string(vol_after) + "; not accepted)";
    }
  }
  out.volume = volume_of(out.shape);
  out.area = shape_area(out.shape);
  if (v.valid && !(out.volume > 0)) {
    v.valid = false;
    v.failed_check = "solid has no positive volume (" + std::to_string(out.volume) + ")";
  }
  Bnd_Box box;
  BRepBndLib::AddOptimal(out.shape, box, /*useTriangulation=*/false, /*useShapeTolerance=*/false);
  if (!box.IsVoid()) {
    double x0, y0, z0, x1, y1, z1;
    box.Get(x0, y0, z0, x1, y1, z1);
    out.bounds.add({x0, y0, z0});
    out.bounds.add({x1, y1, z1});
  }
}

Expected<CadSolid> build_impl(const ParametricModel& m, const CadBuildOptions& opt, std::string& stage) {
  auto impl = std::make_shared<CadSolid::Impl>();
  CadTimings& tm = impl->timings;
  TopoDS_Shape body;
  for (size_t i = 0; i < m.extrusions.size(); ++i) {
    const ModelExtrusion& e = m.extrusions[i];
    const std::string ex = "extrusion " + std::to_string(i) + " (" + op_name(e.op) + ")";
    // Faces and prisms of every sketch; the sketches of one extrusion are united.
    TopoDS_Shape tool;
    for (size_t k = 0; k < e.sketches.size(); ++k) {
      const std::string where = ex + " sketch " + std::to_string(k) + " '" + e.sketches[k].template_name + "'";
      stage = "faces";
      auto t0 = Clock::now();
      Expected<TopoDS_Face> face = sketch_face(e.sketches[k], e.axis, e.start, where, opt);
      tm.faces_ms += ms_since(t0);
      if (!face) return face.error().context("faces");
      stage = "prisms";
      t0 = Clock::now();
      const gp_Dir d = axis_dir(e.axis);
      const double len = e.end - e.start;
      BRepPrimAPI_MakePrism mp(*face, gp_Vec(d.X() * len, d.Y() * len, d.Z() * len), /*Copy=*/false, /*Canonize=*/true);
      if (!mp.IsDone()) return geom("prisms: " + where + ": BRepPrimAPI_MakePrism failed");
      TopoDS_Shape prism = mp.Shape();
      tm.prisms_ms += ms_since(t0);
      if (tool.IsNull()) {
        tool = prism;
      } else {
        stage = "booleans";
        t0 = Clock::now();
        Expected<TopoDS_Shape> u = run_boolean<BRepAlgoAPI_Fuse>(tool, prism, "BRepAlgoAPI_Fuse", "booleans: " + where + " (union with the extrusion's other sketches)", opt);
        tm.booleans_ms += ms_since(t0);
        if (!u) return u.error();
        tool = *u;
      }
    }
    stage = "booleans";
    const auto t0 = Clock::now();
    if (i == 0 || e.op == BoolOp::New) {
      if (!body.IsNull()) return geom("booleans: " + ex + ": a second new body (the recipe allows one)");
      body = tool;
    } else {
      Expected<TopoDS_Shape> r = Error();
      const std::string where = "booleans: " + ex;
      switch (e.op) {
        case BoolOp::Join: r = run_boolean<BRepAlgoAPI_Fuse>(body, tool, "BRepAlgoAPI_Fuse", where, opt); break;
        case BoolOp::Cut: r = run_boolean<BRepAlgoAPI_Cut>(body, tool, "BRepAlgoAPI_Cut", where, opt); break;
        case BoolOp::Intersect: r = run_boolean<BRepAlgoAPI_Common>(body, tool, "BRepAlgoAPI_Common", where, opt); break;
        case BoolOp::New: break;
      }
      if (!r) return r.error();
      body = *r;
    }
    tm.booleans_ms += ms_since(t0);
  }
  if (opt.unify_same_domain) {
    stage = "unify";
    const auto t0 = Clock::now();
    ShapeUpgrade_UnifySameDomain unify(body, /*UnifyEdges=*/true, /*UnifyFaces=*/true, /*ConcatBSplines=*/false);
    unify.Build();
    const TopoDS_Shape u = unify.Shape();
    if (u.IsNull()) return geom("unify: ShapeUpgrade_UnifySameDomain gave an empty shape");
    body = u;
    tm.unify_ms = ms_since(t0);
  }
  {
    stage = "transform";
    const auto t0 = Clock::now();
    BRepBuilderAPI_Transform tr(body, recipe_to_world(m), /*Copy=*/true);
    if (!tr.IsDone()) return geom("transform: BRepBuilderAPI_Transform failed");
    impl->shape = tr.Shape();
    tm.transform_ms = ms_since(t0);
  }
  stage = "check";
  const auto t0 = Clock::now();
  check(*impl, opt);
  tm.check_ms = ms_since(t0);
  return CadSolid(std::move(impl));
}

}  // namespace

CadSolid make_cad_solid(const TopoDS_Shape& shape) {
  auto impl = std::make_shared<CadSolid::Impl>();
  impl->shape = shape;
  CadBuildOptions opt;
  opt.shape_fix_invalid = false;
  const auto t0 = Clock::now();
  check(*impl, opt);
  impl->timings.check_ms = ms_since(t0);
  return CadSolid(std::move(impl));
}

Expected<CadSolid> build_solid(const ParametricModel& m, const CadBuildOptions& opt) {
  Status ok = validate_model(m);
  if (!ok) return ok.error();
  std::string stage = "faces";
  try {
    return build_impl(m, opt, stage);
  } catch (const Standard_Failure& e) {
    return geom(stage + ": " + occt_message(e));
  } catch (const std::exception& e) {
    return geom(stage + ": " + e.what());
  } catch (...) {
    return geom(stage + ": unknown exception");
  }
}

}  // namespace prismcad
