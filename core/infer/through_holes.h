#pragma once
// Round through holes of a fine occupancy, and which of them a model fills.
//
// A hole drilled through a plate is a feature a designer always draws, however little volume it has:
// a Ø1.5 hole through a 3-voxel plate is 5 voxels, fewer than the bits of the circle that describes it,
// so a description length counted in wrong voxels (pair_search.h) leaves it out, and a 64³ profile
// drops it as a speck. Its trace is clear in the fine input's topology: along the hole's axis the whole
// part projects onto a region with an enclosed empty patch where the hole goes through.
//
//  * round_through_holes: per axis of the occupancy's frame, the projection along the axis (a column is
//    set when any of its cells is inside) and its enclosed empty components (4-connected, not reaching
//    the grid's border through empty cells). A component is a round through hole when its area is at
//    least that of a circle of min_radius and it covers the disc of its own area about its centroid
//    with an IoU of at least min_roundness (a slot or a square window is not round; its loop is the
//    profile's business).
//  * filled_holes: the holes whose footprint the model's projection along the same axis covers for at
//    least fill_share of its cells: the model has material all along where the input has a hole through.
//
// Both take their occupancies in one frame (a model's recipe frame: FineModelVoxelizer's input() and
// occupancy()); the count over all three axes does not depend on the frame, so it compares models read
// in different orientations.

#include <vector>

#include "core/common/vec.h"
#include "core/voxel/fine_occupancy.h"

namespace prismcad {

struct ThroughHoleOptions {
  double min_radius = 0.5;     ///< canonical voxels: a smaller hole is a speck of the cells
  double min_roundness = 0.9;  ///< IoU of the footprint with the disc of its area about its centroid (a square: 0.83)
  double fill_share = 0.5;     ///< filled_holes: share of the footprint the model's projection covers
};

/// A round through hole along an axis of the frame (see the header).
struct ThroughHole {
  int axis = 2;              ///< the axis it runs along (0 x, 1 y, 2 z)
  Vec2d centre{0, 0};        ///< in the projection's (a, b), canonical voxels: the two other axes in order (x < y < z)
  double radius = 0;         ///< of the disc of its area, canonical voxels
  std::vector<int> cells;    ///< its projection cells, a * n + b
};

/// The projection of `occ` along `axis`: n² bytes, [a * n + b] for the two other axes a < b, 1 where
/// any cell of the column is inside.
std::vector<uint8_t> fine_projection(const FineOccupancy& occ, int axis);

/// The round through holes of `occ` along each of its three axes (see the header).
std::vector<ThroughHole> round_through_holes(const FineOccupancy& occ, const ThroughHoleOptions& opt = {});

/// Of `holes` (round_through_holes of an input), the indices of those `model` (same frame, same n)
/// fills (see the header).
std::vector<int> filled_holes(const std::vector<ThroughHole>& holes, const FineOccupancy& model, const ThroughHoleOptions& opt = {});

}  // namespace prismcad
