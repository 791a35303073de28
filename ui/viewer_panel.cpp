// The 3D viewer: the model's marching-cubes surface (or its rounding preview) drawn into an off-screen
// framebuffer and shown as an image filling the space between the menu and status bars, with a toolbar
// (standard views, fit, wireframe, transparency, rounding radius) and an axes gizmo. Mouse: left drag
// orbits, right or middle drag pans, the wheel zooms.
#include <imgui.h>

#include <cmath>

#include "render/axes.h"
#include "render/gl.h"
#include "ui/panels.h"

namespace prismcad::ui {

void apply_view_preset(render::OrbitCamera& cam, ViewPreset preset, const Box3d* bounds) {
  const double kPole = 1.5607;  // just short of straight down (look_at needs a non-vertical view)
  switch (preset) {
    case ViewPreset::Top: cam.set_view(-M_PI / 2, kPole); break;
    case ViewPreset::Front: cam.set_view(-M_PI / 2, 0.0); break;
    case ViewPreset::Side: cam.set_view(0.0, 0.0); break;
    case ViewPreset::Iso: cam.set_view(-M_PI / 4, std::atan(1.0 / std::sqrt(2.0))); break;
    case ViewPreset::Fit: break;
  }
  if (bounds && !bounds->empty()) cam.fit(*bounds);
}

namespace {

void sync_camera(const Document& doc, UiState& st) {
  const Model* m = doc.model();
  if (m && st.framed_model_id != m->id) {
    apply_view_preset(st.camera, ViewPreset::Iso, &m->bounds);
    st.framed_model_id = m->id;
  }
  const ViewRequest& vr = doc.view_request();
  if (vr.serial != st.seen_view_serial) {
    st.seen_view_serial = vr.serial;
    apply_view_preset(st.camera, vr.preset, m ? &m->bounds : nullptr);
  }
}

void upload(const Document& doc, ViewerGl& gl) {
  const Model* m = doc.model();
  uint64_t id = m ? m->id : 0;
  if (gl.target_model_id != id) {
    gl.target.upload(m ? m->surface : TriMesh{});
    gl.target_model_id = id;
  }
  const RoundedSurface* r = doc.rounded_preview();
  if (gl.rounded_ptr != r) {
    gl.rounded.upload(r ? r->surface : TriMesh{});
    gl.rounded_ptr = r;
  }
}

void draw_scene(const Document& doc, UiState& st, int w, int h) {
  ViewerGl& gl = *st.gl;
  const auto& c = st.camera;
  ViewerGl::SceneKey key{doc.revision(), c.yaw(), c.pitch(), c.distance(), c.target().x, c.target().y,
                         c.target().z, w, h};
  if (key == gl.drawn && gl.viewport.valid()) return;
  if (!gl.viewport.resize(w, h)) return;
  gl.drawn = key;
  ++gl.scene_draws;
  gl.viewport.bind();
  glClearColor(0.15f, 0.16f, 0.18f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  render::Mat4 view = st.camera.view(), proj = st.camera.projection(double(w) / double(h));
  render::DrawStyle style;
  style.wireframe = doc.state().wireframe;
  if (doc.state().transparent) style.color[3] = 0.45f;
  if (doc.rounded_preview()) {
    style.color = {0.90f, 0.64f, 0.38f, style.color[3]};
    gl.rounded.draw(view, proj, style);
  } else {
    gl.target.draw(view, proj, style);
  }
  glDisable(GL_DEPTH_TEST);
  render::Framebuffer::unbind();
}

void axes_overlay(const UiState& st, ImVec2 lo, ImVec2 hi) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float len = 34.0f;
  ImVec2 c(lo.x + 52, hi.y - 52);
  const ImU32 colors[3] = {IM_COL32(230, 80, 70, 255), IM_COL32(90, 200, 90, 255), IM_COL32(90, 140, 240, 255)};
  const char* labels[3] = {"x", "y", "z"};
  dl->AddCircleFilled(c, 46, IM_COL32(0, 0, 0, 70), 32);
  for (const auto& g : render::axes_gizmo(st.camera.view())) {
    ImVec2 tip(c.x + g.dx * len, c.y + g.dy * len);
    dl->AddLine(c, tip, colors[g.axis], 2.5f);
    dl->AddText(ImVec2(tip.x + g.dx * 8 - 3, tip.y + g.dy * 8 - 7), colors[g.axis], labels[g.axis]);
  }
}

void toolbar(const Document& doc, UiState& st, Commands& out) {
  const struct { const char* label; ViewPreset p; } views[] = {{"Fit", ViewPreset::Fit}, {"Top", ViewPreset::Top},
      {"Front", ViewPreset::Front}, {"Side", ViewPreset::Side}, {"Iso", ViewPreset::Iso}};
  for (const auto& v : views) {
    if (ImGui::Button(v.label)) out.push_back(cmd::View{v.p});
    ImGui::SameLine();
  }
  bool wire = doc.state().wireframe, transp = doc.state().transparent;
  if (ImGui::Checkbox("Wireframe", &wire)) out.push_back(cmd::SetWireframe{wire});
  ImGui::SameLine();
  if (ImGui::Checkbox("Transparent", &transp)) out.push_back(cmd::SetTransparency{transp});
  ImGui::SameLine();
  bool has_model = doc.model() != nullptr;
  if (!has_model) ImGui::BeginDisabled();
  ImGui::SetNextItemWidth(220);
  float r = st.rounding_slider;
  ImGui::SliderFloat("Rounding radius (voxels)", &r, 0.0f, st.options.rounding_slider_max, "%.2f");
  // Follow the document (undo, scripts) unless the user is dragging the slider.
  bool active = ImGui::IsItemActive();
  if (active) st.rounding_slider = r;
  else st.rounding_slider = float(doc.state().rounding_radius);
  if (ImGui::IsItemDeactivatedAfterEdit()) out.push_back(cmd::SetRoundingPreview{double(r)});
  if (!has_model) ImGui::EndDisabled();
}

}  // namespace

void viewer_panel(const Document& doc, UiState& st, float top, float bottom, Commands& out) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x, vp->Pos.y + top));
  ImGui::SetNextWindowSize(ImVec2(vp->Size.x, std::max(1.0f, vp->Size.y - top - bottom)));
  ImGuiWindowFlags f = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                       ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoScrollWithMouse |
                       ImGuiWindowFlags_NoBackground;  // the image covers it: saves a full-screen blend
  ImGui::PushStyleVar(ImGuiStyleVar_WindowRounding, 0.0f);
  bool visible = ImGui::Begin("##viewer", nullptr, f);
  ImGui::PopStyleVar();
  if (visible) {
    sync_camera(doc, st);
    toolbar(doc, st, out);
    ImVec2 avail = ImGui::GetContentRegionAvail();
    int w = std::max(1, int(avail.x)), h = std::max(1, int(avail.y));
    ImVec2 lo = ImGui::GetCursorScreenPos();
    ImVec2 hi(lo.x + float(w), lo.y + float(h));
    if (st.gl) {
      upload(doc, *st.gl);
      draw_scene(doc, st, w, h);
      ImTextureID tex = reinterpret_cast<ImTextureID>(static_cast<intptr_t>(st.gl->viewport.texture()));
      ImGui::Image(tex, ImVec2(float(w), float(h)), ImVec2(0, 1), ImVec2(1, 0));
    } else {
      ImGui::Dummy(ImVec2(float(w), float(h)));
    }
    // Mouse: an invisible button over the image takes the drags.
    ImGui::SetCursorScreenPos(lo);
    ImGui::InvisibleButton("##viewport", ImVec2(float(w), float(h)),
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                               ImGuiButtonFlags_MouseButtonMiddle);
    ImGuiIO& io = ImGui::GetIO();
    if (ImGui::IsItemActive()) {
      if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) st.camera.orbit(io.MouseDelta.x, io.MouseDelta.y);
      else if (ImGui::IsMouseDown(ImGuiMouseButton_Right) || ImGui::IsMouseDown(ImGuiMouseButton_Middle))
        st.camera.pan(io.MouseDelta.x, io.MouseDelta.y, double(h));
    }
    if (ImGui::IsItemHovered() && io.MouseWheel != 0) st.camera.zoom(io.MouseWheel);

    axes_overlay(st, lo, hi);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    if (!doc.model()) {
      const char* hint = "Open a model: File > Open (Ctrl+O), drop a file on the window, or run prismcad FILE";
      ImVec2 ts = ImGui::CalcTextSize(hint);
      dl->AddText(ImVec2(lo.x + (float(w) - ts.x) * 0.5f, lo.y + (float(h) - ts.y) * 0.5f),
                  IM_COL32(200, 200, 200, 255), hint);
    } else {
      char legend[128] = {0};
      const auto& rs = doc.stages().rounding;
      if (doc.rounded_preview())
        std::snprintf(legend, sizeof legend, "rounding preview: r = %.2f voxels", doc.rounded_preview()->radius);
      else if (rs.pending)
        std::snprintf(legend, sizeof legend, "computing rounding r = %.2f ...", doc.state().rounding_radius);
      if (legend[0]) dl->AddText(ImVec2(lo.x + 12, lo.y + 10), IM_COL32(240, 190, 120, 255), legend);
    }
  }
  ImGui::End();
}

}  // namespace prismcad::ui
