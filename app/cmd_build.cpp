// prismcad build (see cmd_build.h).
#include "app/cmd_build.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/cli_common.h"
#include "core/cad/build_repair.h"
#include "core/cad/cad_export.h"
#include "core/cad/freecad_export.h"
#include "core/model/model_json.h"

namespace prismcad::app {
namespace {

struct BuildArgs {
  std::string model;
  std::string step;
  std::string stl;
  std::string freecad;
  std::string json;
  bool no_repair = false;
};

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

int run_build(const BuildArgs& a) {
  Expected<ParametricModel> model = read_model_file(a.model);
  if (!model) return report_error(model.error());
  RepairBuildOptions opt;
  if (a.no_repair) opt.max_attempts = 1;
  Expected<RepairedBuild> built = build_solid_repaired(*model, opt);
  if (!built) return report_error(built.error().context(a.model));
  const CadSolid& solid = built->solid;
  const CadValidity& v = solid.validity();
  const Box3d& b = solid.bounds();
  const CadTimings& t = solid.timings();
  std::printf("recipe %c, %d extrusions, orientation %s\n", model->recipe_row().id, int(model->extrusions.size()),
              model->orientation.name().c_str());
  std::printf("valid solid: %d solid, %d faces, %d edges%s\n", v.solids, v.faces, v.edges,
              v.shape_fixed ? " (after ShapeFix)" : "");
  std::printf("volume %.9g, bounds [%.6g, %.6g, %.6g] - [%.6g, %.6g, %.6g]\n", solid.volume(), b.lo.x, b.lo.y, b.lo.z,
              b.hi.x, b.hi.y, b.hi.z);
  if (built->repaired())
    for (const RepairAction& r : built->report.actions) std::printf("repair: %s\n", r.what.c_str());
  std::printf("timings ms: faces %.2f prisms %.2f booleans %.2f unify %.2f transform %.2f check %.2f\n", t.faces_ms,
              t.prisms_ms, t.booleans_ms, t.unify_ms, t.transform_ms, t.check_ms);
  auto t0 = std::chrono::steady_clock::now();
  if (Status s = write_step(solid, a.step); !s) return report_error(s.error());
  std::printf("wrote %s (STEP AP214, %.2f ms)\n", a.step.c_str(), ms_since(t0));
  if (!a.stl.empty()) {
    if (Status s = write_stl(solid, a.stl); !s) return report_error(s.error());
    std::printf("wrote %s (STL)\n", a.stl.c_str());
  }
  if (!a.freecad.empty()) {
    FreeCadExportOptions fo;
    fo.solids = v.solids;
    if (Status s = write_freecad_script(a.freecad, built->model, fo); !s) return report_error(s.error());
    std::printf("wrote %s (FreeCAD script)\n", a.freecad.c_str());
  }
  if (!a.json.empty()) {
    if (Status s = write_model_file(a.json, built->model); !s) return report_error(s.error());
    std::printf("wrote %s (parametric model%s)\n", a.json.c_str(), built->repaired() ? ", repaired" : "");
  }
  return kExitOk;
}

}  // namespace

void register_build_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<BuildArgs>();
  CLI::App* cmd = app.add_subcommand("build", "Build a parametric model (JSON) into CAD: STEP, STL, FreeCAD script");
  cmd->add_option("model", args->model, "Parametric model file (prismcad.parametric_model JSON)")->required();
  cmd->add_option("-o,--output", args->step, "STEP file to write (AP214)")->required();
  cmd->add_option("--stl", args->stl, "Also write the tessellated solid as STL");
  cmd->add_option("--freecad", args->freecad, "Also write a FreeCAD Python script that rebuilds the part");
  cmd->add_option("--json", args->json, "Also write the model as built (after any repair)");
  cmd->add_flag("--no-repair", args->no_repair, "Fail instead of repairing touching loops or snapping planes");
  cmd->callback([args, &exit_code] { exit_code = run_build(*args); });
}

}  // namespace prismcad::app
