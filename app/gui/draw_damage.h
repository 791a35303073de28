#pragma once
// DrawDamage: which part of the UI's image changed since the last frame, so a frame redraws only that
// (or nothing). ImGui rebuilds its draw lists every frame; most frames of a desktop application are
// identical to the one before (nobody touches anything, or the mouse moves over one button). Each
// frame's draw lists are hashed (vertices, indices, commands, and the content generation of every
// texture a command samples, render/texture.h); a list whose hash changed damages the union of its
// commands' scissor rectangles, before and after. Lists are matched by identity (a window keeps its
// draw list): one that appears (a tooltip) or goes damages its own rectangle; lists that change their
// order (a window brought to the front) damage everything. The frame then clears and redraws only the damaged
// rectangle: every command's clip rectangle is intersected with it, so pixels outside it keep the last
// frame's values, which are what a full redraw would give them again. Nothing damaged: nothing drawn.
//
// A partial frame is pixel-identical to a full one: the same vertices, the same order, and scissor
// rectangles that are exactly the full frame's intersected with the damage (the same integer
// rectangles the OpenGL3 backend computes).

#include <cstdint>
#include <vector>

struct ImDrawData;

namespace prismcad::app {

/// An integer rectangle in framebuffer pixels, GL's convention (origin bottom left), [x0, x1) x [y0, y1).
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  long area() const { return empty() ? 0 : long(x1 - x0) * long(y1 - y0); }
};
PixelRect unite(const PixelRect& a, const PixelRect& b);
PixelRect intersect(const PixelRect& a, const PixelRect& b);

class DrawDamage {
 public:
  /// The part of a `fb_width` x `fb_height` target that `dd` changes compared with the previous call's
  /// draw data (the whole target after invalidate(), a size change or a layout DrawDamage cannot match).
  /// Remembers `dd` for the next call.
  PixelRect update(const ImDrawData& dd, int fb_width, int fb_height);
  /// The next update() damages everything (the target's pixels were lost or replaced).
  void invalidate() { valid_ = false; }

  /// Restricts `dd`'s commands to `damage`: each command's clip rectangle becomes its scissor rectangle
  /// intersected with `damage` (commands outside it end up empty, which the backend skips).
  static void clip_to(ImDrawData& dd, const PixelRect& damage, int fb_height);

 private:
  struct ListState {
    const void* id = nullptr;  ///< the ImDrawList (a window's own, the same object every frame)
    uint64_t hash = 0;
    PixelRect bounds;
  };
  std::vector<ListState> lists_;
  int w_ = 0, h_ = 0;
  bool valid_ = false;
};

}  // namespace prismcad::app
