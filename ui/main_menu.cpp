// Main menu bar: File (open, recent), Edit (undo, redo), View (presets, display toggles), Pipeline (the
// stage panels: heads, profiles, sketches, parameters, export,
// interpolation), Help (keys).
#include <imgui.h>

#include <filesystem>

#include "ui/panels.h"

namespace prismcad::ui {

float main_menu_bar(const Document& doc, UiState& st, Commands& out) {
  float h = 0;
  if (!ImGui::BeginMainMenuBar()) return h;
  h = ImGui::GetWindowSize().y;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open...", "Ctrl+O")) out.push_back(cmd::Panel{PanelId::FileBrowser, true});
    if (ImGui::BeginMenu("Recent", !doc.recent_files().empty())) {
      for (const auto& f : doc.recent_files())
        if (ImGui::MenuItem(f.c_str())) out.push_back(cmd::Open{f});
      ImGui::EndMenu();
    }
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    if (ImGui::MenuItem("Undo", "Ctrl+Z", false, doc.can_undo())) out.push_back(cmd::Undo{});
    if (ImGui::MenuItem("Redo", "Ctrl+Y", false, doc.can_redo())) out.push_back(cmd::Redo{});
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    const struct { const char* label; const char* key; ViewPreset p; } views[] = {
        {"Fit", "F", ViewPreset::Fit}, {"Top", "1", ViewPreset::Top}, {"Front", "2", ViewPreset::Front},
        {"Side", "3", ViewPreset::Side}, {"Iso", "4", ViewPreset::Iso}};
    for (const auto& v : views)
      if (ImGui::MenuItem(v.label, v.key)) out.push_back(cmd::View{v.p});
    ImGui::Separator();
    if (ImGui::MenuItem("Wireframe", "W", doc.state().wireframe))
      out.push_back(cmd::SetWireframe{!doc.state().wireframe});
    if (ImGui::MenuItem("Transparency", "T", doc.state().transparent))
      out.push_back(cmd::SetTransparency{!doc.state().transparent});
    ImGui::Separator();
    // The target as the network sees it (its 64³ grid) instead of the fine surface.
    if (ImGui::MenuItem("Network grid 64³", nullptr, doc.state().network_grid))
      out.push_back(cmd::SetNetworkGrid{!doc.state().network_grid});
    if (ImGui::BeginMenu("Fine input")) {
      const struct { const char* label; int cells; } fine[] = {{"Off (64³ only)", 0}, {"128³", 128}, {"256³", 256}, {"512³", 512}};
      for (const auto& f : fine)
        if (ImGui::MenuItem(f.label, nullptr, doc.state().fine_resolution == f.cells) && doc.state().fine_resolution != f.cells)
          out.push_back(cmd::SetFineResolution{f.cells});
      ImGui::EndMenu();
    }
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Pipeline")) {
    const struct { const char* label; PanelId p; } panels[] = {{"Heads", PanelId::Heads}, {"Profiles", PanelId::Profiles},
        {"Sketches", PanelId::Sketches}, {"Parameters", PanelId::Parameters}, {"Export", PanelId::Export},
        {"Interpolation", PanelId::Interpolation}, {"Frame and input", PanelId::Frame}};
    for (const auto& p : panels)
      if (ImGui::MenuItem(p.label, nullptr, doc.panel_open(p.p))) out.push_back(cmd::Panel{p.p, !doc.panel_open(p.p)});
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    if (ImGui::MenuItem("Keys", "F1", doc.panel_open(PanelId::HelpKeys)))
      out.push_back(cmd::Panel{PanelId::HelpKeys, !doc.panel_open(PanelId::HelpKeys)});
    ImGui::EndMenu();
  }
  if (const Model* m = doc.model()) {
    std::string name = std::filesystem::path(m->path).filename().string();
    float w = ImGui::CalcTextSize(name.c_str()).x;
    ImGui::SameLine(ImGui::GetWindowWidth() - w - 16);
    ImGui::TextDisabled("%s", name.c_str());
  }
  ImGui::EndMainMenuBar();
  return h;
}

}  // namespace prismcad::ui
