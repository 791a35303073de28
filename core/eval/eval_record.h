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
//   cad_iou      IoU of the solid's occupancy against the unrounded target, same frame (valid only)
//   voxel_iou    IoU of the chosen pair's φ < 0 against the target
//   chamfer      Chamfer distance, units of the target's bounding box diagonal (valid only)
//   seconds      wall time of the whole evaluation of this line (load, reconstruct, score)
//   timings      milliseconds: load, network, loops, retrieval, fit, cad, reconstruct, score
//   recipe       the chosen head's recipe id (A..R); orientation: its index into all_orientations()
//   gt_recipe, gt_extrusions, gt_axis_aligned  what the ground truth says, where it says it
//   subset       ground truth with only axis-aligned sketch planes and at most three extrusions
//   stage, error where it failed ("input", "reconstruct", "score") and why; a reconstruction that ran
//                but made no valid solid has stage "reconstruct" and the pipeline's last repair note
//
// Keys: a line is identified by (input, round); round is compared after rounding to 1e-6 voxels.

#include <map>
#include <optional>
#include <string>

#include "core/common/expected.h"

namespace prismcad {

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
  std::string gt_recipe;
  std::optional<int> gt_extrusions;
  std::optional<bool> gt_axis_aligned;
  bool subset = false;
  std::string stage;  ///< empty when nothing failed
  std::string error;  ///< empty when nothing failed

  /// True when the input could not be loaded (nothing was reconstructed).
  bool input_failed() const { return stage == "input"; }
};

/// "input\tround" with the radius printed to 1e-6 voxels: the identity of a line.
std::string record_key(const std::string& input, double round);
inline std::string record_key(const EvalRecord& r) { return record_key(r.input, r.round); }

/// One line of JSON (no newline).
std::string record_to_json_line(const EvalRecord& r);

/// Parses one line. Errors (Format) for text that is not a JSON object with at least input and round.
Expected<EvalRecord> record_from_json_line(const std::string& line);

}  // namespace prismcad
