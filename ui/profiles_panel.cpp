// Profiles: per extrusion of the chosen (head, orientation) pair, the decoded profile image (dark
// outside, light inside, u to the right and v up) with the outlines of the loops extracted from it
// (outer loops green, holes red, numbered in extraction order), and the start and end envelope arrays
// as plots with the chosen planes marked (yellow: start, cyan: end). All of it read from the
// Document's profile stage; the images are uploaded once per stage result.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/recipe/recipe.h"
#include "ui/panels.h"

namespace prismcad::ui {
namespace {

const uint8_t kOuter[3] = {90, 220, 110}, kHole[3] = {240, 80, 80};

/// The profile image as RGBA, top row = highest v, with every loop's boundary pixels coloured.
render::Image profile_picture(const ExtrusionProfile& e) {
  const Grid2f& im = e.image;
  render::Image out;
  out.width = im.nu();
  out.height = im.nv();
  out.rgba.assign(size_t(out.width) * out.height * 4, 255);
  auto px = [&](int p, int q) { return &out.rgba[(size_t(out.height - 1 - q) * out.width + p) * 4]; };
  for (int q = 0; q < im.nv(); ++q) {
    for (int p = 0; p < im.nu(); ++p) {
      const float occ = 1.0f / (1.0f + std::exp(im(p, q)));  // logits of outside
      uint8_t* c = px(p, q);
      c[0] = uint8_t(30 + occ * (170 - 30));
      c[1] = uint8_t(32 + occ * (205 - 32));
      c[2] = uint8_t(38 + occ * (235 - 38));
    }
  }
  for (const ProfileLoop& l : e.loops.loops) {
    const Grid2u8& m = l.mask;
    if (m.nu() != im.nu() || m.nv() != im.nv()) continue;
    const uint8_t* col = l.hole ? kHole : kOuter;
    for (int q = 0; q < m.nv(); ++q) {
      for (int p = 0; p < m.nu(); ++p) {
        if (!m(p, q)) continue;
        bool edge = p == 0 || q == 0 || p == m.nu() - 1 || q == m.nv() - 1 || !m(p - 1, q) || !m(p + 1, q) ||
                    !m(p, q - 1) || !m(p, q + 1);
        if (!edge) continue;
        uint8_t* c = px(p, q);
        c[0] = col[0];
        c[1] = col[1];
        c[2] = col[2];
      }
    }
  }
  return out;
}

void sync_images(const ProfileStage* ps, ProfilesGl& gl) {
  if (gl.stage == ps) return;
  gl.stage = ps;
  gl.images.clear();
  if (!ps) return;
  for (const auto& e : ps->extrusions) {
    auto t = std::make_unique<render::Texture>();
    t->upload(profile_picture(e));
    gl.images.push_back(std::move(t));
  }
}

/// An envelope array plot with a vertical marker at `plane` (voxel units; entry k sits at k + 0.5).
void envelope_plot(const char* label, const std::vector<float>& a, bool mark, double plane, ImU32 color) {
  if (a.empty()) return;
  const auto [lo, hi] = std::minmax_element(a.begin(), a.end());
  const float pad = 0.05f * std::max(1e-3f, *hi - *lo);
  ImVec2 size(ImGui::GetContentRegionAvail().x, 56);
  ImGui::PlotLines(label, a.data(), int(a.size()), 0, nullptr, *lo - pad, *hi + pad, size);
  ImVec2 r0 = ImGui::GetItemRectMin(), r1 = ImGui::GetItemRectMax();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  // PlotLines spans the samples' indices 0..n-1 over the frame's inner width.
  const ImGuiStyle& s = ImGui::GetStyle();
  const float x0 = r0.x + s.FramePadding.x, x1 = r1.x - s.FramePadding.x;
  // Zero line: the plane's threshold.
  if (*lo < 0 && *hi > 0) {
    float t = (0 - (*lo - pad)) / ((*hi + pad) - (*lo - pad));
    float y = r1.y - s.FramePadding.y - t * (r1.y - r0.y - 2 * s.FramePadding.y);
    dl->AddLine(ImVec2(x0, y), ImVec2(x1, y), IM_COL32(255, 255, 255, 60));
  }
  if (mark) {
    double k = std::clamp(plane - 0.5, 0.0, double(a.size() - 1));
    float x = x0 + float(k / double(a.size() - 1)) * (x1 - x0);
    dl->AddLine(ImVec2(x, r0.y), ImVec2(x, r1.y), color, 2.0f);
  }
}

void extrusion_section(const ProfileStage& ps, size_t i, ProfilesGl& gl) {
  const ExtrusionProfile& e = ps.extrusions[i];
  const Recipe& r = recipe_at(ps.recipe);
  const ExtrusionSpec& ex = r.extrusions[size_t(e.extrusion)];
  char head[160];
  if (e.planes_ok)
    std::snprintf(head, sizeof head, "Extrusion %d: %s %s, planes %.2f .. %.2f", e.extrusion, axis_name(ex.axis),
                  op_name(ex.op), e.start_plane, e.end_plane);
  else
    std::snprintf(head, sizeof head, "Extrusion %d: %s %s, no planes", e.extrusion, axis_name(ex.axis), op_name(ex.op));
  if (!ImGui::CollapsingHeader(head, ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::PushID(int(i));
  const float side = std::min(256.0f, ImGui::GetContentRegionAvail().x);
  ImVec2 lo = ImGui::GetCursorScreenPos();
  if (i < gl.images.size() && gl.images[i]->valid()) {
    ImTextureID tex = reinterpret_cast<ImTextureID>(static_cast<intptr_t>(gl.images[i]->texture()));
    ImGui::Image(tex, ImVec2(side, side));
  } else {
    ImGui::Dummy(ImVec2(side, side));
  }
  // Loop numbers at their bounding boxes (profile pixel (p, q) is drawn at column p, row n-1-q).
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float s = side / float(std::max(1, e.image.nu()));
  for (size_t k = 0; k < e.loops.loops.size(); ++k) {
    const ProfileLoop& l = e.loops.loops[k];
    ImVec2 a(lo.x + l.lo[0] * s, lo.y + (e.image.nv() - 1 - l.hi[1]) * s);
    ImVec2 b(lo.x + (l.hi[0] + 1) * s, lo.y + (e.image.nv() - l.lo[1]) * s);
    const uint8_t* c = l.hole ? kHole : kOuter;
    dl->AddRect(a, b, IM_COL32(c[0], c[1], c[2], 110));
    char n[8];
    std::snprintf(n, sizeof n, "%zu", k);
    dl->AddText(ImVec2(a.x + 2, a.y + 1), IM_COL32(c[0], c[1], c[2], 255), n);
  }
  ImGui::SameLine();
  ImGui::BeginGroup();
  ImGui::Text("%d loops", int(e.loops.loops.size()));
  for (size_t k = 0; k < e.loops.loops.size() && k < 12; ++k) {
    const ProfileLoop& l = e.loops.loops[k];
    ImGui::TextDisabled("%zu %s c%d %d px", k, l.hole ? "hole " : "outer", l.component, l.pixels);
  }
  if (!e.loops_error.empty()) ImGui::TextWrapped("%s", e.loops_error.c_str());
  ImGui::EndGroup();
  envelope_plot("##start", e.start, e.planes_ok, e.start_plane, IM_COL32(250, 210, 70, 255));
  ImGui::TextDisabled("start array (logits; plane %s)", e.planes_ok ? "marked" : "none");
  envelope_plot("##end", e.end, e.planes_ok, e.end_plane, IM_COL32(80, 220, 240, 255));
  ImGui::TextDisabled("end array");
  if (!e.planes_ok) ImGui::TextWrapped("%s", e.planes_error.c_str());
  ImGui::PopID();
}

}  // namespace

void profiles_panel(const Document& doc, UiState& st, float top, float bottom, Commands& out) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + 8, vp->Pos.y + top + 36), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(430, vp->Size.y - top - bottom - 44), ImGuiCond_FirstUseEver);
  bool open = true;
  if (ImGui::Begin("Profiles", &open)) {
    const auto& stage = doc.stages().profiles;
    const ProfileStage* ps = doc.profiles();
    if (!doc.model()) {
      ImGui::TextDisabled("Open a model to see its profiles.");
    } else if (!doc.head_gallery()) {
      const auto& hs = doc.stages().heads;
      if (!stage_placeholder(doc, hs.pending, hs.error, "ranking heads")) ImGui::TextDisabled("No head ranking.");
    } else if (!stage_placeholder(doc, stage.pending, stage.error, "profiles") && ps && st.profiles_gl) {
      sync_images(ps, *st.profiles_gl);
      const Recipe& r = recipe_at(ps->recipe);
      ImGui::Text("Recipe %c (%s), orientation %d", r.id, r.extrusions_text.c_str(), ps->orientation);
      ImGui::TextDisabled("%s", r.meaning.c_str());
      for (size_t i = 0; i < ps->extrusions.size(); ++i) extrusion_section(*ps, i, *st.profiles_gl);
    }
  }
  ImGui::End();
  if (!open) out.push_back(cmd::Panel{PanelId::Profiles, false});
}

}  // namespace prismcad::ui
