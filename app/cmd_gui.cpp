#include "app/cmd_gui.h"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <vector>

#include "app/gui/gui_options.h"
#include "app/gui/run_headless.h"
#include "app/gui/run_window.h"
#include "render/gl_context.h"

namespace prismcad::app {
namespace {

/// OSMesa is not in this binary (its GL cannot share one with GLVND): run prismcad-gui-osmesa, found
/// beside this executable, with the same options. Returns only on failure.
int exec_osmesa_runner(const GuiOptions& o) {
  std::error_code ec;
  auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  std::string runner = (exe.parent_path() / "prismcad-gui-osmesa").string();
  std::vector<std::string> args = {runner, "--headless", "--backend", "osmesa", "--size", o.size};
  if (!o.script.empty()) args.insert(args.end(), {"--script", o.script});
  if (!o.screenshot.empty()) args.insert(args.end(), {"--screenshot", o.screenshot});
  if (o.bench_frames > 0) args.insert(args.end(), {"--bench-frames", std::to_string(o.bench_frames)});
  if (o.bench_full_redraw) args.push_back("--bench-full-redraw");
  if (!o.file.empty()) args.push_back(o.file);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  execv(runner.c_str(), argv.data());
  std::fprintf(stderr, "prismcad gui: the osmesa backend needs %s beside prismcad (%s)\n", runner.c_str(),
               std::strerror(errno));
  return 1;
}

int run(const GuiOptions& o) {
  if (o.headless) {
    auto compiled = render::compiled_backends();
    bool here = o.backend.empty() || std::find(compiled.begin(), compiled.end(), o.backend) != compiled.end();
    if (!here && o.backend == "osmesa") return exec_osmesa_runner(o);
    return headless_main(o);
  }
  if (!o.backend.empty() && o.backend != "glfw") {
    std::fprintf(stderr, "prismcad gui: --backend %s is headless: add --headless\n", o.backend.c_str());
    return 2;
  }
  if (!o.script.empty() || !o.screenshot.empty()) {
    std::fprintf(stderr, "prismcad gui: --script and --screenshot need --headless\n");
    return 2;
  }
  return window_main(o);
}

}  // namespace

void register_gui_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<GuiOptions>();
  CLI::App* cmd = app.add_subcommand("gui", "Open the desktop application (or run it headless with a script)");
  add_gui_options(*cmd, *opts);
  cmd->callback([opts, &exit_code] { exit_code = run(*opts); });
}

int open_gui(const std::string& file, int max_frames) {
  GuiOptions o;
  o.file = file;
  o.max_frames = max_frames;
  return run(o);
}

}  // namespace prismcad::app
