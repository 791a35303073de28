#pragma once
// Occupancy helpers: the inside of a signed distance grid as voxels (value < 0), its fraction, its
// voxel bounding box, and the intersection over union of two occupancy grids.

#include <array>

#include "core/common/expected.h"
#include "core/voxel/grid.h"

namespace prismcad {

/// 1 where sdf < 0, else 0; same frame.
Grid3u8 occupancy_from_sdf(const Grid3f& sdf);

/// Fraction of voxels inside (sdf < 0, or non-zero occupancy), in [0, 1]; 0 for an empty grid.
double inside_fraction(const Grid3f& sdf);
double inside_fraction(const Grid3u8& occupancy);

/// Voxel index box of the inside: lo inclusive, hi exclusive, per axis. empty when nothing is inside.
struct VoxelBox {
  std::array<int, 3> lo{0, 0, 0};
  std::array<int, 3> hi{0, 0, 0};
  bool empty = true;
};
VoxelBox inside_voxel_bounds(const Grid3u8& occupancy);
VoxelBox inside_voxel_bounds(const Grid3f& sdf);

/// |A ∩ B| / |A ∪ B| of two occupancy grids of the same dims (frames are not compared). Two empty
/// grids give 1. Error (InvalidValue) if the dims differ.
Expected<double> voxel_iou(const Grid3u8& a, const Grid3u8& b);

}  // namespace prismcad
