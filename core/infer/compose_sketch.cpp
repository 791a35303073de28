#include "core/infer/compose_sketch.h"

#include <cmath>

#include "core/sketch/geometry.h"
#include "core/sketch/solver.h"

namespace prismcad {

namespace {

bool length_kind(ConstraintKind k) {
  return k == ConstraintKind::Distance || k == ConstraintKind::Diameter || k == ConstraintKind::Radius;
}

EntityRef shifted(EntityRef r, int points, int lines, int arcs, int circles) {
  switch (r.kind) {
    case EntityKind::Point: r.index += points; break;
    case EntityKind::Line: r.index += lines; break;
    case EntityKind::Arc: r.index += arcs; break;
    case EntityKind::Circle: r.index += circles; break;
  }
  return r;
}

PointId anchor_of(const Sketch& s) { return s.anchor.valid() ? s.anchor : PointId(0); }

Dimension offset_dimension(const std::string& name, double value, double size, const std::string& what) {
  Dimension d;
  d.name = name;
  d.unit = DimensionUnit::Length;
  d.value = value;
  d.min = 0.0;
  d.max = std::max(4.0 * size, 2.0 * value);
  d.step = size / 20.0;
  d.description = what;
  return d;
}

}  // namespace

Vec2d turn_point(Vec2d p, int quarter_turns) {
  switch (((quarter_turns % 4) + 4) % 4) {
    case 1: return {-p.y, p.x};
    case 2: return {-p.x, -p.y};
    case 3: return {p.y, -p.x};
    default: return p;
  }
}

Sketch turn_sketch(const Sketch& s, int quarter_turns) {
  const int q = ((quarter_turns % 4) + 4) % 4;
  Sketch out = s;
  if (q == 0) return out;
  for (SketchPoint& p : out.points) p.p = turn_point(p.p, q);
  if (q % 2 == 1) {
    for (Constraint& c : out.constraints) {
      if (c.kind == ConstraintKind::Horizontal)
        c.kind = ConstraintKind::Vertical;
      else if (c.kind == ConstraintKind::Vertical)
        c.kind = ConstraintKind::Horizontal;
    }
  }
  return out;
}

Expected<ModelSketch> merge_hole_sketch(const ModelSketch& outer, const ModelSketch& hole, const std::string& prefix,
                                        const MergeOptions& opt) {
  const Sketch& H = hole.sketch;
  if (H.loops.empty()) return Error(ErrorKind::InvalidValue, "merge: hole sketch '" + H.name + "' has no loop");
  Sketch m = outer.sketch;
  const double r = hole.scale / outer.scale;
  const Vec2d d = (hole.translation - outer.translation) / outer.scale;
  const int np = int(m.points.size()), nl = int(m.lines.size()), na = int(m.arcs.size()), nc = int(m.circles.size());

  for (const SketchPoint& p : H.points) m.points.push_back({prefix + p.name, d + p.p * r});
  for (SketchLine l : H.lines) {
    l.name = l.name.empty() ? l.name : prefix + l.name;
    l.a.v += np;
    l.b.v += np;
    m.lines.push_back(l);
  }
  for (SketchArc a : H.arcs) {
    a.name = a.name.empty() ? a.name : prefix + a.name;
    a.center.v += np;
    a.start.v += np;
    a.end.v += np;
    m.arcs.push_back(a);
  }
  for (SketchCircle c : H.circles) {
    c.name = c.name.empty() ? c.name : prefix + c.name;
    c.center.v += np;
    c.radius *= r;
    m.circles.push_back(c);
  }
  for (Dimension dim : H.dimensions) {
    dim.name = prefix + dim.name;
    if (dim.unit == DimensionUnit::Length) {
      dim.value *= r;
      dim.min *= r;
      dim.max *= r;
      dim.step *= r;
    }
    m.dimensions.push_back(dim);
  }
  for (Constraint c : H.constraints) {
    for (EntityRef& e : c.refs) e = shifted(e, np, nl, na, nc);
    if (!c.dimension.empty())
      c.dimension = prefix + c.dimension;
    else if (length_kind(c.kind))
      c.value *= r;
    m.constraints.push_back(c);
  }
  SketchLoop hl;
  for (EntityRef e : H.loops[0].curves) hl.curves.push_back(shifted(e, np, nl, na, nc));
  m.loops.push_back(hl);

  // Tie the hole's anchor to the outer sketch's anchor.
  Expected<Profile> op = sketch_profile(outer.sketch);
  if (!op) return op.error().context("merge");
  const Vec2d osize = profile_bounds(*op).size();
  const double size = std::max(osize.x, osize.y);
  const double tol = opt.align_tolerance * size;
  const PointId ao = anchor_of(outer.sketch);
  const PointId ah(anchor_of(H).v + np);
  const Vec2d po = m.pos(ao), ph = m.pos(ah);
  const double dx = ph.x - po.x, dy = ph.y - po.y;
  if (std::abs(dx) < tol && std::abs(dy) < tol) {
    m.pos(ah) = po;
    m.constraints.push_back({ConstraintKind::Coincident, {ao, ah}, "", 0.0});
  } else if (std::abs(dy) < tol) {
    m.pos(ah).y = po.y;
    m.constraints.push_back({ConstraintKind::Horizontal, {ao, ah}, "", 0.0});
    m.dimensions.push_back(offset_dimension(prefix + "dx", std::abs(dx), size, "horizontal offset of the hole"));
    m.constraints.push_back({ConstraintKind::Distance, {ao, ah}, prefix + "dx", 0.0});
  } else if (std::abs(dx) < tol) {
    m.pos(ah).x = po.x;
    m.constraints.push_back({ConstraintKind::Vertical, {ao, ah}, "", 0.0});
    m.dimensions.push_back(offset_dimension(prefix + "dy", std::abs(dy), size, "vertical offset of the hole"));
    m.constraints.push_back({ConstraintKind::Distance, {ao, ah}, prefix + "dy", 0.0});
  } else {
    const PointId corner = m.add_point({ph.x, po.y}, prefix + "corner");
    m.constraints.push_back({ConstraintKind::Horizontal, {ao, corner}, "", 0.0});
    m.constraints.push_back({ConstraintKind::Vertical, {corner, ah}, "", 0.0});
    m.dimensions.push_back(offset_dimension(prefix + "dx", std::abs(dx), size, "horizontal offset of the hole"));
    m.dimensions.push_back(offset_dimension(prefix + "dy", std::abs(dy), size, "vertical offset of the hole"));
    m.constraints.push_back({ConstraintKind::Distance, {ao, corner}, prefix + "dx", 0.0});
    m.constraints.push_back({ConstraintKind::Distance, {corner, ah}, prefix + "dy", 0.0});
  }
  m.free_dof = outer.sketch.free_dof + std::max(0, H.free_dof - 2);
  if (!m.description.empty()) m.description += "; ";
  m.description += "hole '" + H.name + "' (" + prefix + "*)";

  if (auto st = m.validate(); !st) return st.error().context("merge");
  SolveOptions so;
  so.find_failed = false;
  auto rep = solve_sketch(m, so);
  if (!rep) return rep.error().context("merge");
  if (!rep->solved()) return Error(ErrorKind::Solver, "merge: sketch '" + m.name + "' with hole '" + H.name + "': " + rep->describe(m));
  return make_model_sketch(m, outer.translation, outer.scale, outer.fitted_iou);
}

}  // namespace prismcad
