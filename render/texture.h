#pragma once
// Texture: an RGBA8 image uploaded as a GL texture (nearest filtering, clamped), shown with
// ImGui::Image(texture()). For pictures computed on the CPU (decoded profile images with their loops).
// Needs a current GL 3.3 context; the owner destroys it while that context is current.

#include "render/image.h"

namespace prismcad::render {

class Texture {
 public:
  Texture() = default;
  ~Texture();
  Texture(const Texture&) = delete;
  Texture& operator=(const Texture&) = delete;

  /// Uploads `img` (top row first; the texture's v = 0 is its top row), replacing the previous one.
  void upload(const Image& img);
  unsigned texture() const { return tex_; }
  int width() const { return w_; }
  int height() const { return h_; }
  bool valid() const { return tex_ != 0; }

 private:
  unsigned tex_ = 0;
  int w_ = 0, h_ = 0;
};

}  // namespace prismcad::render
