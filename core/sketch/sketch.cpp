#include "core/sketch/sketch.h"

#include <cmath>

namespace prismcad {

namespace {
struct KindName {
  ConstraintKind kind;
  const char* name;
};
constexpr KindName kKindNames[] = {
    {ConstraintKind::Coincident, "coincident"},     {ConstraintKind::Horizontal, "horizontal"},
    {ConstraintKind::Vertical, "vertical"},         {ConstraintKind::Parallel, "parallel"},
    {ConstraintKind::Perpendicular, "perpendicular"}, {ConstraintKind::Tangent, "tangent"},
    {ConstraintKind::EqualLength, "equal_length"},  {ConstraintKind::EqualRadius, "equal_radius"},
    {ConstraintKind::Symmetric, "symmetric"},       {ConstraintKind::PointOnLine, "point_on_line"},
    {ConstraintKind::PointOnCircle, "point_on_circle"}, {ConstraintKind::Midpoint, "midpoint"},
    {ConstraintKind::Distance, "distance"},         {ConstraintKind::Diameter, "diameter"},
    {ConstraintKind::Radius, "radius"},             {ConstraintKind::Angle, "angle"},
};

const char* kind_prefix(EntityKind k) {
  switch (k) {
    case EntityKind::Point: return "p";
    case EntityKind::Line: return "l";
    case EntityKind::Arc: return "a";
    case EntityKind::Circle: return "c";
  }
  return "?";
}
}  // namespace

bool is_dimensional(ConstraintKind k) {
  return k == ConstraintKind::Distance || k == ConstraintKind::Diameter || k == ConstraintKind::Radius ||
         k == ConstraintKind::Angle;
}

const char* constraint_kind_name(ConstraintKind k) {
  for (const auto& kn : kKindNames)
    if (kn.kind == k) return kn.name;
  return "unknown";
}

Expected<ConstraintKind> constraint_kind_from_name(const std::string& name) {
  for (const auto& kn : kKindNames)
    if (name == kn.name) return kn.kind;
  return Error(ErrorKind::Format, "unknown constraint kind '" + name + "'");
}

Expected<ConstraintKind> constraint_kind_from_int(int v) {
  for (const auto& kn : kKindNames)
    if (int(kn.kind) == v) return kn.kind;
  return Error(ErrorKind::Format, "unknown constraint kind code " + std::to_string(v));
}

PointId Sketch::add_point(Vec2d p, std::string n) {
  points.push_back({std::move(n), p});
  return PointId(int32_t(points.size() - 1));
}
LineId Sketch::add_line(PointId a, PointId b, std::string n) {
  lines.push_back({std::move(n), a, b, false});
  return LineId(int32_t(lines.size() - 1));
}
ArcId Sketch::add_arc(PointId c, PointId s, PointId e, std::string n) {
  arcs.push_back({std::move(n), c, s, e, false});
  return ArcId(int32_t(arcs.size() - 1));
}
CircleId Sketch::add_circle(PointId c, double r, std::string n) {
  circles.push_back({std::move(n), c, r, false});
  return CircleId(int32_t(circles.size() - 1));
}

DimensionId Sketch::find_dimension(const std::string& n) const {
  for (size_t i = 0; i < dimensions.size(); ++i)
    if (dimensions[i].name == n) return DimensionId(int32_t(i));
  return DimensionId();
}

std::string Sketch::entity_name(EntityRef r) const {
  const std::string* stored = nullptr;
  auto in = [&](size_t n) { return r.index >= 0 && size_t(r.index) < n; };
  switch (r.kind) {
    case EntityKind::Point: if (in(points.size())) stored = &points[size_t(r.index)].name; break;
    case EntityKind::Line: if (in(lines.size())) stored = &lines[size_t(r.index)].name; break;
    case EntityKind::Arc: if (in(arcs.size())) stored = &arcs[size_t(r.index)].name; break;
    case EntityKind::Circle: if (in(circles.size())) stored = &circles[size_t(r.index)].name; break;
  }
  if (stored && !stored->empty()) return *stored;
  return std::string(kind_prefix(r.kind)) + std::to_string(r.index);
}

EntityRef Sketch::find_entity(const std::string& n) const {
  for (size_t i = 0; i < points.size(); ++i)
    if (entity_name(EntityRef(EntityKind::Point, int32_t(i))) == n) return {EntityKind::Point, int32_t(i)};
  for (size_t i = 0; i < lines.size(); ++i)
    if (entity_name(EntityRef(EntityKind::Line, int32_t(i))) == n) return {EntityKind::Line, int32_t(i)};
  for (size_t i = 0; i < arcs.size(); ++i)
    if (entity_name(EntityRef(EntityKind::Arc, int32_t(i))) == n) return {EntityKind::Arc, int32_t(i)};
  for (size_t i = 0; i < circles.size(); ++i)
    if (entity_name(EntityRef(EntityKind::Circle, int32_t(i))) == n) return {EntityKind::Circle, int32_t(i)};
  return {EntityKind::Point, -1};
}

double Sketch::constraint_value(const Constraint& c) const {
  if (c.dimension.empty()) return c.value;
  DimensionId d = find_dimension(c.dimension);
  return d.valid() ? dimensions[size_t(d.v)].value : c.value;
}

Status Sketch::set_dimension(const std::string& n, double value) {
  DimensionId d = find_dimension(n);
  if (!d.valid()) {
    std::string known;
    for (const auto& dim : dimensions) known += (known.empty() ? "" : ", ") + dim.name;
    return Error(ErrorKind::InvalidValue,
                 "template '" + name + "' has no parameter '" + n + "' (parameters: " + known + ")");
  }
  Dimension& dim = dimensions[size_t(d.v)];
  if (!std::isfinite(value) || value < dim.min || value > dim.max)
    return Error(ErrorKind::InvalidValue, "template '" + name + "': parameter '" + n + "' = " +
                                              std::to_string(value) + " is outside its range [" +
                                              std::to_string(dim.min) + ", " + std::to_string(dim.max) + "]");
  dim.value = value;
  return {};
}

Status Sketch::validate() const {
  auto bad = [&](const std::string& what) { return Error(ErrorKind::Format, "sketch '" + name + "': " + what); };
  auto pt_ok = [&](PointId p) { return p.v >= 0 && size_t(p.v) < points.size(); };
  auto ref_ok = [&](EntityRef r) {
    if (r.index < 0) return false;
    switch (r.kind) {
      case EntityKind::Point: return size_t(r.index) < points.size();
      case EntityKind::Line: return size_t(r.index) < lines.size();
      case EntityKind::Arc: return size_t(r.index) < arcs.size();
      case EntityKind::Circle: return size_t(r.index) < circles.size();
    }
    return false;
  };
  for (size_t i = 0; i < lines.size(); ++i)
    if (!pt_ok(lines[i].a) || !pt_ok(lines[i].b) || lines[i].a == lines[i].b) return bad("line " + std::to_string(i) + " has bad points");
  for (size_t i = 0; i < arcs.size(); ++i)
    if (!pt_ok(arcs[i].center) || !pt_ok(arcs[i].start) || !pt_ok(arcs[i].end)) return bad("arc " + std::to_string(i) + " has bad points");
  for (size_t i = 0; i < circles.size(); ++i)
    if (!pt_ok(circles[i].center)) return bad("circle " + std::to_string(i) + " has a bad centre");
  if (anchor.valid() && !pt_ok(anchor)) return bad("anchor point out of range");
  for (size_t ci = 0; ci < constraints.size(); ++ci) {
    const Constraint& c = constraints[ci];
    std::string where = "constraint " + std::to_string(ci) + " (" + constraint_kind_name(c.kind) + ")";
    for (const auto& r : c.refs)
      if (!ref_ok(r)) return bad(where + " refers to a missing entity");
    auto k = [&](size_t i) { return i < c.refs.size() ? c.refs[i].kind : EntityKind(-1); };
    auto is_round = [&](size_t i) { return k(i) == EntityKind::Arc || k(i) == EntityKind::Circle; };
    const size_t n = c.refs.size();
    bool ok = false;
    switch (c.kind) {
      case ConstraintKind::Coincident: ok = n == 2 && k(0) == EntityKind::Point && k(1) == EntityKind::Point; break;
      case ConstraintKind::Horizontal:
      case ConstraintKind::Vertical:
        ok = (n == 1 && k(0) == EntityKind::Line) || (n == 2 && k(0) == EntityKind::Point && k(1) == EntityKind::Point);
        break;
      case ConstraintKind::Parallel:
      case ConstraintKind::Perpendicular:
      case ConstraintKind::EqualLength:
      case ConstraintKind::Angle: ok = n == 2 && k(0) == EntityKind::Line && k(1) == EntityKind::Line; break;
      case ConstraintKind::Tangent:
        ok = n == 2 && ((k(0) == EntityKind::Line && k(1) == EntityKind::Arc) ||
                        (k(0) == EntityKind::Arc && (k(1) == EntityKind::Line || k(1) == EntityKind::Arc)));
        break;
      case ConstraintKind::EqualRadius: ok = n == 2 && is_round(0) && is_round(1); break;
      case ConstraintKind::Symmetric:
        ok = n == 3 && k(0) == EntityKind::Point && k(1) == EntityKind::Point && k(2) == EntityKind::Line;
        break;
      case ConstraintKind::PointOnLine:
      case ConstraintKind::Midpoint: ok = n == 2 && k(0) == EntityKind::Point && k(1) == EntityKind::Line; break;
      case ConstraintKind::PointOnCircle: ok = n == 2 && k(0) == EntityKind::Point && is_round(1); break;
      case ConstraintKind::Distance:
        ok = (n == 1 && k(0) == EntityKind::Line) ||
             (n == 2 && k(0) == EntityKind::Point && (k(1) == EntityKind::Point || k(1) == EntityKind::Line));
        break;
      case ConstraintKind::Diameter:
      case ConstraintKind::Radius: ok = n == 1 && is_round(0); break;
    }
    if (!ok) return bad(where + " has the wrong number or kinds of arguments");
    if (!c.dimension.empty() && !find_dimension(c.dimension).valid())
      return bad(where + " names an unknown dimension '" + c.dimension + "'");
    if (!c.dimension.empty() && !is_dimensional(c.kind)) return bad(where + " cannot take a dimension");
  }
  for (size_t li = 0; li < loops.size(); ++li) {
    if (loops[li].curves.empty()) return bad("loop " + std::to_string(li) + " is empty");
    for (const auto& r : loops[li].curves) {
      if (r.kind == EntityKind::Point || !ref_ok(r)) return bad("loop " + std::to_string(li) + " has a bad curve");
      if (r.kind == EntityKind::Circle && loops[li].curves.size() != 1)
        return bad("loop " + std::to_string(li) + ": a circle must be a loop on its own");
    }
  }
  if (loops.empty()) return bad("no loops");
  return {};
}

}  // namespace prismcad
