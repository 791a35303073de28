#pragma once
// DeviationTarget: what the CAD preview's deviation overlay measures the CAD surface against — the
// finest input the document has, in the model's (aligned) frame, world units, negative inside:
//   - DeviationSource::Mesh: a mesh or STEP input opened with a fine input: the exact distance to its
//     own (aligned) triangles (core/mesh/triangle_bvh.h closest point), signed as distance() says;
//   - DeviationSource::FineSdf: a voxel grid above 64³ with a fine input (its own cells resampled):
//     the signed distance of the fine occupancy (core/voxel/distance_transform.h
//     signed_distance_from_occupancy; surface half way between inside and outside cell centres),
//     trilinear;
//   - DeviationSource::Grid64: no fine input (fine resolution 0), or a voxel grid of at most 64³ (its
//     fine input is only the trilinear inside of that grid, which rounds convex corners by a voxel):
//     the Model's grid, trilinear, as before the fine input existed.
// The numbers (mean, max) come from distance() at the CAD vertices. The viewer colours FineSdf and
// Grid64 per pixel from `display` (a 3D texture of `sdf`: the fine SDF, at most max_resolution cells
// per axis over the inside's box plus a margin, or the Model's grid); against a Mesh it colours the
// CAD per vertex of its surface subdivided to edges of a voxel (subdivide_edges), since the fine SDF's
// cell-size error would show wherever the CAD is closer to the mesh than a fine cell.

#include <memory>
#include <string>

#include "core/common/expected.h"
#include "core/common/vec.h"
#include "core/mesh/tri_mesh.h"
#include "core/mesh/triangle_bvh.h"
#include "core/voxel/canonical_transform.h"
#include "core/voxel/fine_occupancy.h"
#include "core/voxel/grid.h"

namespace prismcad {

struct Model;

/// Values are stable (tests, reports): never reuse one.
enum class DeviationSource : int { Grid64 = 0, FineSdf = 1, Mesh = 2 };

/// "64³ grid", "fine SDF", "exact to the mesh"
const char* deviation_source_name(DeviationSource s);

struct DeviationTargetOptions {
  /// The fine SDF's cells per axis at most: a finer fine input is downsampled (a cell inside when at
  /// least half its fine cells are). 256: a 256³ EDT is ~0.8 s on one core, over the part's box less.
  int max_resolution = 256;
  double margin_voxels = 4.0;  ///< canonical voxels around the inside's box that the fine SDF covers
};

struct DeviationTarget {
  DeviationSource source = DeviationSource::Grid64;
  std::string label;    ///< the legend's line, e.g. "exact distance to the mesh (12,404 triangles)"
  Grid3f sdf;           ///< world units, the model's frame (see above)
  int resolution = 0;   ///< the fine SDF's cells per canonical 64 voxels (0 for Grid64)
  std::shared_ptr<const TriMesh> mesh;  ///< Mesh: the aligned triangles (the Model's surface)
  TriangleBvh bvh;                      ///< Mesh: over `mesh`
  /// Mesh: per triangle +1 when its normal (vertex order) points out of the fine input, -1 when in
  /// (wound the other way), 0 when the fine input cannot tell (a wall thinner than three cells).
  std::vector<signed char> orientation;
  std::shared_ptr<const FineOccupancy> fine;  ///< Mesh: the fine input (signs far from the surface)
  CanonicalTransform canonical_to_world;      ///< Mesh: the fine input's frame
  double far_band = 0;  ///< Mesh: beyond this distance (world) the fine input's cell gives the sign
  /// Mesh: the CAD surface is subdivided to edges of at most this (world; two canonical voxels) and
  /// coloured per vertex by distance() (exact; the fine SDF's texture would show its cell-size error).
  double max_edge = 0;
  /// `sdf` averaged over 2³ blocks until no side exceeds 160 cells: what the viewer uploads.
  Grid3f display;
  double build_ms = 0;

  /// Signed distance of world point `p` to the target (see above). Mesh: the exact distance; its sign
  /// from the nearest face's side when the nearest point is inside a face whose orientation is known,
  /// else from the fine input's cell beyond far_band, else from the generalized winding number.
  double distance(const Vec3d& p) const;
  /// Mesh: whether world point `p` lies in an inside cell of the fine input.
  bool fine_inside(const Vec3d& p) const;
};

/// The deviation target of `model` (see above). Never fails: without a fine input, the Model's grid.
std::shared_ptr<const DeviationTarget> make_deviation_target(const Model& model, const DeviationTargetOptions& options = {});

/// `mesh` with every edge longer than `max_edge` split at its midpoint, pass after pass, until none is
/// (conforming: an edge is split for both its triangles, so no T-junction opens a crack). The CAD
/// preview measured against a mesh is coloured per vertex of this (the exact distance, interpolated
/// across triangles at most `max_edge` wide). At most `max_triangles` (the passes stop there).
TriMesh subdivide_edges(const TriMesh& mesh, double max_edge, size_t max_triangles = 400000);

/// The target made from the Model's grid alone (Grid64): what compute_cad_preview used before.
std::shared_ptr<const DeviationTarget> grid_deviation_target(const Grid3f& sdf);

/// The fine occupancy's signed distance in world units: cells per axis min(n, max_resolution), over
/// the inside's box plus `margin_voxels`, mapped by `canonical_to_world` (origin at the covered box's
/// corner, spacing cell * scale). Empty when the occupancy is empty.
Grid3f fine_signed_distance(const FineOccupancy& fine, const CanonicalTransform& canonical_to_world,
                            const DeviationTargetOptions& options = {});

}  // namespace prismcad
