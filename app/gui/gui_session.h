#pragma once
// GuiSession: the Document, the UI state and the Dear ImGui context of one GUI run, and the frame step
// shared by the windowed and the headless runners: poll the document, build the UI, render it, apply
// the commands the UI returned. The platform side (window events, or none) is the runner's.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/document/document.h"
#include "render/framebuffer.h"
#include "render/gl_context.h"
#include "ui/ui_state.h"

struct ImGuiContext;

namespace prismcad::app {

/// Document options of the GUI: the bundled extrusion network weights (assets/weights/extrusion_net.pt)
/// when that file exists, so opening a model ranks its heads, and the reconstruction's assets (profile
/// autoencoder, retrieval index, templates) when they exist too, so it is reconstructed.
DocumentOptions default_document_options();

class GuiSession {
 public:
  explicit GuiSession(ui::UiOptions opts, DocumentOptions doc_opts = default_document_options());
  ~GuiSession();
  GuiSession(const GuiSession&) = delete;
  GuiSession& operator=(const GuiSession&) = delete;

  /// Creates the ImGui context (no ini file: the windowed runner loads and saves settings itself) and
  /// the OpenGL3 renderer backend and UI GL objects, on `ctx` (current).
  Status init(render::GlContext& ctx);

  struct FrameInput {
    int width = 0, height = 0;                ///< display size, pixels
    float dt = 1.0f / 60.0f;                  ///< seconds; headless: fixed
    bool set_display = true;                  ///< headless: set io.DisplaySize/DeltaTime from above
    render::Framebuffer* target = nullptr;    ///< null: the default framebuffer
    std::function<void()> platform_new_frame; ///< windowed: ImGui_ImplGlfw_NewFrame
  };
  /// One frame. Returns the commands the UI issued (already applied).
  std::vector<Command> frame(const FrameInput& in);

  /// Applies a command as the UI would; a failure is left in the document for the UI to show.
  Status apply(const Command& c);

  Document& doc() { return doc_; }
  ui::UiState& ui_state() { return ui_; }

 private:
  Document doc_;
  ui::UiState ui_;
  ImGuiContext* imgui_ = nullptr;
  bool renderer_ = false;
};

}  // namespace prismcad::app
