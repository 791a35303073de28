// Test driver for the `build` subcommand: the registration app/main.cpp uses, on a bare CLI11 app, so
// the command is tested without the GUI and the other pipeline libraries.
#include <CLI/CLI.hpp>

#include "app/cli_common.h"
#include "app/cmd_build.h"

int main(int argc, char** argv) {
  CLI::App app{"prismcad (build only)"};
  app.require_subcommand(1);
  int exit_code = prismcad::app::kExitOk;
  prismcad::app::register_build_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : prismcad::app::kExitUsage;
  }
  return exit_code;
}
