// Design intent: near relations between loops become constraints. See design_intent.h.

#include "core/model/design_intent.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <tuple>

#include "core/common/format.h"
#include "core/model/model_repair.h"
#include "core/sketch/solver.h"

namespace prismcad {

int DesignIntentReport::count(const std::string& rule) const {
  int n = 0;
  for (const AppliedRelation& a : applied) n += a.rule == rule;
  return n;
}

std::string DesignIntentReport::describe() const {
  if (applied.empty()) return "no relation";
  std::string s;
  for (const AppliedRelation& a : applied) s += a.rule + ": " + a.what + "\n";
  return s;
}

namespace {

/// A hole loop of a sketch that is one circle.
struct HoleCircle {
  size_t loop = 0;
  int circle = -1;
  PointId centre;
  Vec2d c;       ///< sketch units
  double r = 0;  ///< sketch units
};

std::vector<HoleCircle> hole_circles(const Sketch& k) {
  std::vector<HoleCircle> out;
  for (size_t l = 1; l < k.loops.size(); ++l) {
    const auto& cs = k.loops[l].curves;
    if (cs.size() != 1 || cs[0].kind != EntityKind::Circle) continue;
    const SketchCircle& c = k.circle(CircleId(cs[0].index));
    out.push_back({l, cs[0].index, c.center, k.pos(c.center), c.radius});
  }
  return out;
}

double profile_size(const Profile& p) {
  const Vec2d s = profile_bounds(p).size();
  return std::max({s.x, s.y, 1e-9});
}

/// Solves `k` in place; true when the solve is exact (not redundant), with its degrees of freedom.
bool solve_exact(Sketch& k, int& dof) {
  SolveOptions so;
  so.find_failed = false;
  Expected<SolveReport> r = solve_sketch(k, so);
  if (!r || !r->solved()) return false;
  dof = r->dof;
  return true;
}

int dimension_uses(const Sketch& k, const std::string& name) {
  int n = 0;
  for (const Constraint& c : k.constraints) n += !name.empty() && c.dimension == name;
  return n;
}

std::string unique_dimension_name(const Sketch& k, const std::string& base) {
  if (!k.find_dimension(base).valid()) return base;
  for (int i = 2;; ++i) {
    const std::string n = base + "_" + std::to_string(i);
    if (!k.find_dimension(n).valid()) return n;
  }
}

/// A relation to add to one sketch: constraints (and a new dimension) that take `k` degrees of freedom
/// from the holes `movable` (loop indices), with `aux` prepared (construction geometry, zero net DOF).
struct SketchRelation {
  Sketch base;                      ///< the sketch with any construction geometry the relation needs
  std::vector<size_t> movable;      ///< loops that may move
  std::vector<PointId> movable_points;
  std::vector<Constraint> add;
  std::vector<Dimension> add_dims;
  int k = 1;
  double max_move = 0;              ///< sketch units
};

/// Replaces k constraints positioning the movable loops by the relation (see the header). Only
/// distances are taken out (a driving dimension used once, or a fixed distance): a Horizontal /
/// Vertical tie taken out instead would leave a point-to-point distance that still holds the hole on a
/// circle about its reference, with the dimension's meaning changed. On success
/// returns the names of the values taken out and sets `out` (sketch solved, profile, parameters) and
/// `moved` (sketch units).
bool swap_in_once(const ModelSketch& s, const SketchRelation& rel, ModelSketch& out, std::string& removed, double& moved);

/// swap_in_once with the relation's own holes movable, then with every hole movable (a hole bound to
/// a moved one by an earlier relation, e.g. its mirror image, follows it).
bool swap_in(const ModelSketch& s, const SketchRelation& rel, ModelSketch& out, std::string& removed, double& moved) {
  if (swap_in_once(s, rel, out, removed, moved)) return true;
  SketchRelation all = rel;
  for (size_t l = 1; l < s.profile.loops.size(); ++l)
    if (std::find(all.movable.begin(), all.movable.end(), l) == all.movable.end()) all.movable.push_back(l);
  if (all.movable.size() == rel.movable.size()) return false;
  return swap_in_once(s, all, out, removed, moved);
}

bool swap_in_once(const ModelSketch& s, const SketchRelation& rel, ModelSketch& out, std::string& removed, double& moved) {
  Sketch base = rel.base;
  int dof0 = 0;
  if (!solve_exact(base, dof0)) return false;
  Expected<Profile> p0 = sketch_profile(base);
  if (!p0 || p0->loops.size() != s.profile.loops.size()) return false;
  const double size = profile_size(*p0);
  auto is_movable = [&](size_t l) { return std::find(rel.movable.begin(), rel.movable.end(), l) != rel.movable.end(); };
  auto others_still = [&](const Profile& p, double tol) {
    if (p.loops.size() != p0->loops.size()) return false;
    for (size_t l = 0; l < p.loops.size(); ++l)
      if (!is_movable(l) && !(loop_point_distance(p.loops[l], p0->loops[l]) <= tol)) return false;
    return true;
  };
  auto moves_some = [&](const Profile& p) {
    for (size_t l : rel.movable)
      if (loop_point_distance(p.loops[l], p0->loops[l]) > 1e-6 * size) return true;
    return false;
  };
  // Constraints that position the movable loops and nothing else. One whose points (a line's ends
  // included) all lie on loops that must stay still cannot change without moving them: not tried
  // (a polygon's sides, every template's outer dimensions), which saves a solve each.
  std::vector<uint8_t> still(base.points.size(), 0);
  auto mark = [&](PointId p) {
    if (p.valid() && size_t(p.v) < still.size()) still[size_t(p.v)] = 1;
  };
  for (size_t l = 0; l < base.loops.size(); ++l) {
    if (is_movable(l)) continue;
    for (const EntityRef& r : base.loops[l].curves) {
      if (r.kind == EntityKind::Line) mark(base.line(LineId(r.index)).a), mark(base.line(LineId(r.index)).b);
      if (r.kind == EntityKind::Arc) mark(base.arc(ArcId(r.index)).center), mark(base.arc(ArcId(r.index)).start), mark(base.arc(ArcId(r.index)).end);
      if (r.kind == EntityKind::Circle) mark(base.circle(CircleId(r.index)).center);
    }
  }
  auto only_still = [&](const Constraint& c) {
    auto is_still = [&](PointId p) { return p.valid() && size_t(p.v) < still.size() && still[size_t(p.v)]; };
    for (const EntityRef& r : c.refs) {
      if (r.kind == EntityKind::Point && !is_still(PointId(r.index))) return false;
      if (r.kind == EntityKind::Line && !(is_still(base.line(LineId(r.index)).a) && is_still(base.line(LineId(r.index)).b))) return false;
      if (r.kind == EntityKind::Arc || r.kind == EntityKind::Circle) return false;
    }
    return true;
  };
  std::vector<size_t> cands;
  for (size_t ci = 0; ci < base.constraints.size(); ++ci) {
    const Constraint& c = base.constraints[ci];
    if (c.kind == ConstraintKind::Distance && !only_still(c)) {
      if (!c.dimension.empty() && dimension_uses(base, c.dimension) != 1) continue;
      Sketch t = base;
      Constraint& tc = t.constraints[ci];
      if (!c.dimension.empty()) {
        Dimension& d = t.dimensions[size_t(t.find_dimension(c.dimension).v)];
        if (!(d.value > 0)) continue;
        d.value *= 1.0 + 1e-3;
      } else {
        if (!(tc.value > 0)) continue;
        tc.value *= 1.0 + 1e-3;
      }
      int dof = 0;
      if (!solve_exact(t, dof)) continue;
      Expected<Profile> p = sketch_profile(t);
      if (!p || !others_still(*p, 1e-9 * size) || !moves_some(*p)) continue;
      cands.push_back(ci);
    }
  }
  if (int(cands.size()) < rel.k) return false;
  std::vector<std::vector<size_t>> sets;
  if (rel.k == 1) {
    for (size_t a : cands) sets.push_back({a});
  } else if (rel.k == 2) {
    for (size_t a = 0; a < cands.size(); ++a)
      for (size_t b = a + 1; b < cands.size(); ++b) sets.push_back({cands[a], cands[b]});
  } else {
    return false;
  }
  for (const std::vector<size_t>& set : sets) {
    Sketch t = base;
    std::vector<std::string> dims;
    std::string names;
    for (auto it = set.rbegin(); it != set.rend(); ++it) {
      const Constraint& c = t.constraints[*it];
      const std::string what = !c.dimension.empty() ? c.dimension : std::string(constraint_kind_name(c.kind)) + " constraint";
      names = what + (names.empty() ? "" : ", " + names);
      if (!c.dimension.empty()) dims.push_back(c.dimension);
      t.constraints.erase(t.constraints.begin() + std::ptrdiff_t(*it));
    }
    for (const std::string& d : dims)
      if (dimension_uses(t, d) == 0)
        t.dimensions.erase(std::remove_if(t.dimensions.begin(), t.dimensions.end(), [&](const Dimension& x) { return x.name == d; }),
                           t.dimensions.end());
    for (const Dimension& d : rel.add_dims) t.dimensions.push_back(d);
    for (const Constraint& c : rel.add) t.constraints.push_back(c);
    if (!t.validate()) continue;
    int dof = 0;
    if (!solve_exact(t, dof) || dof != dof0) continue;
    Expected<Profile> p = sketch_profile(t);
    if (!p || !others_still(*p, 1e-7 * size)) continue;
    double mv = 0;
    for (size_t l : rel.movable) {
      if (p->loops[l].size() != p0->loops[l].size()) return false;
      mv = std::max(mv, loop_point_distance(p->loops[l], p0->loops[l]));
    }
    if (!(mv <= rel.max_move)) continue;
    out = s;
    out.sketch = std::move(t);
    out.profile = std::move(*p);
    out.parameters.clear();
    for (const Dimension& d : out.sketch.dimensions) out.parameters.emplace_back(d.name, d.value);
    removed = names;
    moved = mv;
    return true;
  }
  return false;
}

/// The construction line through the midpoints of the outer loop's two edges at the bottom and top
/// (vertical = true) or left and right, when both are straight edges whose midpoints lie on the loop's
/// centre line: added to `k` (two points held by Midpoint constraints, zero net DOF) or found there.
LineId centre_line(Sketch& k, const Profile& p, bool vertical) {
  const std::string name = vertical ? "intent_vertical_centre" : "intent_horizontal_centre";
  const EntityRef have = k.find_entity(name);
  if (have.index >= 0 && have.kind == EntityKind::Line) return LineId(have.index);
  if (k.loops.empty() || p.loops.empty()) return {};
  const Box2d box = profile_bounds(Profile{{p.loops[0]}});
  const double size = std::max({box.size().x, box.size().y, 1e-9});
  const int along = vertical ? 1 : 0, across = vertical ? 0 : 1;
  LineId lo, hi;
  for (const EntityRef& c : k.loops[0].curves) {
    if (c.kind != EntityKind::Line) continue;
    const SketchLine& l = k.line(LineId(c.index));
    const Vec2d a = k.pos(l.a), b = k.pos(l.b);
    if (std::fabs(a[along] - b[along]) > 1e-9 * size) continue;
    if (std::fabs(0.5 * (a[across] + b[across]) - box.center()[across]) > 1e-6 * size) continue;
    if (std::fabs(a[along] - box.lo[along]) <= 1e-7 * size) lo = LineId(c.index);
    if (std::fabs(a[along] - box.hi[along]) <= 1e-7 * size) hi = LineId(c.index);
  }
  if (!lo.valid() || !hi.valid()) return {};
  auto mid = [&](LineId l) { return (k.pos(k.line(l).a) + k.pos(k.line(l).b)) * 0.5; };
  const PointId m0 = k.add_point(mid(lo), name + "_0");
  const PointId m1 = k.add_point(mid(hi), name + "_1");
  const LineId line = k.add_line(m0, m1, name);
  k.lines[size_t(line.v)].construction = true;
  k.constraints.push_back({ConstraintKind::Midpoint, {m0, lo}, "", 0.0});
  k.constraints.push_back({ConstraintKind::Midpoint, {m1, hi}, "", 0.0});
  return line;
}

/// The outer loop's centre point when the outer loop is one circle.
PointId outer_circle_centre(const Sketch& k) {
  if (k.loops.empty() || k.loops[0].curves.size() != 1 || k.loops[0].curves[0].kind != EntityKind::Circle) return {};
  return k.circle(CircleId(k.loops[0].curves[0].index)).center;
}

/// A straight edge of the outer loop at distance `d` from a hole centre (its foot on the edge).
struct EdgeDistance {
  int line = -1;
  Vec2d dir;
  double d = 0;
};

/// Per hole, the nearest outer edge of each edge direction (parallel edges: the nearest one).
std::vector<EdgeDistance> edge_distances(const Sketch& k, const HoleCircle& h) {
  std::vector<EdgeDistance> all;
  if (k.loops.empty()) return all;
  for (const EntityRef& c : k.loops[0].curves) {
    if (c.kind != EntityKind::Line) continue;
    const SketchLine& l = k.line(LineId(c.index));
    const Vec2d a = k.pos(l.a), b = k.pos(l.b), ab = b - a;
    const double len = norm(ab);
    if (!(len > 0)) continue;
    // A free-form polygon's slanted edges trace a curve or a chamfer: distances are dimensioned to its
    // horizontal and vertical edges only.
    if (k.family == polygon_family() && std::fabs(ab.x) > 1e-9 * len && std::fabs(ab.y) > 1e-9 * len) continue;
    const double t = dot(h.c - a, ab) / (len * len);
    if (t < 0 || t > 1) continue;
    const double d = std::fabs(cross(ab, h.c - a)) / len;
    if (!(d > h.r)) continue;
    all.push_back({c.index, ab / len, d});
  }
  std::vector<EdgeDistance> out;
  for (const EdgeDistance& e : all) {
    bool nearest = true;
    for (const EdgeDistance& o : all)
      if (std::fabs(cross(e.dir, o.dir)) < 1e-6 && (o.d < e.d || (o.d == e.d && o.line < e.line))) nearest = false;
    if (nearest) out.push_back(e);
  }
  return out;
}

std::string where_of(size_t e, size_t k) {
  return "extrusions[" + std::to_string(e) + "].sketches[" + std::to_string(k) + "]";
}

/// A full circle of the placed profiles, with its role.
struct ModelCircle {
  size_t e = 0, k = 0, l = 0;
  Axis axis = Axis::Z;
  Vec2d c;       ///< (u, v), voxels
  double r = 0;  ///< voxels
  bool boss = false, cutter = false;
};

std::vector<ModelCircle> model_circles(const ParametricModel& m) {
  std::vector<ModelCircle> out;
  for (size_t e = 0; e < m.extrusions.size(); ++e) {
    const ModelExtrusion& x = m.extrusions[e];
    for (size_t k = 0; k < x.sketches.size(); ++k) {
      const ModelSketch& s = x.sketches[k];
      for (size_t l = 0; l < s.profile.loops.size(); ++l) {
        const Loop2& loop = s.profile.loops[l];
        if (loop.size() != 1 || loop[0].kind != CurveKind::Circle) continue;
        ModelCircle c;
        c.e = e, c.k = k, c.l = l, c.axis = x.axis;
        c.c = s.translation + loop[0].center * s.scale;
        c.r = loop[0].radius * s.scale;
        const bool adds = x.op == BoolOp::New || x.op == BoolOp::Join;
        c.boss = l == 0 && adds;
        c.cutter = (l == 0 && x.op == BoolOp::Cut) || (l > 0 && adds);
        out.push_back(c);
      }
    }
  }
  return out;
}

/// Moves circle loop `l` of `s` to centre `c` and radius `r` (voxels): a lone outer circle by its
/// placement (and its diameter through the sketch), a hole through the sketch's dimensions. False when
/// the sketch cannot carry it (the model is then unchanged by the caller, who works on a copy).
bool move_circle(ModelSketch& s, size_t l, Vec2d c, double r, std::string& how) {
  const Curve2 cur = s.profile.loops[l][0];
  const Vec2d now = s.translation + cur.center * s.scale;
  const double tol = 1e-9 * std::max(1.0, r);
  if (l == 0) {
    if (s.profile.loops.size() != 1) return false;
    if (norm(c - now) > tol) s.translation += c - now;
    if (std::fabs(cur.radius * s.scale - r) > tol) {
      Curve2 t = cur;
      t.radius = r / s.scale;
      Expected<std::string> ex = express_loop_in_sketch(s, 0, Loop2{t}, t.radius / cur.radius);
      if (!ex) return false;
      how = *ex;
    }
    return true;
  }
  if (!sketch_describes_profile(s)) return false;
  Curve2 t = cur;
  t.center = (c - s.translation) / s.scale;
  t.radius = r / s.scale;
  Expected<std::string> ex = express_loop_in_sketch(s, l, Loop2{t}, 1.0);
  if (!ex) return false;
  how = *ex;
  return true;
}

}  // namespace

DesignIntentReport apply_design_intent(ParametricModel& m, const DesignIntentOptions& opt, const ModelScore& score) {
  DesignIntentReport rep;
  double current = score ? score(m) : 0.0;
  // Applies a trial model when the score allows it.
  auto commit = [&](ParametricModel&& trial, AppliedRelation rel) {
    if (score) {
      const double s = score(trial);
      rel.score_change = s - current;
      if (!(s >= current - opt.max_iou_drop)) {
        rep.rejected.push_back(rel.rule + ": " + rel.what + ": not applied, the model's IoU with the input would drop by " +
                               format_sig(current - s));
        return false;
      }
      current = s;
    }
    m = std::move(trial);
    rep.applied.push_back(std::move(rel));
    return true;
  };

  // --- In-sketch rules ------------------------------------------------------------------------------
  for (size_t e = 0; e < m.extrusions.size(); ++e) {
    for (size_t k = 0; k < m.extrusions[e].sketches.size(); ++k) {
      const std::string where = where_of(e, k);
      auto current_sketch = [&]() -> const ModelSketch& { return m.extrusions[e].sketches[k]; };
      if (!sketch_describes_profile(current_sketch())) continue;
      // Tries a relation on sketch (e, k); commits it when it solves and the score allows.
      auto attempt = [&](SketchRelation rel, const std::string& rule, const std::string& what, const std::string& detail,
                         const std::vector<size_t>& loops, const std::vector<int>& edges) {
        const ModelSketch& s = current_sketch();
        ModelSketch out;
        std::string removed;
        double moved = 0;
        if (!swap_in(s, rel, out, removed, moved)) return false;
        ParametricModel trial = m;
        trial.extrusions[e].sketches[k] = std::move(out);
        AppliedRelation a{rule, where + ": " + what + " (replaces " + removed + "; moved by " + format_sig(moved * s.scale) + ")",
                          moved * s.scale, 0.0, detail, {}, edges};
        for (size_t l : loops) a.features.push_back({e, k, l});
        return commit(std::move(trial), std::move(a));
      };
      // Symmetric pairs.
      if (opt.symmetric) {
        const std::vector<HoleCircle> holes = hole_circles(current_sketch().sketch);
        for (size_t a = 0; a < holes.size(); ++a) {
          for (size_t b = a + 1; b < holes.size(); ++b) {
            const ModelSketch& s = current_sketch();
            const std::vector<HoleCircle> hs = hole_circles(s.sketch);
            const HoleCircle& ha = hs[a];
            const HoleCircle& hb = hs[b];
            const double tol = opt.symmetric_tolerance / s.scale;
            if (std::fabs(ha.r - hb.r) > std::max(opt.symmetric_size * std::max(ha.r, hb.r), tol)) continue;
            const double size = profile_size(s.profile);
            const Box2d box = profile_bounds(Profile{{s.profile.loops[0]}});
            const Vec2d mid = (ha.c + hb.c) * 0.5;
            const PointId oc = outer_circle_centre(s.sketch);
            bool done = false;
            for (int kind = 0; kind < 4 && !done; ++kind) {
              // kind 0: vertical centre line, 1: horizontal centre line, 2: the outer circle's centre,
              // 3: the crossing of both centre lines.
              SketchRelation rel;
              rel.base = s.sketch;
              rel.movable = {hb.loop};
              rel.movable_points = {hb.centre};
              rel.k = 2;
              rel.max_move = 2 * tol;
              std::string what;
              if (kind < 2) {
                if (oc.valid()) continue;
                const int across = kind == 0 ? 0 : 1, along = 1 - across;
                if (std::fabs(ha.c[along] - hb.c[along]) > tol || std::fabs(mid[across] - box.center()[across]) > tol) continue;
                if (std::fabs(ha.c[across] - hb.c[across]) < 2 * tol) continue;  // on the line: not a mirrored pair
                if (std::fabs(ha.c[along] - hb.c[along]) <= 1e-9 * size && std::fabs(mid[across] - box.center()[across]) <= 1e-9 * size)
                  continue;  // symmetric already
                const LineId line = centre_line(rel.base, s.profile, kind == 0);
                if (!line.valid()) continue;
                rel.add.push_back({ConstraintKind::Symmetric, {ha.centre, hb.centre, line}, "", 0.0});
                what = "holes " + std::to_string(ha.loop) + " and " + std::to_string(hb.loop) + " symmetric about the " +
                       (kind == 0 ? "vertical" : "horizontal") + " centre line";
              } else if (kind == 3) {
                if (oc.valid()) continue;
                if (norm(mid - box.center()) > tol || std::fabs(ha.c.x - hb.c.x) < 2 * tol || std::fabs(ha.c.y - hb.c.y) < 2 * tol)
                  continue;  // mirrored through the centre, not about one line
                const LineId vl = centre_line(rel.base, s.profile, true), hl = centre_line(rel.base, s.profile, false);
                if (!vl.valid() || !hl.valid()) continue;
                const EntityRef have = rel.base.find_entity("intent_centre");
                PointId cp;
                if (have.index >= 0 && have.kind == EntityKind::Point) {
                  cp = PointId(have.index);
                } else {
                  cp = rel.base.add_point(box.center(), "intent_centre");
                  rel.base.constraints.push_back({ConstraintKind::PointOnLine, {cp, vl}, "", 0.0});
                  rel.base.constraints.push_back({ConstraintKind::PointOnLine, {cp, hl}, "", 0.0});
                }
                const LineId pair = rel.base.add_line(ha.centre, hb.centre, "intent_pair_" + std::to_string(ha.loop) + "_" + std::to_string(hb.loop));
                rel.base.lines[size_t(pair.v)].construction = true;
                rel.add.push_back({ConstraintKind::Midpoint, {cp, pair}, "", 0.0});
                what = "holes " + std::to_string(ha.loop) + " and " + std::to_string(hb.loop) + " symmetric about the outer loop's centre";
              } else {
                if (!oc.valid()) continue;
                const Vec2d c = s.sketch.pos(oc);
                if (norm(mid - c) > tol || norm(ha.c - hb.c) < 2 * tol || norm(mid - c) <= 1e-9 * size) continue;
                const LineId pair = rel.base.add_line(ha.centre, hb.centre, "intent_pair_" + std::to_string(ha.loop) + "_" + std::to_string(hb.loop));
                rel.base.lines[size_t(pair.v)].construction = true;
                rel.add.push_back({ConstraintKind::Midpoint, {oc, pair}, "", 0.0});
                what = "holes " + std::to_string(ha.loop) + " and " + std::to_string(hb.loop) + " symmetric about the outer circle's centre";
              }
              const char* detail[] = {"vertical", "horizontal", "point", "point"};
              done = attempt(std::move(rel), "symmetric", what, detail[kind], {ha.loop, hb.loop}, {});
            }
          }
        }
      }
      // Single holes on a centre line (symmetric with themselves).
      if (opt.symmetric) {
        const size_t n = hole_circles(current_sketch().sketch).size();
        for (size_t a = 0; a < n; ++a) {
          for (int kind = 0; kind < 2; ++kind) {
            const ModelSketch& s = current_sketch();
            if (outer_circle_centre(s.sketch).valid()) break;
            const HoleCircle h = hole_circles(s.sketch)[a];
            const double tol = opt.symmetric_tolerance / s.scale;
            const Box2d box = profile_bounds(Profile{{s.profile.loops[0]}});
            const int across = kind == 0 ? 0 : 1;
            if (std::fabs(h.c[across] - box.center()[across]) > tol) continue;
            SketchRelation rel;
            rel.base = s.sketch;
            rel.movable = {h.loop};
            rel.movable_points = {h.centre};
            rel.k = 1;
            rel.max_move = tol;
            const LineId line = centre_line(rel.base, s.profile, kind == 0);
            if (!line.valid()) continue;
            rel.add.push_back({ConstraintKind::PointOnLine, {h.centre, line}, "", 0.0});
            attempt(std::move(rel), "symmetric",
                    "hole " + std::to_string(h.loop) + " on the " + (kind == 0 ? "vertical" : "horizontal") + " centre line",
                    kind == 0 ? "on_vertical" : "on_horizontal", {h.loop}, {});
          }
        }
      }
      // Aligned centres.
      if (opt.aligned) {
        const size_t n = hole_circles(current_sketch().sketch).size();
        for (size_t a = 0; a < n; ++a) {
          for (size_t b = a + 1; b < n; ++b) {
            for (int axis = 0; axis < 2; ++axis) {
              const ModelSketch& s = current_sketch();
              const std::vector<HoleCircle> hs = hole_circles(s.sketch);
              const HoleCircle& ha = hs[a];
              const HoleCircle& hb = hs[b];
              const double tol = opt.align_tolerance / s.scale, size = profile_size(s.profile);
              // axis 0: a common horizontal line (equal y), 1: a common vertical line (equal x).
              const int same = axis == 0 ? 1 : 0;
              const double diff = std::fabs(ha.c[same] - hb.c[same]);
              if (diff > tol || diff <= 1e-9 * size) continue;
              for (int which = 0; which < 2; ++which) {
                const HoleCircle& mv = which == 0 ? hb : ha;
                SketchRelation rel;
                rel.base = s.sketch;
                rel.movable = {mv.loop};
                rel.movable_points = {mv.centre};
                rel.k = 1;
                rel.max_move = tol;
                rel.add.push_back({axis == 0 ? ConstraintKind::Horizontal : ConstraintKind::Vertical, {ha.centre, hb.centre}, "", 0.0});
                if (attempt(std::move(rel), "aligned",
                            "holes " + std::to_string(ha.loop) + " and " + std::to_string(hb.loop) + " centres on one " +
                                (axis == 0 ? "horizontal" : "vertical") + " line",
                            axis == 0 ? "horizontal" : "vertical", {ha.loop, hb.loop}, {}))
                  break;
              }
            }
          }
        }
      }
      // Equal distances to the outer loop's edges.
      if (opt.edge_distance) {
        const size_t n = hole_circles(current_sketch().sketch).size();
        for (size_t a = 0; a < n; ++a) {
          for (size_t b = a; b < n; ++b) {
            bool found = true;
            while (found) {  // pairs of edges of holes a and b, until none applies
              found = false;
              const ModelSketch& s = current_sketch();
              const std::vector<HoleCircle> hs = hole_circles(s.sketch);
              const HoleCircle& ha = hs[a];
              const HoleCircle& hb = hs[b];
              const double tol = opt.edge_tolerance / s.scale, size = profile_size(s.profile);
              const std::vector<EdgeDistance> ea = edge_distances(s.sketch, ha), eb = edge_distances(s.sketch, hb);
              for (const EdgeDistance& x : ea) {
                for (const EdgeDistance& y : eb) {
                  if (a == b && !(x.line < y.line && std::fabs(dot(x.dir, y.dir)) < 1e-6)) continue;  // one hole: two perpendicular edges
                  if (a != b && x.line == y.line) continue;  // one edge: that is alignment
                  const double diff = std::fabs(x.d - y.d);
                  if (diff > tol || diff <= 1e-9 * size) continue;
                  SketchRelation rel;
                  rel.base = s.sketch;
                  rel.movable = a == b ? std::vector<size_t>{ha.loop} : std::vector<size_t>{ha.loop, hb.loop};
                  rel.movable_points = a == b ? std::vector<PointId>{ha.centre} : std::vector<PointId>{ha.centre, hb.centre};
                  rel.k = 2;
                  rel.max_move = tol;
                  Dimension d;
                  d.name = unique_dimension_name(s.sketch, "hole_edge_distance");
                  d.value = 0.5 * (x.d + y.d);
                  d.min = 0;
                  d.max = std::max(4 * d.value, size);
                  d.description = "distance of holes to the outer loop's edges (design intent)";
                  rel.add_dims.push_back(d);
                  rel.add.push_back({ConstraintKind::Distance, {ha.centre, LineId(x.line)}, d.name, 0.0});
                  rel.add.push_back({ConstraintKind::Distance, {hb.centre, LineId(y.line)}, d.name, 0.0});
                  const std::string what = (a == b ? "hole " + std::to_string(ha.loop) + " at equal distances from two edges"
                                                   : "holes " + std::to_string(ha.loop) + " and " + std::to_string(hb.loop) +
                                                         " at equal distances from edges") +
                                           " (" + s.sketch.entity_name(LineId(x.line)) + ", " + s.sketch.entity_name(LineId(y.line)) +
                                           "): " + d.name + " " + format_sig(d.value) + " drives both";
                  if (attempt(std::move(rel), "edge_distance", what, "", {ha.loop, hb.loop}, {x.line, y.line})) {
                    found = true;
                    break;
                  }
                }
                if (found) break;
              }
            }
          }
        }
      }
    }
  }

  // --- Across extrusions ------------------------------------------------------------------------------
  auto move_in_trial = [&](const ModelCircle& c, const ModelCircle& to, Vec2d centre, double r, const std::string& rule,
                           const std::string& what) {
    ParametricModel trial = m;
    ModelSketch& s = trial.extrusions[c.e].sketches[c.k];
    std::string how;
    const double moved = std::max(norm(centre - c.c), std::fabs(r - c.r));
    if (!move_circle(s, c.l, centre, r, how)) {
      rep.rejected.push_back(rule + ": " + what + ": not applied, the sketch cannot carry the move");
      return false;
    }
    return commit(std::move(trial), {rule, what + " (moved by " + format_sig(moved) + (how.empty() ? "" : "; in the sketch: " + how) + ")", moved, 0.0,
                                     "", {{c.e, c.k, c.l}, {to.e, to.k, to.l}}, {}});
  };
  auto name_of = [](const ModelCircle& c) {
    return where_of(c.e, c.k) + (c.l == 0 ? " circle" : " hole " + std::to_string(c.l));
  };
  if (opt.concentric) {
    const std::vector<ModelCircle> cs = model_circles(m);
    for (const ModelCircle& c : cs) {
      if (!c.cutter) continue;
      const ModelCircle* best = nullptr;
      double bd = opt.concentric_tolerance;
      for (const ModelCircle& b : cs)
        if (b.boss && b.e != c.e && b.axis == c.axis && norm(b.c - c.c) <= bd && b.r > c.r) {
          bd = norm(b.c - c.c);
          best = &b;
        }
      if (!best) continue;
      const std::string what = name_of(c) + " concentric with the boss " + name_of(*best);
      if (bd <= 1e-9 * std::max(1.0, best->r)) {
        rep.applied.push_back({"concentric", what + " (already concentric)", 0.0, 0.0, "", {{c.e, c.k, c.l}, {best->e, best->k, best->l}}, {}});
        continue;
      }
      const std::vector<ModelCircle> now = model_circles(m);  // an earlier move may have changed c
      for (const ModelCircle& n : now)
        if (n.e == c.e && n.k == c.k && n.l == c.l) move_in_trial(n, *best, best->c, n.r, "concentric", what);
    }
  }
  if (opt.through_holes) {
    const std::vector<ModelCircle> cs = model_circles(m);
    std::set<std::tuple<size_t, size_t, size_t>> bound;
    for (size_t i = 0; i < cs.size(); ++i) {
      const ModelCircle& a = cs[i];
      if (!a.cutter) continue;
      for (size_t j = 0; j < cs.size(); ++j) {
        const ModelCircle& b = cs[j];
        if (!b.cutter || b.e <= a.e || b.axis != a.axis || bound.count({b.e, b.k, b.l})) continue;
        const double dc = norm(a.c - b.c), dr = std::fabs(a.r - b.r);
        if (dc > opt.through_tolerance || dr > opt.through_tolerance) continue;
        const std::string what = name_of(b) + " and " + name_of(a) + " one through hole (same centre and diameter)";
        bound.insert({b.e, b.k, b.l});
        if (dc <= 1e-9 * std::max(1.0, a.r) && dr <= 1e-9 * std::max(1.0, a.r)) {
          rep.applied.push_back({"through_hole", what + " (already equal)", 0.0, 0.0, "", {{b.e, b.k, b.l}, {a.e, a.k, a.l}}, {}});
          continue;
        }
        // a's circle as it is now (an earlier relation may have moved it), b moved onto it.
        for (const ModelCircle& na : model_circles(m))
          if (na.e == a.e && na.k == a.k && na.l == a.l)
            for (const ModelCircle& nb : model_circles(m))
              if (nb.e == b.e && nb.k == b.k && nb.l == b.l) move_in_trial(nb, na, na.c, na.r, "through_hole", what);
      }
    }
  }
  return rep;
}

}  // namespace prismcad
