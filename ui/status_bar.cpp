// Status bar: background work with progress and Cancel, the last message, the model's size.
#include <imgui.h>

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
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted(doc.message().empty() ? "Ready" : doc.message().c_str());
    if (const Model* m = doc.model()) {
      char info[160];
      std::snprintf(info, sizeof info, "%s  %dx%dx%d  %zu triangles", m->format.c_str(), m->sdf.nx(),
                    m->sdf.ny(), m->sdf.nz(), m->surface.triangle_count());
      float w = ImGui::CalcTextSize(info).x;
      ImGui::SameLine(ImGui::GetWindowWidth() - w - 12);
      ImGui::TextUnformatted(info);
    }
  }
  ImGui::End();
  return h;
}

}  // namespace prismcad::ui
