#pragma once
// Annotated drawing of a sketch into an RGB image (what `prismcad templates render` saves as PNG):
// the loop curves in black, construction geometry dashed grey, points as small squares, a glyph per
// geometric constraint in blue (H, V, //, _|_, T, =n, R=n, S, M, on) placed beside the entity it
// constrains, and each driving dimension in red as "name=value" with a leader.
//
// Frame: the sketch's bounding box is fitted into the image with `margin` pixels free on each side;
// image rows run top to bottom, so sketch +y is up in the picture.

#include <cstdint>
#include <vector>

#include "core/sketch/sketch.h"

namespace prismcad {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  ///< width * height * 3, row-major from the top row
};

struct DrawOptions {
  int size = 640;              ///< image width and height, pixels
  int margin = 80;             ///< free border, pixels (room for labels)
  double line_width = 2.0;     ///< curve stroke width, pixels
  int text_scale = 2;          ///< bitmap font scale (1: 7-pixel glyphs)
  bool constraints = true;     ///< draw constraint glyphs
  bool dimensions = true;      ///< draw dimension labels
};

RgbImage draw_sketch(const Sketch& s, const DrawOptions& opt = {});

}  // namespace prismcad
