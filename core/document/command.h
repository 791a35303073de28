#pragma once
// Commands: every change to a Document, from a click, a shortcut, a script line or a test, is one of
// these values passed to Document::apply. The UI never changes the document another way, so a scripted
// run exercises exactly what a user does. Each command has a kind with a stable value (scripts and logs
// name it); pipeline stages append their commands (select head, swap sketch, set parameter,
// interpolate, export) as new alternatives and new kinds, never reusing a value.

#include <array>
#include <string>
#include <variant>
#include <vector>

namespace prismcad {

/// Stable ids (written in logs and scripts): never reuse a value.
enum class CommandKind : int {
  Open = 0,
  Frames = 1,
  SetRoundingPreview = 2,
  Panel = 3,
  View = 4,
  SetWireframe = 5,
  SetTransparency = 6,
  Undo = 7,
  Redo = 8,
  Cancel = 9,
  DismissError = 10,
  SelectHead = 11,
  SwapSketch = 12,
  SetParameter = 13,
  SetCadOverlay = 14,
  Export = 15,
  Interpolate = 16,
  PreviewParameter = 17,
  ExportInterpolation = 18,
  TurnFrame = 19,
  SnapFrame = 20,
  SetFrame = 21,
  SetFineResolution = 22,
  SetNetworkGrid = 23,
};

/// Panels the UI can show. Stable values; later stages add theirs.
enum class PanelId : int {
  FileBrowser = 0,
  HelpKeys = 1,
  Viewer = 2,
  Heads = 3,          ///< head gallery
  Profiles = 4,       ///< the chosen pair's profiles, envelopes and loops
  Sketches = 5,       ///< sketch browser
  Parameters = 6,     ///< the chosen sketches' dimensions
  Export = 7,
  Interpolation = 8,
  Frame = 9,          ///< the part's frame (alignment): angle, agreeing share, turns, snap to a face
};

/// How the viewer shows the CAD result over the target. Stable values.
enum class CadOverlay : int {
  Off = 0,        ///< the target only
  Solid = 1,      ///< the CAD surface, the target transparent around it
  Deviation = 2,  ///< the CAD surface coloured by its signed distance to the target, with a colour bar
};

/// Export formats. Stable values.
enum class ExportFormat : int { Step = 0, Stl = 1, ModelJson = 2, FreeCad = 3 };

/// Camera presets. Top looks down -z, front looks along +y, side along -x; iso from (+x, -y, +z).
enum class ViewPreset : int { Top = 0, Front = 1, Side = 2, Iso = 3, Fit = 4 };

namespace cmd {
struct Open { std::string path; };                ///< load a model file (worker thread)
struct Frames { int count = 1; };                 ///< scripts: render this many frames (no edit)
struct SetRoundingPreview { double radius = 0; }; ///< voxels; 0 = off. Edit (undoable)
struct Panel { PanelId id = PanelId::FileBrowser; bool open = true; };
struct View { ViewPreset preset = ViewPreset::Iso; };
struct SetWireframe { bool on = true; };          ///< edit (undoable)
struct SetTransparency { bool on = true; };       ///< edit (undoable)
struct Undo {};
struct Redo {};
struct Cancel {};                                 ///< cancel the running background job
struct DismissError {};
/// Overrides the (head, orientation) pair the network ranked best. Edit (undoable); recipe -1 clears
/// the override (back to the best-ranked pair).
struct SelectHead {
  int recipe = -1;       ///< recipe index 0..17 (scripts may name it "A".."R")
  int orientation = 0;   ///< index into all_orientations()
};
/// Swaps candidate `candidate` of loop `loop` (indices of the reconstruction's loops and their
/// candidates) into the model; the CAD rebuilds. Edit (undoable).
struct SwapSketch {
  int loop = 0;
  int candidate = 0;
};
/// Sets dimension `name` of loop `loop`'s sketch to `value` (sketch units or degrees) and re-solves;
/// a value the solver rejects leaves the document as it was. Edit (undoable).
struct SetParameter {
  int loop = 0;
  std::string name;
  double value = 0;
};
/// Display edit (undoable).
struct SetCadOverlay {
  CadOverlay mode = CadOverlay::Solid;
};
/// Writes the current CAD result (with the edits) to `path` (worker; atomic).
struct Export {
  ExportFormat format = ExportFormat::Step;
  std::string path;
};
/// Interpolates between loops `a` and `b` of the chosen pair's profiles (flat loop indices,
/// core/document/interpolation_stage.h) at `t` in [0, 1]. A view, not an edit (not undoable).
struct Interpolate {
  int a = 0, b = 1;
  double t = 0.5;
};
/// A parameter slider being dragged: as SetParameter, but a preview, not an edit (not undoable, no
/// error dialog for a value the solver rejects: the last previewed shape stays). The CAD preview shows
/// it as soon as it is rebuilt; queued rebuilds for older values are skipped. Any edit ends the
/// preview; the drag's release issues the SetParameter that commits it.
struct PreviewParameter {
  int loop = 0;
  std::string name;
  double value = 0;
};
/// Writes `frames` PNG images of the current interpolation's loops (a, b of the last interpolate
/// command) at t = i / (frames - 1), i = 0 .. frames - 1, into directory `dir` (created if missing) as
/// interpolation_000.png ... (worker; each file written atomically). Each image is the decoded
/// profile with the sketch fitted to it, as the interpolation panel shows it.
struct ExportInterpolation {
  std::string dir;
  int frames = 10;
};
/// Turns the part's frame by `quarters` quarter turns (right-handed) about its own axis `axis` (0 x,
/// 1 y, 2 z, as the viewer shows them): the input is aligned again with the new frame and the pipeline
/// reruns. Meshes and STEP only. Edit (undoable).
struct TurnFrame {
  int axis = 2;
  int quarters = 1;
};
/// Snaps the frame's z to `normal` (a face normal in the viewer's frame, e.g. the clicked face's):
/// the smallest turn that takes `normal` to +z. Meshes and STEP only. Edit (undoable).
struct SnapFrame {
  std::array<double, 3> normal{0, 0, 1};
};
/// Sets the frame as `prismcad reconstruct --align` does: "auto" (the frame found), "none" (the
/// input's pose) or a rotation input -> aligned (9 numbers row-major, or axis-angle ax,ay,az,degrees).
/// Meshes and STEP only. Edit (undoable).
struct SetFrame {
  std::string align = "auto";
};
/// Sets the fine input's cells per axis (0: off, the 64³ grid only, as before the fine input; else a
/// multiple of 64 in [64, 1024]; the panel offers 128, 256, 512): the open model is made again with it
/// (a mesh voxelized again in the same frame, a grid read again) and the pipeline reruns; later opens
/// use it too. Edit (undoable).
struct SetFineResolution {
  int cells = 256;
};
/// The viewer shows the network's 64³ grid's surface (what the network sees) instead of the fine
/// surface (core/document/model.h). Display edit (undoable).
struct SetNetworkGrid {
  bool on = true;
};
}  // namespace cmd

using Command = std::variant<cmd::Open, cmd::Frames, cmd::SetRoundingPreview, cmd::Panel, cmd::View,
                             cmd::SetWireframe, cmd::SetTransparency, cmd::Undo, cmd::Redo, cmd::Cancel,
                             cmd::DismissError, cmd::SelectHead, cmd::SwapSketch, cmd::SetParameter,
                             cmd::SetCadOverlay, cmd::Export, cmd::Interpolate, cmd::PreviewParameter,
                             cmd::ExportInterpolation, cmd::TurnFrame, cmd::SnapFrame, cmd::SetFrame,
                             cmd::SetFineResolution, cmd::SetNetworkGrid>;

CommandKind kind_of(const Command& c);
/// Script name of a kind: "open", "frames", "rounding_preview", "panel", "view", "wireframe",
/// "transparency", "undo", "redo", "cancel", "dismiss_error", "select_head", "swap_sketch", "set_parameter",
/// "cad_overlay", "export", "interpolate", "preview_parameter", "export_interpolation", "turn_frame",
/// "snap_frame", "set_frame", "fine", "network_grid".
const char* command_name(CommandKind k);
/// "file_browser", "help_keys", "viewer", "heads", "profiles", "sketches", "parameters", "export",
/// "interpolation", "frame".
const char* panel_name(PanelId p);
const char* view_preset_name(ViewPreset v);  ///< "top", "front", "side", "iso", "fit"
const char* cad_overlay_name(CadOverlay o);  ///< "off", "solid", "deviation"
const char* export_format_name(ExportFormat f);  ///< "step", "stl", "json", "freecad"

}  // namespace prismcad
