#pragma once
// Options of `prismcad gui` (and of prismcad-gui-osmesa, which takes the same flags), and their CLI11
// definition, shared by both binaries.

#include <string>

namespace CLI { class App; }
namespace prismcad { struct DocumentOptions; }

namespace prismcad::app {

struct GuiOptions {
  std::string file;            ///< model to open at start (empty: nothing)
  bool headless = false;       ///< render off-screen, no window, no input, no settings files
  std::string backend;         ///< glfw | egl | osmesa; empty: glfw windowed, the first headless one headless
  std::string size = "1280x800";  ///< WIDTHxHEIGHT, pixels
  std::string script;          ///< headless: JSON list of commands (core/document/command_json.h)
  std::string screenshot;      ///< headless: PNG written after the script (and 3 settling frames)
  int bench_frames = 0;        ///< headless: time this many extra frames and print the statistics
  bool bench_full_redraw = false;  ///< headless: the timed frames redraw every pixel (no damage tracking)
  int max_frames = -1;         ///< windowed: close after this many frames (smoke tests); -1 = never
  int settle_frames = 3;       ///< headless: frames rendered after the script, before the screenshot
  /// The fine input's cells per axis for opens (DocumentOptions::fine_resolution): 0 = off (the 64³
  /// grid only, the view and deviation as before the fine input), else a multiple of 64 in [64, 1024].
  int fine = 256;
};

/// Adds the options above to `cmd` (a subcommand or an app).
void add_gui_options(CLI::App& cmd, GuiOptions& opts);

/// Sets what these options say about the document (the fine resolution) in `doc`.
void apply_gui_options(const GuiOptions& opts, prismcad::DocumentOptions& doc);

/// Parses "1280x800". Returns false when malformed or out of [16, 16384].
bool parse_size(const std::string& s, int& width, int& height);

}  // namespace prismcad::app
