// prismcad reconstruct and prismcad templates index (see cmd_reconstruct.h).
#include "app/cmd_reconstruct.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/asset_paths.h"
#include "app/cli_common.h"
#include "core/cad/cad_export.h"
#include "core/cad/fillets.h"
#include "core/cad/freecad_export.h"
#include "core/common/atomic_file.h"
#include "core/infer/retrieval.h"
#include "core/input/load_input.h"
#include "core/model/model_json.h"
#include "core/net/profile_autoencoder.h"
#include "core/sketch/variations_io.h"
#include "core/voxel/normalize.h"

namespace prismcad::app {

ReconstructAssets default_reconstruct_assets(const std::string& extrusion_weights, const std::string& profile_weights,
                                             const std::string& index) {
  ReconstructAssets a;
  a.extrusion_weights = extrusion_weights.empty() ? asset_path("weights/extrusion_net.pt") : extrusion_weights;
  a.profile_weights = profile_weights.empty() ? asset_path("weights/profile_ae.pt") : profile_weights;
  a.retrieval_index = index.empty() ? asset_path("templates/retrieval_index.bin") : index;
  a.template_dir = asset_path("templates");
  return a;
}

namespace {

struct ReconstructArgs {
  std::string input, step, json, freecad, stl, report, weights, profile_weights, index, orientations = "3", rank = "synthesis";
  std::string head, align = "auto";
  bool align_given = false;  ///< --align was on the command line (voxel grids are aligned only then)
  int orientation = -1;
  int k = 10;
  int fit_candidates = 1;
  int pairs = ReconstructOptions().compare_pairs;
  double synthesis_band = SynthesisOptions().surface_band;
  int fine = InputOptions().fine_resolution;
  std::string thin_grid = "union";
  bool quiet = false, no_refine = false, no_snap = false, no_relations = false, no_hole_features = false, no_input_profiles = false, fillets = false;
  bool polygon_arcs = true;
  bool no_fine_profiles = false;
  double fillet_radius = 0;
};

Expected<int> parse_head(const std::string& s) {
  if (s.empty()) return -1;
  if (s.size() == 1 && s[0] >= 'A' && s[0] < 'A' + recipe_count()) return s[0] - 'A';
  if (s.size() == 1 && s[0] >= 'a' && s[0] < 'a' + recipe_count()) return s[0] - 'a';
  try {
    size_t used = 0;
    const int v = std::stoi(s, &used);
    if (used == s.size() && v >= 0 && v < recipe_count()) return v;
  } catch (const std::exception&) {
  }
  return Error(ErrorKind::InvalidValue, "--head '" + s + "': expected a recipe id A-R or an index 0-17");
}

/// The report's "alignment": what was asked, whether the part was turned, the rotation (input ->
/// aligned, about `centre`), its angle and the surface area share that agrees with the frame.
nlohmann::json alignment_json(const LoadedInput& in) {
  const InputAlignment& al = in.alignment;
  nlohmann::json j;
  j["mode"] = align_mode_name(al.mode);
  j["rotated"] = al.rotated;
  j["rotation"] = al.rotation.m;
  j["centre"] = {al.centre.x, al.centre.y, al.centre.z};
  j["angle_degrees"] = al.angle_degrees;
  if (al.agreeing_share >= 0) j["agreeing_share"] = al.agreeing_share;
  if (!al.method.empty()) j["method"] = al.method;
  if (al.mode == AlignMode::Auto) {
    j["found_axes"] = al.found_axes;
    j["smoothed"] = al.smoothed;
  }
  j["ms"] = al.ms;
  return j;
}

int run_reconstruct(const ReconstructArgs& a) {
  using Clock = std::chrono::steady_clock;
  auto t0 = Clock::now();
  auto set = parse_orientation_set(a.orientations);
  if (!set) return report_error(set.error());
  auto rank = parse_rank_criterion(a.rank);
  if (!rank) return report_error(rank.error());
  auto head = parse_head(a.head);
  if (!head) return report_error(head.error());
  if (a.orientation >= 0 && *head < 0) return report_error(Error(ErrorKind::InvalidValue, "--orientation needs --head"));
  InputOptions io;
  auto align = parse_align(a.align, &io.rotation);
  if (!align) return report_error(align.error());
  io.align = *align;
  if (a.fine != 0 && (a.fine < 64 || a.fine > 1024 || a.fine % 64 != 0))
    return report_error(Error(ErrorKind::InvalidValue, "--fine " + std::to_string(a.fine) + ": expected 0 (off) or a multiple of 64 in [64, 1024]"));
  io.fine_resolution = a.fine;
  auto thin_grid = parse_thin_grid(a.thin_grid);
  if (!thin_grid) return report_error(thin_grid.error().context("--thin-grid"));
  io.thin.grid = *thin_grid;
  io.align_grids = a.align_given;  // grids are aligned only when asked: the default keeps their frame
  const ReconstructAssets assets = default_reconstruct_assets(a.weights, a.profile_weights, a.index);
  for (const std::string& p : {assets.extrusion_weights, assets.profile_weights, assets.retrieval_index})
    if (!std::filesystem::exists(p))
      return report_error(Error(ErrorKind::Io, p + ": missing (train the networks with prismcad-train, build the index with "
                                                   "prismcad templates index, or pass the path)"));

  auto in = load_input(a.input, io);
  if (!in) return report_error(in.error());
  if (!a.quiet)
    for (const auto& w : in->warnings) std::cerr << "prismcad: warning: " << a.input << ": " << w << "\n";
  const InputAlignment& al = in->alignment;
  if (!a.quiet && al.mode != AlignMode::None)
    std::fprintf(stderr, "prismcad reconstruct: alignment (%s): %s %.3f deg%s%s, %.0f ms\n", align_mode_name(al.mode),
                 al.rotated ? "rotated by" : "not rotated, frame at", al.angle_degrees,
                 al.method.empty() ? "" : (", method " + al.method).c_str(),
                 al.agreeing_share < 0 ? "" : (", " + std::to_string(int(std::lround(100 * al.agreeing_share))) + "% of the area agrees").c_str(),
                 al.ms);
  if (!a.quiet && in->fine)
    std::fprintf(stderr, "prismcad reconstruct: fine input %d³, %ld cells inside, %.0f ms%s%s\n", in->fine->n, in->fine->count(),
                 in->fine_ms, in->thin.thin ? "; thin part: " : "", in->thin.reason.c_str());
  auto canon = canonical_grid(*in);
  if (!canon) return report_error(canon.error());
  // The reconstruction runs in the aligned frame; its transform takes every output back to the input's pose.
  const CanonicalTransform to_input = input_transform(*in, canon->transform);
  auto rec = Reconstructor::load(assets);
  if (!rec) return report_error(rec.error());

  ReconstructOptions opt;
  opt.orientations = *set;
  opt.rank = *rank;
  opt.head = *head;
  opt.orientation = a.orientation;
  opt.retrieval_k = a.k;
  opt.fit_candidates = a.fit_candidates;
  opt.compare_pairs = a.pairs;
  opt.synthesis.surface_band = a.synthesis_band;
  opt.max_pairs = std::max(opt.max_pairs, a.pairs);
  opt.refine = !a.no_refine;
  opt.snap = !a.no_snap;
  opt.relations = !a.no_relations;
  opt.hole_features.enabled = !a.no_hole_features;
  opt.polygon.arcs = a.polygon_arcs;
  opt.input_profiles = !a.no_input_profiles;
  opt.fine_profiles = !a.no_fine_profiles;
  opt.keep_phi = false;
  std::string last_stage;
  Progress progress([&](double f, const std::string& stage) {
    if (a.quiet || stage == last_stage) return;
    last_stage = stage;
    std::fprintf(stderr, "prismcad reconstruct: %3.0f%% %s\n", 100.0 * f, stage.c_str());
  });
  auto res = rec->run(canon->sdf, to_input, opt, &progress, in->fine);
  if (!res) return report_error(res.error().context(a.input));

  // Fillets where the input shows its convex edges round (core/cad/fillets.h).
  CadSolid solid = res->solid;
  nlohmann::json fillets_json;
  FreeCadExportOptions fo;
  if ((a.fillets || a.fillet_radius > 0) && res->valid) {
    FilletOptions fopt;
    fopt.radius = a.fillet_radius;
    auto plan = plan_fillets(res->solid, FilletInput{res->input, to_input}, fopt);
    if (!plan) return report_error(plan.error().context(a.input));
    auto filleted = apply_fillets(res->solid, *plan);
    if (!filleted) return report_error(filleted.error().context(a.input));
    solid = filleted->solid;
    fo.fillet_radius = filleted->filleted > 0 ? plan->radius : 0;
    fo.fillet_points = filleted->points;
    fillets_json = {{"radius", plan->radius},
                    {"estimated", plan->estimated},
                    {"estimate_voxels", plan->estimate_voxels},
                    {"edges", plan->edges},
                    {"convex_edges", plan->convex_edges},
                    {"planned", plan->edge_indices.size()},
                    {"filleted", filleted->filleted},
                    {"left_sharp", filleted->failed},
                    {"note", filleted->note}};
    if (!a.quiet) std::fprintf(stderr, "prismcad reconstruct: fillets: %s\n", filleted->note.c_str());
  }
  if (!a.report.empty()) {
    nlohmann::json rj = nlohmann::json::parse(res->report_json());
    rj["alignment"] = alignment_json(*in);
    if (!fillets_json.is_null()) rj["fillets"] = fillets_json;
    nlohmann::json fj;
    fj["resolution"] = in->fine ? in->fine->n : 0;
    if (in->fine) {
      fj["inside_cells"] = in->fine->count();
      fj["ms"] = in->fine_ms;
      fj["thin"] = in->thin.thin;
      if (in->thin.thin) {
        fj["thin_reason"] = in->thin.reason;
        fj["thin_grid"] = thin_grid_name(io.thin.grid);
      }
      fj["thinnest_extent_voxels"] = in->thin.thinnest_extent;
    }
    rj["fine"] = fj;
    if (auto st = write_file_atomic(a.report, rj.dump(2) + "\n"); !st) return report_error(st.error());
  }
  if (!res->valid) {
    std::cerr << "prismcad: error: " << a.input << ": no valid solid could be made\n";
    for (const auto& r : res->repairs) std::cerr << "  " << r << "\n";
    return kExitNoSolid;
  }
  // Outputs; on a failure the ones written by this run are removed again.
  std::vector<std::string> written;
  auto fail = [&](const Error& e) {
    for (const auto& p : written) std::filesystem::remove(p);
    return report_error(e);
  };
  if (auto st = write_step(solid, a.step); !st) return fail(st.error());
  written.push_back(a.step);
  if (!a.json.empty()) {
    if (auto st = write_model_file(a.json, res->model); !st) return fail(st.error());
    written.push_back(a.json);
  }
  if (!a.freecad.empty()) {
    fo.solids = res->solid.validity().solids;
    if (auto st = write_freecad_script(a.freecad, res->model, fo); !st) return fail(st.error());
    written.push_back(a.freecad);
  }
  if (!a.stl.empty()) {
    if (auto st = write_stl(solid, a.stl); !st) return fail(st.error());
    written.push_back(a.stl);
  }
  const RankedHead& p = res->ranking.pairs[size_t(res->pair)];
  const auto& t = res->timings;
  std::printf("%s: recipe %c, orientation %d (%s), %zu loops, volume %.6g, valid\n", a.input.c_str(), recipe_at(p.result.recipe).id,
              p.orientation_index, p.result.orient.name().c_str(), res->loops.size(), solid.volume());
  std::printf("timings: network %.0f ms, loops %.0f ms, retrieval %.0f ms, fit %.0f ms, refine %.0f ms, cad %.0f ms, "
              "pipeline %.0f ms, total %.0f ms\n",
              t.network_ms, t.loops_ms, t.retrieval_ms, t.fit_ms, t.refine_ms, t.cad_ms, t.total_ms,
              std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  if (!res->repairs.empty() && !a.quiet)
    for (const auto& r : res->repairs) std::fprintf(stderr, "  repair: %s\n", r.c_str());
  return kExitOk;
}

struct IndexArgs {
  std::string out, weights;
  std::vector<std::string> only;
  bool no_turns = false;
};

int run_index(const IndexArgs& a) {
  const std::string weights = a.weights.empty() ? asset_path("weights/profile_ae.pt") : a.weights;
  const std::string out = a.out.empty() ? asset_path("templates/retrieval_index.bin") : a.out;
  const std::string vars_path = asset_path("templates/variations.json");
  auto ae = ProfileAutoencoder::load(weights);
  if (!ae) return report_error(ae.error());
  auto vars = read_variations(vars_path);
  if (!vars) return report_error(vars.error());
  IndexBuildOptions opt;
  opt.only_templates = a.only;
  opt.quarter_turns = !a.no_turns;
  for (const auto& name : a.only) {
    bool known = false;
    for (const auto& t : vars->templates) known = known || t.name == name;
    if (!known) return report_error(Error(ErrorKind::InvalidValue, "--only " + name + ": no such template in " + vars_path));
  }
  auto t0 = std::chrono::steady_clock::now();
  int last = -1;
  Progress progress([&](double f, const std::string&) {
    const int pct = int(100 * f);
    if (pct / 10 != last / 10) std::fprintf(stderr, "prismcad templates index: %3d%%\n", pct);
    last = pct;
  });
  auto index = build_retrieval_index(*ae, *vars, opt, &progress);
  if (!index) return report_error(index.error());
  auto wf = file_fingerprint(weights);
  auto vf = file_fingerprint(vars_path);
  if (!wf) return report_error(wf.error());
  if (!vf) return report_error(vf.error());
  index->weights_fingerprint = *wf;
  index->variations_fingerprint = *vf;
  if (auto st = write_retrieval_index(out, *index); !st) return report_error(st.error());
  std::printf("%zu entries (dim %d) in %.1f s -> %s\n", index->entries.size(), index->dim,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), out.c_str());
  return kExitOk;
}

}  // namespace

void register_reconstruct_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ReconstructArgs>();
  auto* cmd = app.add_subcommand("reconstruct", "Reconstruct an editable CAD model (STEP, parametric JSON, FreeCAD script)");
  cmd->add_option("input", args->input, "Voxel grid, mesh or STEP file")->required();
  cmd->add_option("-o,--output", args->step, "Output STEP file")->required();
  cmd->add_option("--json", args->json, "Write the parametric model (JSON)");
  cmd->add_option("--freecad", args->freecad, "Write a FreeCAD Python script that rebuilds the part with constrained sketches");
  cmd->add_option("--stl", args->stl, "Write the solid's tessellation (STL)");
  cmd->add_option("--report", args->report, "Write the report: chosen head, candidates, repairs, validity, timings (JSON)");
  cmd->add_option("--align", args->align,
                  "Meshes and STEP: turn the part into its own frame before voxelizing (auto), keep its pose (none), "
                  "or turn it by a rotation input->aligned: 9 numbers row-major or axis-angle ax,ay,az,degrees. "
                  "The outputs are turned back into the input's pose. Voxel grids keep their frame unless --align is "
                  "given: then the frame is found on the grid's surface (auto) and the grid resampled into it")
      ->capture_default_str()
      ->each([args](const std::string&) { args->align_given = true; });
  cmd->add_option("--fine", args->fine,
                  "Cells per axis of the fine input (a multiple of 64; 0: off, the 64³ grid only). Thin parts get a 64³ grid "
                  "made from it")
      ->capture_default_str();
  cmd->add_option("--thin-grid", args->thin_grid,
                  "How a thin part's 64³ grid is made from the fine input: downsample (a voxel is inside when any of its fine "
                  "cells is), offset (the 64³ distance moved outward by 0.75 voxels) or union (the 64³ grid plus the walls it "
                  "lost)")
      ->capture_default_str();
  cmd->add_option("--head", args->head, "Use this recipe (A-R or 0-17) instead of the best-ranked one");
  cmd->add_option("--orientation", args->orientation, "With --head: this orientation (0-11)")->check(CLI::Range(0, 11));
  cmd->add_option("--orientations", args->orientations, "Orientations the network tries: 3, 6 or 12")->capture_default_str();
  cmd->add_option("--rank", args->rank, kRankOptionHelp)->capture_default_str();
  cmd->add_option("--synthesis-band", args->synthesis_band, kSynthesisBandHelp)->check(CLI::Range(0.0, 4.0))->capture_default_str();
  cmd->add_option("-k,--retrieve", args->k, "Templates retrieved per loop")->check(CLI::Range(1, 100))->capture_default_str();
  cmd->add_option("--fit", args->fit_candidates, "Retrieved templates per loop given the full fit")
      ->check(CLI::Range(1, 100))->capture_default_str();
  cmd->add_option("--weights", args->weights, "Extrusion network weights (default: assets/weights/extrusion_net.pt)");
  cmd->add_option("--profile-weights", args->profile_weights, "2D autoencoder weights (default: assets/weights/profile_ae.pt)");
  cmd->add_option("--index", args->index, "Retrieval index (default: assets/templates/retrieval_index.bin)");
  cmd->add_option("--pairs", args->pairs, "Build this many (head, orientation) pairs in rank order and keep the one closest to the input")
      ->check(CLI::Range(1, 20))->capture_default_str();
  cmd->add_flag("--no-refine", args->no_refine, "Do not refine planes and sketches against the input (the paper's pipeline)");
  cmd->add_flag("--no-input-profiles", args->no_input_profiles, "Fit sketches to the decoded profile images only, not also to the input's optimal profiles");
  cmd->add_flag("--no-fine-profiles", args->no_fine_profiles,
                "Take the input's optimal profiles at 64² and choose loops by the 64³ field, not at the fine input's resolution");
  cmd->add_flag("--no-snap", args->no_snap, "Do not snap nearly coincident planes and nearly concentric circles before building");
  cmd->add_flag("--fillets", args->fillets,
                "Fillet the convex edges the input shows round, with the rounding radius estimated from the input "
                "(STEP, STL and the FreeCAD script; the model JSON stays sharp)");
  cmd->add_option("--fillet-radius", args->fillet_radius, "Fillet with this radius (input units) instead of the estimated one (implies --fillets)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--no-hole-features", args->no_hole_features,
                "Do not add the input's round holes that the recipe's extrusions fill (side holes, counterbores, holes a voxel "
                "across) as cut extrusions of their own after the recipe's");
  cmd->add_flag("--no-relations", args->no_relations,
                "Do not turn design intent (symmetric, aligned, equally edge-distant holes; bores concentric with bosses; "
                "through holes) into constraints");
  cmd->add_flag("--polygon-arcs,!--no-polygon-arcs", args->polygon_arcs,
                "Free-form polygon sketches (loops no template fits) get arcs where their outline runs on a circle "
                "(the default; --no-polygon-arcs: straight edges only)");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress or repair lines on stderr");
  cmd->callback([args, &exit_code] { exit_code = run_reconstruct(*args); });
}

void register_templates_index_command(CLI::App& app, int& exit_code) {
  CLI::App* templates = app.get_subcommand("templates");
  auto args = std::make_shared<IndexArgs>();
  auto* cmd = templates->add_subcommand("index", "Rebuild the retrieval index of the template variations (2D autoencoder embeddings)");
  cmd->add_option("-o,--output", args->out, "Output file (default: assets/templates/retrieval_index.bin)");
  cmd->add_option("--weights", args->weights, "2D autoencoder weights (default: assets/weights/profile_ae.pt)");
  cmd->add_option("--only", args->only, "Index only these templates (repeatable)");
  cmd->add_flag("--no-turns", args->no_turns, "Index each variation as drawn only (no quarter turns)");
  cmd->callback([args, &exit_code] { exit_code = run_index(*args); });
}

}  // namespace prismcad::app
