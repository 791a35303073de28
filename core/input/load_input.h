#pragma once
// The input loader: any file a user may open — a voxel grid (.npy, .binvox, .vti), a mesh (STL, OBJ,
// PLY) or a STEP solid — read into a signed distance grid, with the format detected from the content.
//
// Voxel grids keep their own frame (see core/voxel/grid.h and the sidecar rules in npy_io.h). Meshes
// and STEP solids are voxelized: into explicit world bounds when given (so two models can share one
// grid), otherwise into the canonical frame (res³, the part centred, its longest side spanning
// res - 2 * margin voxels), the grid's origin and spacing then being world coordinates.
//
// Alignment (InputOptions::align, meshes and STEP only, canonical frame only): a part lying at an
// angle would voxelize into a staircase that no axis-aligned recipe fits. With AlignMode::Auto the
// part's principal frame (core/align/principal_frame.h) is found from its surface and, when it is
// at least min_align_degrees from the identity, the mesh is rotated into it (about the centre of
// its bounding box) before voxelizing; AlignMode::Given applies a rotation the caller chose. The
// grid then holds the aligned part: its origin and spacing are coordinates of the aligned frame, and
// LoadedInput::alignment says how to turn it back (aligned_to_input, input_transform). `mesh`,
// `solid` and `solid_volume` stay in the input's pose. A mesh voxelized into explicit bounds is never
// rotated. Voxel grids keep the file's frame unless InputOptions::align_grids is set: then the frame
// is found (Auto) on the grid's marching-cubes surface (core/mesh/marching_cubes.h, smoothed as a
// mesh's when its normals scatter) and the grid is resampled into it (trilinear, same spacing, over
// the aligned surface's box plus `margin` voxels), so the grid's origin and spacing are coordinates
// of the aligned frame, as for a mesh. LoadedInput::mesh stays empty for grids.
//
// Fine input (InputOptions::fine_resolution > 0, the default 256; 0 = off, the behaviour before it):
// when the input goes into the canonical frame (no `bounds`), load_input also makes the network's 64³
// canonical grid (LoadedInput::canonical, to_canonical of `sdf`) and the fine input in the same frame
// (LoadedInput::fine, core/voxel/fine_occupancy.h): for meshes and STEP the (aligned) surface's inside
// at fine_resolution³ (core/mesh/fine_voxelize.h); for voxel files with more than 64 cells along some
// axis their own cells resampled into the canonical frame, for others the trilinear inside of the 64³
// SDF (core/voxel/fine_grid.h). A thin part (fine_grid.h assess_thin: nothing inside at 64³, a side
// under 3 voxels, or most of its volume lost) then gets a 64³ grid made from the fine input
// (thin_part_grid, InputOptions::thin), and `sdf` is that grid in world units, so a mesh or STEP with a
// solid never ends with "nothing inside". Use canonical_grid() to get the network's grid either way.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/cad/solid_metrics.h"
#include "core/common/expected.h"
#include "core/common/mat3.h"
#include "core/mesh/mesh_io.h"
#include "core/mesh/tri_mesh.h"
#include "core/voxel/fine_grid.h"
#include "core/voxel/fine_occupancy.h"
#include "core/voxel/normalize.h"
#include "core/voxel/canonical_transform.h"
#include "core/voxel/grid.h"
#include "core/voxel/voxel_format.h"

namespace prismcad {

/// Values are stable (they may be written to files): never reuse one.
enum class InputKind : int { VoxelGrid = 0, Mesh = 1, Step = 2 };

/// How a mesh or STEP input is turned before voxelizing. Values are stable: never reuse one.
enum class AlignMode : int {
  None = 0,   ///< voxelize in the input's pose (the default of the library; grids always)
  Auto = 1,   ///< the part's principal frame (core/align), when it is at least min_align_degrees away
  Given = 2,  ///< InputOptions::rotation (input -> aligned, about the bounding-box centre)
};

/// "none", "auto", "given".
const char* align_mode_name(AlignMode m);

/// An --align value: "auto", "none", 9 numbers (a rotation matrix, row-major, input -> aligned) or 4
/// numbers "ax,ay,az,degrees" (axis-angle, right-handed), separated by commas or spaces. A matrix
/// must be a proper rotation within 1e-6 (it is then re-orthonormalized). `rotation` gets the matrix
/// for Given.
Expected<AlignMode> parse_align(const std::string& text, Mat3d* rotation);

struct InputOptions {
  VoxelReadOptions voxel;            ///< limits and validation for voxel grids
  MeshReadOptions mesh;              ///< limits for mesh files
  int resolution = 64;               ///< voxels per axis when voxelizing a mesh or STEP solid
  std::optional<Box3d> bounds;       ///< voxelize into these world bounds instead of the canonical frame
  double margin = 2.0;               ///< canonical frame: empty voxels around the part, per side
  double step_relative_deflection = 0.001;  ///< STEP tessellation: chord error / bounding box diagonal
  AlignMode align = AlignMode::None;  ///< meshes and STEP without `bounds`: turn into the part's frame
  /// Voxel grids follow `align` only when this is set (a bare 64³ grid is usually in its own frame
  /// already, so `prismcad reconstruct` sets it only for an --align given on the command line): the
  /// frame is found on the grid's marching-cubes surface and the grid is resampled into it.
  bool align_grids = false;
  Mat3d rotation;                     ///< AlignMode::Given: input -> aligned (a proper rotation)
  /// AlignMode::Auto: a frame closer than this to the identity is noise, the input is not rotated.
  double min_align_degrees = 0.1;
  /// AlignMode::Auto: when less of the surface than this agrees with the frame found (scan noise on
  /// small triangles scatters the normals), the frame is found again on a copy smoothed by
  /// smooth_rounds of Taubin smoothing, and kept if more of that copy agrees. 0 rounds: never.
  double smooth_below_share = 0.3;
  int smooth_rounds = 10;
  /// Fine input cells per axis (a multiple of 64; 0: no fine input, no thin-part grid). See above.
  int fine_resolution = 256;
  /// Without a fine input: a mesh or STEP that voxelizes to nothing inside is not an error (the caller
  /// makes its own fine input from `mesh`, as the evaluation does); `sdf` then has nothing inside.
  bool keep_empty = false;
  ThinPartOptions thin;  ///< when a part is thin, and how its 64³ grid is made (core/voxel/fine_grid.h)
};

/// What the alignment stage did. Without a rotation (`rotated` false) the grid is in the input's
/// pose and aligned_to_input() is the identity.
struct InputAlignment {
  AlignMode mode = AlignMode::None;  ///< as asked (Given and Auto may still leave `rotated` false)
  bool rotated = false;              ///< the mesh was turned before voxelizing
  Mat3d rotation;                    ///< input -> aligned, about `centre` (identity when not rotated)
  Vec3d centre{0, 0, 0};             ///< input bounding-box centre (world units)
  double angle_degrees = 0;          ///< angle of the frame found (Auto) or given, even when below the threshold
  double agreeing_share = -1;        ///< Auto: area share whose normal agrees with the frame; -1 otherwise
  std::string method;                ///< Auto: frame_method_name ("normals", "inertia", "identity")
  int found_axes = 0;                ///< Auto: axes found from the part itself (principal_frame.h)
  bool smoothed = false;             ///< Auto: the frame came from the smoothed copy (noisy input)
  double ms = 0;                     ///< time of finding the frame and turning the mesh

  /// Aligned frame -> input pose: q -> centre + Rᵀ (q - centre), as a CanonicalTransform (scale 1).
  CanonicalTransform aligned_to_input() const;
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
  InputAlignment alignment;           ///< the frame `sdf` is in relative to the input's pose
  /// With a fine input (see above): the network's 64³ grid and its canonical -> grid transform.
  std::optional<CanonicalGrid> canonical;
  /// The fine input in `canonical`'s frame, or null (fine_resolution 0, explicit bounds).
  std::shared_ptr<const FineOccupancy> fine;
  ThinAssessment thin;                ///< whether `canonical` was made from the fine input, and why
  double fine_ms = 0;                 ///< time of the fine input and the thin-part grid
};

/// The network's 64³ canonical grid of a loaded input: `canonical` when load_input made it, else
/// to_canonical(input.sdf) (the behaviour without a fine input). Errors name the file.
Expected<CanonicalGrid> canonical_grid(const LoadedInput& input);

/// The map from the canonical frame to the input's pose: `canonical_to_grid` (to_canonical's
/// transform of input.sdf) followed by the alignment's way back. Give this to the reconstruction so
/// every output (solid, model JSON, FreeCAD script) lies where the input did.
CanonicalTransform input_transform(const LoadedInput& input, const CanonicalTransform& canonical_to_grid);

struct InputFormat {
  InputKind kind = InputKind::VoxelGrid;
  std::string name;  ///< "npy", "binvox", "vti", "stl-ascii", "stl-binary", "obj", "ply", "step"
};

/// The format of `path`, detected from its content (the extension only words the error).
Expected<InputFormat> detect_input_format(const std::string& path);

/// Reads any supported input as a signed distance grid. Errors name the file and the problem.
Expected<LoadedInput> load_input(const std::string& path, const InputOptions& options = {});

/// The alignment and voxelization of load_input for a surface already in memory: `in` holds path,
/// kind (Mesh or Step), format and mesh (and for STEP the solid); its alignment, sdf and warnings are
/// set as load_input sets them. For callers that change the surface first (the rotated evaluation,
/// core/eval). Errors as load_input's.
Status voxelize_surface(LoadedInput& in, const InputOptions& options);

/// Writes a grid in the format named by the extension of `path` (.npy, .binvox, .vti), atomically.
/// .npy also gets a sidecar FILE.json with the grid's frame unless it is the bare frame (origin 0,
/// spacing 1), so reading it back gives the same world coordinates.
Status write_grid(const std::string& path, const Grid3f& sdf);

}  // namespace prismcad
