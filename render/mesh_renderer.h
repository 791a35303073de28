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
  /// Non-zero: a Texture3D of signed distances (texture.h); each fragment is coloured by the distance
  /// sampled (trilinear) at its own world position, blue (-range) through white (0) to red (+range),
  /// instead of `color`.rgb or vertex colours. Exact per pixel however large the triangles are.
  unsigned deviation_texture = 0;
  /// World position -> the grid's normalised coordinates, per grid axis (i, j, k):
  /// u = p * deviation_scale + deviation_offset, u in [0, 1] across the grid (Texture3D::map).
  std::array<float, 3> deviation_scale{1, 1, 1}, deviation_offset{0, 0, 0};
  float deviation_range = 1.0f;  ///< distance of full red / blue (> 0)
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
  int loc_use_dev_ = -1, loc_dev_tex_ = -1, loc_dev_scale_ = -1, loc_dev_offset_ = -1, loc_dev_range_ = -1;
};

}  // namespace prismcad::render
