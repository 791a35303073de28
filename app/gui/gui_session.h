#pragma once
// GuiSession: the Document, the UI state and the Dear ImGui context of one GUI run, and the frame step
// shared by the windowed and the headless runners: poll the document, build the UI, render it, apply
// the commands the UI returned. The platform side (window events, or none) is the runner's.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/gui/draw_damage.h"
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
    bool full_redraw = false;                 ///< redraw every pixel (benchmarks of the worst case)
  };
  /// One frame. Returns the commands the UI issued (already applied). Only the part of the image that
  /// changed since the last frame is redrawn (app/gui/draw_damage.h); with no target the UI is drawn
  /// into the session's own framebuffer and copied to the default one when anything changed.
  std::vector<Command> frame(const FrameInput& in);
  /// Whether the last frame changed any pixel (a windowed runner swaps buffers only then).
  bool last_frame_drawn() const { return drawn_; }
  /// Pixels the last frame redrew (tests, benchmarks).
  long last_frame_pixels() const { return drawn_pixels_; }
  /// The next frame redraws everything (the window was exposed, the target was drawn over).
  void invalidate() { damage_.invalidate(); }

  /// Applies a command as the UI would; a failure is left in the document for the UI to show.
  Status apply(const Command& c);

  Document& doc() { return doc_; }
  ui::UiState& ui_state() { return ui_; }

 private:
  Document doc_;
  ui::UiState ui_;
  ImGuiContext* imgui_ = nullptr;
  bool renderer_ = false;
  DrawDamage damage_;
  render::Framebuffer composite_;          ///< windowed: what the default framebuffer shows
  const render::Framebuffer* last_target_ = nullptr;
  bool drawn_ = false;
  long drawn_pixels_ = 0;
};

}  // namespace prismcad::app
