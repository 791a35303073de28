#include "app/gui/gui_session.h"

#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <filesystem>

#include "render/gl.h"
#include "ui/frame.h"

namespace prismcad::app {

DocumentOptions default_document_options() {
  DocumentOptions o;
  std::error_code ec;
  const std::filesystem::path w = std::filesystem::path(PRISMCAD_ASSETS_DIR) / "weights/extrusion_net.pt";
  if (std::filesystem::exists(w, ec)) o.extrusion_weights = w.string();
  const std::filesystem::path a = PRISMCAD_ASSETS_DIR;
  ReconstructAssets ra;
  ra.extrusion_weights = w.string();
  ra.profile_weights = (a / "weights/profile_ae.pt").string();
  ra.retrieval_index = (a / "templates/retrieval_index.bin").string();
  ra.template_dir = (a / "templates").string();
  if (!o.extrusion_weights.empty() && std::filesystem::exists(ra.profile_weights, ec) &&
      std::filesystem::exists(ra.retrieval_index, ec))
    o.assets = ra;
  o.reconstruct_on_open = false;  // reconstructed when a panel or the CAD overlay shows it
  return o;
}

GuiSession::GuiSession(ui::UiOptions opts, DocumentOptions doc_opts) : doc_(doc_opts), ui_(std::move(opts)) {}

GuiSession::~GuiSession() {
  ui_.release_gl();
  if (imgui_) {
    ImGui::SetCurrentContext(imgui_);
    if (renderer_) ImGui_ImplOpenGL3_Shutdown();
    ImGui::DestroyContext(imgui_);
  }
}

Status GuiSession::init(render::GlContext& ctx) {
  IMGUI_CHECKVERSION();
  imgui_ = ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // settings go through atomic writes (windowed) or nowhere (headless)
  io.LogFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 4.0f;
  if (!ImGui_ImplOpenGL3_Init("#version 330 core"))
    return Error(ErrorKind::Unsupported, "ImGui OpenGL3 backend failed to initialise on " + ctx.name());
  renderer_ = true;
  return ui_.init_gl();
}

Status GuiSession::apply(const Command& c) { return doc_.apply(c); }

std::vector<Command> GuiSession::frame(const FrameInput& in) {
  ImGui::SetCurrentContext(imgui_);
  doc_.poll();
  ImGuiIO& io = ImGui::GetIO();
  if (in.set_display) {
    io.DisplaySize = ImVec2(float(in.width), float(in.height));
    io.DisplayFramebufferScale = ImVec2(1, 1);
    io.DeltaTime = in.dt;
  }
  ImGui_ImplOpenGL3_NewFrame();
  if (in.platform_new_frame) in.platform_new_frame();
  ImGui::NewFrame();
  std::vector<Command> cmds = ui::frame(doc_, ui_);
  ImGui::Render();
  ImDrawData* dd = ImGui::GetDrawData();
  // The windowed runner's default framebuffer loses its pixels at every swap: the UI is kept in a
  // framebuffer of its own and copied over when it changed.
  render::Framebuffer* target = in.target;
  if (!target) {
    if (!composite_.resize(in.width, in.height)) damage_.invalidate();
    target = &composite_;
  }
  if (target != last_target_) damage_.invalidate();
  last_target_ = target;
  if (in.full_redraw) damage_.invalidate();
  const int fb_w = target->valid() ? target->width() : in.width, fb_h = target->valid() ? target->height() : in.height;
  const PixelRect damage = damage_.update(*dd, fb_w, fb_h);
  drawn_ = !damage.empty();
  drawn_pixels_ = damage.area();
  if (drawn_) {
    DrawDamage::clip_to(*dd, damage, fb_h);
    target->bind();
    glEnable(GL_SCISSOR_TEST);
    glScissor(damage.x0, damage.y0, damage.x1 - damage.x0, damage.y1 - damage.y0);
    glClearColor(0.10f, 0.10f, 0.11f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    ImGui_ImplOpenGL3_RenderDrawData(dd);
    if (!in.target) {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, composite_.fbo());
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
      glBlitFramebuffer(0, 0, fb_w, fb_h, 0, 0, fb_w, fb_h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      render::Framebuffer::unbind();
    }
  }
  for (const auto& c : cmds) (void)doc_.apply(c);
  return cmds;
}

}  // namespace prismcad::app
