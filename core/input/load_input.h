#pragma once
// The input loader: any file a user may open — a voxel grid (.npy, .binvox, .vti), a mesh (STL, OBJ,
// PLY) or a STEP solid — read into a signed distance grid, with the format detected from the content.
//
// Voxel grids keep their own frame (see core/voxel/grid.h and the sidecar rules in npy_io.h). Meshes
// and STEP solids are voxelized: into explicit world bounds when given (so two models can share one
// grid), otherwise into the canonical frame (res³, the part centred, its longest side spanning
// res - 2 * margin voxels), the grid's origin and spacing then being world coordinates.

#include <optional>
#include <string>
#include <vector>

#include "core/cad/solid_metrics.h"
#include "core/common/expected.h"
#include "core/mesh/mesh_io.h"
#include "core/mesh/tri_mesh.h"
#include "core/voxel/grid.h"
#include "core/voxel/voxel_format.h"

namespace prismcad {

/// Values are stable (they may be written to files): never reuse one.
enum class InputKind : int { VoxelGrid = 0, Mesh = 1, Step = 2 };

struct InputOptions {
  VoxelReadOptions voxel;            ///< limits and validation for voxel grids
  MeshReadOptions mesh;              ///< limits for mesh files
  int resolution = 64;               ///< voxels per axis when voxelizing a mesh or STEP solid
  std::optional<Box3d> bounds;       ///< voxelize into these world bounds instead of the canonical frame
  double margin = 2.0;               ///< canonical frame: empty voxels around the part, per side
  double step_relative_deflection = 0.001;  ///< STEP tessellation: chord error / bounding box diagonal
};

struct LoadedInput {
  std::string path;
  InputKind kind = InputKind::VoxelGrid;
  std::string format;                 ///< InputFormat::name
  Grid3f sdf;                         ///< signed distance, world units, negative inside
  bool from_occupancy = false;        ///< the grid came from occupancy (voxel files)
  TriMesh mesh;                       ///< the surface read or tessellated (meshes and STEP only)
  std::optional<double> solid_volume; ///< STEP: the B-Rep solid's volume (world units³)
  ReferenceSolid solid;               ///< STEP: the B-Rep solids (world units), for exact scoring
  std::vector<std::string> warnings;  ///< e.g. "mesh is not closed: 12 boundary edges (...)"
};

struct InputFormat {
  InputKind kind = InputKind::VoxelGrid;
  std::string name;  ///< "npy", "binvox", "vti", "stl-ascii", "stl-binary", "obj", "ply", "step"
};

/// The format of `path`, detected from its content (the extension only words the error).
Expected<InputFormat> detect_input_format(const std::string& path);

/// Reads any supported input as a signed distance grid. Errors name the file and the problem.
Expected<LoadedInput> load_input(const std::string& path, const InputOptions& options = {});

/// Writes a grid in the format named by the extension of `path` (.npy, .binvox, .vti), atomically.
/// .npy also gets a sidecar FILE.json with the grid's frame unless it is the bare frame (origin 0,
/// spacing 1), so reading it back gives the same world coordinates.
Status write_grid(const std::string& path, const Grid3f& sdf);

}  // namespace prismcad
