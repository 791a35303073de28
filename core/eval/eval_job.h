#pragma once
// Evaluating one job end to end (paper section 5): load the input (eval_inputs.h), reconstruct it
// (core/infer/reconstruct.h, canonical frame, identity transform, so the solid comes back in voxel
// units of the target's frame), and score the result against the unrounded target:
//   - valid: the Reconstructor made a valid solid (BRepCheck);
//   - cad_iou: the solid tessellated (core/cad/cad_export.h) and voxelized at the target's voxel
//     centres, IoU with the target occupancy;
//   - voxel_iou: the chosen (head, orientation) pair's φ < 0, mapped back to the input frame, IoU with
//     the target occupancy;
//   - chamfer: between the tessellation and the target's marching-cubes surface, in units of the
//     target's bounding box diagonal (metrics.h).
// Timings (milliseconds): load, the Reconstructor's stages (network, loops, retrieval, fit, cad),
// reconstruct (its total) and score. Never fails: a failure is a record with stage and error.

#include "core/eval/eval_inputs.h"
#include "core/eval/eval_record.h"
#include "core/eval/metrics.h"
#include "core/infer/reconstruct.h"

namespace prismcad {

struct EvalJobOptions {
  ReconstructOptions reconstruct;  ///< the pipeline's options (defaults: as `prismcad reconstruct`)
  ChamferOptions chamfer;          ///< surface samples per side, seed
  EvalInputOptions input;          ///< canonical resolution and margin, voxelization threads
};

/// Scores a reconstruction of `in` into `rec` (valid, cad_iou, voxel_iou, chamfer, recipe, orientation,
/// and stage/error when the solid is missing or cannot be scored).
void score_reconstruction(const ReconstructResult& r, const EvalInput& in, const EvalJobOptions& opt, EvalRecord& rec);

/// Loads, reconstructs and scores one job (see above).
EvalRecord evaluate_job(const Reconstructor& reconstructor, const EvalJob& job, const EvalJobOptions& opt = {});

}  // namespace prismcad
