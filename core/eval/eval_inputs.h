#pragma once
// The inputs of an evaluation run: what the command line names (files and directories) expanded into
// a list of inputs, the (input, rounding radius) jobs, a deterministic shard of them, and each input
// loaded into the grids the evaluation needs.
//
// Kinds of input (detected from the path and the content, not trusted from the extension alone):
//   - a synthetic sample directory (`prismcad synth`: input.npy, target.npy, recipe.json; see
//     core/net/sample.h), its ground truth read from recipe.json;
//   - DeepCAD JSON or Fusion 360 Gallery reconstruction JSON (told apart by their top-level keys:
//     "sequence" / "timeline"), built with core/cad/sequence_build.h;
//   - any file core/input/load_input.h reads: STEP solids, meshes (STL, OBJ, PLY), voxel grids
//     (.npy, .binvox, .vti).
// Directories: a directory holding input.npy is a sample; any other directory expands to its entries
// in sorted name order, recursively: sample directories and files with a known extension (.json,
// .step, .stp, .npy, .binvox, .vti, .stl, .obj, .ply); hidden entries (a leading '.') are skipped, and
// so is FILE.json beside FILE.npy (a grid's frame sidecar). A file named explicitly is always an input.
//
// Frame: the grids are in the 64³ canonical frame (voxel units, origin 0, spacing 1), the frame the
// network works in: input SDF (rounded by the job's radius), unrounded target SDF and occupancy.
// Synthetic samples and imported JSON come in it; STEP and meshes are voxelized into it (load_input's
// canonical frame, values converted to voxels); other grids are resampled into it
// (core/voxel/normalize.h) unless they are already 64³ with origin 0 and spacing 1.
// Ground truth in the source's frame: DeepCAD / Fusion JSON and STEP keep their exact solid and its
// tessellation (millimetres), meshes their surface, each with `to_source`, the map from the canonical
// frame to the source's (x_source = offset + scale * x_canonical), so that a reconstruction made in the
// canonical frame can be moved onto the ground truth. Grids and synthetic samples have no solid.
//
// Fine input (EvalInputOptions::fine_resolution > 0, core/voxel/fine_occupancy.h), in the same
// canonical frame: at rounding 0, for DeepCAD / Fusion JSON, STEP and meshes the ground truth's
// surface at fine_resolution³ (core/mesh/fine_voxelize.h), for voxel files with more than 64 cells
// per axis their own cells (core/voxel/fine_grid.h fine_from_grid), for other grids and synthetic
// samples the trilinear inside of the 64³ SDF; at a radius r > 0 the trilinear inside of the rounded
// 64³ SDF (the input is the paper's rounded grid). A thin part at rounding 0 (fine_grid.h assess_thin;
// not for 64³ grids, which have nothing finer) gets its 64³ grid from the fine input (thin_part_grid):
// input and target are then that grid (the exact IoU against the solid is the measure that counts).
//
// Without a fine input, a part that nothing of is inside once voxelized at 64³ (thinner than a voxel)
// is an error whose message says it vanishes at voxelization (kVanishesAtVoxelization), at every
// radius; with one, such a part runs at rounding 0, and at r > 0 it is rounded away. A part that
// voxelizes but that the job's rounding removes entirely says "rounding by R voxels leaves nothing
// inside" (kRoundedAway). load_failure_cause tells the two apart from other load errors.

#include <memory>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/cad/solid_metrics.h"
#include "core/eval/intent_score.h"
#include "core/common/expected.h"
#include "core/common/mat3.h"
#include "core/input/load_input.h"
#include "core/mesh/tri_mesh.h"
#include "core/voxel/canonical_transform.h"
#include "core/voxel/fine_grid.h"
#include "core/voxel/fine_occupancy.h"
#include "core/voxel/grid.h"

namespace prismcad {

/// One (input, rounding radius) to evaluate.
struct EvalJob {
  std::string input;
  double round = 0;          ///< radius in voxels (the sample's own radius when !round_given)
  bool round_given = false;  ///< false: a synthetic sample is used as it is (its own rounding)
  /// --rotate SEED: the input's surface (CAD JSON, STEP, mesh) is turned by seeded_rotation(seed,
  /// input) (eval_rotation.h) before it is aligned (AlignMode::Auto) and voxelized, and the ground
  /// truth is turned alike. Grids and synthetic samples have no surface to turn: a load error.
  std::optional<uint64_t> rotate;
};

/// Expands command-line arguments into inputs (see above), in argument order, directories sorted.
/// Errors (Io) for an argument that does not exist; unreadable files are inputs (they fail later).
Expected<std::vector<std::string>> expand_inputs(const std::vector<std::string>& args);

/// True when `path` is a synthetic sample directory (holds input.npy).
bool is_sample_dir(const std::string& path);

/// Jobs for `inputs` x `rounds`, input by input. No radii: one job per input, at the sample's own
/// radius (recipe.json "rounding_radius", 0 when absent or unreadable) or 0 for other inputs.
std::vector<EvalJob> make_jobs(const std::vector<std::string>& inputs, const std::vector<double>& rounds);

/// "i/N" -> (i, N), 0 <= i < N. Error (InvalidValue) names the text.
Expected<std::pair<int, int>> parse_shard(const std::string& text);

/// Every input whose position in `inputs` is i modulo N (so the N shards partition the inputs).
std::vector<std::string> shard_inputs(const std::vector<std::string>& inputs, int index, int count);

/// An input loaded for evaluation: grids in the canonical frame (see above) and what the ground truth
/// says about the part.
struct EvalInput {
  std::string source;       ///< "synthetic", "deepcad", "fusion", "step", "mesh", "voxel"
  Grid3f input_sdf;         ///< 64³, voxel units, rounded by the job's radius
  Grid3f target_sdf;        ///< unrounded, same frame
  Grid3u8 target;           ///< target_sdf < 0
  std::string gt_recipe;    ///< synthetic samples: the recipe id
  std::optional<int> gt_extrusions;      ///< extrusions of the ground truth, where known
  std::optional<bool> gt_axis_aligned;   ///< every sketch plane normal to a world axis, where known
  std::vector<std::string> warnings;
  std::string ground_truth = "grid";    ///< "solid" (gt_solid set), "mesh" (gt_surface only) or "grid"
  ReferenceSolid gt_solid;              ///< JSON and STEP: the exact ground-truth solid, source units
  TriMesh gt_surface;                   ///< JSON and STEP: gt_solid's tessellation; meshes: the mesh
  CanonicalTransform to_source;         ///< canonical -> source frame (identity for grids)
  std::shared_ptr<const FineOccupancy> fine;  ///< the fine input (see above), or null
  bool thin = false;                    ///< the 64³ grid was made from the fine input (a thin part)
  /// DeepCAD / Fusion JSON: the design intent of the ground truth (intent_score.h), in gt_solid's
  /// frame; absent for every other input, and when the B-rep cannot be analysed (a warning says so).
  std::optional<IntentTruth> intent_truth;
  /// Rotated jobs (EvalJob::rotate): the turn applied (true frame -> turned input, about the ground
  /// truth's box centre), the alignment of the turned input and its angular error (eval_rotation.h).
  /// The ground truth (gt_solid, gt_surface) and to_source are then in the turned pose.
  std::optional<Mat3d> rotation;
  InputAlignment alignment;
  std::optional<double> align_error_degrees;
  /// Ground truth says: axis-aligned sketch planes and at most three extrusions.
  bool in_subset() const { return gt_axis_aligned.value_or(false) && gt_extrusions && *gt_extrusions <= 3; }
};

struct EvalInputOptions {
  int resolution = 64;   ///< canonical grid size (the network's)
  double margin = 2.0;   ///< canonical frame margin, voxels per side (as import and synth)
  int threads = 1;       ///< voxelization threads
  int fine_resolution = 256;  ///< fine input cells per axis (see above); 0: none, the behaviour before it
  ThinPartOptions thin;       ///< when a part is thin and how its 64³ grid is made
  /// CAD JSON, STEP and meshes: Auto turns the part into its own frame before voxelizing, as
  /// `prismcad reconstruct` does by default (the result is scored back in the part's pose; the default
  /// of `prismcad eval --align`); None keeps the file's frame. Rotated jobs are always aligned. Grids
  /// keep their frame either way.
  AlignMode align = AlignMode::None;
};

/// The source of an input that could not be loaded, for its line's label: "synthetic", "step", "mesh",
/// "voxel" or "file" from the path; a .json file is "deepcad" or "fusion" when its content says so (the
/// top-level keys "sequence" / "timeline" as load_eval_input tells them apart, or, for text that does not
/// parse, those keys appearing in it), else "json" (also for a file over 64 MiB, not read again).
std::string input_source_guess(const std::string& path);

/// Phrases of the load errors load_failure_cause recognises (see above).
inline constexpr const char* kVanishesAtVoxelization = "vanishes at voxelization";
inline constexpr const char* kRoundedAway = "leaves nothing inside";

/// The failure cause (eval_record.h) of a load error: "voxelization", "rounded_away" or "load".
std::string load_failure_cause(const std::string& message);

/// What a DeepCAD / Fusion JSON file's sequence says about the part without building it: its extrude
/// features and whether every sketch plane is normal to a world axis; false (nothing set) for a file
/// that is not such JSON. For lines whose part voxelized to nothing or was rounded away, so that they
/// still count in the axis-aligned subset their ground truth belongs to.
bool cad_json_ground_truth(const std::string& path, std::optional<int>* extrusions, std::optional<bool>* axis_aligned);

/// The design intent of a DeepCAD / Fusion JSON file's ground truth (parsed and built again), for lines
/// whose part voxelized to nothing or was rounded away: they are misses of that truth. Absent for a
/// file that is not such JSON or does not build.
std::optional<IntentTruth> cad_json_intent_truth(const std::string& path);

/// Loads the job's input (see above). Errors name the file and the stage: unreadable, truncated or
/// NaN grids, JSON that is neither format or cannot be built, a STEP without a solid, a part that
/// vanishes at voxelization, a part that the rounding removes entirely.
Expected<EvalInput> load_eval_input(const EvalJob& job, const EvalInputOptions& opt = {});

}  // namespace prismcad
