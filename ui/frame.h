#pragma once
// One UI frame: builds every panel from the Document with Dear ImGui and returns the commands the user
// issued this frame (clicks, shortcuts). Call between ImGui::NewFrame() and ImGui::Render(), with the
// GL context current (the viewer draws its meshes into an off-screen framebuffer). The caller applies
// the commands to the Document, as a script would.
//
// Layout: main menu bar on top, the 3D viewer filling the middle, a status bar at the bottom, and the
// floating panels (file browser, head gallery on the right, profiles on the left, Help ▸ Keys, error
// dialog) over the viewer.

#include <vector>

#include "core/document/command.h"
#include "core/document/document.h"
#include "ui/ui_state.h"

namespace prismcad::ui {

std::vector<Command> frame(const Document& doc, UiState& state);

/// Keyboard shortcuts, for the Help ▸ Keys panel and the README: {keys, what}.
struct Shortcut { const char* keys; const char* what; };
const std::vector<Shortcut>& shortcuts();

}  // namespace prismcad::ui
