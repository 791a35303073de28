// prismcad round IN -r R -o OUT: the rounding augmentation (offset in by R voxels, re-initialise the
// distance, offset out by R).
#include <CLI/CLI.hpp>

#include <cstdio>

#include "app/cli_common.h"
#include "core/input/load_input.h"
#include "core/voxel/grid_validate.h"
#include "core/voxel/rounding.h"

namespace prismcad::app {
namespace {

struct RoundArgs {
  std::string input, output;
  double radius = 0;
};

int run_round(const RoundArgs& a) {
  auto in = load_input(a.input);
  if (!in) return report_error(in.error());
  Grid3f rounded = round_sdf(in->sdf, a.radius);
  // A radius larger than half the part's thinnest section removes the part altogether.
  if (auto st = validate_sdf(rounded, a.input + " rounded by " + std::to_string(a.radius) + " voxels"); !st)
    return report_error(st.error());
  if (auto st = write_grid(a.output, rounded); !st) return report_error(st.error());
  std::printf("wrote %s: rounded by %g voxels\n", a.output.c_str(), a.radius);
  return kExitOk;
}

}  // namespace

void register_round_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RoundArgs>();
  auto* cmd = app.add_subcommand("round", "Round a model's edges by R voxels (the paper's augmentation)");
  cmd->add_option("input", args->input, "Voxel grid, mesh or STEP file")->required();
  cmd->add_option("-r,--radius", args->radius, "Rounding radius in voxels (e.g. 1.6, 3.7, 5.8, 8)")->required()->check(CLI::Range(0.0, 64.0));
  cmd->add_option("-o,--output", args->output, "Output grid (.npy, .binvox or .vti)")->required();
  cmd->callback([args, &exit_code] { exit_code = run_round(*args); });
}

}  // namespace prismcad::app
