// Frame: the part's own frame as the alignment stage found it (core/input load_input.h, core/align):
// how far it lies from the input's pose, how it was found and how much of the surface agrees with it;
// quarter turns about each of its axes, "snap z to a face" (the next click on the viewer picks the
// face), back to the frame found (auto) or to the input's pose (none). Every button issues a frame
// command (turn_frame, snap_frame, set_frame), which the Document applies as an undoable edit; the
// viewer draws the frame's axes on the part while this panel is open. Below, the input: what the viewer
// shows (the fine surface, or the network's 64³ grid with the toggle), the fine input's resolution (a
// change makes the model again: set_fine_resolution) and the 64³ grid toggle (set_network_grid).
#include <imgui.h>

#include <cstdio>

#include "ui/panels.h"

namespace prismcad::ui {

void frame_panel(const Document& doc, UiState& st, Commands& out) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + vp->Size.x - 340, vp->Pos.y + 60), ImGuiCond_FirstUseEver);
  bool open = true;
  if (ImGui::Begin("Frame and input###Frame", &open, ImGuiWindowFlags_AlwaysAutoResize)) {
    const Model* m = doc.model();
    if (!m) {
      ImGui::TextDisabled("No model.");
    } else if (!m->source) {
      ImGui::TextWrapped("Voxel grid: shown in the file's frame.");
      ImGui::TextDisabled("prismcad reconstruct --align auto turns grids.");
    } else {
      const InputAlignment& al = m->alignment;
      ImGui::Text("alignment: %s", align_mode_name(al.mode));
      if (al.rotated)
        ImGui::Text("turned %.2f deg from the input's pose", al.angle_degrees);
      else
        ImGui::Text("in the input's pose");
      if (!al.method.empty()) ImGui::Text("found from %s, %d axes", al.method.c_str(), al.found_axes);
      if (al.agreeing_share >= 0)
        ImGui::Text("%.1f%% of the area agrees%s", 100.0 * al.agreeing_share, al.smoothed ? " (smoothed)" : "");
      ImGui::Separator();
      ImGui::TextUnformatted("Quarter turns about the frame's axes");
      const char* names[] = {"x", "y", "z"};
      for (int a = 0; a < 3; ++a) {
        char minus[16], plus[16];
        std::snprintf(minus, sizeof minus, "-90 %s", names[a]);
        std::snprintf(plus, sizeof plus, "+90 %s", names[a]);
        if (ImGui::Button(minus)) out.push_back(cmd::TurnFrame{a, -1});
        ImGui::SameLine();
        if (ImGui::Button(plus)) out.push_back(cmd::TurnFrame{a, 1});
        if (a < 2) ImGui::SameLine();
      }
      if (ImGui::Checkbox("Snap z to a clicked face", &st.frame_pick) && st.frame_pick)
        ImGui::SetWindowFocus(nullptr);
      if (st.frame_pick) ImGui::TextColored(ImVec4(0.95f, 0.75f, 0.45f, 1), "click a face in the viewer");
      if (ImGui::Button("Frame found (auto)")) out.push_back(cmd::SetFrame{"auto"});
      ImGui::SameLine();
      if (ImGui::Button("Input's pose (none)")) out.push_back(cmd::SetFrame{"none"});
    }
    ImGui::Separator();
    // The input: the fine surface shown, the fine input's cells per axis, the network's 64³ grid.
    if (m) {
      if (doc.state().network_grid)
        ImGui::Text("shown: the network's 64³ grid");
      else
        ImGui::Text("shown: %s", m->surface_label.c_str());
    }
    const int values[] = {0, 128, 256, 512};
    const char* labels[] = {"off (64³ only)", "128³", "256³", "512³"};
    const int cur = doc.state().fine_resolution;
    int sel = -1;
    for (int i = 0; i < 4; ++i)
      if (values[i] == cur) sel = i;
    char custom[32];
    std::snprintf(custom, sizeof custom, "%d³", cur);
    ImGui::SetNextItemWidth(140);
    if (ImGui::BeginCombo("Fine input", sel >= 0 ? labels[sel] : custom)) {
      for (int i = 0; i < 4; ++i)
        if (ImGui::Selectable(labels[i], i == sel) && i != sel) out.push_back(cmd::SetFineResolution{values[i]});
      ImGui::EndCombo();
    }
    bool network = doc.state().network_grid;
    if (ImGui::Checkbox("Network grid 64³ (what the network sees)", &network)) out.push_back(cmd::SetNetworkGrid{network});
  }
  ImGui::End();
  if (!open) {
    st.frame_pick = false;
    out.push_back(cmd::Panel{PanelId::Frame, false});
  }
}

}  // namespace prismcad::ui
