#pragma once
// The rotated evaluation (`prismcad eval --rotate SEED`): every input turned by a random rotation
// before it is voxelized, to measure how well the alignment stage (core/align, core/input
// load_input's AlignMode::Auto) brings a part in an arbitrary pose back to a frame the recipes fit.
//
// Rotation: uniformly distributed over SO(3) (Shoemake's unit quaternion from three uniforms), a pure
// function of the seed and the input's file name (not its directory, not the order of the run), so
// shards, resumed runs and the same part in another folder get the same turn. It turns the part about
// the centre of its bounding box: p' = c + R (p - c).
//
// Angular error of a found frame: the found rotation F maps the turned input to the aligned frame, so
// F R is a symmetry of the part's frame when the frame is the part's own (unturned) one. A box frame
// has 24 proper symmetries (axis permutations with sign flips, determinant +1), any of which is an
// equally correct answer; the error is the smallest rotation angle of Sᵀ F R over those 24 S, in
// degrees, in [0, 62.8] (the largest distance of any rotation from the octahedral group).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/mat3.h"
#include "core/eval/eval_record.h"

namespace prismcad {

/// The rotation of input `name` under `seed` (see above); `name` is reduced to its file name.
Mat3d seeded_rotation(uint64_t seed, const std::string& name);

/// The 24 proper rotations that permute the axes and flip their signs, the identity first.
const std::array<Mat3d, 24>& box_symmetries();

/// The angular error in degrees of `found` (turned input -> aligned) against `turn` (true frame ->
/// turned input), modulo box_symmetries (see above).
double frame_error_degrees(const Mat3d& found, const Mat3d& turn);

/// The table section of turned lines (summary_table.h appends it when there are any), per seed, over
/// the (input, round) lines that also have an unturned line in `records` (a --merge of the two runs):
/// exact IoU turned and unturned (mean with a line without a valid solid counted as 0, and median
/// over valid solids), and the angular error (median, 90th percentile, share within 1°) over the
/// turned lines whose ground truth has only axis-aligned sketch planes (the others have no box frame
/// to find) and over all. Empty when no line is turned. `records` must be deduplicated.
std::string rotation_summary_markdown(const std::vector<EvalRecord>& records, int digits = 3);

}  // namespace prismcad
