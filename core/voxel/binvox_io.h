#pragma once
// .binvox files (Patrick Min's binvox voxelizer, used by ShapeNet): a text header then run-length
// encoded occupancy.
//
//   #binvox 1
//   dim D0 D1 D2
//   translate tx ty tz
//   scale s
//   data
//   (value byte, count byte) pairs, count 1..255, value non-zero = inside
//
// Axis order. binvox stores voxels with y varying fastest, then z, then x:
//   stored index = x * (D1 * D2) + z * D1 + y,   with nx = D0, ny = D1, nz = D2
// (the binvox documentation's "index = x * wxh + z * width + y" with dim = depth width height). We map
// that onto Grid3 (axis 0 = x, 1 = y, 2 = z), so voxel (x, y, z) of the grid is binvox's (x, y, z).
// Nearly all files are cubic (D0 = D1 = D2), where readers that disagree about D1/D2 agree anyway.
//
// Frame. binvox maps voxel i to the normalised coordinate (i + 0.5) / dim and then to the model frame
// by  world = translate + scale * normalised.  So origin = translate and spacing = scale / dim (dim =
// the largest of D0, D1, D2, the binvox cube; isotropic).
//
// The reader returns occupancy or, through signed_distance_from_occupancy, signed distance.
// The writer takes occupancy or a signed distance grid (inside where < 0), needs isotropic spacing and
// writes through write_file_atomic (no partial files).

#include <string>

#include "core/common/expected.h"
#include "core/voxel/grid.h"
#include "core/voxel/grid_validate.h"

namespace prismcad {

struct BinvoxReadOptions {
  uint64_t max_voxels = kDefaultMaxVoxels;  ///< larger dims are refused before allocating (512³)
  bool validate = true;                     ///< run validate_occupancy (nothing inside, entirely inside)
  GridValidateOptions validate_options;
};

/// Reads occupancy (1 inside, 0 outside) with origin = translate, spacing = scale / dim.
Expected<Grid3u8> read_binvox_occupancy(const std::string& path, const BinvoxReadOptions& opts = {});

/// Reads and converts to signed distance (negative inside, world units).
Expected<Grid3f> read_binvox(const std::string& path, const BinvoxReadOptions& opts = {});

/// Writes occupancy (non-zero inside). Error (Unsupported) if the spacing is anisotropic.
Status write_binvox(const std::string& path, const Grid3u8& occupancy);

/// Writes the inside (value < 0) of a signed distance grid.
Status write_binvox(const std::string& path, const Grid3f& sdf);

}  // namespace prismcad
