#pragma once
// Framebuffer: an off-screen RGBA8 colour texture + 24-bit depth renderbuffer. Headless runs draw the
// whole UI into one; the viewer and thumbnails draw meshes into one each and show its texture with
// ImGui::Image. Needs a current GL 3.3 context; the owner destroys it while that context is current.

#include "core/common/expected.h"
#include "render/image.h"

namespace prismcad::render {

class Framebuffer {
 public:
  Framebuffer() = default;
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  /// (Re)allocates at width x height pixels; a no-op when the size is unchanged. Leaves the caller's
  /// framebuffer binding as it was.
  Status resize(int width, int height);
  /// Binds for drawing and sets the viewport to the whole buffer.
  void bind() const;
  /// Binds the default framebuffer again.
  static void unbind();
  /// Reads the colour buffer back, top row first (flipped from GL's bottom-up order).
  Image read_rgba() const;

  unsigned texture() const { return tex_; }
  unsigned fbo() const { return fbo_; }
  int width() const { return w_; }
  int height() const { return h_; }
  bool valid() const { return fbo_ != 0; }

 private:
  void release();
  unsigned fbo_ = 0, tex_ = 0, depth_ = 0;
  int w_ = 0, h_ = 0;
};

}  // namespace prismcad::render
