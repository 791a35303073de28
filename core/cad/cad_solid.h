#pragma once
// CAD solids from a parametric model (paper section 4.4, docs/ARCHITECTURE.md section 1): each sketch's loops
// become OpenCASCADE wires and a planar face with holes in the extrusion's start plane, the face is
// extruded to the end plane (a prism), the prisms are combined with the recipe's Booleans in order,
// coplanar faces are merged, and the solid is moved from the recipe frame to the input's canonical
// frame (the inverse of the model's orientation) and then to world units (uniform scale, then
// translation: x_world = offset + scale * x_canonical). The result is checked with BRepCheck_Analyzer;
// an invalid result is handed to ShapeFix once and checked again.
//
// Stages, in order (the names used in errors and timings): "faces", "prisms", "booleans", "unify",
// "transform", "check". Every OCCT status is checked and every Standard_Failure is caught; an error
// names the stage and the extrusion / sketch / loop: "booleans: extrusion 1 (cut): BRepAlgoAPI_Cut
// failed: ...". A solid that builds but is not valid is NOT an error: the result says valid = false
// and which check failed, so the caller can repair (build_repair.h) or report.
//
// CadSolid holds the OCCT shape behind a pointer (this header includes no OCCT); copies share the
// same immutable shape. Units: world units of the model's transform (voxel units for an identity
// transform).

#include <memory>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/common/vec.h"
#include "core/model/parametric_model.h"

namespace prismcad {

struct CadBuildOptions {
  bool unify_same_domain = true;  ///< merge coplanar faces / collinear edges (ShapeUpgrade_UnifySameDomain)
  bool shape_fix_invalid = true;  ///< run ShapeFix_Shape once on an invalid result and re-check
  /// ShapeFix's result is accepted only if it keeps the volume within this relative tolerance.
  double fix_volume_tolerance = 1e-6;
  /// Voxel units: loops of one profile closer than this (touching, crossing, self-crossing, a hole
  /// outside its outer loop) fail the "faces" stage before OCCT sees them; 0 disables the check.
  double loop_contact_tolerance = 1e-6;
  bool parallel = false;          ///< let the Boolean operations run in parallel (TBB)
  double fuzzy_value = 0.0;       ///< Boolean fuzzy tolerance (world-independent: recipe frame, voxel units); 0: off
  /// Relative mismatch allowed between each face's area and its profile's area (a guard against a
  /// mis-oriented hole, which OCCT would otherwise accept as a face with the hole filled).
  double face_area_tolerance = 1e-6;
};

/// Validity of a built solid.
struct CadValidity {
  bool valid = false;
  std::string failed_check;  ///< empty when valid, e.g. "face 3: BRepCheck_NotClosed" or "empty result"
  bool shape_fixed = false;  ///< ShapeFix was applied (and the result is what is reported)
  int solids = 0, shells = 0, faces = 0, edges = 0;
};

/// Milliseconds per stage.
struct CadTimings {
  double faces_ms = 0, prisms_ms = 0, booleans_ms = 0, unify_ms = 0, transform_ms = 0, check_ms = 0;
  double total_ms() const { return faces_ms + prisms_ms + booleans_ms + unify_ms + transform_ms + check_ms; }
};

class CadSolid {
 public:
  struct Impl;  ///< defined in cad_solid.cpp; holds the TopoDS_Shape
  CadSolid() = default;
  explicit CadSolid(std::shared_ptr<const Impl> impl);

  bool empty() const { return !impl_; }
  double volume() const;              ///< exact B-rep volume (GProp), world units³
  double area() const;                ///< surface area, world units²
  const Box3d& bounds() const;        ///< tight bounding box (BRepBndLib::AddOptimal), world units
  const CadValidity& validity() const;
  const CadTimings& timings() const;
  const Impl* impl() const { return impl_.get(); }

 private:
  std::shared_ptr<const Impl> impl_;
};

/// Builds the model's solid in world units. Validates the model first (validate_model). Errors
/// (ErrorKind::Geometry) name the stage, extrusion, sketch and loop; see above.
Expected<CadSolid> build_solid(const ParametricModel& m, const CadBuildOptions& opt = {});

}  // namespace prismcad
