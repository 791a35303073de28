#pragma once
// Model: one opened input as the document holds it — the signed distance grid read (or voxelized) from
// the file, the surface the viewer shows, the network's 64³ grid's surface and the fine input, immutable
// once loaded (shared between undo states).
//
// Surfaces. `surface` is the fine surface, what the viewer shows as the target: with a fine input
// (fine_resolution > 0), for a mesh or STEP its own triangles turned into the aligned frame (creases
// split, so flat faces shade flat), for a voxel grid the marching cubes of its own grid (a 256³ file at
// 256³). `network_surface` is the marching cubes of the 64³ grid the network reads (the voxelized mesh
// or thin-part grid in world units, or the canonical 64³ resample of a larger grid), the viewer's
// "network grid 64³" toggle. Without a fine input (fine_resolution 0) both are the marching cubes of
// `sdf`, as before the fine input existed.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/common/progress.h"
#include "core/common/vec.h"
#include "core/input/load_input.h"
#include "core/mesh/tri_mesh.h"
#include "core/voxel/fine_occupancy.h"
#include "core/voxel/grid.h"
#include "core/voxel/normalize.h"

namespace prismcad {

struct Model {
  uint64_t id = 0;               ///< unique per load within a Document (cache keys)
  std::string path;
  std::string format;            ///< "npy", "binvox", "vti", "stl", "obj", "ply", "step"
  InputKind kind = InputKind::VoxelGrid;
  Grid3f sdf;                    ///< signed distance, the aligned frame (the grid's world frame), negative inside
  TriMesh surface;               ///< the fine surface (see above), the frame of sdf
  TriMesh network_surface;       ///< the network's 64³ grid's marching cubes (see above), same frame
  std::string surface_label;     ///< what `surface` is: "mesh, 12404 triangles", "256x256x256 grid", ...
  /// Meshes and STEP with a fine input: their own triangles in the frame of sdf (`surface` before the
  /// creases were split), for the exact deviation (core/document/deviation_target.h); else null.
  std::shared_ptr<const TriMesh> aligned_mesh;
  int fine_resolution = 0;       ///< of the fine input (0: none), InputOptions::fine_resolution it was opened with
  Box3d bounds;                  ///< of network_surface (of the grid when empty): what "fit" frames
  std::vector<std::string> warnings;
  /// The network's 64³ canonical grid and the fine input in its frame, when load_input made them
  /// (core/input/load_input.h: fine_resolution > 0); the head stage then uses these instead of
  /// resampling `sdf`.
  std::optional<CanonicalGrid> canonical;
  std::shared_ptr<const FineOccupancy> fine;
  /// The frame `sdf` is in relative to the input's pose (core/input load_input.h): the viewer shows
  /// the part in it, exports are turned back by alignment.aligned_to_input().
  InputAlignment alignment;
  /// Meshes and STEP: the input's surface in its own pose, shared by every re-alignment of it (a frame
  /// edit voxelizes it again); null for voxel grids.
  std::shared_ptr<const LoadedInput> source;
};

/// Reads `path` with the input loader (core/input) and extracts its surface. Reports to and polls
/// `progress`; errors name the file (ErrorKind::Cancelled when cancelled). `input` says how meshes and
/// STEP are aligned (the Document opens them with AlignMode::Auto, voxel grids keep their frame).
Expected<std::shared_ptr<const Model>> load_model(const std::string& path, uint64_t id, const Progress& progress,
                                                  const InputOptions& input = {});

/// The same input aligned again (`input.align`, `input.rotation`: a frame edit) as a new Model with
/// id `id`. Error (InvalidValue) for a voxel grid (no surface of its own to turn).
Expected<std::shared_ptr<const Model>> realign_model(const Model& model, const InputOptions& input, uint64_t id,
                                                     const Progress& progress);

/// The same input with another fine resolution (`fine`: 0 or a multiple of 64) as a new Model with id
/// `id`, in the same frame: a mesh or STEP is voxelized again from its surface (the alignment kept), a
/// voxel grid is read again from its file. Errors name the file (a grid file that is gone, a bad value).
Expected<std::shared_ptr<const Model>> refine_model(const Model& model, int fine, uint64_t id, const Progress& progress);

/// Extensions the loader opens (lower case, with the dot): .npy .binvox .vti .stl .obj .ply .step .stp .json
const std::vector<std::string>& supported_extensions();

}  // namespace prismcad
