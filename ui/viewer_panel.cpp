// The 3D viewer: the model's fine surface (a mesh's own triangles, a fine grid's marching cubes; or the
// network's 64³ grid with "Network grid 64³", or the rounding preview) drawn into an off-screen
// framebuffer and shown as an image filling the space between the menu and status bars, with a toolbar
// (standard views, fit, wireframe, transparency, CAD overlay, rounding radius) and an axes gizmo; the
// fine input's resolution and the network grid toggle are in the View menu and the Frame panel. The CAD overlay draws the reconstruction's
// surface opaque with the target see-through around it, in one colour or coloured by its signed
// distance to the fine input (deviation, core/document/deviation_target.h), with a colour bar whose
// legend says what it was measured against. Mouse: left drag orbits, right or middle drag pans, the
// wheel zooms.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "render/axes.h"
#include "render/gl.h"
#include "ui/panels.h"

namespace prismcad::ui {

std::array<float, 3> deviation_color(double d, double range) {
  double t = range > 0 ? std::clamp(d / range, -1.0, 1.0) : 0.0;
  const std::array<float, 3> white{0.95f, 0.95f, 0.95f}, red{0.85f, 0.15f, 0.12f}, blue{0.15f, 0.35f, 0.90f};
  const auto& end = t >= 0 ? red : blue;
  const float a = float(std::abs(t));
  return {white[0] + a * (end[0] - white[0]), white[1] + a * (end[1] - white[1]), white[2] + a * (end[2] - white[2])};
}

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

std::optional<Vec3d> pick_face_normal(const TriMesh& surface, const Vec3d& eye, const Vec3d& dir, double radius) {
  double best = 1e300;
  int hit = -1;
  const auto& V = surface.vertices;
  for (size_t t = 0; t < surface.triangles.size(); ++t) {
    const auto& tri = surface.triangles[t];
    const Vec3d a = V[size_t(tri[0])], e1 = V[size_t(tri[1])] - a, e2 = V[size_t(tri[2])] - a;
    const Vec3d pv = cross(dir, e2);
    const double det = dot(e1, pv);
    if (std::abs(det) < 1e-18) continue;
    const Vec3d tv = eye - a;
    const double u = dot(tv, pv) / det;
    if (u < 0 || u > 1) continue;
    const Vec3d qv = cross(tv, e1);
    const double v = dot(dir, qv) / det;
    if (v < 0 || u + v > 1) continue;
    const double d = dot(e2, qv) / det;
    if (d > 0 && d < best) {
      best = d;
      hit = int(t);
    }
  }
  if (hit < 0) return std::nullopt;
  auto normal_of = [&](size_t t) {
    const auto& tri = surface.triangles[t];
    return cross(V[size_t(tri[1])] - V[size_t(tri[0])], V[size_t(tri[2])] - V[size_t(tri[0])]);  // |n| = 2 area
  };
  const Vec3d p = eye + dir * best, n0 = normalized(normal_of(size_t(hit)));
  Vec3d sum{0, 0, 0};
  for (size_t t = 0; t < surface.triangles.size(); ++t) {
    const auto& tri = surface.triangles[t];
    const Vec3d c = (V[size_t(tri[0])] + V[size_t(tri[1])] + V[size_t(tri[2])]) / 3.0;
    if (norm(c - p) > radius) continue;
    const Vec3d n = normal_of(t);
    if (norm(n) > 0 && dot(normalized(n), n0) > std::cos(30.0 * M_PI / 180.0)) sum = sum + n;
  }
  if (!(norm(sum) > 0)) return n0;
  return normalized(sum);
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
  const bool network = doc.state().network_grid;
  if (gl.target_model_id != id || gl.target_network != network) {
    gl.target.upload(m ? (network ? m->network_surface : m->surface) : TriMesh{});
    gl.target_model_id = id;
    gl.target_network = network;
  }
  const RoundedSurface* r = doc.rounded_preview();
  if (gl.rounded_ptr != r) {
    gl.rounded.upload(r ? r->surface : TriMesh{});
    gl.rounded_ptr = r;
  }
  const CadPreview* cad = doc.state().cad_overlay != CadOverlay::Off ? doc.cad_preview() : nullptr;
  const int mode = int(doc.state().cad_overlay);
  if (gl.cad_ptr != cad || gl.cad_mode != mode) {
    // Measured against a mesh: exact distances per vertex of the subdivided surface, as vertex colours.
    if (cad && mode == int(CadOverlay::Deviation) && cad->deviation_source == DeviationSource::Mesh &&
        cad->deviation.size() == cad->surface.vertices.size()) {
      std::vector<std::array<float, 3>> colors(cad->deviation.size());
      const double range = cad->max_abs_deviation > 0 ? cad->max_abs_deviation : 1.0;
      for (size_t i = 0; i < colors.size(); ++i) colors[i] = deviation_color(cad->deviation[i], range);
      gl.cad.upload(cad->surface, &colors);
    } else {
      gl.cad.upload(cad ? cad->surface : TriMesh{});
    }
    gl.cad_ptr = cad;
    gl.cad_mode = mode;
  }
  const DeviationTarget* t = doc.deviation_target();
  if (cad && doc.state().cad_overlay == CadOverlay::Deviation && t && t->source != DeviationSource::Mesh &&
      gl.sdf_target_key != doc.stages().target.key) {
    gl.target_sdf.upload(t->display.data(), t->display.nx(), t->display.ny(), t->display.nz());
    gl.sdf_target_key = doc.stages().target.key;
  }
}

void draw_scene(const Document& doc, UiState& st, int w, int h) {
  ViewerGl& gl = *st.gl;
  const auto& c = st.camera;
  const int scale = st.view_interacting ? 2 : 1;
  ViewerGl::SceneKey key{doc.revision(), c.yaw(), c.pitch(), c.distance(), c.target().x, c.target().y,
                         c.target().z, w, h, scale};
  if (key == gl.drawn && gl.viewport.valid()) return;
  if (!gl.viewport.resize(std::max(1, w / scale), std::max(1, h / scale))) return;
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
  const bool cad = gl.cad_ptr && gl.cad.triangle_count() > 0;
  if (cad) {
    // The CAD result opaque, the target (or its rounding preview) see-through around it.
    render::DrawStyle cs;
    cs.wireframe = doc.state().wireframe;
    cs.color = {0.93f, 0.62f, 0.35f, 1.0f};
    const Model* m = doc.model();
    const CadPreview* cp = doc.cad_preview();
    const DeviationTarget* t = doc.deviation_target();
    if (doc.state().cad_overlay == CadOverlay::Deviation && cp && cp->deviation_source == DeviationSource::Mesh) {
      cs.vertex_colors = true;
    } else if (doc.state().cad_overlay == CadOverlay::Deviation && m && cp && t && gl.sdf_target_key == doc.stages().target.key && gl.target_sdf.valid()) {
      // Per pixel: the target's distance sampled where the pixel's surface point is (grid samples
      // sit at voxel centres, which are texel centres).
      const Grid3f& g = t->display;
      const int n[3] = {g.nx(), g.ny(), g.nz()};
      const double o[3] = {g.origin().x, g.origin().y, g.origin().z}, sp[3] = {g.spacing().x, g.spacing().y, g.spacing().z};
      for (int a = 0; a < 3; ++a) {
        cs.deviation_scale[size_t(a)] = float(1.0 / (sp[a] * n[a]));
        cs.deviation_offset[size_t(a)] = float(-o[a] / (sp[a] * n[a]));
      }
      cs.deviation_texture = gl.target_sdf.texture();
      cs.deviation_range = float(cp->max_abs_deviation > 0 ? cp->max_abs_deviation : 1.0);
    }
    gl.cad.draw(view, proj, cs);
    style.color[3] = std::min(style.color[3], 0.28f);
  }
  if (doc.rounded_preview()) {
    style.color = {0.90f, 0.64f, 0.38f, style.color[3]};
    gl.rounded.draw(view, proj, style);
  } else {
    gl.target.draw(view, proj, style);
  }
  glDisable(GL_DEPTH_TEST);
  render::Framebuffer::unbind();
  gl.viewport_image.copy_from(gl.viewport, scale > 1);
}

void deviation_bar(const Document& doc, ImVec2 lo, ImVec2 hi) {
  const CadPreview* cad = doc.cad_preview();
  if (!cad || cad->surface.empty() || doc.state().cad_overlay != CadOverlay::Deviation) return;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float w = 22, h = std::min(260.0f, (hi.y - lo.y) * 0.5f);
  ImVec2 b0(hi.x - w - 120, lo.y + 40), b1(hi.x - 120, lo.y + 40 + h);
  dl->AddRectFilled(ImVec2(b0.x - 8, b0.y - 30), ImVec2(hi.x - 8, b1.y + 44), IM_COL32(0, 0, 0, 110), 4.0f);
  const int steps = 32;
  const double R = cad->max_abs_deviation;
  for (int i = 0; i < steps; ++i) {
    // Top = +R (outside the target), bottom = -R (inside).
    double d0 = R * (1.0 - 2.0 * i / steps), d1 = R * (1.0 - 2.0 * (i + 1) / steps);
    auto c0 = deviation_color(d0, R), c1 = deviation_color(d1, R);
    float y0 = b0.y + h * float(i) / steps, y1 = b0.y + h * float(i + 1) / steps;
    ImU32 u0 = IM_COL32(int(c0[0] * 255), int(c0[1] * 255), int(c0[2] * 255), 255);
    ImU32 u1 = IM_COL32(int(c1[0] * 255), int(c1[1] * 255), int(c1[2] * 255), 255);
    dl->AddRectFilledMultiColor(ImVec2(b0.x, y0), ImVec2(b1.x, y1), u0, u0, u1, u1);
  }
  dl->AddRect(b0, b1, IM_COL32(220, 220, 220, 200));
  char t[64];
  const ImU32 text = IM_COL32(230, 230, 230, 255);
  dl->AddText(ImVec2(b0.x - 2, b0.y - 24), text, "deviation");
  std::snprintf(t, sizeof t, "%+.2f", R);
  dl->AddText(ImVec2(b1.x + 6, b0.y - 6), text, t);
  dl->AddText(ImVec2(b1.x + 6, (b0.y + b1.y) * 0.5f - 6), text, " 0");
  std::snprintf(t, sizeof t, "%+.2f", -R);
  dl->AddText(ImVec2(b1.x + 6, b1.y - 8), text, t);
  std::snprintf(t, sizeof t, "mean |d| %.2f", cad->mean_abs_deviation);
  dl->AddText(ImVec2(b0.x - 2, b1.y + 8), text, t);
  dl->AddText(ImVec2(b0.x - 2, b1.y + 24), IM_COL32(180, 180, 180, 255), "+ outside target");
  // What it was measured against: the fine input (exact to a mesh, a fine SDF) or the 64³ grid.
  if (!cad->deviation_label.empty()) {
    const std::string line = "against " + cad->deviation_label;
    const ImVec2 ts = ImGui::CalcTextSize(line.c_str());
    dl->AddRectFilled(ImVec2(hi.x - 16 - ts.x, b1.y + 46), ImVec2(hi.x - 8, b1.y + 66), IM_COL32(0, 0, 0, 110), 4.0f);
    dl->AddText(ImVec2(hi.x - 12 - ts.x, b1.y + 49), IM_COL32(180, 180, 180, 255), line.c_str());
  }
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

/// Screen position of world point p (nullopt behind the camera).
std::optional<ImVec2> project(const render::Mat4& pv, const Vec3d& p, ImVec2 lo, ImVec2 hi) {
  float c[4];
  for (int r = 0; r < 4; ++r) c[r] = pv(r, 0) * float(p.x) + pv(r, 1) * float(p.y) + pv(r, 2) * float(p.z) + pv(r, 3);
  if (!(c[3] > 1e-6f)) return std::nullopt;
  const float x = c[0] / c[3], y = c[1] / c[3];
  return ImVec2(lo.x + (x * 0.5f + 0.5f) * (hi.x - lo.x), lo.y + (0.5f - y * 0.5f) * (hi.y - lo.y));
}

/// The part's frame drawn on it (frame panel open): its three axes from the centre of the part's box,
/// x red, y green, z blue, each as long as the box's largest half side. The viewer shows the part in
/// its frame, so the axes are the view's x, y, z; a frame edit turns the part under them.
void frame_axes_overlay(const Document& doc, const UiState& st, ImVec2 lo, ImVec2 hi) {
  const Model* m = doc.model();
  if (!m || m->bounds.empty() || !doc.panel_open(PanelId::Frame)) return;
  const double w = double(hi.x - lo.x), h = double(hi.y - lo.y);
  const render::Mat4 pv = st.camera.projection(w / std::max(1.0, h)) * st.camera.view();
  const Vec3d c = m->bounds.center(), half = (m->bounds.hi - m->bounds.lo) * 0.5;
  const double len = 1.25 * std::max({half.x, half.y, half.z});
  auto o = project(pv, c, lo, hi);
  if (!o) return;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImU32 colors[3] = {IM_COL32(235, 70, 60, 255), IM_COL32(80, 210, 80, 255), IM_COL32(80, 140, 250, 255)};
  const char* labels[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    Vec3d e{0, 0, 0};
    (a == 0 ? e.x : a == 1 ? e.y : e.z) = len;
    auto t = project(pv, c + e, lo, hi);
    if (!t) continue;
    dl->AddLine(*o, *t, colors[a], 3.0f);
    dl->AddCircleFilled(*t, 4.0f, colors[a]);
    dl->AddText(ImVec2(t->x + 6, t->y - 8), colors[a], labels[a]);
  }
  dl->AddCircleFilled(*o, 4.5f, IM_COL32(240, 240, 240, 255));
}

/// The ray through screen point `at` of the viewport [lo, hi] (world frame): eye and unit direction.
std::pair<Vec3d, Vec3d> view_ray(const UiState& st, ImVec2 at, ImVec2 lo, ImVec2 hi) {
  const double w = double(hi.x - lo.x), h = double(hi.y - lo.y);
  const render::Mat4 v = st.camera.view(), p = st.camera.projection(w / std::max(1.0, h));
  const double nx = 2.0 * double(at.x - lo.x) / std::max(1.0, w) - 1.0, ny = 1.0 - 2.0 * double(at.y - lo.y) / std::max(1.0, h);
  // The view matrix's rows are the camera's right, up and backward axes; P(0,0), P(1,1) the focal scales.
  const Vec3d right{v(0, 0), v(0, 1), v(0, 2)}, up{v(1, 0), v(1, 1), v(1, 2)}, back{v(2, 0), v(2, 1), v(2, 2)};
  const Vec3d dir = normalized(right * (nx / double(p(0, 0))) + up * (ny / double(p(1, 1))) - back);
  return {st.camera.eye(), dir};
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
  {
    const char* modes[] = {"CAD: off", "CAD: solid", "CAD: deviation"};
    int m = int(doc.state().cad_overlay);
    ImGui::SetNextItemWidth(140);
    if (ImGui::Combo("##cad_overlay", &m, modes, 3)) out.push_back(cmd::SetCadOverlay{CadOverlay(m)});
  }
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
      ImTextureID tex = reinterpret_cast<ImTextureID>(static_cast<intptr_t>(st.gl->viewport_image.texture()));
      // The image is opaque: drawn without blending (a software renderer then writes its pixels
      // instead of reading and mixing each of them).
      ImDrawList* idl = ImGui::GetWindowDrawList();
      idl->AddCallback([](const ImDrawList*, const ImDrawCmd*) { glDisable(GL_BLEND); }, nullptr);
      ImGui::Image(tex, ImVec2(float(w), float(h)), ImVec2(0, 1), ImVec2(1, 0));
      idl->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
    } else {
      ImGui::Dummy(ImVec2(float(w), float(h)));
    }
    // Mouse: an invisible button over the image takes the drags.
    ImGui::SetCursorScreenPos(lo);
    ImGui::InvisibleButton("##viewport", ImVec2(float(w), float(h)),
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                               ImGuiButtonFlags_MouseButtonMiddle);
    ImGuiIO& io = ImGui::GetIO();
    const bool active = ImGui::IsItemActive();
    const bool orbiting = active && ImGui::IsMouseDown(ImGuiMouseButton_Left);
    const bool panning = active && !orbiting && (ImGui::IsMouseDown(ImGuiMouseButton_Right) || ImGui::IsMouseDown(ImGuiMouseButton_Middle));
    const bool zooming = ImGui::IsItemHovered() && io.MouseWheel != 0;
    if (orbiting) st.camera.orbit(io.MouseDelta.x, io.MouseDelta.y);
    else if (panning) st.camera.pan(io.MouseDelta.x, io.MouseDelta.y, double(h));
    if (zooming) st.camera.zoom(io.MouseWheel);
    st.view_interacting = orbiting || panning || zooming;
    // Frame panel, "snap z to a clicked face": a click (no drag) on the part picks the face.
    if (st.frame_pick && doc.model() && ImGui::IsItemDeactivated() && ImGui::IsMouseReleased(ImGuiMouseButton_Left) &&
        io.MouseDragMaxDistanceSqr[ImGuiMouseButton_Left] < 16.0f) {
      const Model* m = doc.model();
      auto [eye, dir] = view_ray(st, io.MousePos, lo, hi);
      const double voxel = m->sdf.empty() ? 1.0 : m->sdf.spacing().x;
      if (auto n = pick_face_normal(doc.state().network_grid ? m->network_surface : m->surface, eye, dir, 2.0 * voxel)) {
        out.push_back(cmd::SnapFrame{{n->x, n->y, n->z}});
        st.frame_pick = false;
      }
    }

    axes_overlay(st, lo, hi);
    frame_axes_overlay(doc, st, lo, hi);
    deviation_bar(doc, lo, hi);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    if (!doc.model()) {
      const char* hint = "Open a model: File > Open (Ctrl+O), drop a file on the window, or run prismcad FILE";
      ImVec2 ts = ImGui::CalcTextSize(hint);
      dl->AddText(ImVec2(lo.x + (float(w) - ts.x) * 0.5f, lo.y + (float(h) - ts.y) * 0.5f),
                  IM_COL32(200, 200, 200, 255), hint);
    } else {
      char legend[128] = {0};
      const auto& rs = doc.stages().rounding;
      const auto& cs = doc.stages().cad;
      const auto& rs2 = doc.stages().recon;
      if (doc.state().cad_overlay != CadOverlay::Off && (rs2.pending || cs.pending))
        std::snprintf(legend, sizeof legend, "%s", rs2.pending ? "reconstructing ..." : "building CAD ...");
      else if (doc.state().cad_overlay != CadOverlay::Off && doc.cad_preview() && doc.cad_preview()->surface.empty())
        std::snprintf(legend, sizeof legend, "no CAD surface: %.100s", doc.cad_preview()->note.c_str());
      else if (doc.rounded_preview())
        std::snprintf(legend, sizeof legend, "rounding preview: r = %.2f voxels", doc.rounded_preview()->radius);
      else if (rs.pending)
        std::snprintf(legend, sizeof legend, "computing rounding r = %.2f ...", doc.state().rounding_radius);
      if (legend[0]) dl->AddText(ImVec2(lo.x + 12, lo.y + 10), IM_COL32(240, 190, 120, 255), legend);
    }
  }
  ImGui::End();
}

}  // namespace prismcad::ui
