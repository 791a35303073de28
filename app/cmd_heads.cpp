// prismcad heads: decode an input with every head of the extrusion network in every orientation and
// print the pairs ranked by BCE against the input's occupancy.
#include "app/cmd_heads.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/asset_paths.h"
#include "app/cli_common.h"
#include "core/common/atomic_file.h"
#include "core/infer/head_selection.h"
#include "core/input/load_input.h"
#include "core/mesh/marching_cubes.h"
#include "core/mesh/mesh_io.h"
#include "core/voxel/normalize.h"

namespace prismcad::app {
namespace {

struct HeadsArgs {
  std::string input, weights, json, mesh_dir, orientations = "6", rank = "bce";
  int top = 10;
};

/// The marching-cubes surface of a pair's φ, in the input's own frame and units.
Status write_pair_mesh(const RankedHead& p, const CanonicalTransform& t, const std::string& path) {
  Grid3f phi = phi_in_input_frame(p);
  phi.set_origin(t.offset);
  phi.set_spacing(t.scale);
  auto mesh = marching_cubes(phi);
  if (!mesh) return mesh.error().context(path);
  if (mesh->empty()) return {};  // a head that decodes nothing inside has no surface to write
  return write_mesh(path, *mesh);
}

int run_heads(const HeadsArgs& a) {
  auto set = parse_orientation_set(a.orientations);
  if (!set) return report_error(set.error());
  auto rank = parse_rank_criterion(a.rank);
  if (!rank) return report_error(rank.error());
  auto in = load_input(a.input);
  if (!in) return report_error(in.error());
  auto canon = to_canonical(in->sdf);
  if (!canon) return report_error(canon.error().context(a.input));
  const std::string weights = a.weights.empty() ? asset_path("weights/extrusion_net.pt") : a.weights;
  if (!std::filesystem::exists(weights))
    return report_error(Error(ErrorKind::Io, weights + ": no network weights (train them with prismcad-train 3d, or pass --weights)"));
  auto net = ExtrusionNet::load(weights);
  if (!net) return report_error(net.error());
  HeadSelectionOptions opt;
  opt.orientations = *set;
  opt.rank = *rank;
  opt.keep_phi = !a.mesh_dir.empty();
  opt.keep_profiles = false;
  auto ranking = rank_heads(*net, canon->sdf, opt);
  if (!ranking) return report_error(ranking.error().context(a.input));

  const auto& pairs = ranking->pairs;
  const int shown = std::min<int>(a.top, int(pairs.size()));
  std::printf("%4s  %-6s  %-3s  %-12s  %8s  %6s\n", "rank", "recipe", "o", "orientation", "bce", "iou");
  for (int i = 0; i < shown; ++i) {
    const HeadResult& r = pairs[i].result;
    std::printf("%4d  %-6c  %-3d  %-12s  %8.5f  %5.1f%%\n", i + 1, recipe_at(r.recipe).id, pairs[i].orientation_index,
                r.orient.name().c_str(), r.bce, 100.0 * r.iou);
  }
  std::fprintf(stderr, "prismcad heads: %zu pairs in %.3f s\n", pairs.size(), ranking->seconds);

  if (!a.json.empty()) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& p : pairs)
      list.push_back({{"recipe", std::string(1, recipe_at(p.result.recipe).id)},
                      {"orientation", p.orientation_index},
                      {"orientation_name", p.result.orient.name()},
                      {"bce", p.result.bce},
                      {"iou", p.result.iou}});
    if (auto st = write_file_atomic(a.json, list.dump(2) + "\n"); !st) return report_error(st.error());
  }
  if (!a.mesh_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(a.mesh_dir, ec);
    if (ec) return report_error(Error(ErrorKind::Io, a.mesh_dir + ": cannot create the directory: " + ec.message()));
    for (size_t i = 0; i < pairs.size(); ++i) {
      char name[64];
      std::snprintf(name, sizeof name, "rank%03zu_%c_o%d.stl", i + 1, recipe_at(pairs[i].result.recipe).id,
                    pairs[i].orientation_index);
      if (auto st = write_pair_mesh(pairs[i], canon->transform, (std::filesystem::path(a.mesh_dir) / name).string()); !st)
        return report_error(st.error());
    }
  }
  return kExitOk;
}

}  // namespace

void register_heads_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<HeadsArgs>();
  auto* cmd = app.add_subcommand("heads", "Rank every (head, orientation) pair of the extrusion network for an input");
  cmd->add_option("input", args->input, "Voxel grid, mesh or STEP file")->required();
  cmd->add_option("--weights", args->weights, "Network weights (default: assets/weights/extrusion_net.pt)");
  cmd->add_option("--orientations", args->orientations, "Orientations to try: 3 (the paper's), 6 or 12")->capture_default_str();
  cmd->add_option("--rank", args->rank, kRankOptionHelp)->capture_default_str();
  cmd->add_option("--top", args->top, "Rows to print")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--json", args->json, "Write every pair, best first, as JSON (recipe, orientation, bce, iou)");
  cmd->add_option("--mesh", args->mesh_dir, "Write each pair's marching-cubes surface (input frame) into this directory");
  cmd->callback([args, &exit_code] { exit_code = run_heads(*args); });
}

}  // namespace prismcad::app
