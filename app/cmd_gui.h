#pragma once
// `prismcad gui [FILE] [--headless --backend egl|osmesa --size WxH --script S.json --screenshot O.png
// --bench-frames N]` and `prismcad [FILE]` (no subcommand): the desktop application.
#include <string>

namespace CLI { class App; }

namespace prismcad::app {

/// Adds the `gui` subcommand; its callback sets `exit_code`.
void register_gui_command(CLI::App& app, int& exit_code);

/// The windowed GUI on FILE (empty: start empty). `max_frames` > 0 closes after that many frames
/// (smoke tests). Returns the process exit code.
int open_gui(const std::string& file, int max_frames = -1);

}  // namespace prismcad::app
