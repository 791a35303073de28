#pragma once
// MeshRenderer: draws a TriMesh with per-vertex normals and simple two-light shading in an OpenGL 3.3
// core context (the caller makes the context current). Upload once, draw every frame.

#include <array>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/mesh/tri_mesh.h"
#include "render/math.h"

namespace prismcad::render {

struct DrawStyle {
  std::array<float, 4> color{0.62f, 0.72f, 0.84f, 1.0f};  ///< RGBA; alpha < 1 draws transparent
  bool wireframe = false;  ///< draw each edge once as a line (shaded with its vertex normals)
  bool vertex_colors = false;  ///< shade the per-vertex colours given to upload() instead of `color`.rgb
};

class MeshRenderer {
 public:
  MeshRenderer() = default;
  ~MeshRenderer();
  MeshRenderer(const MeshRenderer&) = delete;
  MeshRenderer& operator=(const MeshRenderer&) = delete;

  /// Compiles the shaders; needs a current GL context. Error carries the compiler log.
  Status init();
  /// Uploads the mesh (replacing any previous one); normals are area-weighted vertex normals.
  /// `colors` (optional): one RGB colour per vertex, each channel in [0, 1] (DrawStyle::vertex_colors).
  void upload(const TriMesh& mesh, const std::vector<std::array<float, 3>>* colors = nullptr);
  void draw(const Mat4& view, const Mat4& proj, const DrawStyle& style) const;
  size_t triangle_count() const { return count_ / 3; }

 private:
  unsigned program_ = 0, vao_ = 0, vbo_ = 0;
  unsigned edge_vao_ = 0, edge_vbo_ = 0;  ///< unique edges as GL_LINES, for wireframe
  size_t count_ = 0, edge_count_ = 0;
  int loc_view_ = -1, loc_proj_ = -1, loc_color_ = -1, loc_use_vcol_ = -1;
};

}  // namespace prismcad::render
