// prismcad eval: see cmd_eval.h.
#include "app/cmd_eval.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/asset_paths.h"
#include "app/cli_common.h"
#include "app/eval_gallery.h"
#include "core/common/atomic_file.h"
#include "core/eval/eval_batch.h"
#include "core/eval/eval_job.h"
#include "core/eval/results_file.h"
#include "core/eval/summary_table.h"

namespace prismcad::app {
namespace {

struct EvalArgs {
  std::vector<std::string> inputs, merge;
  std::vector<double> rounds;
  std::string out, table, shard, weights, profile_weights, index, orientations = "3", rank = "synthesis", title = "Evaluation";
  std::string gallery;
  int gallery_n = 12;
  double timeout = 0;
  int jobs = 1;
  int chamfer_samples = 10000;
  int cd_samples = 8192;
  int pairs = ReconstructOptions().compare_pairs;
  double synthesis_band = SynthesisOptions().surface_band;
  std::optional<uint64_t> rotate;
  int fine = EvalInputOptions().fine_resolution;
  std::string thin_grid = "union";
  std::string align = "auto";
  bool quiet = false, no_refine = false, no_snap = false, no_relations = false, no_hole_features = false, no_input_profiles = false, fillets = false;
  bool polygon_arcs = true;
  bool no_fine_profiles = false;
};

int print_table(const std::vector<EvalRecord>& records, const EvalArgs& a) {
  SummaryOptions so;
  so.title = a.title;
  const std::string md = summary_markdown(records, so);
  std::fputs(md.c_str(), stdout);
  if (!a.table.empty())
    if (Status st = write_file_atomic(a.table, md); !st) return report_error(st.error());
  return kExitOk;
}

ReconstructAssets assets_of(const EvalArgs& a) {
  ReconstructAssets assets;
  assets.extrusion_weights = a.weights.empty() ? asset_path("weights/extrusion_net.pt") : a.weights;
  assets.profile_weights = a.profile_weights.empty() ? asset_path("weights/profile_ae.pt") : a.profile_weights;
  assets.retrieval_index = a.index.empty() ? asset_path("templates/retrieval_index.bin") : a.index;
  assets.template_dir = asset_path("templates");
  return assets;
}

Expected<EvalJobOptions> job_options(const EvalArgs& a) {
  auto set = parse_orientation_set(a.orientations);
  if (!set) return set.error();
  auto rank = parse_rank_criterion(a.rank);
  if (!rank) return rank.error();
  EvalJobOptions jopt;
  jopt.reconstruct.orientations = *set;
  jopt.reconstruct.rank = *rank;
  jopt.reconstruct.compare_pairs = a.pairs;
  jopt.reconstruct.synthesis.surface_band = a.synthesis_band;
  jopt.reconstruct.max_pairs = std::max(jopt.reconstruct.max_pairs, a.pairs);
  jopt.reconstruct.refine = !a.no_refine;
  jopt.reconstruct.snap = !a.no_snap;
  jopt.reconstruct.relations = !a.no_relations;
  jopt.reconstruct.hole_features.enabled = !a.no_hole_features;
  jopt.reconstruct.polygon.arcs = a.polygon_arcs;
  jopt.reconstruct.input_profiles = !a.no_input_profiles;
  jopt.reconstruct.fine_profiles = !a.no_fine_profiles;
  jopt.chamfer.samples = a.chamfer_samples;
  jopt.cd.samples = a.cd_samples;
  jopt.timeout_s = a.timeout;
  jopt.fillets = a.fillets;
  jopt.input.threads = 1;  // the workers are the parallelism
  if (a.fine != 0 && (a.fine < 64 || a.fine > 1024 || a.fine % 64 != 0))
    return Error(ErrorKind::InvalidValue, "--fine " + std::to_string(a.fine) + ": expected 0 (off) or a multiple of 64 in [64, 1024]");
  jopt.input.fine_resolution = a.fine;
  auto thin_grid = parse_thin_grid(a.thin_grid);
  if (!thin_grid) return thin_grid.error().context("--thin-grid");
  jopt.input.thin.grid = *thin_grid;
  if (a.align != "auto" && a.align != "none") return Error(ErrorKind::InvalidValue, "--align " + a.align + ": expected auto or none");
  jopt.input.align = a.align == "auto" ? AlignMode::Auto : AlignMode::None;
  return jopt;
}

// --gallery: the worst results drawn again (app/eval_gallery.h), after the table.
int write_gallery(const std::vector<EvalRecord>& records, const EvalArgs& a) {
  if (a.gallery.empty()) return kExitOk;
  auto jopt = job_options(a);
  if (!jopt) return report_error(jopt.error());
  auto rec = Reconstructor::load(assets_of(a));
  if (!rec) return report_error(rec.error());
  GalleryOptions go;
  go.dir = a.gallery;
  go.n = a.gallery_n;
  auto g = write_eval_gallery(dedup_sorted(records), *rec, *jopt, go);
  if (!g) return report_error(g.error());
  std::fprintf(stderr, "prismcad eval: gallery %s/index.md: %d lines, %d images\n", a.gallery.c_str(), g->listed, g->images);
  for (const std::string& n : g->notes) std::fprintf(stderr, "prismcad eval: gallery: %s\n", n.c_str());
  return kExitOk;
}

int run_merge(const EvalArgs& a) {
  auto merged = merge_results(a.merge);
  if (!merged) return report_error(merged.error());
  if (int rc = print_table(*merged, a); rc != kExitOk) return rc;
  return write_gallery(*merged, a);
}

int run_eval(const EvalArgs& a) {
  if (!a.merge.empty()) return run_merge(a);
  if (a.inputs.empty()) return report_error(Error(ErrorKind::InvalidValue, "eval: no inputs (or use --merge FILES)"));
  if (a.out.empty()) return report_error(Error(ErrorKind::InvalidValue, "eval: --out results.jsonl is required"));
  auto jopt_or = job_options(a);
  if (!jopt_or) return report_error(jopt_or.error());
  const EvalJobOptions jopt = *jopt_or;
  std::pair<int, int> shard{0, 1};
  if (!a.shard.empty()) {
    auto s = parse_shard(a.shard);
    if (!s) return report_error(s.error());
    shard = *s;
  }
  auto inputs = expand_inputs(a.inputs);
  if (!inputs) return report_error(inputs.error());
  const std::vector<std::string> mine = shard_inputs(*inputs, shard.first, shard.second);
  std::vector<EvalJob> jobs = make_jobs(mine, a.rounds);
  for (EvalJob& j : jobs) j.rotate = a.rotate;

  const ReconstructAssets assets = assets_of(a);

  // Several workers: one torch thread each (LibTorch reads OMP_NUM_THREADS when a thread first runs an
  // operator; the Reconstructor leaves torch's thread count at its default). A value the user set wins.
  if (a.jobs > 1) ::setenv("OMP_NUM_THREADS", "1", 0);
  // Each worker loads its own Reconstructor (not thread-safe) on its own thread.
  EvaluatorFactory factory = [&]() -> Expected<JobEvaluator> {
    auto r = Reconstructor::load(assets);
    if (!r) return r.error();
    auto rec = std::make_shared<Reconstructor>(std::move(*r));
    return JobEvaluator([rec, jopt](const EvalJob& j) { return evaluate_job(*rec, j, jopt); });
  };
  BatchOptions bopt;
  bopt.jobs = a.jobs;
  bopt.on_record = [&](const EvalRecord& r, size_t done, size_t total) {
    if (a.quiet) return;
    char turned[96] = "";
    if (r.rotate && r.align_error) std::snprintf(turned, sizeof turned, ", turned: frame error %.2f deg", *r.align_error);
    if (r.error.empty()) {
      char exact[64] = "no solid ground truth";
      if (r.exact_iou)
        std::snprintf(exact, sizeof exact, "%.3f", *r.exact_iou);
      else if (!r.exact_error.empty())
        std::snprintf(exact, sizeof exact, "failed");
      std::fprintf(stderr, "eval %zu/%zu: %s (round %g): exact IoU %s, CAD IoU %.3f, voxel IoU %.3f, CD x10^3 %.3f, %.2f s%s\n", done,
                   total, r.input.c_str(), r.round, exact, r.cad_iou.value_or(0), r.voxel_iou.value_or(0), 1000 * r.cd.value_or(0),
                   r.seconds, turned);
    } else {
      std::fprintf(stderr, "eval %zu/%zu: %s (round %g): %s (%s): %s\n", done, total, r.input.c_str(), r.round, r.stage.c_str(),
                   failure_cause(r).c_str(), r.error.c_str());
    }
  };
  auto report = run_batch(jobs, a.out, factory, bopt);
  if (!report) return report_error(report.error());
  std::fprintf(stderr, "prismcad eval: %zu jobs (shard %d/%d of %zu inputs): %zu already in %s, %zu evaluated, %zu failed%s\n",
               report->jobs, shard.first, shard.second, inputs->size(), report->skipped, a.out.c_str(), report->evaluated,
               report->failed, report->dropped_partial_line ? "; dropped a partial last line" : "");
  if (report->malformed_lines)
    std::fprintf(stderr, "prismcad: warning: %s: %zu malformed lines ignored\n", a.out.c_str(), report->malformed_lines);
  auto all = read_results(a.out);
  if (!all) return report_error(all.error());
  if (int rc = print_table(all->records, a); rc != kExitOk) return rc;
  return write_gallery(all->records, a);
}

}  // namespace

void register_eval_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<EvalArgs>();
  auto* cmd = app.add_subcommand("eval", "Evaluate reconstruction on datasets (JSONL results, resumable, shardable) and print the table");
  cmd->add_option("inputs", args->inputs, "DeepCAD / Fusion 360 JSON, STEP, meshes, grids, synthetic sample folders, or directories of them");
  cmd->add_option("--out", args->out, "Results file (JSON lines), appended to and resumed");
  cmd->add_option("--round", args->rounds, "Rounding radii in voxels (default: 0; synthetic samples as they are)")
      ->check(CLI::Range(0.0, 32.0));
  cmd->add_option("--jobs", args->jobs, "Worker threads, each with its own Reconstructor")->check(CLI::Range(1, 256))->capture_default_str();
  cmd->add_option("--shard", args->shard, "Evaluate every N-th input starting at i (i/N, 0 <= i < N)");
  cmd->add_option("--table", args->table, "Also write the table (markdown) to this file");
  cmd->add_option("--merge", args->merge, "Print the table of these results files (deduplicated by input and round)")->expected(1, -1);
  cmd->add_option("--title", args->title, "Heading of the table")->capture_default_str();
  cmd->add_option("--orientations", args->orientations, "Orientations to try: 3, 6 or 12")->capture_default_str();
  cmd->add_option("--rank", args->rank, kRankOptionHelp)->capture_default_str();
  cmd->add_option("--synthesis-band", args->synthesis_band, "As prismcad reconstruct --synthesis-band")->check(CLI::Range(0.0, 4.0))->capture_default_str();
  cmd->add_option("--weights", args->weights, "Extrusion network weights (default: assets/weights/extrusion_net.pt)");
  cmd->add_option("--profile-weights", args->profile_weights, "2D autoencoder weights (default: assets/weights/profile_ae.pt)");
  cmd->add_option("--index", args->index, "Retrieval index (default: assets/templates/retrieval_index.bin)");
  cmd->add_option("--chamfer-samples", args->chamfer_samples, "Surface points per side for the Chamfer distance")
      ->check(CLI::Range(100, 10000000))->capture_default_str();
  cmd->add_option("--cd-samples", args->cd_samples, "Surface points per side for CD (CAD-Recode's Chamfer distance)")
      ->check(CLI::Range(100, 1000000))->capture_default_str();
  cmd->add_option("--timeout", args->timeout, "Seconds a reconstruction may run before it counts as a timeout (0: no limit)")
      ->check(CLI::Range(0.0, 1e6))->capture_default_str();
  cmd->add_flag("--fillets", args->fillets, "As prismcad reconstruct --fillets: score the solid with the edges the input shows round filleted");
  cmd->add_option("--gallery", args->gallery, "Write PNGs of the worst results (target beside result) and DIR/index.md");
  cmd->add_option("--gallery-n", args->gallery_n, "Worst results (and failures) drawn in the gallery")
      ->check(CLI::Range(0, 10000))->capture_default_str();
  cmd->add_option("--fine", args->fine, "As prismcad reconstruct --fine: the fine input's cells per axis (0: off, as before it)")
      ->capture_default_str();
  cmd->add_option("--thin-grid", args->thin_grid, "As prismcad reconstruct --thin-grid (downsample, offset or union)")->capture_default_str();
  cmd->add_option("--pairs", args->pairs, "As prismcad reconstruct --pairs")->check(CLI::Range(1, 20))->capture_default_str();
  cmd->add_flag("--no-refine", args->no_refine, "As prismcad reconstruct --no-refine");
  cmd->add_flag("--no-input-profiles", args->no_input_profiles, "As prismcad reconstruct --no-input-profiles");
  cmd->add_flag("--no-fine-profiles", args->no_fine_profiles, "As prismcad reconstruct --no-fine-profiles");
  cmd->add_flag("--no-snap", args->no_snap, "As prismcad reconstruct --no-snap");
  cmd->add_flag("--no-relations", args->no_relations, "As prismcad reconstruct --no-relations");
  cmd->add_flag("--no-hole-features", args->no_hole_features, "As prismcad reconstruct --no-hole-features");
  cmd->add_flag("--polygon-arcs,!--no-polygon-arcs", args->polygon_arcs, "As prismcad reconstruct --no-polygon-arcs");
  cmd->add_option("--align", args->align,
                  "CAD JSON, STEP and meshes: turn the part into its own frame before voxelizing (auto, as prismcad "
                  "reconstruct does) and score the result back in its pose, or keep the file's frame (none)")
      ->capture_default_str();
  cmd->add_option("--rotate", args->rotate,
                  "Turn each input (CAD JSON, STEP, mesh) by a random rotation from this seed and its file name before "
                  "voxelizing, reconstruct it with --align auto and score it against the equally turned ground truth; "
                  "the lines carry the rotation and the frame's angular error. --merge with an unturned run compares the two");
  cmd->add_flag("-q,--quiet", args->quiet, "No line per finished input on stderr");
  cmd->callback([args, &exit_code] { exit_code = run_eval(*args); });
}

}  // namespace prismcad::app
