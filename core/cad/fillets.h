#pragma once
// Fillets for rounded inputs (`--fillets`). A rounded input (a scan, a level-set output, the paper's
// rounding protocol: a morphological opening by r) shows its convex edges as round; the
// reconstruction is the sharp model a designer drew. This stage measures how round each convex edge
// of the built solid is in the input and, where the input shows rounding, adds an OCCT fillet of
// the estimated radius, so the solid (and the FreeCAD script, freecad_export.h) carries it as a
// feature a user can edit or delete.
//
// Estimate. For each edge of the solid, at three points along it, the cross-section is found by
// classifying points on a small circle around the edge: one inside sector between the directions of
// the two faces (its ends refined by bisection); an edge whose interior angle a is under 170 degrees
// is convex. The model is fitted, not exact: its faces may lie a fraction of a voxel off the input's,
// and a sharp corner offset that way looks round. So the input's distance is read on both faces a few
// voxels from the edge (their offsets d1, d2) and at the edge (d). A grid does not hold a sharp edge
// exactly either: trilinear values between samples round it by up to ~0.7 voxel. So the edge's
// radius is the r for which the wedge of the two offset faces, opened by r (the rounding), sampled
// at the same grid points and interpolated the same way, gives d at the edge (0 when even the sharp
// wedge gives as much). The radius is the length-weighted median of those over the convex edges; below
// min_radius_voxels (in canonical voxels) the input shows no rounding and nothing is filleted. An
// edge is filleted when its own estimate reaches edge_share of the radius (edges the input keeps
// sharp stay sharp). Concave edges are left alone: an opening does not round them.
//
// Apply. BRepFilletAPI_MakeFillet with every planned edge at once; when OCCT cannot make that, the
// edges are added one at a time and an edge whose fillet fails is left sharp. A result that is not
// a valid solid is refused (the sharp solid is kept, and the note says so).

#include <memory>
#include <string>
#include <vector>

#include "core/cad/cad_solid.h"
#include "core/common/expected.h"
#include "core/common/vec.h"
#include "core/voxel/canonical_transform.h"
#include "core/voxel/grid.h"

namespace prismcad {

/// The input a plan reads: a signed distance grid (negative inside; e.g. the canonical 64³ grid the
/// reconstruction ran on, shared, not copied) and the map from the grid's coordinates to the solid's
/// world frame. Values between samples are trilinear (normalize.h sample_extrapolated).
struct FilletInput {
  std::shared_ptr<const Grid3f> sdf;
  CanonicalTransform grid_to_world;
};

struct FilletOptions {
  double radius = 0;               ///< > 0: fillet with this radius (world units) instead of the estimate
  /// An estimate below this (canonical voxels) means no rounding shown: a grid does not resolve a round
  /// of under a voxel (a sharp edge re-initialised at 64³ reads as up to ~1 voxel round).
  double min_radius_voxels = 1.0;
  double edge_share = 0.5;         ///< an edge is filleted when its own estimate is this share of the radius
  int angle_samples = 36;          ///< points on the circle around an edge that find its faces
  double face_reach_voxels = 5;    ///< the faces' offsets are measured this far from the edge (or nearer, where a face ends)
  double max_radius_voxels = 12;   ///< the largest radius an edge may show
  double convex_below_degrees = 170;  ///< interior angle under which an edge is convex
};

struct FilletPlan {
  double radius = 0;                ///< world units; 0: no fillets
  bool estimated = false;           ///< the radius is the estimate (not FilletOptions::radius)
  double estimate_voxels = 0;       ///< the estimate in canonical voxels (0 when none was made)
  int edges = 0;                    ///< edges of the solid
  int convex_edges = 0;             ///< of them, convex
  std::vector<int> edge_indices;    ///< edges to fillet (1-based, TopExp::MapShapes order of the solid)
  std::vector<Vec3d> edge_points;   ///< a point on each (its parameter midpoint), world units
  std::string note;                 ///< why there are none, when there are none
};

/// The plan for `solid` (world units) against the input. Error for an empty solid or grid.
Expected<FilletPlan> plan_fillets(const CadSolid& solid, const FilletInput& input, const FilletOptions& opt = {});

struct FilletResult {
  CadSolid solid;              ///< the filleted solid (the input solid when nothing was filleted)
  int filleted = 0;            ///< edges filleted
  int failed = 0;              ///< planned edges OCCT could not fillet (left sharp)
  std::vector<Vec3d> points;   ///< the points of the edges filleted (a subset of the plan's)
  std::string note;            ///< what happened, for the report
};

/// Applies the plan. Never an error for a fillet OCCT cannot make: the edge stays sharp.
Expected<FilletResult> apply_fillets(const CadSolid& solid, const FilletPlan& plan);

}  // namespace prismcad
