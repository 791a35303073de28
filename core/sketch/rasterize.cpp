#include "core/sketch/rasterize.h"

#include <algorithm>
#include <cmath>

namespace prismcad {

RasterFrame normalizing_frame(const Profile& p, const RasterOptions& opt) {
  RasterFrame f;
  f.width = f.height = opt.size;
  Box2d b = profile_bounds(p);
  double side = std::max(b.size().x, b.size().y);
  double span = std::max(1.0, opt.size - 2.0 * opt.margin);
  f.scale = side > 0 ? side / span : 1.0;
  Vec2d c = b.empty() ? Vec2d{0, 0} : b.center();
  f.offset = c - Vec2d{opt.size * 0.5, opt.size * 0.5} * f.scale;
  return f;
}

namespace {
Profile to_pixels(const Profile& p, const RasterFrame& f) {
  return transform_profile(p, Vec2d{0, 0} - f.offset / f.scale, 1.0 / f.scale);
}
}  // namespace

void scanline_crossings(const std::vector<std::vector<Vec2d>>& polys, double y, std::vector<double>& xs) {
  xs.clear();
  for (const auto& poly : polys) {
    const size_t n = poly.size();
    for (size_t k = 0; k < n; ++k) {
      const Vec2d& a = poly[k];
      const Vec2d& b = poly[(k + 1) % n];
      if ((a.y > y) == (b.y > y)) continue;  // half-open rule: each crossing counted once
      xs.push_back(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
    }
  }
  std::sort(xs.begin(), xs.end());
}

Grid2u8 rasterize_mask(const Profile& p, const RasterFrame& frame, const RasterOptions& opt) {
  Grid2u8 mask(frame.width, frame.height, 0);
  const Profile px = to_pixels(p, frame);
  const auto polys = flatten_profile(px, opt.chord_tolerance);
  const int ss = std::max(1, opt.supersample);
  std::vector<int> count(size_t(frame.width) * frame.height, 0);
  std::vector<double> xs;
  for (int j = 0; j < frame.height; ++j) {
    for (int sj = 0; sj < ss; ++sj) {
      const double y = j + (sj + 0.5) / ss;
      scanline_crossings(polys, y, xs);
      for (size_t k = 0; k + 1 < xs.size(); k += 2) {
        // Samples x = i + (si + 0.5) / ss inside [xs[k], xs[k+1]).
        for (int si = 0; si < ss; ++si) {
          const double o = (si + 0.5) / ss;
          int i0 = std::max(0, int(std::ceil(xs[k] - o)));
          int i1 = std::min(frame.width - 1, int(std::ceil(xs[k + 1] - o)) - 1);
          for (int i = i0; i <= i1; ++i) ++count[mask.index(i, j)];
        }
      }
    }
  }
  const int half = ss * ss;
  for (size_t k = 0; k < count.size(); ++k) mask[k] = 2 * count[k] > half ? 1 : 0;
  return mask;
}

namespace {
// Distance queries against one curve with everything that does not depend on the query point
// precomputed: arcs test their angular range with two cross products instead of atan2.
struct DistanceCurve {
  bool line = true;
  Vec2d a, d;        // line: start and direction (b - a); 1 / |d|^2 in inv_len2
  double inv_len2 = 0;
  Vec2d c, s, e;     // arc/circle: centre, start and end points
  Vec2d us, ue;      // unit vectors centre -> start, centre -> end, in the counter-clockwise sense
  double r = 0;
  bool full = false, major = false;  // full circle; counter-clockwise extent above pi

  explicit DistanceCurve(const Curve2& cv) {
    if (cv.kind == CurveKind::Line) {
      a = cv.a;
      d = cv.b - cv.a;
      double l2 = dot(d, d);
      inv_len2 = l2 > 0 ? 1.0 / l2 : 0.0;
      return;
    }
    line = false;
    c = cv.center;
    r = cv.radius;
    full = cv.kind == CurveKind::Circle || std::fabs(cv.sweep) >= 2 * M_PI - 1e-12;
    // Counter-clockwise from `s` to `e` whichever way the curve is traversed.
    Curve2 ccw = cv.sweep >= 0 ? cv : cv.reversed();
    s = ccw.start();
    e = ccw.end();
    us = normalized(s - c);
    ue = normalized(e - c);
    major = std::fabs(cv.sweep) > M_PI;
  }
  double distance(Vec2d q) const {
    if (line) {
      double t = std::clamp(dot(q - a, d) * inv_len2, 0.0, 1.0);
      return norm(q - (a + d * t));
    }
    Vec2d v = q - c;
    double rq = norm(v);
    bool inside;
    if (full) {
      inside = true;
    } else {
      bool after_start = cross(us, v) >= 0, before_end = cross(v, ue) >= 0;
      inside = major ? (after_start || before_end) : (after_start && before_end);
    }
    if (inside) return std::fabs(rq - r);
    return std::sqrt(std::min(dot(q - s, q - s), dot(q - e, q - e)));
  }
};
}  // namespace

Grid2f rasterize_sdf(const Profile& p, const RasterFrame& frame, const RasterOptions& opt) {
  RasterOptions centre = opt;
  centre.supersample = 1;  // the sign follows the pixel centre
  Grid2u8 mask = rasterize_mask(p, frame, centre);
  const Profile px = to_pixels(p, frame);
  std::vector<DistanceCurve> curves;
  for (const auto& loop : px.loops)
    for (const auto& c : loop) curves.emplace_back(c);
  Grid2f sdf(frame.width, frame.height, 0.0f);
  for (int i = 0; i < frame.width; ++i)
    for (int j = 0; j < frame.height; ++j) {
      const Vec2d q{i + 0.5, j + 0.5};
      double d = 1e300;
      for (const auto& c : curves) d = std::min(d, c.distance(q));
      sdf(i, j) = float(mask(i, j) ? -d : d);
    }
  return sdf;
}

RasterImage rasterize_normalized(const Profile& p, const RasterOptions& opt) {
  RasterImage r;
  r.frame = normalizing_frame(p, opt);
  r.mask = rasterize_mask(p, r.frame, opt);
  r.sdf = rasterize_sdf(p, r.frame, opt);
  return r;
}

}  // namespace prismcad
