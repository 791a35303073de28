// Keyboard shortcuts (windowed runs only). ImGui 1.86 indexes io.KeysDown by the platform's key codes;
// with the GLFW backend those are GLFW_KEY_* (letters and digits are their ASCII capitals).
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include "ui/panels.h"

namespace prismcad::ui {

void keyboard_shortcuts(const Document& doc, UiState& st, Commands& out) {
  ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  auto pressed = [](int key) { return ImGui::IsKeyPressed(key, false); };
  if (io.KeyCtrl) {
    if (pressed(GLFW_KEY_Z) && !io.KeyShift && doc.can_undo()) out.push_back(cmd::Undo{});
    if ((pressed(GLFW_KEY_Y) || (pressed(GLFW_KEY_Z) && io.KeyShift)) && doc.can_redo()) out.push_back(cmd::Redo{});
    if (pressed(GLFW_KEY_O)) out.push_back(cmd::Panel{PanelId::FileBrowser, true});
    return;
  }
  if (ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId)) return;
  if (pressed(GLFW_KEY_F)) out.push_back(cmd::View{ViewPreset::Fit});
  if (pressed(GLFW_KEY_1)) out.push_back(cmd::View{ViewPreset::Top});
  if (pressed(GLFW_KEY_2)) out.push_back(cmd::View{ViewPreset::Front});
  if (pressed(GLFW_KEY_3)) out.push_back(cmd::View{ViewPreset::Side});
  if (pressed(GLFW_KEY_4)) out.push_back(cmd::View{ViewPreset::Iso});
  if (pressed(GLFW_KEY_W)) out.push_back(cmd::SetWireframe{!doc.state().wireframe});
  if (pressed(GLFW_KEY_T)) out.push_back(cmd::SetTransparency{!doc.state().transparent});
  if (pressed(GLFW_KEY_F1)) out.push_back(cmd::Panel{PanelId::HelpKeys, !doc.panel_open(PanelId::HelpKeys)});
  if (pressed(GLFW_KEY_ESCAPE) && doc.busy()) out.push_back(cmd::Cancel{});
}

}  // namespace prismcad::ui
