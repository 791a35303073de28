#pragma once
// Axes gizmo: where the world x, y and z axes point on screen for a view matrix, for the small
// labelled triad drawn in a viewport corner. Pure math; the UI draws the lines.

#include <array>

#include "render/math.h"

namespace prismcad::render {

struct AxisGlyph {
  int axis = 0;          ///< 0 = x, 1 = y, 2 = z
  float dx = 0, dy = 0;  ///< screen direction, y down, length <= 1 (foreshortened)
  float depth = 0;       ///< view-space z of the tip; more negative = farther (draw far ones first)
};

/// The three axes sorted far to near.
std::array<AxisGlyph, 3> axes_gizmo(const Mat4& view);

}  // namespace prismcad::render
