#pragma once
// The fine input from grids, and the 64³ grid a thin part gives the network.
//
// Producers of FineOccupancy (core/voxel/fine_occupancy.h) from a signed distance grid (the mesh
// producer is core/mesh/fine_voxelize.h):
//   - fine_from_sdf: a 64³ canonical SDF (a rounded grid, a level set), trilinear at the fine cells'
//     centres, so the fine input holds the sub-voxel surface the samples imply, with the cylinders
//     its surface shows along the axes (sdf_cylinders.h);
//   - fine_from_grid: any grid in its own frame (a 128³ or 256³ voxel file) with the canonical ->
//     grid transform (to_canonical's): each fine cell centre is mapped into the grid and the grid
//     interpolated there (trilinear between sample centres; beyond them the edge value plus the
//     distance, normalize.h's sample_extrapolated). An occupancy file's SDF changes sign half way
//     between inside and outside centres, so its own cells come back as they were, resampled.
//
// Thin parts: a plate, a frame or a bracket whose walls are under a voxel thick at 64³ voxelizes to
// nothing, or to a grid that lost most of the part. assess_thin says so from the 64³ grid and the fine
// input; thin_part_grid then makes a 64³ SDF the network can read from them:
//   - ThinGrid::Downsample: a voxel is inside when more than min_cell_share of its fine cells are (the
//     default 0, any cell, keeps every wall at least a voxel thick), then the exact signed distance of
//     that occupancy (distance_transform.h);
//   - ThinGrid::Offset: the 64³ SDF moved outward by offset_voxels (every wall offset_voxels thicker
//     on each side). It needs a 64³ grid with distances (a voxelized mesh); without one, or when the
//     offset still leaves nothing inside, Downsample;
//   - ThinGrid::Union: only what the 64³ grid lost is added. Kept: the voxels inside at 64³ and those
//     with at least half their fine cells inside; lost: voxels with some fine cells inside, not kept,
//     and with no kept voxel among their 26 neighbours (a wall that no kept voxel stands for). The SDF
//     is the 64³ one where it is, united (min) with the exact signed distance of kept + lost, so the
//     part's faces that the 64³ grid already has keep their sub-voxel distances and a lost wall comes
//     back one or two voxels thick instead of every wall growing. The default.
// The 64³ stages fit the thickened part; the fine refinement moves faces back to the fine input.

#include <string>

#include "core/common/expected.h"
#include "core/voxel/canonical_transform.h"
#include "core/voxel/fine_occupancy.h"
#include "core/voxel/grid.h"

namespace prismcad {

/// Inside where the trilinear value of `canonical_sdf` (64³ canonical frame: origin 0, spacing 1) at
/// the centre of each of n³ fine cells is negative. Error (InvalidValue): n not a multiple of 64 in
/// [64, 1024], an empty grid.
Expected<FineOccupancy> fine_from_sdf(const Grid3f& canonical_sdf, int n);

/// Inside where `sdf` (any frame, world units), interpolated at the world position
/// canonical_to_grid.to_world(centre) of each fine cell centre, is negative (see above).
Expected<FineOccupancy> fine_from_grid(const Grid3f& sdf, const CanonicalTransform& canonical_to_grid, int n);

/// Per voxel of the 64³ canonical grid, the share of its (n / 64)³ fine cells that are inside, as
/// occupancy: 1 where the share is above `min_cell_share` (0: any fine cell), or equal to 1 when
/// min_cell_share is 1.
Grid3u8 downsample_fine(const FineOccupancy& fine, double min_cell_share = 0.0);

/// Values are stable (they may be written to files): never reuse one.
enum class ThinGrid : int { Downsample = 0, Offset = 1, Union = 2 };
const char* thin_grid_name(ThinGrid g);          ///< "downsample", "offset", "union"
Expected<ThinGrid> parse_thin_grid(const std::string& text);

struct ThinPartOptions {
  /// Thin when the fine inside's bounding box is thinner than this along some axis (canonical voxels).
  double min_extent_voxels = 3.0;
  /// Thin when the 64³ grid holds less than this share of the fine input's volume (walls lost).
  double min_volume_share = 0.5;
  ThinGrid grid = ThinGrid::Union;  ///< measured best of the three on the DeepCAD dev set's thin parts
  double min_cell_share = 0.0;  ///< Downsample: see downsample_fine
  double offset_voxels = 0.75;  ///< Offset: outward offset of the 64³ SDF, canonical voxels
};

struct ThinAssessment {
  bool thin = false;
  long inside_voxels = 0;      ///< 64³ voxels inside
  double fine_volume = 0;      ///< the fine input's inside, canonical voxels³
  double thinnest_extent = 0;  ///< the fine inside's bounding box, its smallest side (canonical voxels)
  std::string reason;          ///< why thin ("nothing inside at 64³", ...); empty when not
};

/// Whether the part is thin (see ThinPartOptions) from its 64³ canonical SDF and its fine input.
/// Never thin without a fine input, or when the fine input is empty.
ThinAssessment assess_thin(const Grid3f& canonical_sdf, const FineOccupancy& fine, const ThinPartOptions& options = {});

/// The 64³ canonical SDF (origin 0, spacing 1, voxel units) a thin part gives the network (see
/// above). `canonical_sdf` may be empty (no 64³ grid with distances). Error (InvalidValue): the fine
/// input is empty or has nothing inside.
Expected<Grid3f> thin_part_grid(const Grid3f& canonical_sdf, const FineOccupancy& fine, const ThinPartOptions& options = {});

}  // namespace prismcad
