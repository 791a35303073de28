#pragma once
// prismcad build: builds a parametric model file (core/model, format "prismcad.parametric_model") into
// CAD: STEP (AP214), optionally STL, a FreeCAD script and the (repaired) model JSON. Prints validity,
// volume, bounds, repairs and per-stage timings. Exit 0 with a valid solid written; 2 when the model
// cannot be read or no valid solid can be made (nothing is written then); 1 on a usage error.

namespace CLI { class App; }

namespace prismcad::app {

/// Registers `prismcad build MODEL.json -o OUT.step [--stl OUT.stl] [--freecad OUT.py] [--json OUT.json]
/// [--no-repair]`; the callback stores its exit code in `exit_code`.
void register_build_command(CLI::App& app, int& exit_code);

}  // namespace prismcad::app
