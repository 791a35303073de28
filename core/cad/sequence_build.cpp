// Imported sketch-and-extrude sequences -> OpenCASCADE solids, STEP, canonical grids. See sequence_build.h.

#include "core/cad/sequence_build.h"

#include "core/cad/occt_ops.h"
#include "core/cad/occt_mesh.h"
#include "core/cad/occt_shape.h"

#include <BRepAlgoAPI_Common.hxx>
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GC_MakeArcOfCircle.hxx>
#include <GProp_GProps.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <Poly_Triangulation.hxx>
#include <STEPControl_Writer.hxx>
#include <StepData_Protocol.hxx>
#include <StepData_StepModel.hxx>
#include <StepData_StepWriter.hxx>
#include <ShapeUpgrade_UnifySameDomain.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <TopoDS_Wire.hxx>
#include <Transfer_FinderProcess.hxx>
#include <XSControl_TransferWriter.hxx>
#include <XSControl_WorkSession.hxx>
#include <gp_Ax2.hxx>
#include <gp_Ax3.hxx>
#include <gp_Circ.hxx>
#include <gp_Pln.hxx>
#include <gp_Trsf.hxx>
#include <gp_Vec.hxx>

#include <cmath>
#include <exception>
#include <stdexcept>

#include "core/common/atomic_file.h"
#include "core/voxel/occupancy.h"
#include "core/voxel/rounding.h"

namespace prismcad {

struct SequenceSolid::Shape {
  TopoDS_Shape shape;
};

const TopoDS_Shape& sequence_shape(const SequenceSolid& solid) { return solid.shape->shape; }

namespace {

struct BuildFailure : std::runtime_error {
  ErrorKind kind;
  BuildFailure(ErrorKind k, const std::string& m) : std::runtime_error(m), kind(k) {}
};
[[noreturn]] void fail(const std::string& m, ErrorKind k = ErrorKind::Geometry) { throw BuildFailure(k, m); }

gp_Pnt pnt(const Vec3d& v) { return gp_Pnt(v.x, v.y, v.z); }
gp_Dir dir(const Vec3d& v) { return gp_Dir(v.x, v.y, v.z); }

int count(const TopoDS_Shape& s, TopAbs_ShapeEnum what) {
  int n = 0;
  for (TopExp_Explorer e(s, what); e.More(); e.Next()) ++n;
  return n;
}

double face_area(const TopoDS_Shape& s) {
  GProp_GProps g;
  BRepGProp::SurfaceProperties(s, g);
  return g.Mass();
}

// One loop as a closed wire in world coordinates scaled by `scale`.
TopoDS_Wire make_wire(const SequenceLoop& loop, const SketchFrame& f, const Vec3d& normal, double scale, const std::string& what) {
  auto world = [&](const Vec2d& p) { return pnt(f.to_world(p) * scale); };
  BRepBuilderAPI_MakeWire mw;
  for (const ProfileCurve& c : loop.curves) {
    TopoDS_Edge edge;
    if (c.kind == SequenceCurveKind::Line) {
      BRepBuilderAPI_MakeEdge me(world(c.start), world(c.end));
      if (!me.IsDone()) fail(what + ": line '" + c.curve_id + "': BRepBuilderAPI_MakeEdge failed");
      edge = me.Edge();
    } else if (c.kind == SequenceCurveKind::Arc) {
      GC_MakeArcOfCircle arc(world(c.start), world(c.mid), world(c.end));
      if (!arc.IsDone()) fail(what + ": arc '" + c.curve_id + "': GC_MakeArcOfCircle failed (collinear points?)");
      BRepBuilderAPI_MakeEdge me(arc.Value());
      if (!me.IsDone()) fail(what + ": arc '" + c.curve_id + "': BRepBuilderAPI_MakeEdge failed");
      edge = me.Edge();
    } else {
      gp_Circ circ(gp_Ax2(world(c.center), dir(normal), dir(f.x_axis)), c.radius * scale);
      BRepBuilderAPI_MakeEdge me(circ);
      if (!me.IsDone()) fail(what + ": circle '" + c.curve_id + "': BRepBuilderAPI_MakeEdge failed");
      edge = me.Edge();
      if (c.clockwise) edge.Reverse();
    }
    mw.Add(edge);
    if (!mw.IsDone()) fail(what + ": the wire breaks at curve '" + c.curve_id + "' (BRepBuilderAPI_MakeWire error " + std::to_string(int(mw.Error())) + ")");
  }
  TopoDS_Wire w = mw.Wire();
  if (!w.Closed() && !BRep_Tool::IsClosed(w)) fail(what + ": the wire is not closed");
  return w;
}

// The face of a profile in its sketch plane (scaled), holes included; its area is checked against the
// loops' so a hole that OCCT silently filled is caught.
TopoDS_Face make_face(const SequenceProfile& p, double scale, const std::string& what) {
  const SketchFrame& f = p.frame;
  const Vec3d normal = normalized(cross(f.x_axis, f.y_axis));  // counter-clockwise loops in (x, y) face this way
  const gp_Pln plane(gp_Ax3(pnt(f.origin * scale), dir(normal), dir(f.x_axis)));
  BRepBuilderAPI_MakeFace mf(plane, make_wire(p.loops[0], f, normal, scale, what + " outer loop"), true);
  if (!mf.IsDone()) fail(what + ": BRepBuilderAPI_MakeFace failed (error " + std::to_string(int(mf.Error())) + ")");
  double expected = std::abs(p.loops[0].signed_area);
  for (size_t i = 1; i < p.loops.size(); ++i) {
    mf.Add(make_wire(p.loops[i], f, normal, scale, what + " hole " + std::to_string(i)));
    if (!mf.IsDone()) fail(what + ": adding hole " + std::to_string(i) + " to the face failed");
    expected -= std::abs(p.loops[i].signed_area);
  }
  TopoDS_Face face = mf.Face();
  expected *= scale * scale;
  const double got = face_area(face);
  if (!(expected > 0) || std::abs(got - expected) > 1e-5 * expected)
    fail(what + ": the face's area " + std::to_string(got) + " differs from the loops' " + std::to_string(expected) +
         " (overlapping holes or a mis-oriented loop)");
  return face;
}

TopoDS_Shape boolean(const char* op, const TopoDS_Shape& a, const TopoDS_Shape& b, const std::string& what) {
  TopoDS_Shape out;
  bool ok = false;
  std::string name = op;
  if (name == "fuse") {
    BRepAlgoAPI_Fuse f(a, b);
    ok = f.IsDone() && !f.HasErrors();
    if (ok) out = f.Shape();
    name = "BRepAlgoAPI_Fuse";
  } else if (name == "cut") {
    BRepAlgoAPI_Cut f(a, b);
    ok = f.IsDone() && !f.HasErrors();
    if (ok) out = f.Shape();
    name = "BRepAlgoAPI_Cut";
  } else {
    BRepAlgoAPI_Common f(a, b);
    ok = f.IsDone() && !f.HasErrors();
    if (ok) out = f.Shape();
    name = "BRepAlgoAPI_Common";
  }
  if (!ok || out.IsNull()) fail(what + ": " + name + " failed");
  return out;
}

TopoDS_Shape build_feature_tool(const ExtrudeFeature& feat, double scale, const std::string& label) {
  const auto span = extrude_span(feat);
  TopoDS_Shape tool;
  for (const SequenceProfile& p : feat.profiles) {
    const std::string what = label + ": profile '" + p.profile_id + "'";
    TopoDS_Face face = make_face(p, scale, what);
    const Vec3d pn = p.frame.z_axis;
    gp_Trsf move;
    move.SetTranslation(gp_Vec(pn.x, pn.y, pn.z) * (span.first * scale));
    BRepBuilderAPI_Transform tr(face, move, true);
    if (!tr.IsDone()) fail(what + ": moving the face to the start plane failed");
    BRepPrimAPI_MakePrism prism(tr.Shape(), gp_Vec(pn.x, pn.y, pn.z) * ((span.second - span.first) * scale), true);
    if (!prism.IsDone()) fail(what + ": BRepPrimAPI_MakePrism failed");
    tool = tool.IsNull() ? prism.Shape() : boolean("fuse", tool, prism.Shape(), what + ": fusing the feature's profiles");
  }
  return tool;
}

void tessellate(const TopoDS_Shape& shape, const SequenceBuildOptions& o, double diag, SequenceSolid& out) {
  auto meshed = mesh_shape(shape, std::max(1e-9, o.relative_deflection) * diag, o.angular_deflection,
                           /*parallel=*/false, o.relative_weld_tolerance * diag);
  if (!meshed) fail(meshed.error().message);
  out.mesh = std::move(meshed->mesh);
  if (meshed->untriangulated > 0)
    out.warnings.push_back(std::to_string(meshed->untriangulated) + " faces have no triangulation");
  out.edges = edge_report(out.mesh);
  if (!out.edges.closed()) out.warnings.push_back("triangulated mesh is not closed: " + out.edges.summary());
}

SequenceSolid build_impl(const CadSequence& seq, const SequenceBuildOptions& o) {
  SequenceSolid out;
  out.warnings = seq.warnings;
  out.scale = o.scale_to_mm ? seq.mm_per_unit : 1.0;
  out.unit = o.scale_to_mm ? "mm" : seq.length_unit;
  if (seq.extrudes.empty()) fail("no extrude feature to build", ErrorKind::InvalidValue);
  TopoDS_Shape body;
  for (const ExtrudeFeature& feat : seq.extrudes) {
    const std::string label = "extrude '" + feat.name + "' (" + feat.id + ")";
    if (feat.profiles.empty()) fail(label + ": no profiles", ErrorKind::InvalidValue);
    const TopoDS_Shape tool = build_feature_tool(feat, out.scale, label);
    switch (feat.operation) {
      case ExtrudeOperation::NewBody:
      case ExtrudeOperation::Join:
        body = body.IsNull() ? tool : boolean("fuse", body, tool, label + ": " + operation_name(feat.operation));
        break;
      case ExtrudeOperation::Cut:
        if (body.IsNull()) fail(label + ": cut with no body before it");
        body = boolean("cut", body, tool, label + ": cut");
        break;
      case ExtrudeOperation::Intersect:
        if (body.IsNull()) fail(label + ": intersect with no body before it");
        body = boolean("common", body, tool, label + ": intersect");
        break;
    }
    ++out.features_built;
  }
  if (o.unify_same_domain) {
    ShapeUpgrade_UnifySameDomain unify(body, true, true, false);
    unify.Build();
    if (!unify.Shape().IsNull()) body = unify.Shape();
  }
  out.solid_count = count(body, TopAbs_SOLID);
  out.face_count = count(body, TopAbs_FACE);
  if (out.solid_count == 0) fail("the result has no solid (the Booleans removed everything)");
  BRepCheck_Analyzer check(body);
  out.valid = check.IsValid();
  if (!out.valid) out.failed_check = "BRepCheck_Analyzer: the shape is not valid";
  GProp_GProps vp;
  BRepGProp::VolumeProperties(body, vp);
  out.volume = vp.Mass();
  out.area = face_area(body);
  if (!(out.volume > 0)) {
    out.valid = false;
    out.failed_check = "the solid's volume " + std::to_string(out.volume) + " is not positive";
  }
  Bnd_Box box;
  BRepBndLib::AddOptimal(body, box, false, false);
  if (box.IsVoid()) fail("the solid has an empty bounding box");
  double x0, y0, z0, x1, y1, z1;
  box.Get(x0, y0, z0, x1, y1, z1);
  out.bounds.add({x0, y0, z0});
  out.bounds.add({x1, y1, z1});
  if (o.tessellate) tessellate(body, o, norm(out.bounds.size()), out);
  auto shape = std::make_shared<SequenceSolid::Shape>();
  shape->shape = body;
  out.shape = shape;
  return out;
}

std::string occt_message(const Standard_Failure& e) { return "OpenCASCADE error: " + occt_failure_text(e); }

}  // namespace

Expected<SequenceSolid> build_sequence(const CadSequence& seq, const SequenceBuildOptions& options) {
  try {
    return build_impl(seq, options);
  } catch (const BuildFailure& f) {
    return Error(f.kind, seq.source + ": " + f.what());
  } catch (const Standard_Failure& e) {
    return Error(ErrorKind::Geometry, seq.source + ": " + occt_message(e));
  } catch (const std::exception& e) {
    return Error(ErrorKind::Generic, seq.source + ": error while building the solid: " + e.what());
  } catch (...) {
    return Error(ErrorKind::Generic, seq.source + ": unknown error while building the solid");
  }
}

Status write_sequence_step(const SequenceSolid& solid, const std::string& path) {
  if (!solid.shape || solid.shape->shape.IsNull()) return Error(ErrorKind::InvalidValue, path + ": no solid to write");
  try {
    TopoDS_Shape shape = solid.shape->shape;
    if (solid.unit != "mm") {  // STEP is written in mm (OCCT's default unit): scale to mm first
      const double to_mm = solid.unit == "m" ? 1000.0 : solid.unit == "cm" ? 10.0 : 1.0;
      gp_Trsf s;
      s.SetScale(gp_Pnt(0, 0, 0), to_mm);
      shape = BRepBuilderAPI_Transform(shape, s, true).Shape();
    }
    STEPControl_Writer writer;
    // The transfer statistics go to this writer's own silent messenger, not to stdout.
    Handle(Message_Messenger) quiet = new Message_Messenger();
    quiet->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
    writer.WS()->TransferWriter()->FinderProcess()->SetMessenger(quiet);
    writer.WS()->TransferWriter()->FinderProcess()->SetTraceLevel(0);
    if (writer.Transfer(shape, STEPControl_AsIs) != IFSelect_RetDone)
      return Error(ErrorKind::Geometry, path + ": STEP transfer of the solid failed");
    // Serialise the model ourselves (what STEPControl_Writer::Write does, without its console
    // messages) into write_file_atomic's stream.
    Handle(StepData_StepModel) model = writer.Model();
    Handle(StepData_Protocol) protocol = Handle(StepData_Protocol)::DownCast(writer.WS()->Protocol());
    if (model.IsNull() || protocol.IsNull()) return Error(ErrorKind::Geometry, path + ": no STEP model after the transfer");
    StepData_StepWriter sw(model);
    sw.SendModel(protocol);
    return write_file_atomic(path, [&](std::ostream& out) -> Status {
      if (!sw.Print(out) || !out) return Error(ErrorKind::Io, path + ": writing STEP failed");
      return {};
    });
  } catch (const Standard_Failure& e) {
    return Error(ErrorKind::Geometry, path + ": " + occt_message(e));
  } catch (const std::exception& e) {
    return Error(ErrorKind::Generic, path + ": error while writing STEP: " + e.what());
  }
}

Expected<ImportGrids> voxelize_sequence_solid(const SequenceSolid& solid, const ImportGridOptions& o) {
  if (solid.mesh.empty()) return Error(ErrorKind::InvalidValue, "the solid has no triangulation to voxelize (build with tessellate)");
  auto vox = voxelize_canonical(solid.mesh, o.resolution, o.margin, o.voxelize);
  if (!vox) return vox.error().context("voxelizing the solid");
  ImportGrids g;
  g.transform = vox->transform;
  g.warnings = vox->warnings;
  g.target = occupancy_from_sdf(vox->sdf);
  g.target_inside_voxels = double(vox->inside_voxels);
  const double s = g.transform.scale;
  g.solid_volume_voxels = solid.volume / (s * s * s);
  if (o.round_radius_voxels > 0) {
    g.input_sdf = round_sdf(vox->sdf, o.round_radius_voxels);
    bool any_inside = false;
    for (size_t i = 0; i < g.input_sdf.size() && !any_inside; ++i) any_inside = g.input_sdf.data()[i] < 0;
    if (!any_inside)
      return Error(ErrorKind::InvalidValue, "rounding by " + std::to_string(o.round_radius_voxels) +
                                                " voxels removes the whole part (it is thinner than twice the radius)");
  } else {
    g.input_sdf = std::move(vox->sdf);
  }
  return g;
}

}  // namespace prismcad
