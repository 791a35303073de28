// prismcad-gui-osmesa: the headless GUI on an OSMesa context. OSMesa exports its own GL entry points,
// which cannot share a binary with GLVND's libOpenGL (glfw, egl), so `prismcad gui --headless --backend
// osmesa` runs this binary (found beside prismcad) with the same flags.
#include <CLI/CLI.hpp>

#include "app/gui/gui_options.h"
#include "app/gui/run_headless.h"

int main(int argc, char** argv) {
  CLI::App app{"prismcad headless GUI on OSMesa"};
  prismcad::app::GuiOptions opts;
  prismcad::app::add_gui_options(app, opts);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (!opts.headless) {
    std::fprintf(stderr, "prismcad-gui-osmesa: only --headless runs are possible with OSMesa\n");
    return 2;
  }
  if (opts.backend.empty()) opts.backend = "osmesa";
  return prismcad::app::headless_main(opts);
}
