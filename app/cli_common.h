#pragma once
// Shared pieces of the prismcad subcommands: exit codes and error reporting.
//
// Exit codes: 0 success; 1 usage error (bad or missing arguments, from CLI11); 2 an error in the work
// itself (a file that cannot be read, a value out of range), with a message naming the file and the
// problem on stderr; further codes are documented by the subcommands that use them.

#include <iostream>
#include <string>

#include "core/common/expected.h"

namespace CLI { class App; }

namespace prismcad::app {

constexpr int kExitOk = 0;
constexpr int kExitUsage = 1;
constexpr int kExitError = 2;

/// Help of the --rank option of the commands that rank (head, orientation) pairs.
inline constexpr const char* kRankOptionHelp =
    "What selects the (head, orientation) pair: bce (the paper: BCE with the input's occupancy), iou "
    "(IoU with it, 0.01 less per extrusion beyond the first) or synthesis (reconstruct and eval: every "
    "recipe x orientation synthesised from the input and ranked by description length, core/infer/pair_search.h)";

/// Help of the --synthesis-band option (core/infer/pair_search.h SynthesisOptions::surface_band).
inline constexpr const char* kSynthesisBandHelp =
    "--rank synthesis: a wrong voxel within this many voxels of the input's surface costs |distance| / band "
    "of a voxel in the description length (it is partly inside; 0: every wrong voxel costs 1, as before the band)";

/// Prints "prismcad: error: <message>" on stderr and returns kExitError.
inline int report_error(const Error& e) {
  std::cerr << "prismcad: error: " << e.message << "\n";
  return kExitError;
}

/// Each subcommand registers itself on the root app; its callback stores its exit code in `exit_code`.
void register_info_command(CLI::App& app, int& exit_code);
void register_voxelize_command(CLI::App& app, int& exit_code);
void register_round_command(CLI::App& app, int& exit_code);
void register_mesh_command(CLI::App& app, int& exit_code);

}  // namespace prismcad::app
