#pragma once
// prismcad reconstruct IN -o OUT.step [--json OUT.json] [--freecad OUT.py] [--stl OUT.stl]
//                      [--report OUT.json] [--head ID --orientation K] [--orientations 3|6|12] [-k K]
// Reads any input the program reads (voxel grid, mesh, STEP), normalises it to the canonical 64³ frame,
// runs the whole pipeline (core/infer/reconstruct.h) and writes the solid as STEP, and on request the
// parametric model (JSON), a FreeCAD script, an STL tessellation and the report (chosen head and
// orientation, candidates, repairs, validity, timings). Progress goes to stderr.
// Exit codes: 0 a valid solid was written; 2 an error (unreadable input, bad option, missing asset);
// 3 no valid solid could be made (the report, when asked for, is still written; no other output is).
//
// prismcad templates index [-o PATH] [--weights AE.pt] [--only NAME ...]
// Rebuilds the retrieval index (core/infer/retrieval.h) of the template variations with the 2D
// autoencoder; run it when the library, the variations or the autoencoder weights change.

#include <string>

#include "core/infer/reconstruct.h"

namespace CLI {
class App;
}

namespace prismcad::app {

constexpr int kExitNoSolid = 3;

/// The bundled assets (weights, index, templates); each path may be overridden by a non-empty argument.
ReconstructAssets default_reconstruct_assets(const std::string& extrusion_weights = {}, const std::string& profile_weights = {},
                                             const std::string& index = {});

void register_reconstruct_command(CLI::App& app, int& exit_code);
/// Adds `index` to the existing `templates` subcommand of `app`.
void register_templates_index_command(CLI::App& app, int& exit_code);

}  // namespace prismcad::app
