#pragma once
// Internal to ui/: one function per panel (one .cpp each), called by frame() in this order. Each reads
// the Document and appends the commands its widgets issue.

#include <array>
#include <optional>
#include <vector>

#include "core/document/command.h"
#include <imgui.h>

#include "core/document/document.h"
#include "core/sketch/geometry.h"
#include "ui/ui_state.h"

namespace prismcad::ui {

using Commands = std::vector<Command>;

/// Heights the fixed bars take, pixels (for laying out the viewer between them).
float main_menu_bar(const Document& doc, UiState& st, Commands& out);
float status_bar(const Document& doc, UiState& st, Commands& out);
void viewer_panel(const Document& doc, UiState& st, float top, float bottom, Commands& out);
void file_browser_panel(const Document& doc, UiState& st, Commands& out);
void heads_panel(const Document& doc, UiState& st, float top, float bottom, Commands& out);
void profiles_panel(const Document& doc, UiState& st, float top, float bottom, Commands& out);
void sketches_panel(const Document& doc, UiState& st, float top, float bottom, Commands& out);
void parameters_panel(const Document& doc, UiState& st, float top, float bottom, Commands& out);
void export_panel(const Document& doc, UiState& st, Commands& out);
void interpolation_panel(const Document& doc, UiState& st, Commands& out);
void frame_panel(const Document& doc, UiState& st, Commands& out);
/// Shows the reconstruction's progress or error, or nothing when it is there; true when it is there.
bool reconstruction_ready(const Document& doc);
/// Deviation colour map: signed distance d (world units) over the symmetric range +-range: blue
/// (inside the target) through white (on it) to red (outside). RGB in [0, 1].
std::array<float, 3> deviation_color(double d, double range);
/// A line for a stage that is not ready: progress while pending, the error when it failed. True when
/// something was shown (the caller then has nothing else to draw).
bool stage_placeholder(const Document& doc, bool pending, const std::optional<Error>& error, const char* what);
void help_keys_panel(const Document& doc, UiState& st, Commands& out);
void error_dialog(const Document& doc, UiState& st, Commands& out);
void keyboard_shortcuts(const Document& doc, UiState& st, Commands& out);

/// A sketch picture's frame: `box` (voxel units, v up) fitted into the screen rectangle [lo, hi] with a
/// 4% margin, centred.
struct SketchView {
  Box2d box;
  ImVec2 lo, hi;
  ImVec2 map(Vec2d q) const;
};
/// Draws the constraint glyphs and dimension names of `s` (placed: translation + scale) over its
/// curves drawn in `view` (ui/sketch_glyphs.cpp).
void draw_sketch_glyphs(ImDrawList* dl, const ModelSketch& s, const SketchView& view);

/// The face normal for "snap z to a face": the first triangle of `surface` hit by the ray from `eye`
/// along `dir`, its normal averaged (area-weighted) over the triangles within `radius` of the hit that
/// face the same way within 30°, so a voxel surface's facets give the face's direction. nullopt when
/// the ray misses.
std::optional<Vec3d> pick_face_normal(const TriMesh& surface, const Vec3d& eye, const Vec3d& dir, double radius);

/// Sets the camera for a preset (fit frames `bounds`, keeping the direction).
void apply_view_preset(render::OrbitCamera& cam, ViewPreset preset, const Box3d* bounds);

}  // namespace prismcad::ui
