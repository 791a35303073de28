#pragma once
// Summary tables of evaluation records, like the paper's Table 1: per group of lines (all, per source,
// per rounding radius, and the subset whose ground truth has only axis-aligned sketch planes and at
// most three extrusions), the valid ratio, CAD IoU, voxel-model IoU and Chamfer distance as
// mean ± sd and median, then the time per solid and per stage.
//
// Which lines count where:
//   - inputs: every line of the group; input errors: lines whose input could not be loaded;
//   - valid: valid solids / lines that were reconstructed (inputs - input errors);
//   - CAD IoU and Chamfer: over valid solids (an invalid result has no solid to score);
//   - voxel IoU: over every line that has one (the network ran);
//   - time: over reconstructed lines.
// Then the metrics the field reports, per group (CAD-Recode, cadrille, the paper's Table 1):
//   - IR, the invalid ratio: lines without a valid solid / all lines of the group, whatever failed
//     (an input that fails to load counts); beside it the same without the lines whose part the
//     rounding removed entirely (rounded away: nothing was left to reconstruct);
//   - exact IoU (Boolean, in the source's units) over the lines whose ground truth is a solid: the
//     mean ± sd and median over valid solids, and the mean with every line without a valid solid
//     counted as 0 (a valid solid whose Booleans failed is left out of both and counted in the cause
//     table); groups with no such line say "no solid ground truth";
//   - CD x 10³ (median and mean over valid solids) and what it was measured against (the solid's
//     tessellation, the input mesh, or the target's marching cubes for grids and synthetic samples);
//   - voxel CAD IoU: cad_iou over valid solids, as in the first table;
// and a table of the lines without a valid solid by cause (eval_record.h kFailureCauses), with the
// valid lines whose scoring or exact IoU failed.
// Then, where any line has one, the design-intent score (core/eval/intent_score.h) per group, over the
// lines with an intent score (lines without one, e.g. grids, are left out; failures are misses):
// ground-truth circles found (all parts, and parts with at most 8 circles), cylindrical faces found,
// parts with the extrusion count right, multi-extrusion parts that come back with more than one,
// parts with the through-hole count right, equal circle pairs kept equal; each "found / total (%)".
// The text is a pure function of the records as a set: they are deduplicated and sorted first
// (results_file.h dedup_sorted), so a merge of shards prints exactly what one run over the same inputs
// would, timings aside (they are measured, and sit in their own section, after kTimingHeading).

#include <string>
#include <vector>

#include "core/eval/eval_record.h"

namespace prismcad {

/// The heading line that starts the timing section of summary_markdown().
inline constexpr const char* kTimingHeading = "Time per solid";

struct SampleStats {
  size_t n = 0;
  double mean = 0, sd = 0, median = 0;  ///< sd: sample standard deviation (n - 1); 0 for n < 2
};

/// Statistics of `values` (sorted internally, so the order of the input does not change the result).
SampleStats sample_stats(std::vector<double> values);

struct SummaryOptions {
  std::string title = "Evaluation";  ///< first line, a markdown heading "### title"
  int digits = 3;                    ///< decimals of IoU and Chamfer
};

/// The tables as markdown (see above).
std::string summary_markdown(const std::vector<EvalRecord>& records, const SummaryOptions& opt = {});

}  // namespace prismcad
