#pragma once
// NumPy .npy files: voxel grids (3D) and profile images (2D).
//
// Reading accepts format versions 1.0, 2.0 and 3.0; dtypes float32 ('<f4'), float64 ('<f8'), uint8
// ('|u1') and bool ('|b1'), big-endian floats ('>f4', '>f8') too; C and Fortran order.
// Array axis 0 is x (then y, z), whatever the memory order: a[i, j, k] is voxel (i, j, k) of Grid3.
//   - float arrays are signed distance, negative inside, in the grid's world units;
//   - uint8 / bool arrays are occupancy (non-zero inside) and are turned into signed distance with
//     signed_distance_from_occupancy (surface half way between inside and outside voxel centres).
// Frame: a bare .npy has origin 0 and spacing 1 (voxel (i, j, k) covers [i, i+1] x [j, j+1] x [k, k+1]).
// A sidecar JSON beside it, same name with .json for .npy ("part.npy" -> "part.json"), may give
//   {"origin": [x, y, z], "voxel_size": s}   or   {"origin": [...], "voxel_size": [sx, sy, sz]}
// (origin = min corner of voxel (0, 0, 0), world units; both keys optional; for 2D: origin [u, v] and a
// scalar voxel_size). Other keys are ignored.
//
// Bad input gives an Error naming the file and the problem (wrong magic, truncated, header/size
// mismatch, unsupported dtype, not 3D, absurd dims checked before allocating, NaN/Inf, nothing inside,
// entirely inside). No byte string makes the reader crash.
// Writers write version 1.0, little-endian, C order, through write_file_atomic (no partial files).

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/voxel/grid.h"
#include "core/voxel/grid_validate.h"

namespace prismcad {

/// The parsed header of a .npy file.
struct NpyHeader {
  int major_version = 1;          ///< 1, 2 or 3
  std::string descr;              ///< dtype string as written, e.g. "<f4"
  char kind = 'f';                ///< 'f' float, 'u' unsigned, 'b' bool (only these are accepted)
  int item_size = 4;              ///< bytes per element
  bool big_endian = false;        ///< byte order of multi-byte elements
  bool fortran_order = false;     ///< true: axis 0 varies fastest in the file
  std::vector<uint64_t> shape;    ///< array shape, axis 0 first
  uint64_t data_offset = 0;       ///< bytes from the start of the file to the data
};

struct NpyReadOptions {
  uint64_t max_voxels = kDefaultMaxVoxels;  ///< larger arrays are refused before allocating (512³)
  bool read_sidecar = true;                 ///< honour FILE.json beside FILE.npy
  bool validate = true;                     ///< run validate_sdf / validate_occupancy (3D only)
  GridValidateOptions validate_options;     ///< what validation requires
};

struct NpyWriteOptions {
  bool write_sidecar = false;  ///< also write FILE.json with origin and voxel_size (atomically)
};

/// A 3D grid read from .npy.
struct NpyGrid3 {
  Grid3f sdf;               ///< signed distance, world units, negative inside
  bool from_occupancy = false;  ///< the file held uint8/bool occupancy, converted to signed distance
  std::string descr;        ///< the file's dtype string
  bool had_sidecar = false; ///< a sidecar JSON gave the frame
};

/// Parses the header at the start of `bytes` (at least the magic, version, length and the header text).
/// `name` starts every error message. Checks the dtype is supported; does not check the shape's rank.
Expected<NpyHeader> parse_npy_header(const std::string& bytes, const std::string& name);

/// The sidecar path for `npy_path`: extension .npy replaced by .json (or .json appended).
std::string npy_sidecar_path(const std::string& npy_path);

/// Reads a 3D .npy as signed distance (see above).
Expected<NpyGrid3> read_npy_grid3(const std::string& path, const NpyReadOptions& opts = {});

/// Reads a 2D .npy image as float values, unchanged (uint8 as 0..255, bool as 0/1; no conversion to
/// distance). Sidecar: origin [u, v], scalar voxel_size. No inside/outside validation; NaN/Inf is an error.
Expected<Grid2f> read_npy_grid2(const std::string& path, const NpyReadOptions& opts = {});

/// Writes a float32 signed distance grid ('<f4', C order, shape (nx, ny, nz)).
Status write_npy(const std::string& path, const Grid3f& grid, const NpyWriteOptions& opts = {});
/// Writes a uint8 occupancy grid ('|u1').
Status write_npy(const std::string& path, const Grid3u8& grid, const NpyWriteOptions& opts = {});
/// Writes a float32 2D image ('<f4', shape (nu, nv)).
Status write_npy(const std::string& path, const Grid2f& grid, const NpyWriteOptions& opts = {});

}  // namespace prismcad
