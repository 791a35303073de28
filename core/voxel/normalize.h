#pragma once
// Canonical normalisation: resample any signed distance grid onto the network's canonical grid
// (canonical_transform.h: res³, voxel units, part centred, longest side = res - 2 * margin voxels),
// keeping the transform so every later result can be written back in the input's frame and units.
//
// Steps: (1) the inside's bounding box with sub-voxel accuracy: the extreme zero crossings of the
// values on the grid edges (linear interpolation; where the inside reaches the grid border, the
// border); (2) centre and scale; (3) trilinear resampling, points outside the source's sample centres
// extrapolated as outside (clamp-to-edge value plus the distance beyond the box); values converted to
// canonical voxel units; (4) optional re-initialisation (rounding.h: redistance).

#include <array>

#include "core/common/expected.h"
#include "core/voxel/canonical_transform.h"
#include "core/voxel/grid.h"

namespace prismcad {

struct NormalizeOptions {
  int resolution = 64;     ///< canonical grid size per axis (voxels)
  double margin = 2.0;     ///< voxels between the part's longest side and the grid border, per side
  bool redistance = true;  ///< re-initialise the distance after resampling (recommended)
};

struct CanonicalGrid {
  Grid3f sdf;                    ///< resolution³, origin 0, spacing 1, values in canonical voxels
  CanonicalTransform transform;  ///< canonical -> input frame
  Box3d source_bounds;           ///< the inside's bounding box in the input frame (sub-voxel)
};

/// Bounding box of the inside (value < 0) in world units, from the zero crossings on grid edges.
/// Error (InvalidValue) if nothing is inside.
Expected<Box3d> inside_bounds(const Grid3f& sdf);

/// Value of `src` at world point p: trilinear between sample centres; outside the box of sample
/// centres, the value at the nearest point of that box plus the distance to it.
double sample_extrapolated(const Grid3f& src, const Vec3d& p);

/// Resamples `src` onto a grid of `dims` with the given origin and spacing (world units; values
/// stay in world units), with sample_extrapolated.
Grid3f resample(const Grid3f& src, const std::array<int, 3>& dims, const Vec3d& origin, const Vec3d& spacing);

/// Canonical grid of a signed distance grid in any frame. Errors: empty grid, nothing inside, a
/// degenerate (flat) inside, resolution / margin that leave no room (InvalidValue).
Expected<CanonicalGrid> to_canonical(const Grid3f& sdf, const NormalizeOptions& opts = {});

/// The input-frame grid of a canonical one: resamples `canonical` (values in canonical voxels) onto
/// `dims`/`origin`/`spacing` in the input frame, values converted to world units.
Grid3f from_canonical(const Grid3f& canonical, const CanonicalTransform& t, const std::array<int, 3>& dims,
                      const Vec3d& origin, const Vec3d& spacing);

}  // namespace prismcad
