#pragma once
// Validation of voxel models read from files: the checks that turn a bad grid into a clear error
// instead of garbage later in the pipeline. Every message starts with `name` (normally the file path)
// and says what is wrong, e.g. "part.npy: value NaN at voxel (3, 0, 7)".
//
// A usable signed distance grid is non-empty, has only finite values, and has some voxels inside
// (value < 0) and some outside (value >= 0). An occupancy grid (non-zero inside) likewise needs both.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/common/expected.h"
#include "core/voxel/grid.h"

namespace prismcad {

struct GridValidateOptions {
  bool require_inside = true;   ///< error when no voxel is inside (a grid with nothing inside)
  bool require_outside = true;  ///< error when every voxel is inside (a grid entirely inside)
};

/// Default cap on the number of voxels a reader accepts (512³), checked before anything is allocated.
constexpr uint64_t kDefaultMaxVoxels = uint64_t(512) * 512 * 512;

/// Checks a shape read from a header: exactly as many axes as expected is the caller's job; this checks
/// that no axis is zero (empty grid), and that the product is at most `max_voxels` (absurd dims) and
/// below 2^31 whatever `max_voxels` says (Grid3 dims are int; the transforms index with 32 bits).
/// Errors: InvalidValue for empty, Unsupported for too large; the message prints the shape.
Status validate_dims(const uint64_t* dims, int count, uint64_t max_voxels, const std::string& name);

/// Checks a signed distance grid: not empty, every value finite (reports the first NaN or Inf with its
/// voxel index), something inside and something outside (as `opts` asks).
Status validate_sdf(const Grid3f& sdf, const std::string& name, const GridValidateOptions& opts = {});

/// Checks an occupancy grid (non-zero inside): not empty, something inside and something outside.
Status validate_occupancy(const Grid3u8& occ, const std::string& name, const GridValidateOptions& opts = {});

/// Formats a shape as "(a, b, c)".
std::string format_shape(const uint64_t* dims, int count);

}  // namespace prismcad
