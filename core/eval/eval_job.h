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
//     target's bounding box diagonal (metrics.h);
//   - exact_iou (inputs whose ground truth is a solid: DeepCAD / Fusion JSON, STEP): the solid moved
//     from the canonical frame to the source's by the input's to_source (the transform that took the
//     ground truth into the canonical frame, inverted), then V(∩) / V(∪) with the ground-truth solid by
//     OCCT Booleans (core/cad/solid_metrics.h), in the source's units; a Boolean failure leaves it null
//     and says why in exact_error;
//   - cd: the CAD-Recode / cadrille Chamfer distance (metrics.h point_chamfer_distance) in the source's
//     frame, against the ground truth's tessellation (solids), the input mesh (meshes) or, for grids
//     and synthetic samples, which have no solid, the target's marching-cubes surface (cd_reference).
//   - intent (inputs whose ground truth has curves: DeepCAD / Fusion JSON): the design-intent score
//     (intent_score.h), the model's sketches and the solid moved by to_source against the sequence's
//     curves and the ground-truth B-rep; a line without a valid solid, or whose part vanished or was
//     rounded away, misses every item.
// A line without a valid solid records its failure cause (eval_record.h): load, voxelization and
// rounded_away from the loader's message (eval_inputs.h load_failure_cause); network when no pair
// gave a model (no loop decoded), fit when a decoded loop matched no template, cad when a model was
// made and no valid solid came of it; timeout when the reconstruction ran past `timeout_s` (the
// Reconstructor is cancelled and stops at its next check, so a job may run somewhat longer).
// Timings (milliseconds): load, the Reconstructor's stages (network, loops, retrieval, fit, cad),
// reconstruct (its total) and score. Never fails: a failure is a record with stage and error.

#include "core/cad/solid_metrics.h"
#include "core/eval/eval_inputs.h"
#include "core/eval/eval_record.h"
#include "core/eval/metrics.h"
#include "core/infer/reconstruct.h"

namespace prismcad {

struct EvalJobOptions {
  ReconstructOptions reconstruct;  ///< the pipeline's options (defaults: as `prismcad reconstruct`)
  ChamferOptions chamfer;          ///< surface samples per side, seed
  PointChamferOptions cd;          ///< CD: points per surface (8,192), seed
  ExactIouOptions exact;           ///< exact IoU Booleans
  EvalInputOptions input;          ///< canonical resolution and margin, voxelization threads
  IntentOptions intent;            ///< design-intent score tolerances (intent_score.h)
  double timeout_s = 0;            ///< > 0: a reconstruction running past this many seconds is a timeout
  bool fillets = false;            ///< fillet the edges the input shows round (core/cad/fillets.h) before scoring
};

/// Scores a reconstruction of `in` into `rec` (valid, cad_iou, voxel_iou, chamfer, exact_iou, cd,
/// ground_truth, recipe, orientation, and stage/error/failure when the solid is missing or cannot be
/// scored). `r.solid` must be in the canonical frame (run() with the identity transform).
void score_reconstruction(const ReconstructResult& r, const EvalInput& in, const EvalJobOptions& opt, EvalRecord& rec);

/// The design-intent score of `r` against `in.intent_truth` into `rec.intent` (nothing when the input
/// has no such truth); a result without a valid solid misses every item. Part of score_reconstruction.
void score_intent_into(const ReconstructResult& r, const EvalInput& in, const IntentOptions& opt, EvalRecord& rec);

/// Loads, reconstructs and scores one job (see above).
EvalRecord evaluate_job(const Reconstructor& reconstructor, const EvalJob& job, const EvalJobOptions& opt = {});

}  // namespace prismcad
