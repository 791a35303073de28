#pragma once
// Thumbnail: a small square off-screen rendering of a mesh, framed to fit, for galleries (one per
// decoder head, per sketch candidate) shown with ImGui::Image(texture()). Each thumbnail owns its
// framebuffer; one MeshRenderer is shared by all the thumbnails a panel draws. Needs a current context.

#include <array>

#include "core/common/expected.h"
#include "core/mesh/tri_mesh.h"
#include "render/camera.h"
#include "render/framebuffer.h"
#include "render/image.h"
#include "render/mesh_renderer.h"

namespace prismcad::render {

struct ThumbnailOptions {
  int size = 128;                                           ///< pixels, square
  double yaw = -0.785398, pitch = 0.6155;                   ///< view direction (iso by default), radians
  std::array<float, 4> background{0.12f, 0.13f, 0.15f, 1};  ///< RGBA clear colour
  DrawStyle style;                                          ///< mesh colour, wireframe
};

class Thumbnail {
 public:
  /// Uploads `mesh` into `renderer` (initialised), draws it fitted into this thumbnail's framebuffer.
  /// An empty mesh gives the bare background. Errors: a framebuffer that cannot be created.
  Status render(MeshRenderer& renderer, const TriMesh& mesh, const ThumbnailOptions& opts = {});
  unsigned texture() const { return fb_.texture(); }
  int size() const { return fb_.width(); }
  /// The pixels (tests, exporting a gallery).
  Image read() const { return fb_.read_rgba(); }
  const Framebuffer& framebuffer() const { return fb_; }

 private:
  Framebuffer fb_;
};

}  // namespace prismcad::render
