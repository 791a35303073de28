#pragma once
// The windowed runner: a GLFW window with the ImGui GLFW platform backend, files dropped on the window
// opened, window layout (imgui.ini) and recent files kept in $XDG_CONFIG_HOME/prismcad (or
// ~/.config/prismcad), written atomically.

#include "app/gui/gui_options.h"

namespace prismcad::app {

/// Opens the window (and opts.file), runs until closed. Returns the process exit code.
int window_main(const GuiOptions& opts);

}  // namespace prismcad::app
