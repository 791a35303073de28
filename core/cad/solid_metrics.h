#pragma once
// Exact volumetric comparison of two B-rep solids, for evaluation (core/eval): the IoU of a
// reconstructed solid with the ground-truth solid, V(A ∩ B) / V(A ∪ B), from OpenCASCADE Booleans
// (BRepAlgoAPI_Common, BRepAlgoAPI_Fuse) and exact volumes (BRepGProp::VolumeProperties), in the
// units the two solids share. No voxels: an error of any size counts, where an IoU sampled at voxel
// centres forgives whatever stays within half a voxel.
//
// ReferenceSolid holds an OCCT shape behind a pointer (this header includes no OCCT; copies share the
// same immutable shape), made from:
//   - a ground truth built from DeepCAD / Fusion 360 JSON (core/cad/sequence_build.h), in its units (mm);
//   - the solids of a STEP file (core/cad/step_read.h keeps them in StepModel::solid), mm;
//   - a CadSolid (a reconstruction) mapped by a CanonicalTransform, x' = offset + R (scale * x): the
//     reconstruction runs in the 64³ canonical frame (voxel units) and the transform that took the
//     ground truth into that frame (canonical -> source) brings the solid back to the source's frame.
//
// The Booleans leave both solids as they were (OCCT's non-destructive mode, core/cad/occt_ops.h): the
// result depends on the two solids alone, not on what they were scored against before, and the
// retries below run on the solids given.
//
// Errors, never exceptions: a Boolean that reports errors, does not complete, or whose volumes
// disagree (V(A ∪ B) must equal V(A) + V(B) - V(A ∩ B) within `consistency_tolerance` of V(A ∪ B))
// is an error naming the operation; so is an empty or volumeless solid. So is an empty common of two
// solids that overlap: coincident faces can make both Booleans treat the solids as disjoint (common 0,
// fuse V(A) + V(B), consistent), so when the common is under the tolerance, points of a lattice over
// A's bounding box that lie inside A are classified against B, and one inside both makes it an error
// (and the retries run). A Standard_Failure is caught.

#include <memory>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/common/vec.h"
#include "core/voxel/canonical_transform.h"

namespace prismcad {

class CadSolid;
struct SequenceSolid;

class ReferenceSolid {
 public:
  struct Impl;  ///< defined in solid_metrics.cpp; holds the TopoDS_Shape
  ReferenceSolid() = default;
  explicit ReferenceSolid(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  bool empty() const { return !impl_; }
  double volume() const;        ///< exact B-rep volume (GProp), units³; 0 when empty
  const Box3d& bounds() const;  ///< bounding box (BRepBndLib), units; empty when empty
  const Impl* impl() const { return impl_.get(); }

 private:
  std::shared_ptr<const Impl> impl_;
};

/// The solid of an imported sequence (its build units). Error (InvalidValue): the build kept no shape.
Expected<ReferenceSolid> reference_solid(const SequenceSolid& solid);

/// A CadSolid moved by `to_world` (x' = offset + R (scale * x), R the transform's rotation, the
/// identity unless aligned; the identity transform keeps the shape as it is).
/// Errors (InvalidValue): an empty solid or a scale that is not positive and finite.
Expected<ReferenceSolid> reference_solid(const CadSolid& solid, const CanonicalTransform& to_world = {});

/// `solid` moved by `to_world` as above (a copy; `solid` is unchanged). For turning a ground truth
/// (the rotated evaluation, core/eval). Errors (InvalidValue): an empty solid, a bad scale.
Expected<ReferenceSolid> transformed(const ReferenceSolid& solid, const CanonicalTransform& to_world);

struct ExactIouOptions {
  double fuzzy_value = 0.0;             ///< Boolean fuzzy tolerance, absolute units; 0: off
  double consistency_tolerance = 1e-3;  ///< relative; see above
  bool parallel = false;                ///< let the Booleans run in parallel (TBB)
  /// When the Booleans fail or disagree (faces that coincide exactly, as a result fitted onto the
  /// truth's faces has), try again with a fuzzy value of 1e-6 of the size, then with the first solid
  /// shifted by 1e-6, 1e-5, then 1e-4 of the size.
  bool retry_coincident = true;
};

struct ExactIouResult {
  double iou = 0;                     ///< v_common / v_fuse, in [0, 1]
  double v_common = 0, v_fuse = 0;    ///< units³
  double v_a = 0, v_b = 0;            ///< the two solids' own volumes, units³
  bool retried = false;               ///< the first attempt failed; a retry (see retry_coincident) gave this
};

/// Exact IoU of `a` and `b` (see above). Both must be in the same frame and units.
Expected<ExactIouResult> exact_iou(const ReferenceSolid& a, const ReferenceSolid& b, const ExactIouOptions& opt = {});

/// One cylindrical face of a B-rep (BRepAdaptor_Surface, GeomAbs_Cylinder), in the solid's units: a
/// point of its axis, the unit axis direction and the radius. A cylinder the kernel split into two
/// half faces is two entries (the design-intent score, core/eval/intent_score.h, merges them).
struct SolidCylinder {
  Vec3d point{0, 0, 0}, axis{0, 0, 1};
  double radius = 0;
};

/// The analytic features of a solid that the design-intent score compares (core/eval/intent_score.h):
/// its cylindrical faces and its topology, counted with TopExp::MapShapes (each shared sub-shape
/// once): vertices, edges, faces, wires (face boundaries: one outer per face, the rest inner) and
/// shells; `through_holes` is the genus from the Euler–Poincaré formula for solids,
/// V − E + F − (W − F) = 2 (S − G), i.e. G = S − (V − E + 2F − W) / 2 (a cylinder's seam edge counts
/// once, as OCCT stores it); a box with one through hole has G = 1, a blind hole or a boss G = 0.
struct SolidFeatures {
  std::vector<SolidCylinder> cylinders;
  int vertices = 0, edges = 0, faces = 0, wires = 0, shells = 0;
  int through_holes = 0;
};

/// The features of `s` (see above). Errors (InvalidValue): an empty solid; (Geometry): OCCT failed.
Expected<SolidFeatures> solid_features(const ReferenceSolid& s);

}  // namespace prismcad
