#pragma once
// Reconstruction metrics (paper section 5, plus Chamfer distance): how close a reconstructed surface
// or voxel model is to the unrounded target, in one shared frame.
//
//  - Occupancy IoU: |A ∩ B| / |A ∪ B| over voxels (core/voxel/occupancy.h voxel_iou). A mesh (the CAD
//    result's tessellation) is turned into occupancy by voxelizing it (core/mesh/voxelize.h) in the
//    target's frame, so both sides are sampled at the same voxel centres.
//  - Chamfer distance: surface points sampled uniformly by area on each mesh (a fixed seed, so a rerun
//    gives the same number), each point's exact distance to the other mesh's nearest triangle
//    (TriangleBvh), averaged per direction; the result is the mean of the two directions divided by
//    the diagonal of the target's bounding box. Point-to-surface (not point-to-point) distances, so it
//    does not depend on the sampling density of the other side; unsquared.
//  - CD, the Chamfer distance as CAD-Recode and cadrille report it (point_chamfer_distance): both
//    surfaces normalised the same way (the ground truth's bounding box centred at the origin and
//    divided by its largest extent, so the ground truth spans the unit cube), `samples` points (8,192)
//    drawn uniformly by area on each, then the mean squared distance from each of A's points to its
//    nearest point of B's set, plus the same from B to A. Point-to-point between the two sets,
//    squared, summed over the two directions; tables print it x 10³.
// Frames: every grid and mesh given to one call must be in the same world frame and units (the
// evaluation uses the 64³ canonical frame, voxel units, for the voxel metrics, and the source's frame
// for CD).

#include <cstdint>
#include <vector>

#include "core/common/expected.h"
#include "core/common/vec.h"
#include "core/mesh/tri_mesh.h"
#include "core/mesh/voxelize.h"
#include "core/voxel/grid.h"

namespace prismcad {

/// The frame (dims, origin, spacing) of a grid, for voxelizing a mesh at the same sample positions.
template <typename T>
VoxelFrame frame_of(const Grid3<T>& g) {
  VoxelFrame f;
  f.dims = g.dims();
  f.origin = g.origin();
  f.spacing = g.spacing();
  return f;
}

/// Occupancy (1 inside) of a closed mesh sampled at the voxel centres of `frame`. Errors: those of
/// voxelize (no triangles, non-finite coordinates).
Expected<Grid3u8> mesh_occupancy(const TriMesh& mesh, const VoxelFrame& frame, int threads = 1);

/// `n` points on the surface of `mesh`, uniform by area (a triangle is picked with probability
/// proportional to its area, then a uniform point in it). Deterministic for a given seed. Empty when
/// the mesh has no area.
std::vector<Vec3d> sample_surface(const TriMesh& mesh, int n, uint64_t seed);

struct ChamferOptions {
  int samples = 10000;   ///< points sampled on each surface
  uint64_t seed = 1;     ///< sampling seed (the same for every input, so results are repeatable)
};

struct ChamferResult {
  double chamfer = 0;       ///< (a_to_b + b_to_a) / 2 / diagonal
  double a_to_b = 0;        ///< mean distance of A's samples to B, world units
  double b_to_a = 0;        ///< mean distance of B's samples to A, world units
  double diagonal = 0;      ///< diagonal of the target's (B's) bounding box, world units
};

/// Chamfer distance between a result surface `a` and the target surface `b` (see above), in units of
/// b's bounding box diagonal. Errors (InvalidValue): either mesh without triangles or without area.
Expected<ChamferResult> chamfer_distance(const TriMesh& a, const TriMesh& b, const ChamferOptions& opt = {});

struct PointChamferOptions {
  int samples = 8192;  ///< points per surface (CAD-Recode, cadrille)
  uint64_t seed = 1;   ///< A's points use `seed`, the ground truth's `seed + 1`
};

struct PointChamferResult {
  double cd = 0;        ///< a_to_b + b_to_a, normalised units²
  double a_to_b = 0;    ///< mean squared nearest-neighbour distance of A's points to B's, normalised
  double b_to_a = 0;    ///< the same from B's points to A's
  Vec3d center;         ///< the ground truth's bounding box centre (source units)
  double extent = 0;    ///< its largest side (source units): normalised = (x - center) / extent
};

/// Mean squared nearest-neighbour distances between point sets, `a` to `b` (each point of `a` to the
/// nearest of `b`). 0 when `a` is empty; infinity when only `b` is.
double mean_squared_nearest(const std::vector<Vec3d>& a, const std::vector<Vec3d>& b);

/// CD (see above) between a result surface `a` and the ground-truth surface `gt`, normalised by gt's
/// bounding box. Errors (InvalidValue): a mesh without triangles or area, a ground truth of zero size.
Expected<PointChamferResult> point_chamfer_distance(const TriMesh& a, const TriMesh& gt, const PointChamferOptions& opt = {});

}  // namespace prismcad
