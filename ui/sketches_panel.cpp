// Sketch browser and parameter panel over the chosen pair's reconstruction.
//
// Sketches: per loop (extrusion, outer loop or hole), the retrieved candidates drawn as small pictures
// of their placed profiles (all of a loop's candidates in one frame, so sizes compare), labelled with
// the template name and the fitted IoU ("pose" when only the pose was fitted); the candidate in use is
// framed. A click issues swap_sketch.
// Parameters: per loop, the sketch in use drawn with its constraint glyphs and dimension names
// (ui/sketch_glyphs.cpp), and its named dimensions as sliders over the template's range and as input
// fields. While a slider is dragged each new value is previewed (preview_parameter: re-solved, the CAD
// rebuilt, stale rebuilds skipped); the release or Enter commits it (set_parameter, one undoable
// edit); a rejected value shows the solver's reason in the error dialog and the field returns to the
// last good value. After the loops, the model's hole features: each cut's axis, depth and holes.
#include <imgui.h>

#include <algorithm>
#include <cstdio>

#include "core/recipe/recipe.h"
#include "core/sketch/geometry.h"
#include "ui/panels.h"

namespace prismcad::ui {

bool reconstruction_ready(const Document& doc) {
  if (!doc.model()) {
    ImGui::TextDisabled("Open a model to reconstruct it.");
    return false;
  }
  if (doc.options().assets.extrusion_weights.empty()) {
    ImGui::TextDisabled("The reconstruction's assets (networks, retrieval index) are not configured.");
    return false;
  }
  const auto& hs = doc.stages().heads;
  if (!doc.head_gallery()) {
    if (!stage_placeholder(doc, hs.pending, hs.error, "ranking heads")) ImGui::TextDisabled("No head ranking.");
    return false;
  }
  const auto& rs = doc.stages().recon;
  if (!doc.reconstruction()) {
    if (!stage_placeholder(doc, rs.pending, rs.error, "reconstructing")) ImGui::TextDisabled("Waiting for the reconstruction.");
    return false;
  }
  return true;
}

namespace {

const ImU32 kProfile = IM_COL32(40, 40, 40, 255);

/// Draws `profiles` (each in (u, v) voxel units) fitted into [lo, hi] with the frame `box`, v up.
void draw_profile(ImDrawList* dl, const Profile& p, const Box2d& box, ImVec2 lo, ImVec2 hi, ImU32 col, float width) {
  const double side = std::max(box.size().x, box.size().y) * 1.08 + 1e-9;
  const SketchView view{box, lo, hi};
  for (const auto& poly : flatten_profile(p, side / 200.0)) {
    if (poly.size() < 2) continue;
    std::vector<ImVec2> pts;
    pts.reserve(poly.size());
    for (const auto& q : poly) pts.push_back(view.map(q));
    dl->AddPolyline(pts.data(), int(pts.size()), col, ImDrawFlags_Closed, width);
  }
}

std::string loop_title(const LoopResult& l, int i) {
  char b[128];
  std::snprintf(b, sizeof b, "Loop %d: extrusion %d, %s of component %d (%d px)", i, l.extrusion, l.hole ? "hole" : "outer",
                l.component, l.pixels);
  return b;
}

/// The model's hole features (core/infer/hole_features.h), after the loops: per cut, its axis (the
/// input's), its depth, and each hole's diameter and the centre of its start, in the input's units. They are found again
/// from the input whenever the model is rebuilt, so they have no sliders of their own.
void hole_features_section(const ParametricModel& m) {
  if (!m.has_hole_features()) return;
  const double unit = m.transform.scale;
  for (size_t e = m.recipe_extrusions(); e < m.extrusions.size(); ++e) {
    const ModelExtrusion& x = m.extrusions[e];
    const char axis = "xyz"[m.orientation.src[size_t(int(x.axis))]];
    char title[160];
    std::snprintf(title, sizeof title, "Hole feature %zu: %zu hole%s along %c, depth %.3f", e - m.recipe_extrusions() + 1,
                  x.sketches.size(), x.sketches.size() == 1 ? "" : "s", axis, (x.end - x.start) * unit);
    if (!ImGui::CollapsingHeader(title, ImGuiTreeNodeFlags_DefaultOpen)) continue;
    for (size_t si = 0; si < x.sketches.size(); ++si) {
      const ModelSketch& s = x.sketches[si];
      const Box2d b = profile_bounds(s.placed_profile());
      const Vec3d c = model_recipe_to_world(m, profile_point(x.axis, b.center(), x.start));  // where the cut starts
      ImGui::TextDisabled("hole %zu: diameter %.3f from (%.2f, %.2f, %.2f)", si + 1, b.size().x * unit, c.x, c.y, c.z);
    }
  }
}

}  // namespace

void sketches_panel(const Document& doc, UiState& st, float top, float bottom, Commands& out) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + 8, vp->Pos.y + top + 36), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(560, vp->Size.y - top - bottom - 44), ImGuiCond_FirstUseEver);
  bool open = true;
  st.sketches.buttons.clear();
  if (ImGui::Begin("Sketches", &open) && reconstruction_ready(doc)) {
    const ReconstructResult& r = *doc.reconstruction();
    const SketchEdits& edits = doc.state().sketch_edits;
    const RankedHead& pair = r.ranking.pairs[size_t(r.pair)];
    ImGui::Text("Pair %c / orientation %d, %zu loops", recipe_at(pair.result.recipe).id, pair.orientation_index,
                r.loops.size());
    if (const CadPreview* cad = doc.cad_preview()) {
      const bool valid = cad->result.valid;
      ImGui::SameLine();
      ImGui::TextColored(valid ? ImVec4(0.5f, 0.9f, 0.5f, 1) : ImVec4(0.95f, 0.5f, 0.4f, 1), valid ? "valid solid" : "no valid solid");
    } else if (doc.stages().cad.pending) {
      ImGui::SameLine();
      ImGui::TextDisabled("building CAD ...");
    }
    const float ts = 96;
    for (int li = 0; li < int(r.loops.size()); ++li) {
      const LoopResult& l = r.loops[size_t(li)];
      if (!ImGui::CollapsingHeader(loop_title(l, li).c_str(), ImGuiTreeNodeFlags_DefaultOpen)) continue;
      ImGui::PushID(li);
      const int chosen = edited_choice(r, edits, li);
      // One frame for the loop's candidates: the union of their placed profiles.
      std::vector<Profile> placed(l.candidates.size());
      Box2d box;
      for (size_t c = 0; c < l.candidates.size(); ++c) {
        const ModelSketch* s = int(c) == chosen ? edited_sketch(r, edits, li) : &l.candidates[c].sketch;
        placed[c] = s->placed_profile();
        box.add(profile_bounds(placed[c]));
      }
      const int cols = std::max(1, int((ImGui::GetContentRegionAvail().x + 4) / (ts + 12)));
      for (size_t c = 0; c < l.candidates.size(); ++c) {
        const LoopCandidate& cand = l.candidates[c];
        if (c % size_t(cols) != 0) ImGui::SameLine();
        ImGui::BeginGroup();
        ImGui::PushID(int(c));
        ImVec2 lo = ImGui::GetCursorScreenPos();
        if (ImGui::InvisibleButton("##cand", ImVec2(ts, ts)) && int(c) != chosen)
          out.push_back(cmd::SwapSketch{li, int(c)});
        const bool hovered = ImGui::IsItemHovered();
        ImVec2 hi(lo.x + ts, lo.y + ts);
        st.sketches.buttons.push_back({li, int(c), lo.x, lo.y, hi.x, hi.y});
        ImDrawList* dl = ImGui::GetWindowDrawList();
        dl->AddRectFilled(lo, hi, hovered ? IM_COL32(215, 232, 250, 255) : IM_COL32(235, 240, 245, 255), 3.0f);
        if (!box.empty()) draw_profile(dl, placed[c], box, lo, hi, kProfile, 1.5f);
        if (int(c) == chosen) dl->AddRect(lo, hi, IM_COL32(250, 200, 60, 255), 3.0f, 0, 3.0f);
        char name[24];
        std::snprintf(name, sizeof name, "%.14s", cand.template_name.c_str());
        ImGui::TextUnformatted(name);
        ImGui::TextDisabled("IoU %.2f %s", cand.fitted_iou, cand.fitted ? "fit" : "pose");
        if (hovered) ImGui::SetTooltip("%s (variation %d), embedding distance %.3f", cand.template_name.c_str(),
                                       cand.variation, cand.embedding_distance);
        ImGui::PopID();
        ImGui::EndGroup();
      }
      ImGui::PopID();
    }
  }
  ImGui::End();
  if (!open) out.push_back(cmd::Panel{PanelId::Sketches, false});
}

void parameters_panel(const Document& doc, UiState& st, float top, float bottom, Commands& out) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float width = 400;
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + vp->Size.x - width - 8, vp->Pos.y + top + 36), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(width, vp->Size.y - top - bottom - 44), ImGuiCond_FirstUseEver);
  bool open = true;
  if (ImGui::Begin("Parameters", &open) && reconstruction_ready(doc)) {
    const ReconstructResult& r = *doc.reconstruction();
    const SketchEdits& edits = doc.shown_edits();  // a drag's preview while one is in progress
    for (int li = 0; li < int(r.loops.size()); ++li) {
      const ModelSketch* s = edited_sketch(r, edits, li);
      if (!s) continue;
      char title[160];
      std::snprintf(title, sizeof title, "Loop %d: %s%s", li, s->template_name.c_str(), edits.sketch.count(li) ? " (edited)" : "");
      if (!ImGui::CollapsingHeader(title, ImGuiTreeNodeFlags_DefaultOpen)) continue;
      ImGui::PushID(li);
      // The sketch itself, placed, with its constraint glyphs and dimension names.
      const float side = 180;
      ImVec2 lo = ImGui::GetCursorScreenPos();
      ImGui::Dummy(ImVec2(side, side));
      ImDrawList* dl = ImGui::GetWindowDrawList();
      const ImVec2 hi(lo.x + side, lo.y + side);
      dl->AddRectFilled(lo, hi, IM_COL32(235, 240, 245, 255), 3.0f);
      Profile placed = s->placed_profile();
      // Room for the glyphs and names around the curves: the profile's bounds grown by a quarter.
      Box2d box = profile_bounds(placed);
      if (!box.empty()) {
        const Vec2d grow = Vec2d{1, 1} * (0.24 * std::max(box.size().x, box.size().y));
        box.add(box.lo - grow);
        box.add(box.hi + grow);
      }
      dl->PushClipRect(lo, hi, true);
      draw_profile(dl, placed, box, lo, hi, kProfile, 1.5f);
      draw_sketch_glyphs(dl, *s, SketchView{box, lo, hi});
      dl->PopClipRect();
      ImGui::SameLine();
      ImGui::BeginGroup();
      ImGui::TextDisabled("IoU %.2f, scale %.3f", s->fitted_iou, s->scale);
      ImGui::TextDisabled("%zu constraints, %zu dimensions", s->sketch.constraints.size(), s->sketch.dimensions.size());
      ImGui::EndGroup();
      for (size_t di = 0; di < s->sketch.dimensions.size(); ++di) {
        const Dimension& d = s->sketch.dimensions[di];
        ImGui::PushID(int(di));
        // While the slider is held its value lives in the UI; otherwise it follows the document.
        auto key = std::make_pair(li, d.name);
        auto it = std::find_if(st.sketches.editing.begin(), st.sketches.editing.end(),
                               [&](const auto& e) { return e.first == key; });
        float v = it != st.sketches.editing.end() ? float(it->second) : float(d.value);
        ImGui::SetNextItemWidth(170);
        const bool moved = ImGui::SliderFloat("##slider", &v, float(d.min), float(d.max), "%.2f");
        const bool active = ImGui::IsItemActive();
        // While dragging, each new value is previewed (re-solved, the CAD rebuilt as fast as it can);
        // the release commits it.
        if (moved && active) out.push_back(cmd::PreviewParameter{li, d.name, double(v)});
        const bool released = ImGui::IsItemDeactivatedAfterEdit();
        if (active) {
          if (it == st.sketches.editing.end()) st.sketches.editing.push_back({key, v});
          else it->second = v;
        } else if (it != st.sketches.editing.end()) {
          st.sketches.editing.erase(it);
        }
        if (released) out.push_back(cmd::SetParameter{li, d.name, double(v)});
        ImGui::SameLine();
        double typed = d.value;
        ImGui::SetNextItemWidth(80);
        if (ImGui::InputDouble("##value", &typed, 0, 0, "%.3f", ImGuiInputTextFlags_EnterReturnsTrue) && typed != d.value)
          out.push_back(cmd::SetParameter{li, d.name, typed});
        ImGui::SameLine();
        ImGui::TextUnformatted(d.name.c_str());
        if (ImGui::IsItemHovered() && !d.description.empty()) ImGui::SetTooltip("%s", d.description.c_str());
        ImGui::PopID();
      }
      ImGui::PopID();
    }
    hole_features_section(doc.cad_preview() ? doc.cad_preview()->result.model : r.model);
    if (doc.stages().cad.pending) ImGui::TextDisabled("rebuilding the CAD ...");
    else if (const CadPreview* cad = doc.cad_preview())
      if (!st.options.headless) ImGui::TextDisabled("rebuilt in %.1f ms", cad->rebuild_ms);
  }
  ImGui::End();
  if (!open) out.push_back(cmd::Panel{PanelId::Parameters, false});
}

}  // namespace prismcad::ui
