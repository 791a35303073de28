// Status bar: background work with progress and Cancel, the last message, the model's size.
#include <imgui.h>

#include <cstdio>
#include <string>

#include "ui/panels.h"

namespace prismcad::ui {

float status_bar(const Document& doc, UiState& st, Commands& out) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  float h = ImGui::GetFrameHeight() + 2 * ImGui::GetStyle().WindowPadding.y;
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x, vp->Pos.y + vp->Size.y - h));
  ImGui::SetNextWindowSize(ImVec2(vp->Size.x, h));
  ImGuiWindowFlags f = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                       ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav;
  if (ImGui::Begin("##status", nullptr, f)) {
    Worker::Status job = doc.job_status();
    if (job.running || job.queued > 0) {
      char overlay[160];
      std::snprintf(overlay, sizeof overlay, "%s %d%%", job.name.c_str(), int(job.fraction * 100 + 0.5));
      ImGui::ProgressBar(float(job.fraction), ImVec2(260, 0), overlay);
      ImGui::SameLine();
      if (ImGui::SmallButton("Cancel")) out.push_back(cmd::Cancel{});
      ImGui::SameLine();
    }
    char info[160] = "";
    float info_w = 0;
    const Model* m = doc.model();
    if (m) {
      // The grid and the triangles of the surface shown (the fine one or the network grid's).
      const TriMesh& shown = doc.state().network_grid ? m->network_surface : m->surface;
      std::snprintf(info, sizeof info, "%s  %dx%dx%d  %zu triangles", m->format.c_str(), m->sdf.nx(), m->sdf.ny(),
                    m->sdf.nz(), shown.triangle_count());
      info_w = ImGui::CalcTextSize(info).x;
    }
    // The message gets the room left of the model's size; a longer one is cut with "..." and shown
    // whole in a tooltip, so the two never overlap.
    const std::string message = doc.message().empty() ? std::string("Ready") : doc.message();
    const float room = ImGui::GetWindowWidth() - ImGui::GetCursorPosX() - (m ? info_w + 36 : 12);
    std::string shown = message;
    const bool cut = ImGui::CalcTextSize(message.c_str()).x > room;
    if (cut) {
      size_t lo = 0, hi = message.size();  // the longest prefix that fits with the ellipsis
      while (lo < hi) {
        const size_t mid = (lo + hi + 1) / 2;
        if (ImGui::CalcTextSize((message.substr(0, mid) + "...").c_str()).x <= room) lo = mid;
        else hi = mid - 1;
      }
      while (lo > 0 && (static_cast<unsigned char>(message[lo]) & 0xC0) == 0x80) --lo;  // not inside a UTF-8 character
      shown = message.substr(0, lo) + "...";
    }
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted(shown.c_str());
    if (cut && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", message.c_str());
    if (m) {
      ImGui::SameLine(ImGui::GetWindowWidth() - info_w - 12);
      ImGui::TextUnformatted(info);
    }
  }
  ImGui::End();
  return h;
}

}  // namespace prismcad::ui
