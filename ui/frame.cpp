#include "ui/frame.h"

#include <imgui.h>

#include "ui/panels.h"

namespace prismcad::ui {

UiState::UiState(UiOptions opts) : options(std::move(opts)) {
  apply_view_preset(camera, ViewPreset::Iso, nullptr);
}

Status UiState::init_gl() {
  auto g = std::make_unique<ViewerGl>();
  if (auto s = g->target.init(); !s) return s;
  if (auto s = g->rounded.init(); !s) return s;
  if (auto s = g->cad.init(); !s) return s;
  auto h = std::make_unique<HeadsGl>();
  if (auto s = h->renderer.init(); !s) return s;
  gl = std::move(g);
  heads_gl = std::move(h);
  profiles_gl = std::make_unique<ProfilesGl>();
  return {};
}

const std::vector<Shortcut>& shortcuts() {
  static const std::vector<Shortcut> k = {
      {"Ctrl+O", "File > Open (file browser)"},
      {"Ctrl+Z", "Undo"},
      {"Ctrl+Y / Ctrl+Shift+Z", "Redo"},
      {"F", "Fit the model to the view"},
      {"1 / 2 / 3 / 4", "Top / front / side / iso view"},
      {"W", "Toggle wireframe"},
      {"T", "Toggle transparency"},
      {"F1", "This panel"},
      {"Esc", "Cancel background work; close the error dialog"},
      {"Left drag", "Orbit"},
      {"Right or middle drag", "Pan"},
      {"Wheel", "Zoom"},
      {"Drop a file on the window", "Open it"},
  };
  return k;
}

std::vector<Command> frame(const Document& doc, UiState& st) {
  Commands out;
  float top = main_menu_bar(doc, st, out);
  float bottom = status_bar(doc, st, out);
  viewer_panel(doc, st, top, bottom, out);
  if (doc.panel_open(PanelId::FileBrowser)) file_browser_panel(doc, st, out);
  if (doc.panel_open(PanelId::Heads)) heads_panel(doc, st, top, bottom, out);
  if (doc.panel_open(PanelId::Profiles)) profiles_panel(doc, st, top, bottom, out);
  if (doc.panel_open(PanelId::Sketches)) sketches_panel(doc, st, top, bottom, out);
  if (doc.panel_open(PanelId::Parameters)) parameters_panel(doc, st, top, bottom, out);
  if (doc.panel_open(PanelId::Export)) export_panel(doc, st, out);
  if (doc.panel_open(PanelId::Interpolation)) interpolation_panel(doc, st, out);
  if (doc.panel_open(PanelId::Frame)) frame_panel(doc, st, out);
  if (doc.panel_open(PanelId::HelpKeys)) help_keys_panel(doc, st, out);
  error_dialog(doc, st, out);
  if (!st.options.headless) keyboard_shortcuts(doc, st, out);
  return out;
}

}  // namespace prismcad::ui
