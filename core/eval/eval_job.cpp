// One evaluation job: load, reconstruct, score. See eval_job.h.
#include "core/eval/eval_job.h"

#include <chrono>

#include "core/cad/cad_export.h"
#include "core/infer/head_selection.h"
#include "core/mesh/marching_cubes.h"
#include "core/recipe/recipe.h"
#include "core/voxel/occupancy.h"

namespace prismcad {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

}  // namespace

void score_reconstruction(const ReconstructResult& r, const EvalInput& in, const EvalJobOptions& opt, EvalRecord& rec) {
  if (r.pair >= 0 && size_t(r.pair) < r.ranking.pairs.size()) {
    const RankedHead& pair = r.ranking.pairs[size_t(r.pair)];
    rec.recipe = std::string(1, recipe_at(pair.result.recipe).id);
    rec.orientation = pair.orientation_index;
    if (!pair.result.phi.empty()) {
      auto v = voxel_iou(occupancy_from_sdf(phi_in_input_frame(pair)), in.target);
      if (v) rec.voxel_iou = *v;
    }
  }
  rec.valid = r.valid && !r.solid.empty();
  if (!rec.valid) {
    rec.stage = "reconstruct";
    rec.error = "no valid solid";
    if (!r.repairs.empty()) rec.error += ": " + r.repairs.back();
    return;
  }
  auto mesh = tessellate(r.solid);
  if (!mesh) {
    rec.stage = "score";
    rec.error = mesh.error().message;
    return;
  }
  auto occ = mesh_occupancy(*mesh, frame_of(in.target), opt.input.threads);
  if (!occ) {
    rec.stage = "score";
    rec.error = occ.error().message;
    return;
  }
  auto iou = voxel_iou(*occ, in.target);
  if (iou) rec.cad_iou = *iou;
  auto target_surface = marching_cubes(in.target_sdf);
  if (!target_surface) {
    rec.stage = "score";
    rec.error = target_surface.error().context("target surface").message;
    return;
  }
  auto ch = chamfer_distance(*mesh, *target_surface, opt.chamfer);
  if (!ch) {
    rec.stage = "score";
    rec.error = ch.error().message;
    return;
  }
  rec.chamfer = ch->chamfer;
}

EvalRecord evaluate_job(const Reconstructor& reconstructor, const EvalJob& job, const EvalJobOptions& opt) {
  const auto t0 = Clock::now();
  EvalRecord rec;
  rec.input = job.input;
  rec.round = job.round;
  auto in = load_eval_input(job, opt.input);
  rec.timings_ms["load"] = ms_since(t0);
  if (!in) {
    rec.source = input_source_guess(job.input);
    rec.stage = "input";
    rec.error = in.error().message;
    rec.seconds = ms_since(t0) / 1000;
    return rec;
  }
  rec.source = in->source;
  rec.gt_recipe = in->gt_recipe;
  rec.gt_extrusions = in->gt_extrusions;
  rec.gt_axis_aligned = in->gt_axis_aligned;
  rec.subset = in->in_subset();

  const auto t1 = Clock::now();
  auto r = reconstructor.run(in->input_sdf, CanonicalTransform{}, opt.reconstruct);
  rec.timings_ms["reconstruct"] = ms_since(t1);
  if (!r) {
    rec.stage = "reconstruct";
    rec.error = r.error().message;
    rec.seconds = ms_since(t0) / 1000;
    return rec;
  }
  const ReconstructTimings& t = r->timings;
  rec.timings_ms["network"] = t.network_ms;
  rec.timings_ms["loops"] = t.loops_ms;
  rec.timings_ms["retrieval"] = t.retrieval_ms;
  rec.timings_ms["fit"] = t.fit_ms;
  rec.timings_ms["refine"] = t.refine_ms;
  rec.timings_ms["cad"] = t.cad_ms;

  const auto t2 = Clock::now();
  score_reconstruction(*r, *in, opt, rec);
  rec.timings_ms["score"] = ms_since(t2);
  rec.seconds = ms_since(t0) / 1000;
  return rec;
}

}  // namespace prismcad
