// Help ▸ Keys: the shortcuts and mouse bindings.
#include <imgui.h>

#include "ui/frame.h"
#include "ui/panels.h"

namespace prismcad::ui {

void help_keys_panel(const Document& doc, UiState& st, Commands& out) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  // Top right corner of the viewer (the pivot keeps the auto-sized window inside the screen).
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + vp->Size.x - 16, vp->Pos.y + 64), ImGuiCond_FirstUseEver,
                          ImVec2(1.0f, 0.0f));
  bool open = true;
  if (ImGui::Begin("Keys", &open, ImGuiWindowFlags_AlwaysAutoResize)) {
    if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
      for (const auto& s : shortcuts()) {
        ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(0);
        ImGui::TextUnformatted(s.keys);
        ImGui::TableSetColumnIndex(1);
        ImGui::TextUnformatted(s.what);
      }
      ImGui::EndTable();
    }
  }
  ImGui::End();
  if (!open) out.push_back(cmd::Panel{PanelId::HelpKeys, false});
}

}  // namespace prismcad::ui
