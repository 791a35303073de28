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
