// prismcad: with a subcommand, runs it; with no subcommand (or just a file), opens the desktop application.
#include <CLI/CLI.hpp>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "app/cli_common.h"
#include "app/cmd_build.h"
#include "app/cmd_import.h"
#include "app/cmd_synth.h"
#include "app/cmd_templates.h"
#include "app/cmd_gui.h"
#include "app/cmd_eval.h"
#include "app/cmd_eval_heads.h"
#include "app/cmd_heads.h"
#include "app/cmd_reconstruct.h"
#include "app/cmd_bench2d.h"
#include "app/cmd_bench_equal.h"
#include "app/cmd_align.h"
#include "app/asset_paths.h"

using namespace prismcad::app;

int main(int argc, char** argv) {
  CLI::App app{"prismcad: rounded voxel models to editable prismatic CAD"};
  app.set_version_flag("--version", "prismcad 0.1.0");
  app.require_subcommand(0, 1);
  app.fallthrough(false);

  int exit_code = kExitOk;
  register_info_command(app, exit_code);
  register_voxelize_command(app, exit_code);
  register_round_command(app, exit_code);
  register_mesh_command(app, exit_code);
  register_templates_command(app, exit_code);
  register_templates_index_command(app, exit_code);
  register_import_command(app, exit_code);
  register_synth_command(app, exit_code);
  register_build_command(app, exit_code);
  register_heads_command(app, exit_code);
  register_eval_heads_command(app, exit_code);
  register_eval_command(app, exit_code);
  register_reconstruct_command(app, exit_code);
  register_bench2d_command(app, exit_code);
  register_bench_equal_command(app, exit_code);
  register_align_command(app, exit_code);
  register_gui_command(app, exit_code);

  std::string file;
  int max_frames = -1;
  app.add_option("file", file, "Model to open in the desktop application (default: the bundled sample)");
  app.add_option("--frames", max_frames, "Close the window after this many frames (for smoke tests)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  }
  if (app.get_subcommands().empty()) return open_gui(file.empty() ? bundled_sample_path() : file, max_frames);
  return exit_code;
}
