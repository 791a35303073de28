// Constraint glyphs on a sketch picture, as CAD sketchers draw them: each geometric constraint of the
// sketch (core/sketch/sketch.h ConstraintKind) as a small blue badge beside the entity it constrains
// (H and V for horizontal and vertical, a right angle for perpendicular, two strokes for parallel, a
// circle touching a line for tangent, = with a group number for equal lengths and R= for equal radii,
// S for symmetric, M for midpoint, concentric circles for coincident centres), coincident points as
// filled dots and points on a curve as rings on the point itself, and each named dimension's name in
// red beside what it measures. Construction lines and circles are drawn thin and grey. Badges near one entity fan outward from the sketch's centre.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <string>

#include "ui/panels.h"

namespace prismcad::ui {

ImVec2 SketchView::map(Vec2d q) const {
  const double side = std::max(box.size().x, box.size().y) * 1.08 + 1e-9;
  const Vec2d c = box.center();
  const float w = hi.x - lo.x, h = hi.y - lo.y;
  return ImVec2(lo.x + w * float(0.5 + (q.x - c.x) / side), lo.y + h * float(0.5 - (q.y - c.y) / side));
}

namespace {

const ImU32 kGlyph = IM_COL32(30, 80, 200, 255);
const ImU32 kBadge = IM_COL32(222, 232, 252, 235);
const ImU32 kDimension = IM_COL32(200, 40, 30, 255);

enum class Icon { Text, Perpendicular, Parallel, Tangent, Concentric };

/// A badge centred at `c`: an icon drawn with lines, or `text`.
void badge(ImDrawList* dl, ImVec2 c, Icon icon, const std::string& text) {
  const ImVec2 ts = icon == Icon::Text ? ImGui::CalcTextSize(text.c_str()) : ImVec2(9, 9);
  const float hw = ts.x * 0.5f + 2, hh = std::max(ts.y, 9.0f) * 0.5f + 1;
  dl->AddRectFilled(ImVec2(c.x - hw, c.y - hh), ImVec2(c.x + hw, c.y + hh), kBadge, 2.0f);
  dl->AddRect(ImVec2(c.x - hw, c.y - hh), ImVec2(c.x + hw, c.y + hh), kGlyph, 2.0f);
  const float s = 4.0f;
  switch (icon) {
    case Icon::Text: dl->AddText(ImVec2(c.x - ts.x * 0.5f, c.y - ts.y * 0.5f), kGlyph, text.c_str()); break;
    case Icon::Perpendicular:
      dl->AddLine(ImVec2(c.x - s, c.y + s), ImVec2(c.x + s, c.y + s), kGlyph, 1.5f);
      dl->AddLine(ImVec2(c.x, c.y + s), ImVec2(c.x, c.y - s), kGlyph, 1.5f);
      break;
    case Icon::Parallel:
      dl->AddLine(ImVec2(c.x - s + 0.5f, c.y + s), ImVec2(c.x - 0.5f, c.y - s), kGlyph, 1.5f);
      dl->AddLine(ImVec2(c.x + 0.5f, c.y + s), ImVec2(c.x + s + 0.5f, c.y - s), kGlyph, 1.5f);
      break;
    case Icon::Tangent:
      dl->AddCircle(ImVec2(c.x, c.y - 1), s - 1, kGlyph, 12, 1.2f);
      dl->AddLine(ImVec2(c.x - s, c.y + s - 1), ImVec2(c.x + s, c.y + s - 1), kGlyph, 1.5f);
      break;
    case Icon::Concentric:
      dl->AddCircle(c, s, kGlyph, 12, 1.2f);
      dl->AddCircle(c, s * 0.45f, kGlyph, 8, 1.2f);
      break;
  }
}

Vec2d arc_middle(const Sketch& s, const SketchArc& a) {
  const Vec2d c = s.pos(a.center), p0 = s.pos(a.start) - c, p1 = s.pos(a.end) - c;
  const double r = norm(p0);
  const double a0 = std::atan2(p0.y, p0.x);
  double sweep = std::atan2(p1.y, p1.x) - a0;  // counter-clockwise from start to end
  while (sweep <= 0) sweep += 2 * M_PI;
  return c + Vec2d{r * std::cos(a0 + sweep / 2), r * std::sin(a0 + sweep / 2)};
}

}  // namespace

void draw_sketch_glyphs(ImDrawList* dl, const ModelSketch& ms, const SketchView& view) {
  const Sketch& s = ms.sketch;
  auto place = [&](Vec2d p) { return view.map(ms.translation + p * ms.scale); };
  auto anchor = [&](EntityRef r) -> Vec2d {
    switch (r.kind) {
      case EntityKind::Point: return s.pos(PointId(r.index));
      case EntityKind::Line: return (s.pos(s.line(LineId(r.index)).a) + s.pos(s.line(LineId(r.index)).b)) * 0.5;
      case EntityKind::Arc: return arc_middle(s, s.arc(ArcId(r.index)));
      case EntityKind::Circle: {
        const SketchCircle& c = s.circle(CircleId(r.index));
        return s.pos(c.center) + Vec2d{c.radius * 0.7071, c.radius * 0.7071};
      }
    }
    return {};
  };
  auto valid = [&](EntityRef r) {
    switch (r.kind) {
      case EntityKind::Point: return r.index >= 0 && r.index < int(s.points.size());
      case EntityKind::Line: return r.index >= 0 && r.index < int(s.lines.size());
      case EntityKind::Arc: return r.index >= 0 && r.index < int(s.arcs.size());
      case EntityKind::Circle: return r.index >= 0 && r.index < int(s.circles.size());
    }
    return false;
  };
  // Construction geometry (what many glyphs attach to) thin and grey under the badges.
  const ImU32 kConstruction = IM_COL32(150, 155, 165, 255);
  for (const SketchLine& l : s.lines)
    if (l.construction && l.a.v >= 0 && l.b.v >= 0 && l.a.v < int(s.points.size()) && l.b.v < int(s.points.size()))
      dl->AddLine(place(s.pos(l.a)), place(s.pos(l.b)), kConstruction, 1.0f);
  for (const SketchCircle& c : s.circles)
    if (c.construction && c.center.v >= 0 && c.center.v < int(s.points.size()))
      dl->AddCircle(place(s.pos(c.center)), float(c.radius * ms.scale) * (view.map({1, 0}).x - view.map({0, 0}).x),
                    kConstruction, 32, 1.0f);
  // Badges go outward from the centre of the sketch's points, on screen.
  Vec2d centre{0, 0};
  for (const auto& p : s.points) centre = centre + p.p;
  if (!s.points.empty()) centre = centre * (1.0 / double(s.points.size()));
  const ImVec2 sc = place(centre);
  std::map<int, int> stacked;  // badges already beside an entity
  auto key_of = [](EntityRef r) { return int(r.kind) * 100000 + r.index; };
  auto beside = [&](EntityRef r, Icon icon, const std::string& text) {
    const ImVec2 a = place(anchor(r));
    float dx = a.x - sc.x, dy = a.y - sc.y;
    const float n = std::sqrt(dx * dx + dy * dy);
    if (n > 1e-3f) dx /= n, dy /= n;
    else dx = 0, dy = -1;
    const float off = 11.0f + 15.0f * float(stacked[key_of(r)]++);
    badge(dl, ImVec2(a.x + dx * off, a.y + dy * off), icon, text);
  };
  auto is_centre = [&](int p) {
    for (const auto& c : s.circles) if (c.center.v == p) return true;
    for (const auto& a : s.arcs) if (a.center.v == p) return true;
    return false;
  };
  // Equal lengths and radii: one group number per chain of equalities.
  std::map<int, int> parent;
  std::function<int(int)> find = [&](int k) {
    auto it = parent.find(k);
    if (it == parent.end() || it->second == k) return parent[k] = k;
    return it->second = find(it->second);
  };
  for (const Constraint& c : s.constraints) {
    const auto& r = c.refs;
    bool ok = !r.empty();
    for (const EntityRef& e : r) ok = ok && valid(e);
    if (!ok) continue;
    switch (c.kind) {
      case ConstraintKind::Horizontal:
      case ConstraintKind::Vertical: {
        const char* g = c.kind == ConstraintKind::Horizontal ? "H" : "V";
        if (r.size() == 1) beside(r[0], Icon::Text, g);
        else if (r.size() == 2) {  // two points level with each other: between them
          const ImVec2 a = place(anchor(r[0])), b = place(anchor(r[1]));
          badge(dl, ImVec2((a.x + b.x) * 0.5f, (a.y + b.y) * 0.5f), Icon::Text, g);
        }
        break;
      }
      case ConstraintKind::Parallel:
        for (const EntityRef& e : r) beside(e, Icon::Parallel, "");
        break;
      case ConstraintKind::Perpendicular:
        for (const EntityRef& e : r) beside(e, Icon::Perpendicular, "");
        break;
      case ConstraintKind::Tangent:
        beside(r.size() > 1 && r[0].kind != EntityKind::Arc && r[0].kind != EntityKind::Circle ? r[1] : r[0], Icon::Tangent, "");
        break;
      case ConstraintKind::EqualLength:
      case ConstraintKind::EqualRadius:
        if (r.size() == 2) parent[find(key_of(r[0]))] = find(key_of(r[1]));
        break;
      case ConstraintKind::Symmetric:
        for (size_t k = 0; k < std::min<size_t>(r.size(), 2); ++k) beside(r[k], Icon::Text, "S");
        break;
      case ConstraintKind::Midpoint: beside(r[0], Icon::Text, "M"); break;
      case ConstraintKind::PointOnLine:
      case ConstraintKind::PointOnCircle:
        if (r[0].kind == EntityKind::Point) dl->AddCircle(place(anchor(r[0])), 4.0f, kGlyph, 12, 1.5f);
        break;
      case ConstraintKind::Coincident:
        if (r.size() == 2 && r[0].kind == EntityKind::Point && r[1].kind == EntityKind::Point && is_centre(r[0].index) &&
            is_centre(r[1].index))
          beside(r[0], Icon::Concentric, "");
        else if (r[0].kind == EntityKind::Point)
          dl->AddCircleFilled(place(anchor(r[0])), 3.0f, kGlyph, 10);
        break;
      default: break;
    }
  }
  std::map<int, int> group;
  for (const auto& [k, unused] : parent) {
    (void)unused;
    const int root = find(k);
    if (!group.count(root)) group[root] = int(group.size()) + 1;
    const EntityRef r(EntityKind(k / 100000), k % 100000);
    beside(r, Icon::Text, (r.kind == EntityKind::Line ? "=" : "R=") + std::to_string(group[root]));
  }
  // Named dimensions: the name beside the middle of what it measures.
  for (const Constraint& c : s.constraints) {
    if (!is_dimensional(c.kind) || c.dimension.empty() || c.refs.empty()) continue;
    bool ok = true;
    for (const EntityRef& e : c.refs) ok = ok && valid(e);
    if (!ok) continue;
    Vec2d m{0, 0};
    for (const EntityRef& e : c.refs) m = m + anchor(e);
    m = m * (1.0 / double(c.refs.size()));
    const ImVec2 p = place(m);
    const ImVec2 ts = ImGui::CalcTextSize(c.dimension.c_str());
    float dx = p.x - sc.x, dy = p.y - sc.y;
    const float n = std::sqrt(dx * dx + dy * dy);
    if (n > 1e-3f) dx /= n, dy /= n;
    else dx = 0, dy = 1;
    // Beyond the badges of a single measured entity, inside the picture.
    const float off = 24.0f + (c.refs.size() == 1 ? 15.0f * float(stacked[key_of(c.refs[0])]) : 0.0f);
    ImVec2 at(p.x + dx * off - ts.x * 0.5f, p.y + dy * off - ts.y * 0.5f);
    at.x = std::clamp(at.x, view.lo.x + 2, std::max(view.lo.x + 2, view.hi.x - ts.x - 2));
    at.y = std::clamp(at.y, view.lo.y + 1, std::max(view.lo.y + 1, view.hi.y - ts.y - 1));
    dl->AddText(at, kDimension, c.dimension.c_str());
  }
}

}  // namespace prismcad::ui
