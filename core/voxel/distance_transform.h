#pragma once
// Exact Euclidean distance transforms (Felzenszwalb & Huttenlocher 2012: separable lower envelopes of
// parabolas, linear time per row) in 2D and 3D, and signed distance from occupancy.
//
// Distances are in world units: the grid's spacing scales each axis (anisotropic spacing is exact).

#include "core/voxel/grid.h"

namespace prismcad {

/// Distance from each sample centre to the nearest centre where `feature` is non-zero.
/// Samples where no feature exists anywhere get +infinity.
Grid3f distance_transform(const Grid3u8& feature);
Grid2f distance_transform(const Grid2u8& feature);

/// Signed distance from occupancy (non-zero inside): negative inside, positive outside, with the
/// surface placed half way between inside and outside sample centres, so a sphere's distance is within
/// half a voxel of exact. Output keeps the frame of `inside`.
Grid3f signed_distance_from_occupancy(const Grid3u8& inside);
Grid2f signed_distance_from_occupancy(const Grid2u8& inside);

}  // namespace prismcad
