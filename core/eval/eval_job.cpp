// One evaluation job: load, reconstruct, score. See eval_job.h.
#include "core/eval/eval_job.h"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>

#include "core/cad/cad_export.h"
#include "core/cad/fillets.h"
#include "core/infer/head_selection.h"
#include "core/mesh/marching_cubes.h"
#include "core/recipe/recipe.h"
#include "core/voxel/occupancy.h"

namespace prismcad {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// Cancels `progress` when `seconds` pass before the watchdog is destroyed (the work polls it).
class Watchdog {
 public:
  Watchdog(const Progress& progress, double seconds) : progress_(progress) {
    if (seconds <= 0) return;
    thread_ = std::thread([this, seconds] {
      std::unique_lock<std::mutex> lock(mutex_);
      if (!cv_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return done_; })) {
        fired_ = true;
        progress_.cancel();
      }
    });
  }
  ~Watchdog() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  bool fired() {
    std::lock_guard<std::mutex> lock(mutex_);
    return fired_;
  }

 private:
  Progress progress_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false, fired_ = false;
  std::thread thread_;
};

// Why a reconstruction that ran made no valid solid (eval_record.h's causes).
std::string reconstruct_failure(const ReconstructResult& r) {
  if (!r.model.extrusions.empty()) return "cad";  // a model was assembled: its solid is what failed
  for (const std::string& line : r.repairs)
    if (line.find("no retrieved template fits") != std::string::npos) return "fit";
  return "network";
}

// The exact IoU and CD of a valid solid (see eval_job.h); missing pieces are noted, never fatal.
void score_against_ground_truth(const ReconstructResult& r, const TriMesh& result_mesh, const TriMesh* mc_surface,
                                const EvalInput& in, const EvalJobOptions& opt, EvalRecord& rec) {
  if (in.ground_truth == "solid" && !in.gt_solid.empty()) {
    auto moved = reference_solid(r.solid, in.to_source);
    Expected<ExactIouResult> e = moved ? exact_iou(*moved, in.gt_solid, opt.exact) : Expected<ExactIouResult>(moved.error());
    if (e)
      rec.exact_iou = e->iou;
    else
      rec.exact_error = e.error().message;
  }
  // CD in the source's frame: the result's tessellation moved there, against the ground truth's own
  // surface where there is one, else the target grid's marching cubes (canonical = source for grids).
  TriMesh moved = result_mesh;
  for (Vec3d& v : moved.vertices) v = in.to_source.to_world(v);
  const TriMesh* reference = nullptr;
  if (!in.gt_surface.empty()) {
    reference = &in.gt_surface;
    rec.cd_reference = in.ground_truth == "solid" ? "solid" : "mesh";
  } else if (mc_surface) {
    reference = mc_surface;
    rec.cd_reference = "marching_cubes";
  }
  if (!reference) return;
  auto cd = point_chamfer_distance(moved, *reference, opt.cd);
  if (cd)
    rec.cd = cd->cd;
  else
    rec.cd_reference.clear();
}

}  // namespace

void score_intent_into(const ReconstructResult& r, const EvalInput& in, const IntentOptions& opt, EvalRecord& rec) {
  if (!in.intent_truth) return;
  if (!r.valid || r.solid.empty()) {
    rec.intent = score_intent(*in.intent_truth, nullptr, opt);
    return;
  }
  auto moved = reference_solid(r.solid, in.to_source);
  const IntentGeometry g = model_intent(r.model, in.to_source, moved ? &*moved : nullptr);
  rec.intent = score_intent(*in.intent_truth, &g, opt);
}

void score_reconstruction(const ReconstructResult& r, const EvalInput& in, const EvalJobOptions& opt, EvalRecord& rec) {
  rec.ground_truth = in.ground_truth;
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
  for (const ModelExtrusion& x : r.model.extrusions)
    for (const ModelSketch& s : x.sketches) rec.polygons += s.sketch.family == polygon_family();
  score_intent_into(r, in, opt.intent, rec);
  if (!rec.valid) {
    rec.stage = "reconstruct";
    rec.error = "no valid solid";
    if (!r.repairs.empty()) rec.error += ": " + r.repairs.back();
    rec.failure = reconstruct_failure(r);
    return;
  }
  auto fail_score = [&](const std::string& message) {
    rec.stage = "score";
    rec.error = message;
  };
  auto mesh = tessellate(r.solid);
  if (!mesh) return fail_score(mesh.error().message);
  auto occ = mesh_occupancy(*mesh, frame_of(in.target), opt.input.threads);
  if (!occ) return fail_score(occ.error().message);
  auto iou = voxel_iou(*occ, in.target);
  if (iou) rec.cad_iou = *iou;
  auto target_surface = marching_cubes(in.target_sdf);
  score_against_ground_truth(r, *mesh, target_surface ? &*target_surface : nullptr, in, opt, rec);
  if (!target_surface) return fail_score(target_surface.error().context("target surface").message);
  auto ch = chamfer_distance(*mesh, *target_surface, opt.chamfer);
  if (!ch) return fail_score(ch.error().message);
  rec.chamfer = ch->chamfer;
}

EvalRecord evaluate_job(const Reconstructor& reconstructor, const EvalJob& job, const EvalJobOptions& opt) {
  const auto t0 = Clock::now();
  EvalRecord rec;
  rec.input = job.input;
  rec.round = job.round;
  rec.rotate = job.rotate;
  auto in = load_eval_input(job, opt.input);
  rec.timings_ms["load"] = ms_since(t0);
  if (!in) {
    rec.source = input_source_guess(job.input);
    rec.ground_truth = ground_truth_of_source(rec.source);
    rec.stage = "input";
    rec.error = in.error().message;
    rec.failure = load_failure_cause(rec.error);
    // A part that voxelized to nothing or was rounded away still has the ground truth it came from.
    if (rec.failure != "load" && cad_json_ground_truth(job.input, &rec.gt_extrusions, &rec.gt_axis_aligned)) {
      rec.subset = *rec.gt_axis_aligned && *rec.gt_extrusions <= 3;
      if (auto truth = cad_json_intent_truth(job.input)) rec.intent = score_intent(*truth, nullptr, opt.intent);
    }
    rec.seconds = ms_since(t0) / 1000;
    return rec;
  }
  rec.source = in->source;
  rec.ground_truth = in->ground_truth;
  rec.gt_recipe = in->gt_recipe;
  rec.gt_extrusions = in->gt_extrusions;
  rec.gt_axis_aligned = in->gt_axis_aligned;
  rec.subset = in->in_subset();
  rec.thin = in->thin;
  if (in->rotation) {
    rec.rotation = in->rotation->m;
    rec.align_error = in->align_error_degrees;
  }
  if (in->rotation || in->alignment.mode == AlignMode::Auto) {
    rec.align_angle = in->alignment.angle_degrees;
    rec.align_method = in->alignment.method;
    rec.align_axes = in->alignment.found_axes;
    rec.timings_ms["align"] = in->alignment.ms;
  }

  const auto t1 = Clock::now();
  Expected<ReconstructResult> r = Error(ErrorKind::Generic, "not run");
  bool timed_out = false;
  {
    Progress progress;
    Watchdog watchdog(progress, opt.timeout_s);
    r = reconstructor.run(in->input_sdf, CanonicalTransform{}, opt.reconstruct, opt.timeout_s > 0 ? &progress : nullptr, in->fine);
    timed_out = watchdog.fired();
  }
  rec.timings_ms["reconstruct"] = ms_since(t1);
  if (!r || timed_out) {
    rec.stage = "reconstruct";
    if (timed_out) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "timed out: the reconstruction ran past %g s", opt.timeout_s);
      rec.error = buf;
      rec.failure = "timeout";
    } else {
      rec.error = r.error().message;
      rec.failure = r.error().kind == ErrorKind::Cancelled ? std::string("timeout") : failure_cause(rec);
    }
    if (in->intent_truth) rec.intent = score_intent(*in->intent_truth, nullptr, opt.intent);
    rec.seconds = ms_since(t0) / 1000;
    return rec;
  }
  const ReconstructTimings& t = r->timings;
  rec.timings_ms["network"] = t.network_ms;
  rec.timings_ms["search"] = t.search_ms;
  rec.timings_ms["loops"] = t.loops_ms;
  rec.timings_ms["retrieval"] = t.retrieval_ms;
  rec.timings_ms["fit"] = t.fit_ms;
  rec.timings_ms["refine"] = t.refine_ms;
  rec.timings_ms["cad"] = t.cad_ms;

  if (opt.fillets && r->valid && !r->solid.empty()) {
    const auto tf = Clock::now();
    auto plan = plan_fillets(r->solid, FilletInput{r->input, r->transform});
    if (plan) {
      rec.fillet_radius = plan->estimate_voxels;
      auto done = apply_fillets(r->solid, *plan);
      if (done && done->filleted > 0) {
        r->solid = done->solid;
        rec.fillets = done->filleted;
      }
    }
    rec.timings_ms["fillets"] = ms_since(tf);
  }
  const auto t2 = Clock::now();
  score_reconstruction(*r, *in, opt, rec);
  rec.timings_ms["score"] = ms_since(t2);
  rec.seconds = ms_since(t0) / 1000;
  return rec;
}

}  // namespace prismcad
