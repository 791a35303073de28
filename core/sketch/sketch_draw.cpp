#include "core/sketch/sketch_draw.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <string>

#include "core/sketch/geometry.h"

// stb_easy_font: a public-domain bitmap font that emits axis-aligned quads (all functions static).
#include <stb_easy_font.h>

namespace prismcad {

namespace {
struct Rgb {
  uint8_t r, g, b;
};
constexpr Rgb kBlack{20, 20, 20}, kGrey{150, 150, 150}, kBlue{30, 80, 200}, kRed{200, 30, 30}, kPoint{60, 60, 60};

Curve2 arc_curve(const Sketch& s, const SketchArc& a) {
  Vec2d c = s.pos(a.center), ps = s.pos(a.start), pe = s.pos(a.end);
  double a0 = std::atan2(ps.y - c.y, ps.x - c.x), a1 = std::atan2(pe.y - c.y, pe.x - c.x);
  double sw = std::fmod(a1 - a0 + 4 * M_PI, 2 * M_PI);
  if (sw < 1e-12) sw = 2 * M_PI;
  return Curve2::arc(c, norm(ps - c), a0, sw);
}

class Canvas {
 public:
  Canvas(const Sketch& s, const DrawOptions& opt) : opt_(opt) {
    img_.width = img_.height = opt.size;
    img_.rgb.assign(size_t(opt.size) * opt.size * 3, 255);
    Box2d b;
    for (const auto& p : s.points) b.add(p.p);
    for (const auto& c : s.circles) {
      Vec2d ctr = s.pos(c.center);
      b.add(ctr - Vec2d{c.radius, c.radius});
      b.add(ctr + Vec2d{c.radius, c.radius});
    }
    for (const auto& a : s.arcs) b.add(curve_bounds(arc_curve(s, a)));
    double side = std::max({b.size().x, b.size().y, 1e-9});
    scale_ = (opt.size - 2.0 * opt.margin) / side;
    center_ = b.center();
  }
  Vec2d map(Vec2d p) const {
    return {opt_.size * 0.5 + (p.x - center_.x) * scale_, opt_.size * 0.5 - (p.y - center_.y) * scale_};
  }
  double scale() const { return scale_; }
  void pixel(int x, int y, Rgb c) {
    if (x < 0 || y < 0 || x >= img_.width || y >= img_.height) return;
    uint8_t* p = &img_.rgb[(size_t(y) * img_.width + x) * 3];
    p[0] = c.r, p[1] = c.g, p[2] = c.b;
  }
  void disc(Vec2d q, double r, Rgb c) {
    for (int y = int(std::floor(q.y - r)); y <= int(std::ceil(q.y + r)); ++y)
      for (int x = int(std::floor(q.x - r)); x <= int(std::ceil(q.x + r)); ++x)
        if ((x + 0.5 - q.x) * (x + 0.5 - q.x) + (y + 0.5 - q.y) * (y + 0.5 - q.y) <= r * r) pixel(x, y, c);
  }
  // Segment in image coordinates; dash > 0 draws dashes of that length.
  void segment(Vec2d a, Vec2d b, double width, Rgb c, double dash = 0) {
    double len = norm(b - a);
    int n = std::max(1, int(std::ceil(len / 0.5)));
    for (int i = 0; i <= n; ++i) {
      double t = double(i) / n;
      if (dash > 0 && std::fmod(t * len, 2 * dash) > dash) continue;
      disc(a + (b - a) * t, width * 0.5, c);
    }
  }
  void curve(const Curve2& cv, double width, Rgb c, double dash = 0) {
    auto pts = flatten_curve(cv, 0.2 / scale_, true);
    for (size_t i = 0; i + 1 < pts.size(); ++i) segment(map(pts[i]), map(pts[i + 1]), width, c, dash);
  }
  void square(Vec2d q, int h, Rgb c) {
    for (int y = -h; y <= h; ++y)
      for (int x = -h; x <= h; ++x) pixel(int(q.x) + x, int(q.y) + y, c);
  }
  // Text centred at q (image coordinates).
  void text(Vec2d q, const std::string& s, Rgb c) {
    std::vector<char> buf(s.begin(), s.end());
    buf.push_back('\0');
    const int k = opt_.text_scale;
    double w = stb_easy_font_width(buf.data()) * k, h = 7.0 * k;
    std::vector<float> quads(s.size() * 64 * 4 + 64);
    unsigned char col[4] = {c.r, c.g, c.b, 255};
    int n = stb_easy_font_print(0, 0, buf.data(), col, quads.data(), int(quads.size() * sizeof(float)));
    // Greedy placement: the first of q, q +- 1, +- 2 ... line heights that overlaps no earlier label.
    double x0 = 0, y0 = 0;
    for (int attempt = 0; attempt < 21; ++attempt) {
      int k2 = (attempt + 1) / 2 * (attempt % 2 ? 1 : -1);
      x0 = std::clamp(q.x - w / 2, 2.0, std::max(2.0, img_.width - w - 2));
      y0 = std::clamp(q.y - h / 2 + k2 * (h + 3), 2.0, std::max(2.0, img_.height - h - 2));
      bool clash = false;
      for (const auto& b : placed_)
        clash = clash || !(x0 + w < b.lo.x || b.hi.x < x0 || y0 + h < b.lo.y || b.hi.y < y0);
      if (!clash) break;
    }
    Box2d box;
    box.add({x0 - 1, y0 - 1});
    box.add({x0 + w + 1, y0 + h + 1});
    placed_.push_back(box);
    for (int i = 0; i < n; ++i) {
      const float* v = &quads[size_t(i) * 16];  // 4 vertices of x, y, z, colour (16 bytes each)
      double ax = v[0], ay = v[1], bx = v[8], by = v[9];
      for (int y = int(std::floor(y0 + std::min(ay, by) * k)); y < int(std::ceil(y0 + std::max(ay, by) * k)); ++y)
        for (int x = int(std::floor(x0 + std::min(ax, bx) * k)); x < int(std::ceil(x0 + std::max(ax, bx) * k)); ++x)
          pixel(x, y, c);
    }
  }
  RgbImage take() { return std::move(img_); }

 private:
  DrawOptions opt_;
  RgbImage img_;
  double scale_ = 1;
  Vec2d center_;
  std::vector<Box2d> placed_;
};

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

}  // namespace

RgbImage draw_sketch(const Sketch& s, const DrawOptions& opt) {
  Canvas cv(s, opt);
  const double lw = opt.line_width;
  auto line_mid = [&](LineId l) { return (s.pos(s.line(l).a) + s.pos(s.line(l).b)) * 0.5; };
  auto entity_anchor = [&](EntityRef r) -> Vec2d {
    switch (r.kind) {
      case EntityKind::Point: return s.pos(PointId(r.index));
      case EntityKind::Line: return line_mid(LineId(r.index));
      case EntityKind::Arc: return arc_curve(s, s.arc(ArcId(r.index))).at(0.5);
      case EntityKind::Circle: {
        const auto& c = s.circle(CircleId(r.index));
        return s.pos(c.center) + Vec2d{c.radius * 0.7071, c.radius * 0.7071};
      }
    }
    return {};
  };
  // Outward offset in image pixels for a label beside an entity: away from the sketch's centre.
  Vec2d centre{0, 0};
  for (const auto& p : s.points) centre += p.p;
  if (!s.points.empty()) centre = centre / double(s.points.size());
  auto beside = [&](Vec2d p, double px) {
    Vec2d d = cv.map(p) - cv.map(centre);
    double n = norm(d);
    Vec2d u = n > 1e-9 ? d / n : Vec2d{0, -1};
    return cv.map(p) + u * px;
  };

  for (const auto& l : s.lines)
    cv.segment(cv.map(s.pos(l.a)), cv.map(s.pos(l.b)), l.construction ? 1.0 : lw, l.construction ? kGrey : kBlack,
               l.construction ? 6.0 : 0.0);
  for (const auto& a : s.arcs) cv.curve(arc_curve(s, a), a.construction ? 1.0 : lw, a.construction ? kGrey : kBlack, a.construction ? 6.0 : 0.0);
  for (const auto& c : s.circles)
    cv.curve(Curve2::circle(s.pos(c.center), c.radius), c.construction ? 1.0 : lw, c.construction ? kGrey : kBlack,
             c.construction ? 6.0 : 0.0);
  for (const auto& p : s.points) cv.square(cv.map(p.p), 2, kPoint);

  if (opt.constraints) {
    std::map<int, int> stack;  // labels already placed near an entity, to fan them out
    // Equal lengths / radii: one group number per chain of equalities, one glyph per member.
    std::map<int, int> parent;
    auto key_of = [](EntityRef r) { return int(r.kind) * 100000 + r.index; };
    std::function<int(int)> find = [&](int k) {
      auto it = parent.find(k);
      if (it == parent.end() || it->second == k) return parent[k] = k;
      return it->second = find(it->second);
    };
    auto unite = [&](int a, int b) { parent[find(a)] = find(b); };
    auto glyph = [&](EntityRef r, const std::string& g) {
      int key = int(r.kind) * 100000 + r.index;
      int k = stack[key]++;
      Vec2d q = beside(entity_anchor(r), 14.0 + 16.0 * k);
      cv.text(q, g, kBlue);
    };
    for (const auto& c : s.constraints) {
      const auto& r = c.refs;
      switch (c.kind) {
        case ConstraintKind::Horizontal: glyph(r[0], r.size() == 1 ? "H" : "h"); if (r.size() == 2) glyph(r[1], "h"); break;
        case ConstraintKind::Vertical: glyph(r[0], r.size() == 1 ? "V" : "v"); if (r.size() == 2) glyph(r[1], "v"); break;
        case ConstraintKind::Parallel: glyph(r[0], "//"); glyph(r[1], "//"); break;
        case ConstraintKind::Perpendicular: glyph(r[0], "_|_"); glyph(r[1], "_|_"); break;
        case ConstraintKind::Tangent: glyph(r[0].kind == EntityKind::Arc ? r[0] : r[1], "T"); break;
        case ConstraintKind::EqualLength:
        case ConstraintKind::EqualRadius: unite(key_of(r[0]), key_of(r[1])); break;
        case ConstraintKind::Symmetric: glyph(r[0], "S"); glyph(r[1], "S"); break;
        case ConstraintKind::Midpoint: glyph(r[0], "M"); break;
        case ConstraintKind::PointOnLine:
        case ConstraintKind::PointOnCircle: glyph(r[0], "on"); break;
        case ConstraintKind::Coincident: glyph(r[0], "*"); break;
        default: break;
      }
    }
    std::map<int, int> group_number;
    for (const auto& [k, unused] : parent) {
      (void)unused;
      int root = find(k);
      if (!group_number.count(root)) group_number[root] = int(group_number.size()) + 1;
      EntityRef r(EntityKind(k / 100000), k % 100000);
      std::string g = (r.kind == EntityKind::Line ? "=" : "R=") + std::to_string(group_number[root]);
      glyph(r, g);
    }
  }
  if (opt.dimensions) {
    for (const auto& c : s.constraints) {
      if (!is_dimensional(c.kind)) continue;
      const auto& r = c.refs;
      std::string label = (c.dimension.empty() ? std::string() : c.dimension + "=") + number(s.constraint_value(c));
      Vec2d a, b;  // leader end points, sketch coordinates
      if (c.kind == ConstraintKind::Distance) {
        if (r.size() == 1) {
          a = s.pos(s.line(LineId(r[0].index)).a), b = s.pos(s.line(LineId(r[0].index)).b);
        } else if (r[1].kind == EntityKind::Point) {
          a = s.pos(PointId(r[0].index)), b = s.pos(PointId(r[1].index));
        } else {
          const auto& l = s.line(LineId(r[1].index));
          Vec2d la = s.pos(l.a), u = normalized(s.pos(l.b) - la);
          a = s.pos(PointId(r[0].index));
          b = la + u * dot(a - la, u);
        }
      } else if (c.kind == ConstraintKind::Angle) {
        a = line_mid(LineId(r[0].index)), b = line_mid(LineId(r[1].index));
        label += " deg";
      } else {
        Vec2d ctr = r[0].kind == EntityKind::Arc ? s.pos(s.arc(ArcId(r[0].index)).center) : s.pos(s.circle(CircleId(r[0].index)).center);
        a = ctr, b = entity_anchor(r[0]);
        label = (c.kind == ConstraintKind::Diameter ? "D " : "R ") + label;
      }
      if (c.kind != ConstraintKind::Angle) cv.segment(cv.map(a), cv.map(b), 1.0, kRed, 3.0);
      cv.text(beside((a + b) * 0.5, 34.0), label, kRed);
    }
  }
  return cv.take();
}

}  // namespace prismcad
