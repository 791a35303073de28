// prismcad voxelize MESH|STEP -o OUT.npy [--res 64] [--bounds xmin,ymin,zmin,xmax,ymax,zmax]
#include <CLI/CLI.hpp>

#include <cstdio>
#include <sstream>

#include "app/cli_common.h"
#include "core/input/load_input.h"

namespace prismcad::app {
namespace {

struct VoxelizeArgs {
  std::string input, output, bounds;
  int res = 64;
  double margin = 2.0;
};

Expected<Box3d> parse_bounds(const std::string& s) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      return Error(ErrorKind::InvalidValue, "--bounds: '" + item + "' is not a number");
    }
  }
  if (v.size() != 6) return Error(ErrorKind::InvalidValue, "--bounds needs six numbers xmin,ymin,zmin,xmax,ymax,zmax, got " + std::to_string(v.size()));
  Box3d b;
  b.lo = {v[0], v[1], v[2]};
  b.hi = {v[3], v[4], v[5]};
  if (!(b.hi.x > b.lo.x && b.hi.y > b.lo.y && b.hi.z > b.lo.z))
    return Error(ErrorKind::InvalidValue, "--bounds: each max must exceed its min");
  return b;
}

int run_voxelize(const VoxelizeArgs& a) {
  InputOptions opt;
  opt.resolution = a.res;
  opt.margin = a.margin;
  opt.fine_resolution = 0;  // the voxelization itself: no fine input, no thin-part grid in its place
  if (!a.bounds.empty()) {
    auto b = parse_bounds(a.bounds);
    if (!b) return report_error(b.error());
    opt.bounds = *b;
  }
  auto fmt = detect_input_format(a.input);
  if (!fmt) return report_error(fmt.error());
  if (fmt->kind == InputKind::VoxelGrid)
    return report_error(Error(ErrorKind::Unsupported, a.input + ": is a " + fmt->name + " voxel grid already, not a mesh or STEP file (use 'prismcad round' or 'prismcad mesh' on grids)"));
  auto in = load_input(a.input, opt);
  if (!in) return report_error(in.error());
  for (const auto& w : in->warnings) std::fprintf(stderr, "prismcad: warning: %s: %s\n", a.input.c_str(), w.c_str());
  if (auto st = write_grid(a.output, in->sdf); !st) return report_error(st.error());
  const Grid3f& g = in->sdf;
  std::printf("wrote %s: %dx%dx%d, voxel size %g, origin [%g, %g, %g]\n", a.output.c_str(), g.nx(), g.ny(), g.nz(),
              g.spacing().x, g.origin().x, g.origin().y, g.origin().z);
  return kExitOk;
}

}  // namespace

void register_voxelize_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<VoxelizeArgs>();
  auto* cmd = app.add_subcommand("voxelize", "Voxelize a mesh or STEP solid into a signed distance grid");
  cmd->add_option("input", args->input, "Mesh (STL, OBJ, PLY) or STEP file")->required();
  cmd->add_option("-o,--output", args->output, "Output grid (.npy, .binvox or .vti)")->required();
  cmd->add_option("--res", args->res, "Voxels per axis")->check(CLI::Range(4, 512));
  cmd->add_option("--bounds", args->bounds, "World bounds xmin,ymin,zmin,xmax,ymax,zmax (default: the part centred in the canonical frame)");
  cmd->add_option("--margin", args->margin, "Canonical frame: empty voxels around the part per side")->check(CLI::Range(0.0, 100.0));
  cmd->callback([args, &exit_code] { exit_code = run_voxelize(*args); });
}

}  // namespace prismcad::app
