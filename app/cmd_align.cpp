// prismcad align FILE [--json OUT]: the rotation that turns a part into its own frame.
#include "app/cmd_align.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>
#include <string>

#include "app/cli_common.h"
#include "core/align/principal_frame.h"
#include "core/cad/step_read.h"
#include "core/common/atomic_file.h"
#include "core/input/load_input.h"
#include "core/mesh/marching_cubes.h"
#include "core/mesh/mesh_io.h"

namespace prismcad::app {
namespace {

struct AlignArgs {
  std::string file, json;
};

/// The surface of any input: a mesh as read, a STEP solid triangulated, a voxel grid meshed.
Expected<TriMesh> read_surface(const std::string& path) {
  auto fmt = detect_input_format(path);
  if (!fmt) return fmt.error();
  if (fmt->kind == InputKind::Mesh) return read_mesh(path);
  if (fmt->kind == InputKind::Step) {
    auto step = read_step(path);
    if (!step) return step.error();
    return std::move(step->mesh);
  }
  auto in = load_input(path);
  if (!in) return in.error();
  auto mesh = marching_cubes(in->sdf);
  if (!mesh) return mesh.error().context(path);
  return std::move(*mesh);
}

int run_align(const AlignArgs& a) {
  auto mesh = read_surface(a.file);
  if (!mesh) return report_error(mesh.error());
  auto f = principal_frame(*mesh);
  if (!f) return report_error(f.error().context(a.file));
  const Mat3d& r = f->rotation;
  std::printf("file:            %s\n", a.file.c_str());
  std::printf("triangles:       %zu\n", mesh->triangle_count());
  std::printf("method:          %s (%d axes from the part)\n", frame_method_name(f->method), f->found_axes);
  std::printf("angle:           %.4f degrees from the identity\n", f->angle_degrees);
  std::printf("agreeing area:   %.2f%% (x %.2f%%, y %.2f%%, z %.2f%%)\n", 100 * f->agreeing_share,
              100 * f->axis_share[0], 100 * f->axis_share[1], 100 * f->axis_share[2]);
  std::printf("centre:          [%g, %g, %g]\n", f->centre.x, f->centre.y, f->centre.z);
  for (int i = 0; i < 3; ++i)
    std::printf("%s[%+.9f, %+.9f, %+.9f]\n", i == 0 ? "rotation:        " : "                 ", r(i, 0), r(i, 1), r(i, 2));
  if (!a.json.empty()) {
    nlohmann::json j;
    j["file"] = a.file;
    j["method"] = frame_method_name(f->method);
    j["found_axes"] = f->found_axes;
    j["angle_degrees"] = f->angle_degrees;
    j["agreeing_share"] = f->agreeing_share;
    j["axis_share"] = {f->axis_share[0], f->axis_share[1], f->axis_share[2]};
    j["centre"] = {f->centre.x, f->centre.y, f->centre.z};
    j["rotation"] = {{r(0, 0), r(0, 1), r(0, 2)}, {r(1, 0), r(1, 1), r(1, 2)}, {r(2, 0), r(2, 1), r(2, 2)}};
    j["rotation_maps"] = "aligned = centre + rotation * (p - centre)";
    if (auto st = write_file_atomic(a.json, j.dump(2) + "\n"); !st) return report_error(st.error());
  }
  return kExitOk;
}

}  // namespace

void register_align_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<AlignArgs>();
  auto* cmd = app.add_subcommand("align", "Find the part's own frame: the rotation that makes its faces axis-aligned");
  cmd->add_option("file", args->file, "Mesh (STL, OBJ, PLY), STEP solid or voxel grid")->required();
  cmd->add_option("--json", args->json, "Also write the frame as JSON");
  cmd->callback([args, &exit_code] { exit_code = run_align(*args); });
}

}  // namespace prismcad::app
