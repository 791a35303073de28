#pragma once
// prismcad eval --gallery DIR [--gallery-n N]: pictures of the worst results of an evaluation, to see
// what goes wrong. The N valid results with the lowest exact IoU (lines without one: their voxel CAD
// IoU; an exact IoU counts before a voxel one of the same value) are reconstructed again with the same
// options (the pipeline is deterministic for a given input and options) and drawn as one PNG each: the
// target (marching cubes of the unrounded 64³ target) on the left, the result's tessellation on the
// right, with the same camera (an iso view framing both), headless (EGL, Mesa's llvmpipe when there is
// no GPU). Every line without a valid solid is listed too, with its cause and error; the first N of
// them whose input loads get a picture of the target (and of the input after rounding) beside the
// blank where the result would be. DIR/index.md holds the tables (input, radius, exact IoU, voxel CAD
// IoU, CD x 10³, chosen recipe, cause, error) and links to the images. GL stays in app/ and render/.

#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/eval/eval_job.h"
#include "core/eval/eval_record.h"

namespace prismcad::app {

struct GalleryOptions {
  std::string dir;      ///< output folder (created)
  int n = 12;           ///< worst valid results drawn, and failures drawn
  int image_size = 384; ///< pixels of each half (the PNG is 2 x size wide)
  std::string backend;  ///< GL backend; empty: the first headless one compiled in
};

struct GalleryReport {
  int images = 0;       ///< PNGs written
  int listed = 0;       ///< lines in index.md
  std::vector<std::string> notes;  ///< re-runs that differ from their line, images that could not be made
};

/// Writes the gallery of `records` (see above). `reconstructor` re-runs the selected lines with `opt`.
/// Errors: the folder or index.md cannot be written, no GL context can be made.
Expected<GalleryReport> write_eval_gallery(const std::vector<EvalRecord>& records, const Reconstructor& reconstructor,
                                           const EvalJobOptions& opt, const GalleryOptions& gallery);

}  // namespace prismcad::app
