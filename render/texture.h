#pragma once
// Texture: an RGBA8 image uploaded as a GL texture (nearest filtering, clamped), shown with
// ImGui::Image(texture()). For pictures computed on the CPU (decoded profile images with their loops).
// Needs a current GL 3.3 context; the owner destroys it while that context is current.

#include <cstdint>

#include "render/framebuffer.h"
#include "render/image.h"

namespace prismcad::render {

/// A number that changes whenever the pixels of the Texture with GL name `id` change (upload, copy_from)
/// and differs between two textures that reused one GL name; 0 for names no Texture owns (ImGui's font
/// atlas). The UI hashes it into each frame to tell whether a picture it shows changed.
uint64_t texture_generation(unsigned id);

class Texture {
 public:
  Texture() = default;
  ~Texture();
  Texture(const Texture&) = delete;
  Texture& operator=(const Texture&) = delete;

  /// Uploads `img` (top row first; the texture's v = 0 is its top row), replacing the previous one.
  void upload(const Image& img);
  /// Copies the colour buffer of `fb` into this texture (same size; GL's bottom-up row order, as the
  /// framebuffer's own texture). Leaves the caller's framebuffer binding as it was. On llvmpipe a
  /// framebuffer's attachment is much slower to sample than a plain texture, so a picture shown every
  /// frame (the viewport, gallery thumbnails) is copied once after it is drawn.
  /// `linear`: sampled with linear filtering (a picture shown larger than it was drawn), else nearest.
  void copy_from(const Framebuffer& fb, bool linear = false);
  unsigned texture() const { return tex_; }
  int width() const { return w_; }
  int height() const { return h_; }
  bool valid() const { return tex_ != 0; }

 private:
  unsigned tex_ = 0;
  int w_ = 0, h_ = 0;
};

/// A 3D texture of floats (GL_R32F, trilinear, clamped to the edge): a Grid3f uploaded for sampling in
/// a shader (the deviation overlay's signed distance, MeshRenderer DrawStyle::deviation_texture).
class Texture3D {
 public:
  Texture3D() = default;
  ~Texture3D();
  Texture3D(const Texture3D&) = delete;
  Texture3D& operator=(const Texture3D&) = delete;
  /// Uploads nx * ny * nz values, k fastest (Grid3's order: index (i * ny + j) * nz + k).
  void upload(const float* data, int nx, int ny, int nz);
  unsigned texture() const { return tex_; }
  bool valid() const { return tex_ != 0; }

 private:
  unsigned tex_ = 0;
};

}  // namespace prismcad::render
