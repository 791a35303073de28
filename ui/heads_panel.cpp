// Head gallery: one thumbnail per (head, orientation) pair the network ranked — the marching-cubes
// surface of its φ in the input's frame — labelled with recipe id, orientation, BCE and IoU, best
// first; the chosen pair is framed. Clicking a thumbnail issues select_head for its pair (a click on
// the best pair while no override is set issues nothing).
//
// Cost: a thumbnail is rendered once per ranking, the first frame it is visible, and kept as a
// texture; afterwards a frame draws only textured quads (ImGui clips the rows outside the window).
#include <imgui.h>

#include <cstdio>

#include "core/recipe/recipe.h"
#include "ui/panels.h"

namespace prismcad::ui {

bool stage_placeholder(const Document& doc, bool pending, const std::optional<Error>& error, const char* what) {
  if (pending) {
    Worker::Status job = doc.job_status();
    char line[160];
    std::snprintf(line, sizeof line, "%s %d%%", job.running ? job.name.c_str() : what, int(job.fraction * 100 + 0.5));
    ImGui::ProgressBar(job.running ? float(job.fraction) : 0.0f, ImVec2(-1, 0), line);
    return true;
  }
  if (error) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.95f, 0.55f, 0.45f, 1));
    ImGui::TextWrapped("%s: %s", what, error->message.c_str());
    ImGui::PopStyleColor();
    return true;
  }
  return false;
}

namespace {

void sync_thumbnails(const Document& doc, HeadsGl& gl) {
  const HeadGallery* g = doc.head_gallery();
  uint64_t key = g ? doc.stages().heads.key : 0;
  if (key == gl.ranking_key) return;
  gl.ranking_key = key;
  gl.thumbs.clear();
  gl.textures.clear();
  gl.rendered.clear();
  if (!g) return;
  gl.thumbs = std::vector<render::Thumbnail>(g->ranking.pairs.size());
  gl.textures.resize(g->ranking.pairs.size());
  gl.rendered.assign(g->ranking.pairs.size(), false);
}

}  // namespace

void heads_panel(const Document& doc, UiState& st, float top, float bottom, Commands& out) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float width = 2 * (float(st.thumbnail_size) + 14) + 26;
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + vp->Size.x - width - 8, vp->Pos.y + top + 36), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(width, vp->Size.y - top - bottom - 44), ImGuiCond_FirstUseEver);
  bool open = true;
  if (ImGui::Begin("Heads", &open)) {
    const auto& stage = doc.stages().heads;
    const HeadGallery* g = doc.head_gallery();
    if (!doc.model()) {
      ImGui::TextDisabled("Open a model to rank the network's heads.");
    } else if (doc.options().extrusion_weights.empty()) {
      ImGui::TextDisabled("No extrusion network weights: no heads to rank.");
    } else if (!stage_placeholder(doc, stage.pending, stage.error, "ranking heads") && g && st.heads_gl) {
      HeadsGl& gl = *st.heads_gl;
      sync_thumbnails(doc, gl);
      const int chosen = doc.chosen_pair();
      const bool overridden = doc.state().head_recipe >= 0;
      // Timings vary from run to run: headless screenshots leave them out.
      if (st.options.headless) ImGui::Text("%zu pairs", g->ranking.pairs.size());
      else ImGui::Text("%zu pairs, %.2f s", g->ranking.pairs.size(), g->ranking.seconds);
      ImGui::SameLine();
      if (!overridden) ImGui::BeginDisabled();
      if (ImGui::SmallButton("Best")) out.push_back(cmd::SelectHead{-1, 0});
      if (!overridden) ImGui::EndDisabled();
      ImGui::Separator();
      const float ts = float(st.thumbnail_size);
      const float cell = ts + 14;
      const int cols = std::max(1, int((ImGui::GetContentRegionAvail().x + 4) / cell));
      render::ThumbnailOptions topt;
      topt.size = st.thumbnail_size;
      for (size_t i = 0; i < g->ranking.pairs.size(); ++i) {
        const RankedHead& p = g->ranking.pairs[i];
        if (i % size_t(cols) != 0) ImGui::SameLine();
        ImGui::BeginGroup();
        ImVec2 lo = ImGui::GetCursorScreenPos();
        const bool visible = ImGui::IsRectVisible(ImVec2(ts + 8, ts + 8));
        if (visible && !gl.rendered[i]) {
          if (gl.thumbs[i].render(gl.renderer, g->surfaces.size() > i ? g->surfaces[i] : TriMesh{}, topt)) {
            gl.rendered[i] = true;
            ++gl.renders;
            // Shown from a plain uploaded texture: llvmpipe samples it much faster than a
            // framebuffer attachment (measured: the gallery then costs no more than the idle frame).
            gl.textures[i] = std::make_unique<render::Texture>();
            render::Image img = gl.thumbs[i].read();
            render::flip_rows(img);  // back to GL's bottom-up order: shown with the same flipped UVs
            gl.textures[i]->upload(img);
          }
        }
        ImGui::PushID(int(i));
        bool clicked;
        if (gl.rendered[i]) {
          ImTextureID tex = reinterpret_cast<ImTextureID>(static_cast<intptr_t>(gl.textures[i]->texture()));
          clicked = ImGui::ImageButton(tex, ImVec2(ts, ts), ImVec2(0, 1), ImVec2(1, 0), 4);
        } else {
          clicked = ImGui::Button("##pending", ImVec2(ts + 8, ts + 8));
        }
        if (gl.buttons.size() != gl.thumbs.size()) gl.buttons.assign(gl.thumbs.size(), {});
        gl.buttons[i] = {ImGui::GetItemRectMin().x, ImGui::GetItemRectMin().y, ImGui::GetItemRectMax().x,
                         ImGui::GetItemRectMax().y};
        if (clicked && int(i) != chosen) out.push_back(cmd::SelectHead{p.result.recipe, p.orientation_index});
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s: %s", recipe_at(p.result.recipe).extrusions_text.c_str(),
                                                      recipe_at(p.result.recipe).meaning.c_str());
        ImGui::PopID();
        if (int(i) == chosen)
          ImGui::GetWindowDrawList()->AddRect(lo, ImVec2(lo.x + ts + 8, lo.y + ts + 8), IM_COL32(250, 200, 60, 255), 3.0f, 0,
                                              3.0f);
        ImGui::Text("#%zu %c  o%d", i + 1, recipe_at(p.result.recipe).id, p.orientation_index);
        ImGui::TextDisabled("BCE %.3f IoU %.0f%%", p.result.bce, 100.0 * p.result.iou);
        if (p.synthesis_bits >= 0) ImGui::TextDisabled("%.0f bits", p.synthesis_bits);  // pair_search.h
        ImGui::EndGroup();
      }
    }
  }
  ImGui::End();
  if (!open) out.push_back(cmd::Panel{PanelId::Heads, false});
}

}  // namespace prismcad::ui
