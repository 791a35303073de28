// The design-intent score: see intent_score.h.
#include "core/eval/intent_score.h"

#include <algorithm>
#include <cmath>

namespace prismcad {
namespace {

constexpr double kPi = 3.14159265358979323846;

double cos_limit(const IntentOptions& opt) { return std::cos(opt.parallel_degrees * kPi / 180.0); }

bool parallel(const Vec3d& a, const Vec3d& b, const IntentOptions& opt) {
  const double na = norm(a), nb = norm(b);
  return na > 0 && nb > 0 && std::fabs(dot(a, b)) / (na * nb) >= cos_limit(opt);
}

// Distance from `p` to the line through `q` along the unit direction `d`.
double line_distance(const Vec3d& p, const Vec3d& q, const Vec3d& d) {
  const Vec3d w = p - q;
  return norm(w - d * dot(w, d));
}

bool same_axis_and_radius(const Vec3d& p0, const Vec3d& d0, double r0, const Vec3d& p1, const Vec3d& d1, double r1,
                          double size, const IntentOptions& opt) {
  IntentOptions tight = opt;
  tight.parallel_degrees = 0.05;
  return parallel(d0, d1, tight) && line_distance(p1, p0, normalized(d0)) <= opt.merge_tolerance * size &&
         std::fabs(r0 - r1) <= opt.merge_tolerance * std::max(r0, r1);
}

// A loop of arcs on one centre and radius whose sweeps add up to a full turn, or one circle.
template <typename Curve, typename IsCircle, typename IsArc, typename Sweep>
std::optional<std::pair<Vec2d, double>> circular(const std::vector<Curve>& loop, IsCircle is_circle, IsArc is_arc,
                                                 Sweep sweep) {
  if (loop.size() == 1 && is_circle(loop[0])) return std::make_pair(loop[0].center, loop[0].radius);
  if (loop.empty()) return std::nullopt;
  const Vec2d c = loop[0].center;
  const double r = loop[0].radius;
  if (!(r > 0)) return std::nullopt;
  double turn = 0;
  for (const Curve& k : loop) {
    if (!is_arc(k)) return std::nullopt;
    if (norm(k.center - c) > 1e-6 * r || std::fabs(k.radius - r) > 1e-6 * r) return std::nullopt;
    turn += std::fabs(sweep(k));
  }
  if (std::fabs(turn - 2 * kPi) > 1e-3) return std::nullopt;
  return std::make_pair(c, r);
}

double sequence_arc_sweep(const ProfileCurve& k) {
  // The arc through start, mid and end: twice the angle from start to mid, about the centre.
  const Vec2d a = k.start - k.center, m = k.mid - k.center;
  return 2.0 * std::fabs(std::atan2(cross(a, m), dot(a, m)));
}

// The closest result circle that matches `t` (by centre distance over size plus relative radius
// error), or -1.
int best_match(const IntentCircle& t, const std::vector<IntentCircle>& result, double size, const IntentOptions& opt) {
  int best = -1;
  double best_cost = 1e300;
  for (size_t i = 0; i < result.size(); ++i) {
    if (!circle_matches(t, result[i], size, opt)) continue;
    const Vec3d w = result[i].center - t.center;
    const Vec3d n = normalized(t.normal);
    const double cost = norm(w - n * dot(w, n)) / size + std::fabs(result[i].radius - t.radius) / t.radius;
    if (cost < best_cost) {
      best_cost = cost;
      best = int(i);
    }
  }
  return best;
}

bool equal_radii(double a, double b, const IntentOptions& opt) {
  return std::fabs(a - b) <= opt.equal_tolerance * std::max(a, b);
}

}  // namespace

std::vector<std::pair<Vec2d, double>> circular_loops(const Profile& p) {
  std::vector<std::pair<Vec2d, double>> out;
  for (const Loop2& loop : p.loops) {
    auto c = circular(
        loop, [](const Curve2& k) { return k.kind == CurveKind::Circle; }, [](const Curve2& k) { return k.kind == CurveKind::Arc; },
        [](const Curve2& k) { return k.sweep; });
    if (c) out.push_back(*c);
  }
  return out;
}

bool circle_matches(const IntentCircle& truth, const IntentCircle& result, double size, const IntentOptions& opt) {
  if (!parallel(truth.normal, result.normal, opt)) return false;
  if (line_distance(result.center, truth.center, normalized(truth.normal)) > opt.center_tolerance * size) return false;
  return std::fabs(result.radius - truth.radius) <= opt.radius_tolerance * truth.radius;
}

Expected<IntentTruth> intent_truth(const CadSequence& seq, const SequenceSolid& solid, const IntentOptions& opt) {
  auto ref = reference_solid(solid);
  if (!ref) return ref.error();
  auto features = solid_features(*ref);
  if (!features) return features.error();
  IntentTruth t;
  const Vec3d ext = solid.bounds.size();  // tight (BRepBndLib's box adds tolerances)
  t.size = std::max({ext.x, ext.y, ext.z});
  if (!(t.size > 0)) return Error(ErrorKind::Geometry, "intent score: the ground-truth solid has no extent");
  const double s = solid.scale;
  // A circle the solid shows has a cylindrical face on its axis line with its radius; one that the
  // construction hid (a disk extruded into the hole of the profile beside it) does not.
  auto visible = [&](const IntentCircle& c) {
    for (const SolidCylinder& f : features->cylinders)
      if (same_axis_and_radius(f.point, f.axis, f.radius, c.center, c.normal, c.radius, t.size, opt)) return true;
    return false;
  };
  for (const ExtrudeFeature& f : seq.extrudes)
    for (const SequenceProfile& p : f.profiles)
      for (const SequenceLoop& loop : p.loops) {
        auto c = circular(
            loop.curves, [](const ProfileCurve& k) { return k.kind == SequenceCurveKind::Circle; },
            [](const ProfileCurve& k) { return k.kind == SequenceCurveKind::Arc; }, sequence_arc_sweep);
        if (!c) continue;
        const IntentCircle ic{p.frame.to_world(c->first) * s, normalized(p.frame.z_axis), c->second * s};
        if (!visible(ic)) continue;
        bool seen = false;
        for (const IntentCircle& o : t.geometry.circles)
          seen = seen || same_axis_and_radius(o.center, o.normal, o.radius, ic.center, ic.normal, ic.radius, t.size, opt);
        if (!seen) t.geometry.circles.push_back(ic);
      }
  for (const SolidCylinder& c : features->cylinders) {
    bool seen = false;
    for (const SolidCylinder& o : t.geometry.cylinders)
      seen = seen || same_axis_and_radius(o.point, o.axis, o.radius, c.point, c.axis, c.radius, t.size, opt);
    if (!seen) t.geometry.cylinders.push_back(c);
  }
  t.geometry.extrusions = solid.features_built;
  t.geometry.through_holes = features->through_holes;
  return t;
}

IntentGeometry model_intent(const ParametricModel& m, const CanonicalTransform& to_source, const ReferenceSolid* solid) {
  IntentGeometry g;
  for (const ModelExtrusion& e : m.extrusions) {
    bool has_loop = false;
    for (const ModelSketch& s : e.sketches) {
      const Profile placed = s.placed_profile();
      has_loop = has_loop || !placed.loops.empty();
      auto to_3d = [&](Vec2d c, double r) {
        const Vec3d centre = model_recipe_to_world(m, profile_point(e.axis, c, e.start));
        const Vec3d along = model_recipe_to_world(m, profile_point(e.axis, c, e.start + 1.0));
        const Vec3d rim = model_recipe_to_world(m, profile_point(e.axis, c + Vec2d{r, 0}, e.start));
        const Vec3d centre_s = to_source.to_world(centre);
        return IntentCircle{centre_s, normalized(to_source.to_world(along) - centre_s), norm(to_source.to_world(rim) - centre_s)};
      };
      for (const auto& [c, r] : circular_loops(placed)) g.circles.push_back(to_3d(c, r));
      for (const Loop2& loop : placed.loops) {
        Profile one;
        one.loops.push_back(loop);
        if (!circular_loops(one).empty() || loop.empty()) continue;
        Box2d box;
        for (const Curve2& k : loop)
          for (int q = 0; q <= 16; ++q) box.add(k.at(q / 16.0));
        if (box.empty()) continue;
        g.other_loops.push_back(to_3d((box.lo + box.hi) * 0.5, 0.25 * (box.size().x + box.size().y)));
      }
    }
    if (has_loop && e.start < e.end) {
      ++g.extrusions;
      const Vec3d a = to_source.to_world(model_recipe_to_world(m, profile_point(e.axis, {0, 0}, e.start)));
      const Vec3d b = to_source.to_world(model_recipe_to_world(m, profile_point(e.axis, {0, 0}, e.end)));
      g.extrusion_axes.push_back(normalized(b - a));
    }
  }
  if (solid && !solid->empty()) {
    auto f = solid_features(*solid);
    if (f) {
      g.cylinders = f->cylinders;
      g.through_holes = f->through_holes;
    }
  }
  return g;
}

IntentScore score_intent(const IntentTruth& truth, const IntentGeometry* result, const IntentOptions& opt) {
  const IntentGeometry& t = truth.geometry;
  IntentScore s;
  s.gt_circles = int(t.circles.size());
  s.gt_cylinders = int(t.cylinders.size());
  s.gt_extrusions = t.extrusions;
  s.gt_holes = t.through_holes;
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t i = 0; i < t.circles.size(); ++i)
    for (size_t j = i + 1; j < t.circles.size(); ++j)
      if (equal_radii(t.circles[i].radius, t.circles[j].radius, opt)) pairs.emplace_back(i, j);
  s.gt_equal_pairs = int(pairs.size());
  if (!result) return s;
  const double size = truth.size;
  std::vector<int> match(t.circles.size(), -1);
  for (size_t i = 0; i < t.circles.size(); ++i) {
    match[i] = best_match(t.circles[i], result->circles, size, opt);
    s.circles += match[i] >= 0;
    if (match[i] >= 0) continue;
    const IntentCircle& tc = t.circles[i];
    const double near = std::max(3.0 * opt.center_tolerance * size, tc.radius);
    auto close = [&](const std::vector<IntentCircle>& cs, double radius_share) {
      for (const IntentCircle& c : cs)
        if (parallel(tc.normal, c.normal, opt) && line_distance(c.center, tc.center, normalized(tc.normal)) <= near &&
            std::fabs(c.radius - tc.radius) <= radius_share * tc.radius)
          return true;
      return false;
    };
    if (close(result->circles, 0.5))
      ++s.missed_off;
    else if (close(result->other_loops, 0.3))
      ++s.missed_shape;
    else {
      ++s.missed_none;
      bool along = false;
      for (const Vec3d& a : result->extrusion_axes) along = along || parallel(tc.normal, a, opt);
      s.missed_axis += !along;
    }
  }
  for (const SolidCylinder& c : t.cylinders) {
    bool found = false;
    for (const SolidCylinder& r : result->cylinders)
      found = found || (parallel(c.axis, r.axis, opt) && line_distance(r.point, c.point, normalized(c.axis)) <= opt.center_tolerance * size &&
                        std::fabs(r.radius - c.radius) <= opt.radius_tolerance * c.radius);
    s.cylinders += found;
  }
  s.extrusions = result->extrusions;
  s.holes = result->through_holes;
  for (const auto& [i, j] : pairs) {
    const int a = match[i], b = match[j];
    if (a < 0 || b < 0 || a == b) continue;
    s.equal_pairs += equal_radii(result->circles[size_t(a)].radius, result->circles[size_t(b)].radius, opt);
  }
  return s;
}

}  // namespace prismcad
