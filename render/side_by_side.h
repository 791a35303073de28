#pragma once
// Side-by-side pictures of meshes that share one frame (an evaluation's target and result): each mesh
// drawn into its own square panel with the same camera (a fixed view direction, framed to fit the union
// of every panel's bounds, so sizes and positions compare), the panels laid out left to right with a
// gap. Needs a current GL context and an initialised MeshRenderer.

#include <array>
#include <vector>

#include "core/common/expected.h"
#include "core/mesh/tri_mesh.h"
#include "render/image.h"
#include "render/mesh_renderer.h"

namespace prismcad::render {

struct SideBySideOptions {
  int panel = 384;                                          ///< pixels, square panels
  int gap = 4;                                              ///< pixels between panels (background colour)
  double yaw = -0.785398, pitch = 0.6155;                   ///< view direction (iso by default), radians
  std::array<float, 4> background{0.12f, 0.13f, 0.15f, 1};  ///< RGBA clear colour
};

struct SidePanel {
  const TriMesh* mesh = nullptr;  ///< null or empty: the bare background
  DrawStyle style;
};

/// The panels drawn and laid out (see above). Errors: no panel, a framebuffer that cannot be made.
Expected<Image> render_side_by_side(MeshRenderer& renderer, const std::vector<SidePanel>& panels,
                                    const SideBySideOptions& opts = {});

}  // namespace prismcad::render
