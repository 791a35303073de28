#pragma once
// prismcad templates list | render | variations: the sketch template library from the command line.
//
//   prismcad templates list [--dir D]
//       one line per template: name, family, DOF left after solving (free, i.e. without the anchor),
//       variation count (from D/variations.json when present, else the configured count), parameters
//       as name=value[min,max] with unit.
//   prismcad templates render NAME [--set name=value ...] [--size N] -o out.png [--dir D]
//       solves the template with the given values and draws curves, constraint glyphs and labelled
//       dimensions into a PNG.
//   prismcad templates variations [--per-template N] [--count name=N ...] [-o PATH] [--dir D]
//       runs the variation flood over the library and writes the variations asset (default
//       D/variations.json); prints the count per template and the total.
// D defaults to the bundled assets/templates. Unknown template or parameter, a value out of range, or a
// sketch that cannot be solved: a message on stderr and exit code 2 (app/cli_common.h).

namespace CLI {
class App;
}

namespace prismcad::app {

/// Adds the `templates` subcommand (and its list/render/variations subcommands) to `app`; the chosen
/// subcommand's callback stores its exit code in `exit_code`.
void register_templates_command(CLI::App& app, int& exit_code);

}  // namespace prismcad::app
