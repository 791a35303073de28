#include "app/gui/draw_damage.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "render/texture.h"

namespace prismcad::app {
namespace {

/// 64-bit hash over bytes, eight at a time (draw lists are tens to hundreds of kilobytes per frame).
uint64_t hash_bytes(uint64_t h, const void* data, size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  auto step = [&h](uint64_t w) {
    h ^= w + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    h *= 0xFF51AFD7ED558CCDull;
  };
  size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    uint64_t w;
    std::memcpy(&w, p + i, 8);
    step(w);
  }
  uint64_t tail = 0;
  std::memcpy(&tail, p + i, n - i);
  step(tail ^ (uint64_t(n) << 56));
  return h;
}

template <typename T>
uint64_t hash_value(uint64_t h, const T& v) {
  return hash_bytes(h, &v, sizeof v);
}

/// The scissor rectangle the OpenGL3 backend sets for `c` (its arithmetic exactly), in GL pixels.
PixelRect scissor_of(const ImDrawCmd& c, int fb_height) {
  const ImVec2 lo(c.ClipRect.x, c.ClipRect.y), hi(c.ClipRect.z, c.ClipRect.w);
  if (hi.x <= lo.x || hi.y <= lo.y) return {};
  PixelRect r;
  r.x0 = int(lo.x);
  r.y0 = int(float(fb_height) - hi.y);
  r.x1 = r.x0 + int(hi.x - lo.x);
  r.y1 = r.y0 + int(hi.y - lo.y);
  return r;
}

/// The pixels the triangles of `c` can touch: their bounding box (a pixel more on each side), GL pixels.
PixelRect vertex_bounds(const ImDrawList& l, const ImDrawCmd& c, int fb_height) {
  float x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  const ImDrawIdx* idx = l.IdxBuffer.Data + c.IdxOffset;
  const ImDrawVert* vtx = l.VtxBuffer.Data + c.VtxOffset;
  for (unsigned i = 0; i < c.ElemCount; ++i) {
    const ImVec2 p = vtx[idx[i]].pos;
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
  if (!(x1 >= x0 && y1 >= y0)) return {};
  PixelRect r;
  r.x0 = int(std::floor(x0)) - 1;
  r.x1 = int(std::ceil(x1)) + 1;
  r.y0 = fb_height - (int(std::ceil(y1)) + 1);
  r.y1 = fb_height - (int(std::floor(y0)) - 1);
  return r;
}

}  // namespace

PixelRect unite(const PixelRect& a, const PixelRect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

PixelRect intersect(const PixelRect& a, const PixelRect& b) {
  PixelRect r{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
  return r.empty() ? PixelRect{} : r;
}

PixelRect DrawDamage::update(const ImDrawData& dd, int fb_width, int fb_height) {
  const PixelRect all{0, 0, fb_width, fb_height};
  // Multi-viewport offsets and retina scales would change the backend's arithmetic: not tracked.
  const bool plain = dd.DisplayPos.x == 0 && dd.DisplayPos.y == 0 && dd.FramebufferScale.x == 1 &&
                     dd.FramebufferScale.y == 1;
  std::vector<ListState> now(size_t(std::max(0, dd.CmdListsCount)));
  for (int i = 0; i < dd.CmdListsCount; ++i) {
    const ImDrawList& l = *dd.CmdLists[i];
    uint64_t h = hash_bytes(0x6A09E667F3BCC908ull, l.VtxBuffer.Data, size_t(l.VtxBuffer.Size) * sizeof(ImDrawVert));
    h = hash_bytes(h, l.IdxBuffer.Data, size_t(l.IdxBuffer.Size) * sizeof(ImDrawIdx));
    PixelRect bounds;
    for (const ImDrawCmd& c : l.CmdBuffer) {
      h = hash_value(h, c.ClipRect);
      h = hash_value(h, c.TextureId);
      h = hash_value(h, render::texture_generation(unsigned(reinterpret_cast<intptr_t>(c.TextureId))));
      h = hash_value(h, c.VtxOffset);
      h = hash_value(h, c.IdxOffset);
      h = hash_value(h, c.ElemCount);
      h = hash_value(h, reinterpret_cast<uintptr_t>(c.UserCallback));
      h = hash_value(h, reinterpret_cast<uintptr_t>(c.UserCallbackData));
      // A callback may draw anywhere: it damages the whole target when its list changes.
      bounds = unite(bounds, c.UserCallback ? all
                                            : intersect(intersect(scissor_of(c, fb_height), vertex_bounds(l, c, fb_height)), all));
    }
    now[size_t(i)] = {&l, h, bounds};
  }
  PixelRect damage;
  if (!valid_ || !plain || fb_width != w_ || fb_height != h_) {
    damage = all;
  } else {
    // Lists in both frames must keep their relative order; the others damage their own rectangle.
    size_t j = 0;  // next candidate in the previous frame
    std::vector<bool> matched(lists_.size(), false);
    for (const ListState& n : now) {
      size_t k = j;
      while (k < lists_.size() && lists_[k].id != n.id) ++k;
      if (k == lists_.size()) {
        // Not found after the last match: new, or moved in front of a list it was behind.
        bool earlier = false;
        for (size_t e = 0; e < j; ++e) earlier = earlier || lists_[e].id == n.id;
        if (earlier) {
          damage = all;
          break;
        }
        damage = unite(damage, n.bounds);
        continue;
      }
      matched[k] = true;
      if (lists_[k].hash != n.hash) damage = unite(damage, unite(n.bounds, lists_[k].bounds));
      j = k + 1;
    }
    for (size_t k = 0; k < lists_.size(); ++k)
      if (!matched[k]) damage = unite(damage, lists_[k].bounds);
  }
  lists_ = std::move(now);
  w_ = fb_width;
  h_ = fb_height;
  valid_ = plain;
  return intersect(damage, all);
}

void DrawDamage::clip_to(ImDrawData& dd, const PixelRect& damage, int fb_height) {
  for (int i = 0; i < dd.CmdListsCount; ++i) {
    for (ImDrawCmd& c : dd.CmdLists[i]->CmdBuffer) {
      if (c.UserCallback) continue;
      const PixelRect s = intersect(scissor_of(c, fb_height), damage);
      if (s.empty()) {
        c.ClipRect = ImVec4(0, 0, 0, 0);
        continue;
      }
      // Back to ImGui's top-left coordinates, as integers the backend maps onto exactly `s`.
      c.ClipRect = ImVec4(float(s.x0), float(fb_height - s.y1), float(s.x1), float(fb_height - s.y0));
    }
  }
}

}  // namespace prismcad::app
