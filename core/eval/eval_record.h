#pragma once
// EvalRecord: the result of evaluating one (input, rounding radius), and its JSONL form, one JSON
// object per line, so that a results file can be appended to, resumed, sharded and merged.
//
// Line fields (a field that does not apply is null or absent; readers ignore fields they do not know):
//   input        the input's path as listed (a file, or a synthetic sample directory)
//   round        rounding radius in voxels applied to (or, for a synthetic sample used as is, carried by)
//                the input SDF
//   source       "synthetic", "deepcad", "fusion", "step", "voxel" or "mesh"
//   valid        a valid solid was made (BRepCheck)
//   cad_iou      IoU of the solid's occupancy against the unrounded target, same frame (valid only),
//                sampled at the 64³ voxel centres ("voxel CAD IoU")
//   voxel_iou    IoU of the chosen pair's φ < 0 against the target
//   chamfer      Chamfer distance, units of the target's bounding box diagonal (valid only)
//   ground_truth what the input's ground truth is: "solid" (DeepCAD / Fusion JSON, STEP), "mesh"
//                (STL, OBJ, PLY) or "grid" (voxel files, synthetic samples)
//   exact_iou    V(result ∩ truth) / V(result ∪ truth) from OCCT Booleans, in the source's units
//                (core/cad/solid_metrics.h); null where the ground truth is no solid or the Booleans
//                failed (exact_error then says why; the line is not a failure)
//   cd           CAD-Recode / cadrille Chamfer distance (core/eval/metrics.h point_chamfer_distance:
//                unit-cube normalised by the ground truth, 8,192 points, squared, both directions summed)
//   cd_reference the surface cd was measured against: "solid" (the ground-truth B-rep's tessellation),
//                "mesh" (the input mesh) or "marching_cubes" (the target grid's surface, voxel inputs)
//   failure      the cause of a line without a valid solid, one of kFailureCauses (see below); absent
//                when a valid solid was made. Lines written before the field existed get it from stage
//                and error (failure_cause)
//   seconds      wall time of the whole evaluation of this line (load, reconstruct, score)
//   timings      milliseconds: load, network, loops, retrieval, fit, cad, reconstruct, score
//   recipe       the chosen head's recipe id (A..R); orientation: its index into all_orientations()
//   gt_recipe, gt_extrusions, gt_axis_aligned  what the ground truth says, where it says it
//   subset       ground truth with only axis-aligned sketch planes and at most three extrusions
//   fillet_radius, fillets  with --fillets: the rounding radius estimated from the input (voxels; 0
//                when the input shows none) and the edges filleted; the scores are of the filleted solid
//   thin         written only when true: a thin part whose 64³ grid was made from the fine input
//                (eval_inputs.h)
//   polygons     written only when some: the result's free-form polygon sketches
//                (core/infer/polygon_sketch.h)
//   intent       the design-intent score (core/eval/intent_score.h), only for inputs whose ground truth
//                has curves (DeepCAD / Fusion JSON): an object of counts, gt_circles / circles (found),
//                gt_cylinders / cylinders, gt_extrusions / extrusions, gt_holes / holes (through holes),
//                gt_equal_pairs / equal_pairs (kept); a line without a valid solid has found = 0 and
//                extrusions, holes null
//   rotate       --rotate: the seed the input was turned by (eval_rotation.h); absent for unturned lines
//   rotation     --rotate: the turn, 9 numbers row-major (true frame -> turned input)
//   align_error  --rotate: angular error of the frame found, degrees, modulo the box frame's symmetries
//   align_angle, align_method, align_axes  --rotate: the angle of the frame found, how it was found and
//                how many of its axes came from the part (load_input's InputAlignment)
//   stage, error where it failed ("input", "reconstruct", "score") and why; a reconstruction that ran
//                but made no valid solid has stage "reconstruct" and the pipeline's last repair note
//
// Keys: a line is identified by (input, round, rotate); round is compared after rounding to 1e-6
// voxels, and a turned line (rotate set) never replaces an unturned one of the same input.
//
// Failure causes: "load" (the input cannot be read or its ground truth built), "voxelization" (the
// part is thinner than a voxel at 64³: nothing of it is inside at voxelization, whatever the radius),
// "rounded_away" (the rounding by the line's radius removes every inside voxel of a part that
// voxelizes), "network" (no (head, orientation) pair decodes a loop in every extrusion), "fit" (no
// template fits a decoded loop), "cad" (a model was made but no valid solid), "timeout" (the
// reconstruction ran past --timeout), "score" (scoring failed), "internal" (the evaluator threw).

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "core/common/expected.h"

namespace prismcad {

/// The design-intent counts of one line (core/eval/intent_score.h): ground-truth items and how many came
/// back. Result counts are absent for a line without a valid solid (a failure misses everything).
struct IntentScore {
  int gt_circles = 0, circles = 0;        ///< ground-truth circles, found
  int gt_cylinders = 0, cylinders = 0;    ///< ground-truth cylindrical faces (merged), found
  int gt_extrusions = 0;
  std::optional<int> extrusions;          ///< the result's extrusions
  std::optional<int> gt_holes, holes;     ///< through holes (genus) of the truth and of the result
  int gt_equal_pairs = 0, equal_pairs = 0;  ///< equal ground-truth circle pairs, kept equal
  /// Where the missed ground-truth circles went (intent_score.h): a result circle nearby at the wrong
  /// size or place; a loop of another shape at the circle's place; nothing there. A line without a
  /// valid solid counts none of them (its misses are gt_circles - circles).
  int missed_off = 0, missed_shape = 0, missed_none = 0;
  /// Of missed_none: the circles along whose normal the result has no extrusion at all (a side hole of
  /// a part the result extrudes along another axis only); the rest of missed_none lie on a plane the
  /// result does extrude along (a hole too small for its profile, a blind hole).
  int missed_axis = 0;
};

struct EvalRecord {
  std::string input;
  double round = 0;
  std::string source;
  bool valid = false;
  std::optional<double> cad_iou, voxel_iou, chamfer;
  double seconds = 0;
  std::map<std::string, double> timings_ms;  ///< stage name -> milliseconds
  std::string recipe;                        ///< chosen recipe id, empty when none
  int orientation = -1;
  int polygons = 0;                          ///< polygon sketches in the result
  std::string gt_recipe;
  std::optional<int> gt_extrusions;
  std::optional<bool> gt_axis_aligned;
  bool subset = false;
  bool thin = false;  ///< the 64³ grid was made from the fine input (eval_inputs.h)
  std::string stage;  ///< empty when nothing failed
  std::string error;  ///< empty when nothing failed
  std::string ground_truth;            ///< "solid", "mesh", "grid"; empty when unknown
  std::optional<double> exact_iou;     ///< exact Boolean IoU (solid ground truth, valid result)
  std::string exact_error;             ///< why exact_iou is missing for a valid result with a solid truth
  std::optional<double> cd;            ///< CAD-Recode Chamfer distance (normalised units², not x 10³)
  std::string cd_reference;            ///< "solid", "mesh", "marching_cubes"
  std::string failure;                 ///< a kFailureCauses entry, empty for a valid solid
  std::optional<double> fillet_radius; ///< --fillets: estimated rounding radius, voxels (0: none shown)
  int fillets = 0;                     ///< --fillets: edges filleted
  std::optional<IntentScore> intent;   ///< design intent (ground truth with curves only)
  std::optional<uint64_t> rotate;      ///< --rotate seed (turned lines only)
  std::optional<std::array<double, 9>> rotation;  ///< the turn, row-major (turned lines only)
  std::optional<double> align_error;   ///< degrees (turned lines only)
  std::optional<double> align_angle;   ///< degrees (turned lines only)
  std::string align_method;            ///< turned lines only
  std::optional<int> align_axes;       ///< turned lines: axes found from the part (3 box, 1 cylinder)

  /// True when the input could not be loaded (nothing was reconstructed).
  bool input_failed() const { return stage == "input"; }
};

/// The failure causes, in table order (see above).
inline constexpr const char* kFailureCauses[] = {"load", "voxelization", "rounded_away", "network", "fit",
                                                 "cad",  "timeout",      "score",        "internal"};

/// The cause of a line without a valid solid: `failure` when set, else derived from stage and error
/// (lines of older files); empty for a valid line.
std::string failure_cause(const EvalRecord& r);

/// The ground truth kind of a source label: "solid" for deepcad, fusion, step and json (a CAD JSON that
/// did not load), "mesh" for mesh, "grid" for synthetic and voxel, empty otherwise.
std::string ground_truth_of_source(const std::string& source);

/// "input\tround" with the radius printed to 1e-6 voxels (and "\trotate SEED" for a turned line):
/// the identity of a line.
std::string record_key(const std::string& input, double round, const std::optional<uint64_t>& rotate = std::nullopt);
inline std::string record_key(const EvalRecord& r) { return record_key(r.input, r.round, r.rotate); }

/// One line of JSON (no newline).
std::string record_to_json_line(const EvalRecord& r);

/// Parses one line. Errors (Format) for text that is not a JSON object with at least input and round.
Expected<EvalRecord> record_from_json_line(const std::string& line);

}  // namespace prismcad
