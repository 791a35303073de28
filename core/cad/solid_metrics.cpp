// Exact IoU of two B-rep solids with OCCT Booleans: see solid_metrics.h.
#include "core/cad/solid_metrics.h"

#include <BRepAdaptor_Surface.hxx>
#include <BRepAlgoAPI_Common.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepClass3d_SolidClassifier.hxx>
#include <BRepGProp.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <Message_Report.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <gp_Cylinder.hxx>
#include <TopoDS_Shape.hxx>
#include <gp_Pnt.hxx>
#include <gp_Trsf.hxx>
#include <gp_Vec.hxx>

#include <cmath>
#include <sstream>

#include "core/cad/cad_solid.h"
#include "core/cad/occt_ops.h"
#include "core/cad/occt_shape.h"
#include "core/cad/sequence_build.h"

namespace prismcad {

struct ReferenceSolid::Impl {
  TopoDS_Shape shape;
  double volume = 0;
  Box3d bounds;
};

double ReferenceSolid::volume() const { return impl_ ? impl_->volume : 0.0; }
const Box3d& ReferenceSolid::bounds() const {
  static const Box3d kEmpty;
  return impl_ ? impl_->bounds : kEmpty;
}

namespace {

double shape_volume(const TopoDS_Shape& s) {
  if (s.IsNull()) return 0;
  GProp_GProps g;
  BRepGProp::VolumeProperties(s, g);
  return g.Mass();
}

std::string occt_failure(const Standard_Failure& e) { return "OpenCASCADE error: " + occt_failure_text(e); }

template <typename Op>
Expected<double> boolean_volume(const TopoDS_Shape& a, const TopoDS_Shape& b, const char* name, const ExactIouOptions& opt) {
  auto r = occt_boolean<Op>(a, b, name, "exact IoU: ", opt.parallel, opt.fuzzy_value);
  if (!r) return r.error();
  const double v = shape_volume(*r);  // an empty result (disjoint solids' common) has volume 0
  if (!std::isfinite(v)) return Error(ErrorKind::Geometry, std::string("exact IoU: ") + name + " gave a non-finite volume");
  return v;
}

}  // namespace

ReferenceSolid make_reference_solid(const TopoDS_Shape& shape) {
  auto impl = std::make_shared<ReferenceSolid::Impl>();
  impl->shape = shape;
  impl->volume = shape_volume(shape);
  Bnd_Box box;
  BRepBndLib::Add(shape, box);
  if (!box.IsVoid()) {
    double x0, y0, z0, x1, y1, z1;
    box.Get(x0, y0, z0, x1, y1, z1);
    impl->bounds.add({x0, y0, z0});
    impl->bounds.add({x1, y1, z1});
  }
  return ReferenceSolid(impl);
}

Expected<ReferenceSolid> reference_solid(const SequenceSolid& solid) {
  if (!solid.shape) return Error(ErrorKind::InvalidValue, "reference solid: the sequence was not built into a shape");
  try {
    return make_reference_solid(sequence_shape(solid));
  } catch (const Standard_Failure& e) {
    return Error(ErrorKind::Geometry, "reference solid: " + occt_failure(e));
  }
}

namespace {

Expected<ReferenceSolid> moved_shape(const TopoDS_Shape& s, const CanonicalTransform& to_world) {
  if (!(to_world.scale > 0) || !std::isfinite(to_world.scale))
    return Error(ErrorKind::InvalidValue, "reference solid: the transform's scale is not positive");
  try {
    if (to_world.scale == 1.0 && to_world.offset == Vec3d{0, 0, 0} && to_world.axis_aligned()) return make_reference_solid(s);
    gp_Trsf scale;
    scale.SetScale(gp_Pnt(0, 0, 0), to_world.scale);
    gp_Trsf move;
    move.SetTranslation(gp_Vec(to_world.offset.x, to_world.offset.y, to_world.offset.z));
    const Mat3d& q = to_world.rotation;
    gp_Trsf rot;
    if (!to_world.axis_aligned())
      rot.SetValues(q(0, 0), q(0, 1), q(0, 2), 0, q(1, 0), q(1, 1), q(1, 2), 0, q(2, 0), q(2, 1), q(2, 2), 0);
    BRepBuilderAPI_Transform t(s, move * rot * scale, /*copy=*/true);  // scale, rotate, then move
    if (!t.IsDone()) return Error(ErrorKind::Geometry, "reference solid: BRepBuilderAPI_Transform failed");
    return make_reference_solid(t.Shape());
  } catch (const Standard_Failure& e) {
    return Error(ErrorKind::Geometry, "reference solid: " + occt_failure(e));
  }
}

}  // namespace

Expected<ReferenceSolid> reference_solid(const CadSolid& solid, const CanonicalTransform& to_world) {
  if (solid.empty()) return Error(ErrorKind::InvalidValue, "reference solid: the solid is empty");
  try {
    return moved_shape(cad_shape(solid), to_world);
  } catch (const Standard_Failure& e) {
    return Error(ErrorKind::Geometry, "reference solid: " + occt_failure(e));
  }
}

Expected<ReferenceSolid> transformed(const ReferenceSolid& solid, const CanonicalTransform& to_world) {
  if (solid.empty()) return Error(ErrorKind::InvalidValue, "reference solid: the solid is empty");
  return moved_shape(solid.impl()->shape, to_world);
}

namespace {

/// Whether a point of a 6³ lattice over the bounding box of `sa` (cell centres) lies inside both `sa`
/// and `sb` (not on a boundary, within `tol`).
bool solids_share_a_point(const TopoDS_Shape& sa, const TopoDS_Shape& sb, double tol) {
  Bnd_Box box;
  BRepBndLib::Add(sa, box);
  if (box.IsVoid()) return false;
  double x0, y0, z0, x1, y1, z1;
  box.Get(x0, y0, z0, x1, y1, z1);
  constexpr int kN = 6;
  BRepClass3d_SolidClassifier in_a(sa), in_b(sb);
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j)
      for (int k = 0; k < kN; ++k) {
        const gp_Pnt p(x0 + (i + 0.5) / kN * (x1 - x0), y0 + (j + 0.5) / kN * (y1 - y0), z0 + (k + 0.5) / kN * (z1 - z0));
        in_a.Perform(p, tol);
        if (in_a.State() != TopAbs_IN) continue;
        in_b.Perform(p, tol);
        if (in_b.State() == TopAbs_IN) return true;
      }
  return false;
}

// One attempt: the Booleans of shapes `sa` and `sb` with the fuzzy value of `opt`, checked for
// consistency with the solids' own volumes.
Expected<ExactIouResult> exact_iou_once(const TopoDS_Shape& sa, const TopoDS_Shape& sb, ExactIouResult r, const ExactIouOptions& opt) {
  try {
    auto c = boolean_volume<BRepAlgoAPI_Common>(sa, sb, "BRepAlgoAPI_Common", opt);
    if (!c) return c.error();
    auto f = boolean_volume<BRepAlgoAPI_Fuse>(sa, sb, "BRepAlgoAPI_Fuse", opt);
    if (!f) return f.error();
    r.v_common = *c;
    r.v_fuse = *f;
  } catch (const Standard_Failure& e) {
    return Error(ErrorKind::Geometry, "exact IoU: " + occt_failure(e));
  }
  if (!(r.v_fuse > 0)) return Error(ErrorKind::Geometry, "exact IoU: BRepAlgoAPI_Fuse gave no volume");
  // The Booleans must agree with each other and with the solids' own volumes.
  const double expect_fuse = r.v_a + r.v_b - r.v_common;
  if (std::fabs(r.v_fuse - expect_fuse) > opt.consistency_tolerance * r.v_fuse || r.v_common < -opt.consistency_tolerance * r.v_fuse ||
      r.v_common > std::min(r.v_a, r.v_b) * (1 + opt.consistency_tolerance))
    return Error(ErrorKind::Geometry, "exact IoU: inconsistent Boolean volumes (common " + std::to_string(r.v_common) + ", fuse " +
                                          std::to_string(r.v_fuse) + ", solids " + std::to_string(r.v_a) + " and " +
                                          std::to_string(r.v_b) + ")");
  // Both Booleans can see coincident solids as disjoint, consistently: a common that is empty where
  // the solids share a point is not the answer.
  if (r.v_common <= opt.consistency_tolerance * std::min(r.v_a, r.v_b)) {
    bool shared = false;
    try {
      shared = solids_share_a_point(sa, sb, 1e-7 * std::cbrt(std::max(r.v_a, r.v_b)));
    } catch (const Standard_Failure&) {
    }
    if (shared)
      return Error(ErrorKind::Geometry, "exact IoU: BRepAlgoAPI_Common is empty (" + std::to_string(r.v_common) +
                                            ") but the solids share inside points");
  }
  r.iou = std::min(1.0, std::max(0.0, r.v_common / r.v_fuse));
  return r;
}

}  // namespace

Expected<ExactIouResult> exact_iou(const ReferenceSolid& a, const ReferenceSolid& b, const ExactIouOptions& opt) {
  if (a.empty() || b.empty()) return Error(ErrorKind::InvalidValue, "exact IoU: a solid is missing");
  ExactIouResult r;
  r.v_a = a.volume();
  r.v_b = b.volume();
  if (!(r.v_a > 0) || !(r.v_b > 0))
    return Error(ErrorKind::Geometry, "exact IoU: a solid has no volume (" + std::to_string(r.v_a) + ", " + std::to_string(r.v_b) + ")");
  auto first = exact_iou_once(a.impl()->shape, b.impl()->shape, r, opt);
  if (first || !opt.retry_coincident) return first;
  // Faces that coincide exactly (a result fitted onto the truth's faces) can defeat the Booleans.
  // Again with a fuzzy value of 1e-6 of the size, then with `a` shifted by 1e-6, 1e-5, then 1e-4 of the
  // size along a generic direction (which changes the IoU by about that relative amount).
  Box3d box = a.bounds();
  box.add(b.bounds().lo);
  box.add(b.bounds().hi);
  const double eps = 1e-6 * std::max(1e-300, norm(box.hi - box.lo));
  ExactIouOptions fuzzy = opt;
  fuzzy.fuzzy_value = std::max(opt.fuzzy_value, eps);
  if (auto second = exact_iou_once(a.impl()->shape, b.impl()->shape, r, fuzzy)) {
    second->retried = true;
    return second;
  }
  for (double d : {eps, 10 * eps, 100 * eps}) {
    try {
      gp_Trsf shift;
      shift.SetTranslation(gp_Vec(0.5773 * d, 0.5774 * d, 0.5775 * d));
      BRepBuilderAPI_Transform t(a.impl()->shape, shift, /*copy=*/true);
      if (t.IsDone())
        if (auto third = exact_iou_once(t.Shape(), b.impl()->shape, r, opt)) {
          third->retried = true;
          return third;
        }
    } catch (const Standard_Failure&) {
    }
  }
  return first;
}

Expected<SolidFeatures> solid_features(const ReferenceSolid& s) {
  if (s.empty()) return Error(ErrorKind::InvalidValue, "solid features: the solid is missing");
  try {
    const TopoDS_Shape& shape = s.impl()->shape;
    SolidFeatures out;
    auto count = [&](TopAbs_ShapeEnum kind) {
      TopTools_IndexedMapOfShape map;
      TopExp::MapShapes(shape, kind, map);
      return map.Extent();
    };
    out.vertices = count(TopAbs_VERTEX);
    out.edges = count(TopAbs_EDGE);
    out.faces = count(TopAbs_FACE);
    out.wires = count(TopAbs_WIRE);
    out.shells = count(TopAbs_SHELL);
    out.through_holes = out.shells - (out.vertices - out.edges + 2 * out.faces - out.wires) / 2;
    TopTools_IndexedMapOfShape faces;
    TopExp::MapShapes(shape, TopAbs_FACE, faces);
    for (int i = 1; i <= faces.Extent(); ++i) {
      BRepAdaptor_Surface surface(TopoDS::Face(faces(i)));
      if (surface.GetType() != GeomAbs_Cylinder) continue;
      const gp_Cylinder c = surface.Cylinder();
      const gp_Pnt p = c.Location();
      const gp_Dir d = c.Axis().Direction();
      out.cylinders.push_back({{p.X(), p.Y(), p.Z()}, {d.X(), d.Y(), d.Z()}, c.Radius()});
    }
    return out;
  } catch (const Standard_Failure& e) {
    return Error(ErrorKind::Geometry, "solid features: " + occt_failure(e));
  }
}

}  // namespace prismcad
