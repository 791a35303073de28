#pragma once
// Feature transform: the exact Euclidean distance transform that also reports, for every sample, which
// feature sample is nearest. Same algorithm as distance_transform.h (Felzenszwalb & Huttenlocher's
// separable lower envelope of parabolas), carrying the argmin through the three passes.
//
// Used by signed_distance_from_occupancy (anisotropic half-voxel correction) and by redistance
// (rounding.h), which needs the nearest interface seed of every voxel.

#include <cstdint>

#include "core/voxel/grid.h"

namespace prismcad {

/// Squared distance (world units², from the grid's spacing) from each sample centre to the nearest
/// sample where `feature` is non-zero; +infinity where there is no feature at all.
/// If `nearest` is not null it receives, per sample, the flat index (Grid3::index) of that nearest
/// feature sample, or -1 when there is none. Ties are broken deterministically (lowest envelope index).
Grid3f squared_distance_transform(const Grid3u8& feature, Grid3<int32_t>* nearest = nullptr);

/// The same on caller-owned buffers of feature.size() elements, so that repeated calls need not
/// allocate: `sq` receives the squared distances, `nearest` (may be null) the flat indices or -1.
void squared_distance_transform(const Grid3u8& feature, float* sq, int32_t* nearest);

/// 2D counterpart (isotropic spacing). `nearest` receives flat indices (Grid2::index) or -1.
Grid2f squared_distance_transform(const Grid2u8& feature, Grid2<int32_t>* nearest = nullptr);

}  // namespace prismcad
