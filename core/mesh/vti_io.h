#pragma once
// VTK XML image data (.vti) files: a Grid3f read and written through VTK's vtkXMLImageDataReader /
// vtkXMLImageDataWriter. Lives in pc_mesh (not pc_voxel) so that pc_voxel stays free of VTK.
//
// Frame: VTK's image origin is the position of the first SAMPLE point, while our Grid3 origin is the
// min corner of voxel (0, 0, 0) whose sample sits at its centre. So on reading
//     origin_ours = origin_vtk + extent_min * spacing - spacing / 2
// and on writing origin_vtk = origin_ours + spacing / 2 (extent starting at 0). Spacing is the same.
// Values: the first point-data array (the active scalars if set), one component:
//   - float32 / float64: signed distance, negative inside, world units;
//   - uint8 (and signed char): occupancy, non-zero inside, turned into signed distance with
//     signed_distance_from_occupancy (core/voxel/distance_transform.h).
// Layout: VTK stores x fastest; the reader transposes into Grid3's C order (axis 0 = x, k fastest).
// Images with a non-identity direction matrix are refused (Unsupported).
// Errors name the file: not an XML file, not a VTK ImageData file, no point data, more than one
// component, an unsupported scalar type, absurd dims, NaN/Inf, nothing inside / entirely inside.

#include <cstdint>
#include <string>

#include "core/common/expected.h"
#include "core/voxel/grid.h"
#include "core/voxel/grid_validate.h"

namespace prismcad {

struct VtiReadOptions {
  uint64_t max_voxels = kDefaultMaxVoxels;  ///< refused before VTK allocates the data (default 512³)
  bool validate = true;                     ///< run validate_sdf on the result
  GridValidateOptions validate_options;     ///< what validation requires (inside and outside voxels)
};

struct VtiGrid3 {
  Grid3f sdf;                   ///< signed distance, world units, negative inside
  bool from_occupancy = false;  ///< the file held uint8 occupancy, converted to signed distance
  std::string array_name;       ///< name of the point-data array that was read
};

/// Reads a .vti file (see above for frame and value conventions).
Expected<VtiGrid3> read_vti(const std::string& path, const VtiReadOptions& opts = {});

struct VtiWriteOptions {
  std::string array_name = "sdf";  ///< name of the float32 point-data array written
  bool compress = true;            ///< zlib-compressed appended binary data (VTK's default)
};

/// Writes `grid` as a float32 point-data array, atomically (write_file_atomic_via_path).
/// Errors: empty grid, non-positive spacing, VTK write failure (no file is left behind).
Status write_vti(const std::string& path, const Grid3f& grid, const VtiWriteOptions& opts = {});

}  // namespace prismcad
