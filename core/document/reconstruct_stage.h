#pragma once
// Document stages after the head ranking: the full reconstruction of the chosen (head, orientation)
// pair (core/infer/reconstruct.h: loops, retrieval, fits, planes, CAD) and the CAD preview of it with
// the user's sketch edits applied.
//
// Sketch edits (SketchEdits) are layered over a reconstruction: per loop the candidate swapped in
// (swap_sketch) and the re-solved sketch that replaces the chosen candidate's (set_parameter). The
// preview applies them to a copy of the result, reassembles the model and rebuilds the solid
// (rebuild_with_candidate: no network, no fitting), then tessellates it (core/cad/cad_export.h) and
// measures its deviation from the target: per vertex of the CAD surface, the target's signed distance
// there (world units, negative inside the target) against the finest input the document has
// (core/document/deviation_target.h: exact to a mesh's own triangles, the fine SDF of a grid's fine
// input, or trilinear in the model's grid without a fine input).
//
// set_parameter's solve (edit_sketch_parameter) is cheap (libslvs, well under a millisecond for most
// templates) and runs where the command is applied, so a rejected value is reported at once with the
// solver's reason; the rebuild runs on the worker.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/common/progress.h"
#include "core/document/deviation_target.h"
#include "core/infer/reconstruct.h"
#include "core/mesh/tri_mesh.h"
#include "core/voxel/grid.h"

namespace prismcad {

/// The user's edits over one reconstruction, keyed by loop index (ReconstructResult::loops).
struct SketchEdits {
  std::map<int, int> candidate;        ///< loop -> candidate index swapped in
  std::map<int, ModelSketch> sketch;   ///< loop -> re-solved sketch replacing its chosen candidate's
  bool empty() const { return candidate.empty() && sketch.empty(); }
};

/// The chosen candidate index of `loop` under `edits`.
int edited_choice(const ReconstructResult& r, const SketchEdits& edits, int loop);
/// The sketch `loop` uses under `edits` (the override, else the chosen candidate's), or null when the
/// loop has no candidate.
const ModelSketch* edited_sketch(const ReconstructResult& r, const SketchEdits& edits, int loop);

/// The sketch of `loop` with dimension `name` set to `value`, re-solved (instantiate_template, starting
/// from the current geometry). Errors: unknown loop or name, a value outside the dimension's range
/// (InvalidValue), the solver's failure with its failing constraints (Solver).
Expected<ModelSketch> edit_sketch_parameter(const ReconstructResult& r, const SketchEdits& edits, int loop,
                                            const std::string& name, double value);

struct CadPreview {
  ReconstructResult result;        ///< with the edits applied (loops' chosen, model, solid)
  TriMesh surface;                 ///< tessellated solid, world units; empty when no solid
  std::vector<float> deviation;    ///< per surface vertex: target's signed distance, world units
  double max_abs_deviation = 0;    ///< over the vertices
  double mean_abs_deviation = 0;
  DeviationSource deviation_source = DeviationSource::Grid64;  ///< what the deviation was measured against
  std::string deviation_label;     ///< DeviationTarget::label (the legend's line)
  std::string note;                ///< why there is no surface (no valid solid, tessellation error)
  double rebuild_ms = 0;           ///< edits applied + solid rebuilt + tessellated + deviation
  double solid_ms = 0;             ///< of which the model reassembled and the solid rebuilt
  double tessellate_ms = 0;        ///< of which the tessellation
};

/// Applies `edits` to `base` (rebuilding the solid only when there are edits), tessellates, measures
/// the deviation against `target` (make_deviation_target of the Model). Errors: edits that name missing
/// loops or candidates, a failed rebuild.
Expected<std::shared_ptr<const CadPreview>> compute_cad_preview(const ReconstructResult& base, const SketchEdits& edits,
                                                               const DeviationTarget& target,
                                                               const ReconstructOptions& opt = {});
/// The same against the Model's grid alone (grid_deviation_target: the behaviour before the fine input).
Expected<std::shared_ptr<const CadPreview>> compute_cad_preview(const ReconstructResult& base, const SketchEdits& edits,
                                                               const Grid3f& target_sdf,
                                                               const ReconstructOptions& opt = {});

}  // namespace prismcad
