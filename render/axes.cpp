#include "render/axes.h"

#include <algorithm>

namespace prismcad::render {

std::array<AxisGlyph, 3> axes_gizmo(const Mat4& view) {
  std::array<AxisGlyph, 3> g;
  for (int a = 0; a < 3; ++a) {
    // The rotation part of the view matrix maps world axis a to its column a.
    g[a].axis = a;
    g[a].dx = view(0, a);
    g[a].dy = -view(1, a);
    g[a].depth = view(2, a);
  }
  std::sort(g.begin(), g.end(), [](const AxisGlyph& l, const AxisGlyph& r) {
    return l.depth < r.depth || (l.depth == r.depth && l.axis < r.axis);
  });
  return g;
}

}  // namespace prismcad::render
