// Designing synthetic parts per recipe (see synth_model.h).
#include "core/data/synth_model.h"

#include <algorithm>
#include <cmath>

namespace prismcad {

Profile extrusion_profile(const SynthExtrusion& e) {
  Profile p;
  for (const SynthLoop& l : e.loops)
    if (!l.hole) p.loops.push_back(l.loop);
  for (const SynthLoop& l : e.loops)
    if (l.hole) p.loops.push_back(reverse_loop(l.loop));
  return p;
}

namespace {

constexpr double kLo = 2, kHi = 62, kSpan = 60;

// Body extents built so far, design frame.
struct Extent {
  Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  double lo_of(Axis a) const { return a == Axis::X ? lo.x : a == Axis::Y ? lo.y : lo.z; }
  double hi_of(Axis a) const { return a == Axis::X ? hi.x : a == Axis::Y ? hi.y : hi.z; }
};

void set_axis(Vec3d& v, Axis a, double x) { (a == Axis::X ? v.x : a == Axis::Y ? v.y : v.z) = x; }
double get_axis(const Vec3d& v, Axis a) { return a == Axis::X ? v.x : a == Axis::Y ? v.y : v.z; }

Extent extrusion_extent(const SynthExtrusion& e, Axis axis) {
  Box2d b;
  for (const SynthLoop& l : e.loops)
    if (!l.hole) b.add(loop_bounds(l.loop));
  auto [ua, va] = profile_axes(axis);
  Extent x;
  set_axis(x.lo, ua, b.lo.x);
  set_axis(x.hi, ua, b.hi.x);
  set_axis(x.lo, va, b.lo.y);
  set_axis(x.hi, va, b.hi.y);
  set_axis(x.lo, axis, e.start);
  set_axis(x.hi, axis, e.end);
  return x;
}

Box2d box(double x0, double y0, double x1, double y1) {
  Box2d b;
  b.add({x0, y0});
  b.add({x1, y1});
  return b;
}

Box2d outer_bounds(const SynthExtrusion& e) {
  Box2d b;
  for (const SynthLoop& l : e.loops)
    if (!l.hole) b.add(loop_bounds(l.loop));
  return b;
}

class Designer {
 public:
  Designer(const LoopLibrary& lib, SynthRng& rng, const DesignOptions& opt) : lib_(lib), rng_(rng), opt_(opt) {}

  // A variation of `family` (-1: drawn with the library weights) at a random pose, its outer loop
  // fitted into `b`; with `holes`, the template's own holes too (same transform), else the outer only.
  std::vector<SynthLoop> loops_in(const Box2d& b, int family, bool holes) {
    if (family < 0) family = lib_.sample_family(rng_);
    SynthLoop s;
    s.family = lib_.family_name(family);
    const std::vector<Loop2>& v = lib_.sample_variation(family, rng_, &s.template_name);
    const int q = rng_.below(4);
    const bool m = opt_.mirror && rng_.chance(0.5);
    const Loop2 outer = pose_loop(v.front(), q, m);
    const Box2d ob = loop_bounds(outer);
    const double scale = std::min(b.size().x / std::max(ob.size().x, 1e-12), b.size().y / std::max(ob.size().y, 1e-12));
    const Vec2d offset = b.center() - ob.center() * scale;
    std::vector<SynthLoop> out;
    for (size_t i = 0; i < (holes ? v.size() : 1); ++i) {
      SynthLoop l = s;
      l.hole = i > 0;
      for (const Curve2& c : i == 0 ? outer : pose_loop(v[i], q, m)) l.loop.push_back(transform_curve(c, offset, scale));
      out.push_back(std::move(l));
    }
    return out;
  }
  SynthLoop loop_in(const Box2d& b, int family = -1) { return loops_in(b, family, false).front(); }
  int hole_family() { return lib_.sample_family_from(hole_family_shares(), rng_); }

  // A random point of the region of `e` (outer loops minus holes), inside `b`.
  bool point_in_region(const SynthExtrusion& e, const Box2d& b, Vec2d* p) {
    const Profile prof = extrusion_profile(e);
    for (int t = 0; t < opt_.placement_tries; ++t) {
      Vec2d q{rng_.uniform(b.lo.x, b.hi.x), rng_.uniform(b.lo.y, b.hi.y)};
      if (point_in_profile(prof, q)) {
        *p = q;
        return true;
      }
    }
    return false;
  }

  // Clear of every loop of e by the clearance, and nested correctly: holes inside the first outer and
  // outside other holes; outer components outside everything.
  bool fits(const SynthExtrusion& e, const SynthLoop& c) {
    const Vec2d p = c.loop.front().start();
    for (const SynthLoop& o : e.loops) {
      if (loop_distance(o.loop, c.loop) < opt_.clearance) return false;
      const bool inside = point_in_loop(o.loop, p);
      const bool contains = point_in_loop(c.loop, o.loop.front().start());
      if (contains) return false;
      if (c.hole && !o.hole && &o == &e.loops.front() && !inside) return false;
      if (c.hole && !o.hole && &o != &e.loops.front() && inside) return false;
      if (c.hole && o.hole && inside) return false;
      if (!c.hole && inside) return false;
    }
    return true;
  }

  // Holes in the first outer loop of e (at most 3 loops in all).
  void add_holes(SynthExtrusion& e, double chance) {
    if (e.loops.size() >= 3 || !rng_.chance(chance)) return;
    const Box2d ob = loop_bounds(e.loops.front().loop);
    const double room = std::min(ob.size().x, ob.size().y);
    if (room < 3 + 2 * opt_.clearance) return;
    bool two = e.loops.size() == 1 && rng_.chance(opt_.second_hole_chance);
    const bool mirrored = two && rng_.chance(opt_.symmetric_holes);
    for (int t = 0; t < opt_.placement_tries; ++t) {
      const int fam = hole_family();
      const double s = rng_.uniform(3.0, std::max(3.0, (mirrored ? 0.3 : 0.5) * room));
      const double aspect = rng_.uniform(0.4, 1.0);
      const bool wide = rng_.chance(0.5);
      const double w = wide ? s : s * aspect, h = wide ? s * aspect : s;
      const Vec2d c{rng_.uniform(ob.lo.x, ob.hi.x), rng_.uniform(ob.lo.y, ob.hi.y)};
      SynthLoop hole = loop_in(box(c.x - w / 2, c.y - h / 2, c.x + w / 2, c.y + h / 2), fam);
      hole.hole = true;
      if (!fits(e, hole)) continue;
      if (mirrored) {
        // The mirror image of the hole about the outer loop's bounding-box centre.
        SynthLoop twin = hole;
        const Vec2d oc = ob.center();
        twin.loop = pose_loop(hole.loop, 2, false);
        const Box2d tb = loop_bounds(twin.loop), hb = loop_bounds(hole.loop);
        const Vec2d target = oc * 2.0 - hb.center();
        twin.loop = fit_loop(twin.loop, box(target.x - tb.size().x / 2, target.y - tb.size().y / 2,
                                            target.x + tb.size().x / 2, target.y + tb.size().y / 2));
        SynthExtrusion with = e;
        with.loops.push_back(hole);
        if (!fits(with, twin)) continue;
        e.loops.push_back(hole);
        e.loops.push_back(twin);
        return;
      }
      e.loops.push_back(hole);
      if (!two || e.loops.size() >= 3) return;
      two = false;
    }
  }

  // A second, disjoint outer component inside `area`.
  void add_second_outer(SynthExtrusion& e, const Box2d& area, double chance) {
    if (e.loops.size() >= 3 || !rng_.chance(chance)) return;
    const Box2d fb = loop_bounds(e.loops.front().loop);
    for (int t = 0; t < opt_.placement_tries; ++t) {
      const double w = fb.size().x * rng_.uniform(0.5, 1.0), h = fb.size().y * rng_.uniform(0.5, 1.0);
      const Vec2d c{rng_.uniform(area.lo.x + w / 2, std::max(area.lo.x + w / 2, area.hi.x - w / 2)),
                    rng_.uniform(area.lo.y + h / 2, std::max(area.lo.y + h / 2, area.hi.y - h / 2))};
      SynthLoop o = loop_in(box(c.x - w / 2, c.y - h / 2, c.x + w / 2, c.y + h / 2));
      if (fits(e, o)) {
        e.loops.push_back(o);
        return;
      }
    }
  }

  // Base profile filling the xy square, with holes.
  SynthExtrusion base(double hole_chance) {
    SynthExtrusion e;
    e.loops = loops_in(box(kLo, kLo, kHi, kHi), -1, true);
    if (e.loops.size() == 1) add_holes(e, hole_chance);
    return e;
  }

  double base_height(double max_h) {
    double h;
    const double u = rng_.uniform();
    if (u < opt_.plate_chance) h = rng_.uniform(3, 10);
    else if (u < opt_.plate_chance + opt_.tall_chance) h = rng_.uniform(30, 60);
    else h = rng_.uniform(10, 30);
    return std::max(3.0, std::min(h, max_h));
  }

  // A profile on (part of) the region of `under` (a boss or a pocket): outer loop in a box whose centre
  // lies in the region, sized `lo..hi` of the region's bounds; then holes and a second component.
  bool feature_on(const SynthExtrusion& under, double lo, double hi, double hole_chance, double second_chance,
                  bool hole_families, SynthExtrusion* out) {
    const Box2d ub = outer_bounds(under);
    if (ub.size().x < 4 || ub.size().y < 4) return false;
    SynthExtrusion e;
    for (int t = 0; t < 5 && e.loops.empty(); ++t) {
      Vec2d c;
      if (!point_in_region(under, ub, &c)) return false;
      // One size fraction for both axes (the loop keeps its own aspect when fitted), a little jitter.
      const double f = rng_.uniform(lo, hi);
      const double w = std::max(3.5, ub.size().x * f * rng_.uniform(0.8, 1.0));
      const double h = std::max(3.5, ub.size().y * f * rng_.uniform(0.8, 1.0));
      std::vector<SynthLoop> ls = loops_in(box(c.x - w / 2, c.y - h / 2, c.x + w / 2, c.y + h / 2),
                                           hole_families && rng_.chance(0.5) ? hole_family() : -1, hole_chance > 0);
      const Vec2d sz = loop_bounds(ls.front().loop).size();
      if (std::min(sz.x, sz.y) >= 3.0) e.loops = std::move(ls);  // no sliver of a feature
    }
    if (e.loops.empty()) return false;
    if (e.loops.size() == 1) add_holes(e, hole_chance);
    add_second_outer(e, ub, second_chance);
    *out = e;
    return true;
  }

  // Profile of an extrusion along `a` (X or Y) designed in (lateral, height) coordinates, where
  // lateral is the other horizontal axis; converted to the (u, v) of profile_axes(a).
  Loop2 to_uv(const Loop2& lat_h, Axis a) { return a == Axis::X ? lat_h : swap_loop_axes(lat_h); }

  // Shift a loop so that its bounding box's low height (second coordinate) is at h.
  static Loop2 shift_to(const Loop2& l, double lat_centre, double h_lo) {
    const Box2d b = loop_bounds(l);
    Loop2 out;
    const Vec2d off{lat_centre - b.center().x, h_lo - b.lo.y};
    for (const Curve2& c : l) out.push_back(transform_curve(c, off, 1.0));
    return out;
  }

  // A cut along a (X or Y) through the body `ext`: a side hole or a slot from the top.
  SynthExtrusion orth_cut(Axis a, const Extent& ext) {
    const Axis lat = a == Axis::X ? Axis::Y : Axis::X;
    const double blo = ext.lo_of(lat), bhi = ext.hi_of(lat), zlo = ext.lo.z, zhi = ext.hi.z;
    const double W = bhi - blo, H = zhi - zlo;
    SynthExtrusion e;
    SynthLoop l;
    if (H >= 8 && rng_.chance(0.5)) {
      const double s = rng_.uniform(3, std::max(3.0, std::min(H - 4, 0.5 * W)));
      const double hc = rng_.uniform(zlo + 2 + s / 2, zhi - 2 - s / 2);
      const double lc = rng_.uniform(blo + 2 + s / 2, std::max(blo + 2 + s / 2, bhi - 2 - s / 2));
      const int fam = hole_family();
      l = loop_in(box(lc - s / 2, hc - s / 2, lc + s / 2, hc + s / 2), fam);
    } else {
      const double w = rng_.uniform(3, std::max(3.0, 0.6 * W)), d = rng_.uniform(2, std::max(2.0, 0.7 * H));
      const double lc = rng_.uniform(blo + w / 2, std::max(blo + w / 2, bhi - w / 2));
      const int fam = rng_.chance(0.5) ? lib_.find_family("rectangle") : -1;
      l = loop_in(box(lc - w / 2, zhi - d, lc + w / 2, zhi + 3), fam);
      l.loop = shift_to(l.loop, lc, std::min(zhi - 2, zhi + 3 - loop_bounds(l.loop).size().y));
    }
    l.loop = to_uv(l.loop, a);
    e.loops.push_back(l);
    const double alo = ext.lo_of(a), ahi = ext.hi_of(a);
    if (rng_.chance(0.6)) {
      e.start = alo - 10, e.end = ahi + 10;
    } else if (rng_.chance(0.5)) {
      e.start = alo - 10, e.end = alo + rng_.uniform(0.3, 0.7) * (ahi - alo);
    } else {
      e.start = ahi - rng_.uniform(0.3, 0.7) * (ahi - alo), e.end = ahi + 10;
    }
    return e;
  }

  // A join along a: a wall standing on the top face, or a bracket at one end of the body.
  SynthExtrusion orth_join(Axis a, const Extent& ext, double budget) {
    const Axis lat = a == Axis::X ? Axis::Y : Axis::X;
    const double blo = ext.lo_of(lat), bhi = ext.hi_of(lat), zlo = ext.lo.z, zhi = ext.hi.z;
    const double alo = ext.lo_of(a), ahi = ext.hi_of(a), A = ahi - alo;
    const double W = (bhi - blo) * rng_.uniform(0.4, 1.0);
    const double lc = rng_.uniform(blo + W / 2, std::max(blo + W / 2, bhi - W / 2));
    const double rise = rng_.uniform(4, std::max(4.0, budget));
    SynthExtrusion e;
    SynthLoop l;
    const double t = rng_.uniform(3, std::max(3.0, 0.35 * A));
    if (rng_.chance(0.6)) {
      const double h0 = zhi - 1.5;
      l = loop_in(box(lc - W / 2, h0, lc + W / 2, h0 + rise + 1.5));
      l.loop = shift_to(l.loop, lc, h0);
      e.start = rng_.uniform(alo, std::max(alo, ahi - t));
      e.end = e.start + t;
    } else {
      l = loop_in(box(lc - W / 2, zlo, lc + W / 2, zhi + rise));
      l.loop = shift_to(l.loop, lc, zlo);
      if (rng_.chance(0.5)) e.start = alo - t + 1.5, e.end = alo + 1.5;
      else e.start = ahi - 1.5, e.end = ahi + t - 1.5;
    }
    l.loop = to_uv(l.loop, a);
    e.loops.push_back(l);
    return e;
  }

  // The intersection of L: an x profile trimming the base's silhouette in (y, z).
  SynthExtrusion trim(const Extent& ext) {
    const double m = rng_.uniform(0, 0.12);
    const double W = ext.hi.y - ext.lo.y, H = ext.hi.z - ext.lo.z;
    SynthExtrusion e;
    e.loops.push_back(loop_in(box(ext.lo.y - m * W, ext.lo.z - m * H, ext.hi.y + m * W, ext.hi.z + m * H)));
    const double A = ext.hi.x - ext.lo.x;
    if (rng_.chance(0.7)) e.start = ext.lo.x - 10, e.end = ext.hi.x + 10;
    else e.start = ext.lo.x + rng_.uniform(0, 0.3) * A, e.end = ext.hi.x - rng_.uniform(0, 0.3) * A;
    return e;
  }

  // A cut from the plane `top` down, depth below `depth_max` or through to below `bottom`.
  void cut_planes(SynthExtrusion& e, double top, double depth_max, double bottom) {
    e.end = top;
    if (depth_max < 4 || rng_.chance(opt_.through_chance)) e.start = bottom - 2;
    else e.start = top - rng_.uniform(2, depth_max - 1);
  }

  SynthRng& rng() { return rng_; }
  const DesignOptions& opt() const { return opt_; }

 private:
  const LoopLibrary& lib_;
  SynthRng& rng_;
  const DesignOptions& opt_;
};

Extent add_extent(Extent a, const Extent& b) {
  a.lo = {std::min(a.lo.x, b.lo.x), std::min(a.lo.y, b.lo.y), std::min(a.lo.z, b.lo.z)};
  a.hi = {std::max(a.hi.x, b.hi.x), std::max(a.hi.y, b.hi.y), std::max(a.hi.z, b.hi.z)};
  return a;
}

Error design_error(const Recipe& r, const char* what) {
  return Error(ErrorKind::InvalidValue, std::string("design recipe ") + r.id + ": " + what);
}

}  // namespace

Expected<SynthModel> design_model(int recipe, const LoopLibrary& lib, SynthRng& rng, const DesignOptions& opt) {
  if (recipe < 0 || recipe >= recipe_count())
    return Error(ErrorKind::InvalidValue, "design: recipe index " + std::to_string(recipe) + " out of range");
  const Recipe& r = recipe_at(recipe);
  Designer d(lib, rng, opt);
  SynthModel m;
  m.recipe = recipe;
  const char id = r.id;
  const bool stacked = id == 'B' || id == 'G' || id == 'H' || id == 'K' || id == 'M' || id == 'R' ||
                       id == 'D' || id == 'Q' || id == 'F' || id == 'N' || id == 'O';
  const int tiers = (id == 'G' || id == 'K') ? 3 : stacked ? 2 : 1;
  SynthExtrusion base = d.base(id == 'A' ? opt.base_hole_chance : 0.3);
  double h0 = d.base_height(kSpan - 4.0 * (tiers - 1));
  if (id == 'L') h0 = std::max(h0, rng.uniform(12, 40));
  base.start = kLo;
  base.end = kLo + h0;
  m.extrusions.reserve(3);  // b0 stays valid while extrusions are appended
  m.extrusions.push_back(base);
  SynthExtrusion& b0 = m.extrusions[0];
  const double budget = kSpan - h0;  // height left for bosses
  Extent ext = extrusion_extent(b0, Axis::Z);
  SynthExtrusion e1, e2;

  // Feature sizes relative to the bounds of what they stand on: a boss on the base, a pocket in the
  // base, and larger fractions on a feature (a boss on a boss, a hole in a boss, a counterbore).
  auto boss_on = [&](const SynthExtrusion& under, double top, double room, SynthExtrusion* out) {
    const bool on_base = &under == &m.extrusions[0];
    if (!d.feature_on(under, on_base ? 0.25 : 0.35, on_base ? 0.75 : 0.85, 0.25, on_base ? opt.second_outer_chance : 0.0,
                      false, out))
      return false;
    out->start = top;
    out->end = top + rng.uniform(3, std::max(3.0, room));
    return true;
  };
  auto pocket_in = [&](const SynthExtrusion& under, double top, double depth, double bottom, SynthExtrusion* out) {
    const bool in_base = &under == &m.extrusions[0];
    if (!d.feature_on(under, in_base ? 0.2 : 0.45, in_base ? 0.65 : 0.85, 0.0, in_base ? opt.second_outer_chance : 0.0,
                      true, out))
      return false;
    d.cut_planes(*out, top, depth, bottom);
    return true;
  };

  switch (id) {
    case 'A': break;
    case 'B':
    case 'M':
      if (!boss_on(b0, b0.end, budget, &e1)) return design_error(r, "no boss position");
      m.extrusions.push_back(e1);
      if (id == 'M') m.extrusions.push_back(d.orth_cut(Axis::X, extrusion_extent(e1, Axis::Z)));  // through the boss
      break;
    case 'C':
    case 'P':
      if (!pocket_in(b0, b0.end, h0, b0.start, &e1)) return design_error(r, "no pocket position");
      m.extrusions.push_back(e1);
      if (id == 'P') m.extrusions.push_back(d.orth_cut(Axis::X, ext));
      break;
    case 'D':
    case 'Q': {
      if (!d.feature_on(b0, 0.3, 0.7, 0.2, 0.0, false, &e1)) return design_error(r, "no tower position");
      e1.start = b0.start;
      e1.end = b0.end + rng.uniform(3, std::max(3.0, budget));
      m.extrusions.push_back(e1);
      if (id == 'Q') {
        if (!pocket_in(b0, b0.end, h0, b0.start, &e2)) return design_error(r, "no pocket position");
        m.extrusions.push_back(e2);
      }
      break;
    }
    case 'E': m.extrusions.push_back(d.orth_cut(Axis::X, ext)); break;
    case 'J':
      m.extrusions.push_back(d.orth_cut(Axis::X, ext));
      m.extrusions.push_back(d.orth_cut(Axis::Y, ext));
      break;
    case 'F':
    case 'O':
      m.extrusions.push_back(d.orth_join(Axis::X, ext, budget));
      if (id == 'O') {
        if (!pocket_in(b0, b0.end, h0, b0.start, &e2)) return design_error(r, "no pocket position");
        m.extrusions.push_back(e2);
      }
      break;
    case 'N':
      m.extrusions.push_back(d.orth_join(Axis::X, ext, budget));
      m.extrusions.push_back(d.orth_join(Axis::Y, ext, budget));
      break;
    case 'G': {
      const double room1 = budget * rng.uniform(0.3, 0.7);
      if (!boss_on(b0, b0.end, room1, &e1)) return design_error(r, "no boss position");
      m.extrusions.push_back(e1);
      if (!boss_on(e1, e1.end, kSpan - (e1.end - kLo), &e2)) return design_error(r, "no second boss position");
      m.extrusions.push_back(e2);
      break;
    }
    case 'H': {
      if (!boss_on(b0, b0.end, budget, &e1)) return design_error(r, "no boss position");
      m.extrusions.push_back(e1);
      if (!pocket_in(e1, e1.end, e1.end - e1.start, b0.start, &e2)) return design_error(r, "no pocket position");
      m.extrusions.push_back(e2);
      break;
    }
    case 'I': {
      if (!pocket_in(b0, b0.end, h0, b0.start, &e1)) return design_error(r, "no pocket position");
      m.extrusions.push_back(e1);
      if (e1.start > b0.start && rng.chance(0.6)) {  // counterbore: a smaller, deeper cut inside the first
        if (!pocket_in(e1, b0.end, h0, b0.start, &e2)) return design_error(r, "no counterbore position");
        if (e2.start > e1.start - 2) e2.start = std::max(b0.start - 2, e1.start - rng.uniform(2, 6));
      } else if (!pocket_in(b0, b0.end, h0, b0.start, &e2)) {
        return design_error(r, "no second pocket position");
      }
      m.extrusions.push_back(e2);
      break;
    }
    case 'K': {
      const double up = budget * rng.uniform(0.3, 0.7);
      if (!boss_on(b0, b0.end, up, &e1)) return design_error(r, "no boss position");
      if (!boss_on(b0, 0, kSpan - h0 - (e1.end - e1.start), &e2)) return design_error(r, "no bottom boss position");
      const double hb = e2.end - e2.start;
      e2.end = b0.start;
      e2.start = b0.start - hb;
      m.extrusions.push_back(e1);
      m.extrusions.push_back(e2);
      break;
    }
    case 'L': m.extrusions.push_back(d.trim(ext)); break;
    case 'R': {
      if (!pocket_in(b0, b0.end, h0, b0.start, &e1)) return design_error(r, "no pocket position");
      m.extrusions.push_back(e1);
      if (!boss_on(b0, b0.end, budget, &e2)) return design_error(r, "no boss position");
      m.extrusions.push_back(e2);
      break;
    }
    default: return design_error(r, "unknown recipe");
  }
  if (int(m.extrusions.size()) != r.num_extrusions()) return design_error(r, "extrusion count mismatch");
  apply_shared_planes(m);
  return m;
}

void apply_shared_planes(SynthModel& m) {
  const Recipe& r = recipe_at(m.recipe);
  auto plane_of = [&](const PlaneRef& ref) {
    const EnvelopeArraySpec& a = r.arrays[size_t(ref.array)];
    const SynthExtrusion& owner = m.extrusions[size_t(a.extrusion)];
    return a.side == PlaneSide::Start ? owner.start : owner.end;
  };
  std::vector<std::pair<double, double>> planes;
  for (int i = 0; i < r.num_extrusions(); ++i)
    planes.push_back({plane_of(r.extrusions[i].start), plane_of(r.extrusions[i].end)});
  for (int i = 0; i < r.num_extrusions(); ++i) {
    m.extrusions[i].start = planes[i].first;
    m.extrusions[i].end = planes[i].second;
  }
}

std::pair<Vec3d, Vec3d> model_bounds(const SynthModel& m) {
  const Recipe& r = recipe_at(m.recipe);
  Extent u;
  for (int i = 0; i < r.num_extrusions(); ++i) {
    const ExtrusionSpec& s = r.extrusions[i];
    const Extent e = extrusion_extent(m.extrusions[i], s.axis);
    if (s.op == BoolOp::New || s.op == BoolOp::Join) {
      u = add_extent(u, e);
    } else if (s.op == BoolOp::Intersect) {
      u.lo = {std::max(u.lo.x, e.lo.x), std::max(u.lo.y, e.lo.y), std::max(u.lo.z, e.lo.z)};
      u.hi = {std::min(u.hi.x, e.hi.x), std::min(u.hi.y, e.hi.y), std::min(u.hi.z, e.hi.z)};
    }
  }
  return {u.lo, u.hi};
}

void normalize_model(SynthModel& m, const SynthNormalizeOptions& opt) {
  const Recipe& r = recipe_at(m.recipe);
  auto [lo, hi] = model_bounds(m);
  const Vec3d size = hi - lo;
  const double longest = std::max({size.x, size.y, size.z, 1e-9});
  const double s = (opt.hi - opt.lo) / longest;
  const double mid = 0.5 * (opt.lo + opt.hi);
  const Vec3d c = (lo + hi) * 0.5;
  for (int i = 0; i < r.num_extrusions(); ++i) {
    SynthExtrusion& e = m.extrusions[i];
    const Axis a = r.extrusions[i].axis;
    auto [ua, va] = profile_axes(a);
    const Vec2d off{mid - s * get_axis(c, ua), mid - s * get_axis(c, va)};
    for (SynthLoop& l : e.loops)
      for (Curve2& cv : l.loop) cv = transform_curve(cv, off, s);
    auto map = [&](double w) {
      double x = mid + s * (w - get_axis(c, a));
      if (opt.plane_step > 0) x = std::round(x / opt.plane_step) * opt.plane_step;
      return std::clamp(x, 0.0, 64.0);
    };
    e.start = map(e.start);
    e.end = map(e.end);
  }
  apply_shared_planes(m);
}

}  // namespace prismcad
