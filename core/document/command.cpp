#include "core/document/command.h"

namespace prismcad {

CommandKind kind_of(const Command& c) {
  struct V {
    CommandKind operator()(const cmd::Open&) const { return CommandKind::Open; }
    CommandKind operator()(const cmd::Frames&) const { return CommandKind::Frames; }
    CommandKind operator()(const cmd::SetRoundingPreview&) const { return CommandKind::SetRoundingPreview; }
    CommandKind operator()(const cmd::Panel&) const { return CommandKind::Panel; }
    CommandKind operator()(const cmd::View&) const { return CommandKind::View; }
    CommandKind operator()(const cmd::SetWireframe&) const { return CommandKind::SetWireframe; }
    CommandKind operator()(const cmd::SetTransparency&) const { return CommandKind::SetTransparency; }
    CommandKind operator()(const cmd::Undo&) const { return CommandKind::Undo; }
    CommandKind operator()(const cmd::Redo&) const { return CommandKind::Redo; }
    CommandKind operator()(const cmd::Cancel&) const { return CommandKind::Cancel; }
    CommandKind operator()(const cmd::DismissError&) const { return CommandKind::DismissError; }
    CommandKind operator()(const cmd::SelectHead&) const { return CommandKind::SelectHead; }
    CommandKind operator()(const cmd::SwapSketch&) const { return CommandKind::SwapSketch; }
    CommandKind operator()(const cmd::SetParameter&) const { return CommandKind::SetParameter; }
    CommandKind operator()(const cmd::SetCadOverlay&) const { return CommandKind::SetCadOverlay; }
    CommandKind operator()(const cmd::Export&) const { return CommandKind::Export; }
    CommandKind operator()(const cmd::Interpolate&) const { return CommandKind::Interpolate; }
    CommandKind operator()(const cmd::PreviewParameter&) const { return CommandKind::PreviewParameter; }
    CommandKind operator()(const cmd::ExportInterpolation&) const { return CommandKind::ExportInterpolation; }
    CommandKind operator()(const cmd::TurnFrame&) const { return CommandKind::TurnFrame; }
    CommandKind operator()(const cmd::SnapFrame&) const { return CommandKind::SnapFrame; }
    CommandKind operator()(const cmd::SetFrame&) const { return CommandKind::SetFrame; }
    CommandKind operator()(const cmd::SetFineResolution&) const { return CommandKind::SetFineResolution; }
    CommandKind operator()(const cmd::SetNetworkGrid&) const { return CommandKind::SetNetworkGrid; }
  };
  return std::visit(V{}, c);
}

const char* command_name(CommandKind k) {
  switch (k) {
    case CommandKind::Open: return "open";
    case CommandKind::Frames: return "frames";
    case CommandKind::SetRoundingPreview: return "rounding_preview";
    case CommandKind::Panel: return "panel";
    case CommandKind::View: return "view";
    case CommandKind::SetWireframe: return "wireframe";
    case CommandKind::SetTransparency: return "transparency";
    case CommandKind::Undo: return "undo";
    case CommandKind::Redo: return "redo";
    case CommandKind::Cancel: return "cancel";
    case CommandKind::DismissError: return "dismiss_error";
    case CommandKind::SelectHead: return "select_head";
    case CommandKind::SwapSketch: return "swap_sketch";
    case CommandKind::SetParameter: return "set_parameter";
    case CommandKind::SetCadOverlay: return "cad_overlay";
    case CommandKind::Export: return "export";
    case CommandKind::Interpolate: return "interpolate";
    case CommandKind::PreviewParameter: return "preview_parameter";
    case CommandKind::ExportInterpolation: return "export_interpolation";
    case CommandKind::TurnFrame: return "turn_frame";
    case CommandKind::SnapFrame: return "snap_frame";
    case CommandKind::SetFrame: return "set_frame";
    case CommandKind::SetFineResolution: return "fine";
    case CommandKind::SetNetworkGrid: return "network_grid";
  }
  return "?";
}

const char* panel_name(PanelId p) {
  switch (p) {
    case PanelId::FileBrowser: return "file_browser";
    case PanelId::HelpKeys: return "help_keys";
    case PanelId::Viewer: return "viewer";
    case PanelId::Heads: return "heads";
    case PanelId::Profiles: return "profiles";
    case PanelId::Sketches: return "sketches";
    case PanelId::Parameters: return "parameters";
    case PanelId::Export: return "export";
    case PanelId::Interpolation: return "interpolation";
    case PanelId::Frame: return "frame";
  }
  return "?";
}

const char* view_preset_name(ViewPreset v) {
  switch (v) {
    case ViewPreset::Top: return "top";
    case ViewPreset::Front: return "front";
    case ViewPreset::Side: return "side";
    case ViewPreset::Iso: return "iso";
    case ViewPreset::Fit: return "fit";
  }
  return "?";
}

}  // namespace prismcad

namespace prismcad {

const char* cad_overlay_name(CadOverlay o) {
  switch (o) {
    case CadOverlay::Off: return "off";
    case CadOverlay::Solid: return "solid";
    case CadOverlay::Deviation: return "deviation";
  }
  return "?";
}

const char* export_format_name(ExportFormat f) {
  switch (f) {
    case ExportFormat::Step: return "step";
    case ExportFormat::Stl: return "stl";
    case ExportFormat::ModelJson: return "json";
    case ExportFormat::FreeCad: return "freecad";
  }
  return "?";
}

}  // namespace prismcad
