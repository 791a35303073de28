#pragma once
// Voxel file formats: detection from content and one entry point that reads npy and binvox.
//
// Detection looks at the first bytes, never only the name: "\x93NUMPY" is .npy, "#binvox" is .binvox,
// "<?xml" or "<VTKFile" (after optional whitespace / a UTF-8 BOM) is VTK XML image data (.vti). The
// extension is used only to word the error when the content matches nothing.
//
// .vti is read with VTK by core/mesh (VTK stays out of pc_voxel); read_voxel_grid() returns an
// ErrorKind::Unsupported error for it, so the input loader (core/input) dispatches .vti itself:
//
//   auto fmt = detect_voxel_format_of_file(path);
//   if (fmt && *fmt == VoxelFormat::Vti) ... read with the VTK reader ...
//   else auto g = read_voxel_grid(path);

#include <string>

#include "core/common/expected.h"
#include "core/voxel/grid.h"
#include "core/voxel/grid_validate.h"

namespace prismcad {

/// Values are stable (they may be written to files): never reuse one.
enum class VoxelFormat : int { Unknown = 0, Npy = 1, Binvox = 2, Vti = 3 };

/// "npy", "binvox", "vti" or "unknown".
const char* voxel_format_name(VoxelFormat f);

/// Format from the first bytes of a file (a prefix of 64 bytes is plenty).
VoxelFormat detect_voxel_format(const std::string& first_bytes);

/// Reads the first bytes of `path` and detects. Io error if the file cannot be read; Format error
/// naming the file (and what its extension suggested) when the content is no known voxel format.
Expected<VoxelFormat> detect_voxel_format_of_file(const std::string& path);

struct VoxelReadOptions {
  uint64_t max_voxels = kDefaultMaxVoxels;  ///< refuse larger grids before allocating (512³)
  bool validate = true;                     ///< NaN/Inf, nothing inside, entirely inside
  GridValidateOptions validate_options;
  bool read_sidecar = true;                 ///< .npy: honour FILE.json beside it
};

/// A voxel model read from a file.
struct VoxelGridFile {
  Grid3f sdf;                          ///< signed distance, world units, negative inside
  VoxelFormat format = VoxelFormat::Unknown;
  bool from_occupancy = false;         ///< the file held occupancy, converted to signed distance
};

/// Reads an .npy or .binvox file (detected from content) as signed distance.
/// .vti: ErrorKind::Unsupported ("read by the input loader"); unknown content: ErrorKind::Format.
Expected<VoxelGridFile> read_voxel_grid(const std::string& path, const VoxelReadOptions& opts = {});

}  // namespace prismcad
