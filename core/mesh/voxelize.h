#pragma once
// Voxelization: a triangle mesh (a mesh file or a tessellated STEP solid) to a signed distance grid,
// negative inside, sampled at voxel centres of an explicit frame.
//
// Distance: exact Euclidean distance from each voxel centre to the nearest triangle within a band
// around the surface (TriangleBvh branch and bound, pruned by the band and by the previous voxel's
// distance, starting from its nearest triangle; multi-threaded over x slabs). Beyond the band the
// nearest triangle is carried outward by eight octant sweeps from the band, then improved by walking
// to edge-adjacent triangles while that gets closer; each value is the exact distance to a real
// triangle, so never below the true distance, and measured within 0.002 voxels of it (tests). This
// avoids the BVH's worst case, a voxel with many near-equidistant triangles (the centre of a finely
// tessellated sphere costs a query over most of the mesh). Set VoxelizeOptions::exact_band_voxels to
// infinity for BVH-exact distances everywhere (about 3x slower on such meshes).
//
// Inside/outside: ray parity along three axis-aligned scanlines per voxel (one ray along each of x,
// y and z through the voxel centres), with majority vote. Each ray/triangle test is "watertight": the
// 2D edge functions are evaluated with the edge's endpoints in a canonical order and exact zeros are
// broken by a fixed symbolic perturbation of the ray, so a ray through a shared edge or vertex of a
// closed mesh counts exactly one crossing. Parity ignores triangle orientation, so flipped triangles do
// not matter. A triangle that repeats another (same corners in the same cyclic order: a surface or a
// whole body written twice) is dropped first, since the pair would cancel in the parity. A scanline that crosses the surface an odd number of times has passed through a hole:
// it abstains for its whole column. Voxels left without a clear majority (fewer than two votes, or a
// tie) are decided by the generalized winding number (hierarchical, > 0.5 is inside), which degrades
// gracefully near holes. This is far cheaper than a winding number at every voxel (a few ms for 64³)
// and exact for closed meshes; the fallback handles small gaps. Choosing per voxel instead of one
// global method is what makes real CAD tessellations (tiny gaps, flipped or duplicate faces) robust.
//
// Frames (see also core/voxel/grid.h: origin = min corner of voxel (0, 0, 0), samples at centres):
//   - explicit: any dims, origin, spacing (world units);
//   - bounds: the grid exactly covers [lo, hi] with res voxels along each axis, so spacing may differ
//     per axis (anisotropic); distances stay exact Euclidean in world units. `--bounds 0,0,0,64,64,64`
//     with res 64 gives spacing 1 and origin 0, aligned with a bare 64³ .npy. Option cubic_voxels
//     instead uses cubic voxels of the longest side / res, centred on the box;
//   - canonical: the 64³ voxel-unit frame of the network (origin 0, spacing 1, the grid covers
//     [0, 64]³): the mesh's bounding box centred, its longest side spanning res - 2 * margin voxels.
//     The result's SDF is in voxel units and x_world = transform.offset + transform.scale * x_canonical
//     (the same centring and scaling as core/voxel/normalize.h).

#include <array>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/common/progress.h"
#include "core/mesh/tri_mesh.h"
#include "core/voxel/canonical_transform.h"
#include "core/voxel/grid.h"

namespace prismcad {

/// Where the samples lie: dims, origin (min corner of voxel (0, 0, 0)) and spacing, world units.
struct VoxelFrame {
  std::array<int, 3> dims{64, 64, 64};
  Vec3d origin{0, 0, 0};
  Vec3d spacing{1, 1, 1};
};

/// The frame that exactly covers `bounds` with `res` voxels along every axis (anisotropic spacing),
/// or, with `cubic_voxels`, cubic voxels of (longest side / res) centred on the box.
/// Errors: res < 2 or > 1024, an empty or non-finite box, a zero extent along an axis (without cubic).
Expected<VoxelFrame> frame_from_bounds(const Box3d& bounds, int res = 64, bool cubic_voxels = false);

/// The canonical frame for a part with bounding box `bounds` (as core/voxel/normalize.h computes it):
/// x_world = transform.offset + transform.scale * x_canonical, the box centred in [0, res]³ and its
/// longest side spanning res - 2 * margin voxels. Errors: empty box, zero size, margin too large.
struct CanonicalFrame {
  VoxelFrame world;              ///< the same grid in world units (origin = offset, spacing = scale)
  CanonicalTransform transform;  ///< canonical -> world
};
Expected<CanonicalFrame> canonical_frame(const Box3d& bounds, int res = 64, double margin = 2.0);

struct VoxelizeOptions {
  int threads = 0;                  ///< worker threads for the distance pass; 0 = hardware concurrency
  /// Distances up to this many voxels (of the largest spacing) from the surface are exact (BVH).
  /// Beyond, each voxel's nearest triangle is transported from its neighbours by fast sweeping: the
  /// distance to a real triangle, never below the true distance and in practice within a few
  /// thousandths of a voxel of it (measured in the tests). +infinity: exact everywhere (slower on
  /// shapes with many near-equidistant triangles, e.g. the centre of a finely tessellated sphere).
  double exact_band_voxels = 3.0;
  bool winding_fallback = true;     ///< decide ambiguous voxels by winding number (else: outside)
  double winding_beta = 2.0;        ///< far-field accuracy of the hierarchical winding number
  int bvh_leaf_size = 4;            ///< triangles per BVH leaf
  const Progress* progress = nullptr;  ///< reports and cancels (ErrorKind::Cancelled); may be null
};

struct VoxelizeResult {
  Grid3f sdf;            ///< signed distance, negative inside; world units (canonical: voxel units)
  /// Grid frame -> mesh frame: x_world = offset + scale * x_grid, d_world = scale * d_grid. Identity
  /// when voxelizing into a world frame; the canonical-to-world map for voxelize_canonical.
  CanonicalTransform transform;
  EdgeReport edges;      ///< topology of the input mesh after welding bit-identical vertices (and
                         ///< without duplicate triangles); degenerate_triangles counts those whose
                         ///< corners coincide
  size_t odd_scanlines = 0;      ///< scanlines with an odd number of crossings (holes); they abstained
  size_t winding_voxels = 0;     ///< voxels whose sign came from the winding number fallback
  size_t duplicate_triangles = 0;  ///< triangles repeating another (same corners and orientation), ignored
  size_t inside_voxels = 0;      ///< voxels with sdf < 0
  /// Human-readable, one per problem and what it means for the inside: boundary edges (not closed),
  /// non-manifold edges, flipped triangles, duplicate and degenerate triangles, odd scanlines
  /// (holes), fallback use.
  std::vector<std::string> warnings;
};

/// Voxelizes `mesh` in `frame`. Errors: no triangles, an index out of range, non-finite coordinates,
/// a frame with non-positive dims or spacing, cancellation. An open mesh is not an error: it is
/// voxelized as well as possible and `warnings` says so.
Expected<VoxelizeResult> voxelize(const TriMesh& mesh, const VoxelFrame& frame, const VoxelizeOptions& opts = {});

/// Voxelizes into the frame covering `bounds` (see frame_from_bounds).
Expected<VoxelizeResult> voxelize_in_bounds(const TriMesh& mesh, const Box3d& bounds, int res = 64,
                                            bool cubic_voxels = false, const VoxelizeOptions& opts = {});

/// Voxelizes into the canonical frame: the grid has origin 0 and spacing 1, values in voxel units,
/// and result.transform maps it back to the mesh's frame.
Expected<VoxelizeResult> voxelize_canonical(const TriMesh& mesh, int res = 64, double margin = 2.0,
                                            const VoxelizeOptions& opts = {});

}  // namespace prismcad
