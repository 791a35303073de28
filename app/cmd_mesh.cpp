// prismcad mesh IN -o OUT.stl|.ply|.obj [--iso 0]: marching cubes of a grid, in the grid's world frame.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "app/cli_common.h"
#include "core/input/load_input.h"
#include "core/mesh/marching_cubes.h"
#include "core/mesh/mesh_io.h"

namespace prismcad::app {
namespace {

struct MeshArgs {
  std::string input, output;
  double iso = 0;
};

int run_mesh(const MeshArgs& a) {
  auto in = load_input(a.input);
  if (!in) return report_error(in.error());
  MarchingCubesOptions mc;
  mc.iso = a.iso;
  auto mesh = marching_cubes(in->sdf, mc);
  if (!mesh) return report_error(mesh.error().context(a.input));
  if (mesh->empty())
    return report_error(Error(ErrorKind::InvalidValue, a.input + ": the grid has no surface at iso value " + std::to_string(a.iso)));
  if (auto st = write_mesh(a.output, *mesh); !st) return report_error(st.error());
  std::printf("wrote %s: %zu triangles, area %g, volume %g\n", a.output.c_str(), mesh->triangle_count(),
              surface_area(*mesh), signed_volume(*mesh));
  return kExitOk;
}

}  // namespace

void register_mesh_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<MeshArgs>();
  auto* cmd = app.add_subcommand("mesh", "Extract the iso-surface of a grid (marching cubes) as a mesh");
  cmd->add_option("input", args->input, "Voxel grid (or mesh / STEP, voxelized first)")->required();
  cmd->add_option("-o,--output", args->output, "Output mesh (.stl, .ply or .obj)")->required();
  cmd->add_option("--iso", args->iso, "Iso value, in the grid's distance units");
  cmd->callback([args, &exit_code] { exit_code = run_mesh(*args); });
}

}  // namespace prismcad::app
