// Export: the CAD result's validity (BRepCheck, with the failed check), its volume and topology, and
// buttons that write it as STEP, STL, the parametric recipe JSON or a FreeCAD script. STEP and STL
// need a valid solid; the JSON and the script only the model. Files are written by the Document on
// its worker, atomically.
#include <imgui.h>

#include <cstdio>
#include <string>

#include "core/recipe/recipe.h"
#include "ui/panels.h"

namespace prismcad::ui {

void export_panel(const Document& doc, UiState& st, Commands& out) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + vp->Size.x * 0.5f, vp->Pos.y + vp->Size.y * 0.5f), ImGuiCond_FirstUseEver,
                          ImVec2(0.5f, 0.5f));
  bool open = true;
  if (ImGui::Begin("Export", &open, ImGuiWindowFlags_AlwaysAutoResize) && reconstruction_ready(doc)) {
    const CadPreview* cad = doc.cad_preview();
    if (!cad) {
      const auto& cs = doc.stages().cad;
      if (!stage_placeholder(doc, cs.pending, cs.error, "building CAD")) ImGui::TextDisabled("No CAD result.");
    } else {
      const ReconstructResult& r = cad->result;
      const bool solid = r.valid && !r.solid.empty();
      if (solid) {
        const CadValidity& v = r.solid.validity();
        ImGui::TextColored(ImVec4(0.5f, 0.9f, 0.5f, 1), "valid solid%s", v.shape_fixed ? " (after ShapeFix)" : "");
        ImGui::Text("volume %.2f, area %.2f (model units)", r.solid.volume(), r.solid.area());
        ImGui::Text("%d solids, %d faces, %d edges", v.solids, v.faces, v.edges);
      } else {
        ImGui::TextColored(ImVec4(0.95f, 0.5f, 0.4f, 1), "no valid solid: STEP and STL are not available");
        if (!r.repairs.empty()) ImGui::TextWrapped("%s", r.repairs.back().c_str());
      }
      if (!r.model.extrusions.empty())
        ImGui::Text("recipe %c, %d extrusions", recipe_at(r.model.recipe).id, int(r.model.extrusions.size()));
      ImGui::Separator();
      ImGui::SetNextItemWidth(320);
      ImGui::InputText("file name (no extension)", st.export_path, sizeof st.export_path);
      const struct { const char* label; ExportFormat f; const char* ext; bool needs_solid; } formats[] = {
          {"STEP", ExportFormat::Step, ".step", true},
          {"STL", ExportFormat::Stl, ".stl", true},
          {"Recipe JSON", ExportFormat::ModelJson, ".json", false},
          {"FreeCAD script", ExportFormat::FreeCad, ".py", false}};
      const bool have_model = !r.model.extrusions.empty();
      for (const auto& f : formats) {
        const bool ok = f.needs_solid ? solid : have_model;
        if (!ok) ImGui::BeginDisabled();
        if (ImGui::Button(f.label)) out.push_back(cmd::Export{f.f, std::string(st.export_path) + f.ext});
        if (!ok) ImGui::EndDisabled();
        ImGui::SameLine();
      }
      ImGui::NewLine();
    }
  }
  ImGui::End();
  if (!open) out.push_back(cmd::Panel{PanelId::Export, false});
}

}  // namespace prismcad::ui
