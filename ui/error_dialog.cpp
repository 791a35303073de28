// The error dialog: a modal showing the document's error (a file that cannot be read, a value out of
// range). OK or Esc dismisses it; the document was left as it was before the failed command.
#include <imgui.h>

#include "ui/panels.h"

namespace prismcad::ui {
namespace {

const char* kind_title(ErrorKind k) {
  switch (k) {
    case ErrorKind::Io: return "Cannot read or write the file";
    case ErrorKind::Format: return "The file is not in a readable format";
    case ErrorKind::Unsupported: return "Not supported";
    case ErrorKind::InvalidValue: return "Invalid value";
    case ErrorKind::Solver: return "The solver failed";
    case ErrorKind::Geometry: return "The geometry operation failed";
    case ErrorKind::Cancelled: return "Cancelled";
    case ErrorKind::Generic: break;
  }
  return "Error";
}

}  // namespace

void error_dialog(const Document& doc, UiState& st, Commands& out) {
  const char* id = "Error##dialog";
  const auto& err = doc.error();
  if (err && !ImGui::IsPopupOpen(id)) ImGui::OpenPopup(id);
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + vp->Size.x * 0.5f, vp->Pos.y + vp->Size.y * 0.4f), ImGuiCond_Always,
                          ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSizeConstraints(ImVec2(360, 0), ImVec2(620, 400));
  if (ImGui::BeginPopupModal(id, nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings)) {
    if (!err) {
      ImGui::CloseCurrentPopup();
    } else {
      ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", kind_title(err->kind));
      ImGui::Separator();
      ImGui::PushTextWrapPos(580);
      ImGui::TextUnformatted(err->message.c_str());
      ImGui::PopTextWrapPos();
      ImGui::Spacing();
      ImGui::TextDisabled("The document was left as it was.");
      ImGui::Spacing();
      bool esc = !st.options.headless && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape));
      if (ImGui::Button("OK", ImVec2(120, 0)) || esc) {
        out.push_back(cmd::DismissError{});
        ImGui::CloseCurrentPopup();
      }
    }
    ImGui::EndPopup();
  }
}

}  // namespace prismcad::ui
