// Interpolation: pick two loops of the chosen pair's profiles and t in [0, 1]; the Document decodes
// the interpolated embedding and retrieves and fits a sketch to it. Shown as in the paper's figure:
// the decoded shape in light blue, the fitted sketch in black over it, in the query image's pixels.
// The slider commits (interpolate) on release; Play steps t through [0, 1] and back. Export frames
// writes N frames (t = i / (N - 1)) as PNG files into a directory (export_interpolation; errors show
// in the error dialog).
#include <imgui.h>

#include <algorithm>
#include <cstdio>

#include "core/sketch/geometry.h"
#include "ui/panels.h"

namespace prismcad::ui {
namespace {

render::Image decoded_picture(const Interpolation& in) {
  const Grid2u8& m = in.mask;
  render::Image img;
  img.width = m.nu();
  img.height = m.nv();
  img.rgba.assign(size_t(img.width) * img.height * 4, 255);
  for (int v = 0; v < m.nv(); ++v)
    for (int u = 0; u < m.nu(); ++u) {
      uint8_t* p = &img.rgba[(size_t(m.nv() - 1 - v) * img.width + u) * 4];
      if (m(u, v)) {
        p[0] = 150;
        p[1] = 200;
        p[2] = 245;
      }
    }
  return img;
}

}  // namespace

void interpolation_panel(const Document& doc, UiState& st, Commands& out) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + vp->Size.x * 0.5f, vp->Pos.y + vp->Size.y * 0.5f), ImGuiCond_FirstUseEver,
                          ImVec2(0.5f, 0.5f));
  bool open = true;
  if (ImGui::Begin("Interpolation", &open, ImGuiWindowFlags_AlwaysAutoResize)) {
    const ProfileStage* ps = doc.profiles();
    if (!ps) {
      ImGui::TextDisabled("Waiting for the chosen pair's profiles.");
    } else {
      const auto refs = profile_loop_refs(*ps);
      std::vector<std::string> names;
      for (const auto& r : refs) {
        const ProfileLoop& l = ps->extrusions[size_t(r.extrusion)].loops.loops[size_t(r.loop)];
        char b[64];
        std::snprintf(b, sizeof b, "extrusion %d loop %d (%s)", r.extrusion, r.loop, l.hole ? "hole" : "outer");
        names.push_back(b);
      }
      cmd::Interpolate req = doc.interpolation_request();
      if (refs.size() < 2) {
        ImGui::TextDisabled("The chosen pair has %zu loop(s): interpolation needs two.", refs.size());
      } else {
        bool changed = false;
        auto combo = [&](const char* label, int* idx) {
          ImGui::SetNextItemWidth(240);
          if (ImGui::BeginCombo(label, *idx < int(names.size()) ? names[size_t(*idx)].c_str() : "?")) {
            for (int i = 0; i < int(names.size()); ++i)
              if (ImGui::Selectable(names[size_t(i)].c_str(), i == *idx)) *idx = i, changed = true;
            ImGui::EndCombo();
          }
        };
        req.a = std::min(req.a, int(refs.size()) - 1);
        req.b = std::min(req.b, int(refs.size()) - 1);
        combo("A", &req.a);
        combo("B", &req.b);
        float t = st.interpolation_t >= 0 ? st.interpolation_t : float(req.t);
        ImGui::SetNextItemWidth(240);
        ImGui::SliderFloat("t", &t, 0.0f, 1.0f, "%.2f");
        if (ImGui::IsItemActive()) st.interpolation_t = t;
        else st.interpolation_t = -1;
        if (ImGui::IsItemDeactivatedAfterEdit()) req.t = t, changed = true;
        if (!doc.interpolation() && !doc.stages().interpolation.pending && ImGui::Button("Interpolate")) changed = true;
        // Play: t steps through [0, 1] and back, the next step once the last one is shown.
        ImGui::SameLine();
        if (ImGui::Button(st.interpolation_playing ? "Stop" : "Play")) st.interpolation_playing = !st.interpolation_playing;
        if (st.interpolation_playing && !changed && doc.interpolation() && !doc.stages().interpolation.pending) {
          double next = req.t + 0.05 * st.interpolation_direction;
          if (next > 1.0 || next < 0.0) {
            st.interpolation_direction = -st.interpolation_direction;
            next = std::clamp(next, 0.0, 1.0);
          }
          req.t = next;
          changed = true;
        }
        if (changed) out.push_back(req);
        // Export: frames t = i / (n - 1) as PNG files into a directory (the Document writes them on the
        // worker, each atomically; a failure shows in the error dialog).
        ImGui::Separator();
        ImGui::SetNextItemWidth(240);
        ImGui::InputText("Directory", st.interpolation_dir, sizeof st.interpolation_dir);
        ImGui::SetNextItemWidth(100);
        ImGui::InputInt("Frames", &st.interpolation_frames);
        st.interpolation_frames = std::clamp(st.interpolation_frames, 2, 1000);
        const bool can_export = doc.interpolation_request().a == req.a && doc.interpolation_request().b == req.b &&
                                (doc.interpolation() || doc.stages().interpolation.pending);
        if (!can_export) ImGui::BeginDisabled();
        if (ImGui::Button("Export frames"))
          out.push_back(cmd::ExportInterpolation{st.interpolation_dir, st.interpolation_frames});
        if (!can_export) ImGui::EndDisabled();
      }
      const auto& stage = doc.stages().interpolation;
      if (!stage_placeholder(doc, stage.pending, stage.error, "interpolating")) {
        if (const Interpolation* in = doc.interpolation()) {
          if (!st.interp_gl) st.interp_gl = std::make_unique<render::Texture>();
          if (st.interp_shown != in) {
            st.interp_gl->upload(decoded_picture(*in));
            st.interp_shown = in;
          }
          const float side = 320;
          ImVec2 lo = ImGui::GetCursorScreenPos();
          ImTextureID tex = reinterpret_cast<ImTextureID>(static_cast<intptr_t>(st.interp_gl->texture()));
          ImGui::Image(tex, ImVec2(side, side));
          const float s = side / float(std::max(1, in->mask.nu()));
          const int nv = in->mask.nv();
          if (in->has_sketch) {
            ImDrawList* dl = ImGui::GetWindowDrawList();
            Profile p = in->best.sketch.placed_profile();
            for (const auto& poly : flatten_profile(p, 0.25)) {
              std::vector<ImVec2> pts;
              for (const auto& q : poly) pts.push_back(ImVec2(lo.x + float(q.x) * s, lo.y + float(nv - q.y) * s));
              if (pts.size() > 1) dl->AddPolyline(pts.data(), int(pts.size()), IM_COL32(0, 0, 0, 255), ImDrawFlags_Closed, 2.0f);
            }
            ImGui::Text("t = %.2f: %s, IoU %.2f", in->t, in->best.template_name.c_str(), in->best.fitted_iou);
          } else {
            ImGui::Text("t = %.2f: the decoded shape is empty", in->t);
          }
        }
      }
    }
  }
  ImGui::End();
  if (!open) out.push_back(cmd::Panel{PanelId::Interpolation, false});
}

}  // namespace prismcad::ui
