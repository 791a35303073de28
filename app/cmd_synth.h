#pragma once
// prismcad synth: writes synthetic training samples (core/data/synth.h) as sample directories
// (core/net/sample.h format) and prints the recipe / loop-family / rejection / rounding distribution.

namespace CLI { class App; }

namespace prismcad::app {

/// Registers `prismcad synth -n N --seed S -o DIR [--threads T] [--first K] [--rounding R|random]
/// [--recipe X] [--profiles] [--assets DIR]`; the callback stores its exit code in `exit_code`.
void register_synth_command(CLI::App& app, int& exit_code);

}  // namespace prismcad::app
