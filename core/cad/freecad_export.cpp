// FreeCAD Python script export of a ParametricModel. See freecad_export.h.

#include "core/cad/freecad_export.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "core/common/atomic_file.h"
#include "core/model/model_repair.h"

namespace prismcad {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string num(double v) {
  if (v == 0) return "0.0";
  char b[40];
  std::snprintf(b, sizeof(b), "%.17g", v);
  std::string s = b;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// A Python string literal.
std::string py_str(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\\' || c == '\'') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
  }
  return out + "'";
}

// A FreeCAD object name: letters, digits and underscores.
std::string identifier(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '_') ? c : '_';
  if (out.empty() || std::isdigit(static_cast<unsigned char>(out[0]))) out = "d_" + out;
  return out;
}

struct VertexRef {
  int geo = -1, pos = 0;  // FreeCAD: pos 1 start, 2 end, 3 centre
};

// Emits one ModelSketch's geometry and constraints into the FreeCAD sketch `sk`, starting at geometry
// id `geo_base`. Local coordinates: (translation + scale * p) * world_scale.
class SketchWriter {
 public:
  SketchWriter(std::ostringstream& os, std::ostringstream& post, int& cons, const std::string& sk,
               const ModelSketch& ms, double world_scale, const std::string& prefix)
      : os_(os), post_(post), cons_(cons), sk_(sk), ms_(ms), s_(ms.sketch), k_(ms.scale * world_scale),
        t_(ms.translation * world_scale), prefix_(prefix) {}

  Status write(int& geo_count) {
    geo_ = geo_count;
    find_repaired_loops();
    add_geometry();
    find_tangent_joints();
    add_coincidences();
    Status st = add_constraints();
    if (!st) return st;
    add_anchor();
    add_carried_loops();
    geo_count = geo_;
    return {};
  }

 private:
  Vec2d local(Vec2d p) const { return t_ + p * k_; }
  std::string vec(Vec2d p) const {
    const Vec2d q = local(p);
    return "V(" + num(q.x) + ", " + num(q.y) + ", 0)";
  }
  std::string cons_flag(bool c) const { return c ? "True" : "False"; }

  // The solid is built from the profile (ModelSketch::profile), the sketch is the constrained
  // template. Where a repair changed a loop of the profile without the sketch, the sketch's loop is
  // emitted as construction geometry (its constraints and named dimensions stay) and the profile's
  // loop is carried as built, each curve held by a Block constraint, so the script rebuilds the solid
  // that was built.
  void find_repaired_loops() {
    const std::vector<int> src = profile_loop_sources(ms_);
    std::vector<bool> used(s_.loops.size(), false);
    for (size_t i = 0; i < src.size(); ++i) {
      if (src[i] >= 0) used[size_t(src[i])] = true;
      else carried_.push_back(i);
    }
    for (size_t j = 0; j < s_.loops.size(); ++j) {
      if (used[j]) continue;
      unused_loops_.push_back(j);
      for (const EntityRef& c : s_.loops[j].curves) construction_.insert({int(c.kind), c.index});
    }
    if (!unused_loops_.empty() || !carried_.empty()) {
      os_ << "# Repaired: the solid was built from a profile the template's constraints do not describe in full:";
      for (size_t j : unused_loops_) os_ << " sketch loop " << j << " is construction geometry;";
      for (size_t i : carried_) os_ << " profile loop " << i << " is carried as built (Block constraints);";
      os_ << " see the reconstruction report's repairs.\n";
    }
  }
  bool construction(EntityKind k, size_t i, bool flag) const { return flag || construction_.count({int(k), int(i)}); }

  void add_carried_loops() {
    for (size_t i : carried_) {
      os_ << "# profile loop " << i << ": repaired geometry, as built\n";
      for (const Curve2& c : ms_.profile.loops[i]) {
        if (c.kind == CurveKind::Line) {
          os_ << "geo.append(Part.LineSegment(" << vec(c.a) << ", " << vec(c.b) << ")); construction.append(False)\n";
        } else if (c.kind == CurveKind::Circle) {
          os_ << "geo.append(Part.Circle(" << vec(c.center) << ", V(0, 0, 1), " << num(c.radius * k_)
              << ")); construction.append(False)\n";
        } else {
          const double a0 = c.sweep >= 0 ? c.angle0 : c.angle0 + c.sweep, a1 = a0 + std::fabs(c.sweep);
          os_ << "geo.append(Part.ArcOfCircle(Part.Circle(" << vec(c.center) << ", V(0, 0, 1), " << num(c.radius * k_)
              << "), " << num(a0) << ", " << num(a1) << ")); construction.append(False)\n";
        }
        emit("Sketcher.Constraint('Block', " + std::to_string(geo_) + ")", "");
        ++geo_;
      }
    }
  }

  void add_geometry() {
    auto note = [&](PointId p, int pos) { occ_[p.v].push_back({geo_, pos}); };
    for (size_t i = 0; i < s_.lines.size(); ++i) {
      const SketchLine& l = s_.lines[i];
      os_ << "geo.append(Part.LineSegment(" << vec(s_.pos(l.a)) << ", " << vec(s_.pos(l.b)) << ")); construction.append("
          << cons_flag(construction(EntityKind::Line, i, l.construction)) << ")  # " << s_.entity_name(LineId(int32_t(i))) << "\n";
      line_geo_[i] = geo_;
      note(l.a, 1);
      note(l.b, 2);
      ++geo_;
    }
    for (size_t i = 0; i < s_.arcs.size(); ++i) {
      const SketchArc& a = s_.arcs[i];
      const Vec2d c = s_.pos(a.center), p0 = s_.pos(a.start), p1 = s_.pos(a.end);
      const double r = norm(p0 - c) * k_;
      double a0 = std::atan2(p0.y - c.y, p0.x - c.x), a1 = std::atan2(p1.y - c.y, p1.x - c.x);
      while (a1 <= a0) a1 += 2 * kPi;
      os_ << "geo.append(Part.ArcOfCircle(Part.Circle(" << vec(c) << ", V(0, 0, 1), " << num(r) << "), "
          << num(a0) << ", " << num(a1) << ")); construction.append(" << cons_flag(construction(EntityKind::Arc, i, a.construction))
          << ")  # "
          << s_.entity_name(ArcId(int32_t(i))) << "\n";
      arc_geo_[i] = geo_;
      note(a.start, 1);
      note(a.end, 2);
      note(a.center, 3);
      ++geo_;
    }
    for (size_t i = 0; i < s_.circles.size(); ++i) {
      const SketchCircle& c = s_.circles[i];
      os_ << "geo.append(Part.Circle(" << vec(s_.pos(c.center)) << ", V(0, 0, 1), " << num(c.radius * k_)
          << ")); construction.append(" << cons_flag(construction(EntityKind::Circle, i, c.construction)) << ")  # "
          << s_.entity_name(CircleId(int32_t(i))) << "\n";
      circle_geo_[i] = geo_;
      note(c.center, 3);
      ++geo_;
    }
    for (size_t i = 0; i < s_.points.size(); ++i) {
      if (occ_.count(int(i))) continue;  // a free point: a construction point geometry
      os_ << "geo.append(Part.Point(" << vec(s_.points[i].p) << ")); construction.append(True)  # "
          << s_.entity_name(PointId(int32_t(i))) << "\n";
      occ_[int(i)].push_back({geo_, 1});
      ++geo_;
    }
  }

  // Curve endpoints as (point, vertex) pairs: lines a -> 1, b -> 2; arcs start -> 1, end -> 2.
  std::vector<std::pair<int, VertexRef>> ends(const EntityRef& r) const {
    if (r.kind == EntityKind::Line) {
      const SketchLine& l = s_.lines[size_t(r.index)];
      return {{l.a.v, {curve(r), 1}}, {l.b.v, {curve(r), 2}}};
    }
    if (r.kind == EntityKind::Arc) {
      const SketchArc& a = s_.arcs[size_t(r.index)];
      return {{a.start.v, {curve(r), 1}}, {a.end.v, {curve(r), 2}}};
    }
    return {};
  }

  // FreeCAD treats an edge-to-edge tangency plus a coincidence at the shared end as redundant: a tangent
  // between curves that share an endpoint becomes an endpoint-to-endpoint tangency, which also makes
  // the two vertices coincident, so that coincidence is left out.
  void find_tangent_joints() {
    for (size_t ci = 0; ci < s_.constraints.size(); ++ci) {
      const Constraint& c = s_.constraints[ci];
      if (c.kind != ConstraintKind::Tangent || c.refs.size() != 2) continue;
      for (const auto& [pa, va] : ends(c.refs[0]))
        for (const auto& [pb, vb] : ends(c.refs[1]))
          if (pa == pb && !tangent_at_.count(ci)) tangent_at_[ci] = {va, vb};
    }
  }

  void add_coincidences() {
    auto same = [](const VertexRef& a, const VertexRef& b) { return a.geo == b.geo && a.pos == b.pos; };
    for (const auto& [p, refs] : occ_) {
      // Group the point's vertices: joined by tangencies first, then one coincidence per other group.
      std::vector<int> group(refs.size());
      for (size_t j = 0; j < refs.size(); ++j) group[j] = int(j);
      auto find = [&](int j) {
        while (group[size_t(j)] != j) j = group[size_t(j)];
        return j;
      };
      for (const auto& [ci, joint] : tangent_at_)
        for (size_t a = 0; a < refs.size(); ++a)
          for (size_t b = 0; b < refs.size(); ++b)
            if (same(refs[a], joint.first) && same(refs[b], joint.second)) group[size_t(find(int(a)))] = find(int(b));
      for (size_t j = 1; j < refs.size(); ++j) {
        if (find(int(j)) == find(0)) continue;
        emit("Sketcher.Constraint('Coincident', " + vr(refs[0]) + ", " + vr(refs[j]) + ")", "");
        group[size_t(find(int(j)))] = find(0);
      }
    }
  }

  std::string vr(const VertexRef& r) const { return std::to_string(r.geo) + ", " + std::to_string(r.pos); }
  VertexRef point(const EntityRef& r) const { return occ_.at(r.index).front(); }
  int curve(const EntityRef& r) const {
    switch (r.kind) {
      case EntityKind::Line: return line_geo_.at(r.index);
      case EntityKind::Arc: return arc_geo_.at(r.index);
      case EntityKind::Circle: return circle_geo_.at(r.index);
      case EntityKind::Point: break;
    }
    return -1;
  }

  // Appends a constraint; a named dimension renames it (first use) or follows the first by expression.
  // Constraints are collected in the Python list `cons` and added at once (FreeCAD re-solves the sketch
  // at every addConstraint call); names and expressions go to `post_`, emitted after that.
  void emit(const std::string& expr, const std::string& dimension) {
    os_ << "cons.append(" << expr << ")\n";
    const int index = cons_++;
    if (dimension.empty()) return;
    name(index, prefix_ + identifier(dimension));
  }
  void name(int index, const std::string& name) {
    if (!named_.count(name)) {
      post_ << sk_ << ".renameConstraint(" << index << ", " << py_str(name) << ")\n";
      named_[name] = true;
    } else {
      post_ << sk_ << ".setExpression('Constraints[" << index << "]', " << py_str(".Constraints." + name) << ")\n";
    }
  }

  Status add_constraints() {
    for (size_t ci = 0; ci < s_.constraints.size(); ++ci) {
      const Constraint& c = s_.constraints[ci];
      const auto& r = c.refs;
      const double v = s_.constraint_value(c);
      const std::string len = num(v * k_);
      auto bad = [&]() {
        return Error(ErrorKind::InvalidValue, "FreeCAD export: sketch '" + s_.name + "' constraint " +
                                                  std::to_string(ci) + " (" + constraint_kind_name(c.kind) +
                                                  ") has arguments the script cannot express");
      };
      auto is_pt = [&](size_t i) { return i < r.size() && r[i].kind == EntityKind::Point; };
      std::string e;
      switch (c.kind) {
        case ConstraintKind::Coincident:
          if (!is_pt(0) || !is_pt(1)) return bad();
          e = "Sketcher.Constraint('Coincident', " + vr(point(r[0])) + ", " + vr(point(r[1])) + ")";
          break;
        case ConstraintKind::Horizontal:
        case ConstraintKind::Vertical: {
          const char* kind = c.kind == ConstraintKind::Horizontal ? "Horizontal" : "Vertical";
          if (r.size() == 1) e = std::string("Sketcher.Constraint('") + kind + "', " + std::to_string(curve(r[0])) + ")";
          else if (is_pt(0) && is_pt(1))
            e = std::string("Sketcher.Constraint('") + kind + "', " + vr(point(r[0])) + ", " + vr(point(r[1])) + ")";
          else return bad();
          break;
        }
        case ConstraintKind::Parallel:
        case ConstraintKind::Perpendicular:
        case ConstraintKind::Tangent:
        case ConstraintKind::EqualLength:
        case ConstraintKind::EqualRadius: {
          if (r.size() != 2 || is_pt(0) || is_pt(1)) return bad();
          if (c.kind == ConstraintKind::Tangent && tangent_at_.count(ci)) {
            const auto& [va, vb] = tangent_at_.at(ci);
            e = "Sketcher.Constraint('Tangent', " + vr(va) + ", " + vr(vb) + ")";
            break;
          }
          const char* kind = c.kind == ConstraintKind::Parallel        ? "Parallel"
                             : c.kind == ConstraintKind::Perpendicular ? "Perpendicular"
                             : c.kind == ConstraintKind::Tangent       ? "Tangent"
                                                                        : "Equal";
          e = std::string("Sketcher.Constraint('") + kind + "', " + std::to_string(curve(r[0])) + ", " +
              std::to_string(curve(r[1])) + ")";
          break;
        }
        case ConstraintKind::Symmetric:
          if (r.size() != 3 || !is_pt(0) || !is_pt(1) || is_pt(2)) return bad();
          e = "Sketcher.Constraint('Symmetric', " + vr(point(r[0])) + ", " + vr(point(r[1])) + ", " +
              std::to_string(curve(r[2])) + ")";
          break;
        case ConstraintKind::PointOnLine:
        case ConstraintKind::PointOnCircle:
          if (r.size() != 2 || !is_pt(0) || is_pt(1)) return bad();
          e = "Sketcher.Constraint('PointOnObject', " + vr(point(r[0])) + ", " + std::to_string(curve(r[1])) + ")";
          break;
        case ConstraintKind::Midpoint: {
          if (r.size() != 2 || !is_pt(0) || r[1].kind != EntityKind::Line) return bad();
          const int g = curve(r[1]);
          e = "Sketcher.Constraint('Symmetric', " + std::to_string(g) + ", 1, " + std::to_string(g) + ", 2, " +
              vr(point(r[0])) + ")";
          break;
        }
        case ConstraintKind::Distance:
          if (r.size() == 1 && r[0].kind == EntityKind::Line)
            e = "Sketcher.Constraint('Distance', " + std::to_string(curve(r[0])) + ", " + len + ")";
          else if (r.size() == 2 && is_pt(0) && is_pt(1))
            e = "Sketcher.Constraint('Distance', " + vr(point(r[0])) + ", " + vr(point(r[1])) + ", " + len + ")";
          else if (r.size() == 2 && is_pt(0) && r[1].kind == EntityKind::Line)
            e = "Sketcher.Constraint('Distance', " + vr(point(r[0])) + ", " + std::to_string(curve(r[1])) + ", " + len + ")";
          else return bad();
          break;
        case ConstraintKind::Diameter:
        case ConstraintKind::Radius:
          if (r.size() != 1 || is_pt(0)) return bad();
          e = std::string("Sketcher.Constraint('") + (c.kind == ConstraintKind::Diameter ? "Diameter" : "Radius") + "', " +
              std::to_string(curve(r[0])) + ", " + len + ")";
          break;
        case ConstraintKind::Angle:
          if (r.size() != 2 || r[0].kind != EntityKind::Line || r[1].kind != EntityKind::Line) return bad();
        {
          // FreeCAD measures the angle counter-clockwise from the first line's direction to the second's;
          // ours is unsigned. Order the lines so that the solved sketch's CCW angle is the value.
          auto dir = [&](const EntityRef& l) {
            const SketchLine& ln = s_.lines[size_t(l.index)];
            return s_.pos(ln.b) - s_.pos(ln.a);
          };
          const Vec2d d0 = dir(r[0]), d1 = dir(r[1]);
          double ccw = std::atan2(cross(d0, d1), dot(d0, d1));
          if (ccw < 0) ccw += 2 * kPi;
          const double want = v * kPi / 180.0;
          const bool swap = std::fabs(ccw - want) > std::fabs((2 * kPi - ccw) - want);
          e = "Sketcher.Constraint('Angle', " + std::to_string(curve(r[swap ? 1 : 0])) + ", " +
              std::to_string(curve(r[swap ? 0 : 1])) + ", " + num(want) + ")";
        }
          break;
      }
      cons_of_[ci] = cons_;
      emit(e, c.dimension);
    }
    return {};
  }

  // Fixes the anchor point relative to the sketch origin (removes the 2 translation DOF).
  void add_anchor() {
    const PointId a = s_.anchor.valid() ? s_.anchor : PointId(0);
    if (!occ_.count(a.v)) return;
    const VertexRef ref = occ_.at(a.v).front();
    const Vec2d p = local(s_.pos(a));
    for (int axis = 0; axis < 2; ++axis) {
      const double d = axis == 0 ? p.x : p.y;
      const std::string kind = axis == 0 ? "DistanceX" : "DistanceY";
      const std::string name = prefix_ + (axis == 0 ? "anchor_x" : "anchor_y");
      if (d >= 0)
        emit("Sketcher.Constraint('" + kind + "', -1, 1, " + vr(ref) + ", " + num(d) + ")", "");
      else
        emit("Sketcher.Constraint('" + kind + "', " + vr(ref) + ", -1, 1, " + num(-d) + ")", "");
      this->name(cons_ - 1, name);
      anchor_cons_[axis] = cons_ - 1;
    }
  }

  std::map<size_t, int> cons_of_;  // model constraint -> FreeCAD constraint index
  int anchor_cons_[2] = {-1, -1};  // DistanceX / DistanceY of the anchor

 public:
  // What the cross-sketch bindings need (valid after write()).
  int circle_geo(size_t i) const { return circle_geo_.count(i) ? circle_geo_.at(i) : -1; }
  int constraint_index(size_t ci) const { return cons_of_.count(ci) ? cons_of_.at(ci) : -1; }
  int anchor_constraint(int axis) const { return anchor_cons_[axis]; }
  PointId anchor() const { return s_.anchor.valid() ? s_.anchor : PointId(0); }
  Vec2d local_point(Vec2d p) const { return local(p); }
  const std::string& prefix() const { return prefix_; }

 private:
  std::ostringstream& os_;
  std::ostringstream& post_;
  int& cons_;
  std::string sk_;
  const ModelSketch& ms_;
  const Sketch& s_;
  double k_;
  Vec2d t_;
  std::string prefix_;
  int geo_ = 0;
  std::map<int, std::vector<VertexRef>> occ_;
  std::map<size_t, int> line_geo_, arc_geo_, circle_geo_;
  std::map<std::string, bool> named_;
  std::map<size_t, std::pair<VertexRef, VertexRef>> tangent_at_;  // tangent constraint -> shared endpoint
  std::vector<size_t> carried_;       // profile loops carried as built
  std::vector<size_t> unused_loops_;  // sketch loops the profile no longer has
  std::set<std::pair<int, int>> construction_;  // (kind, index) of their curves
};

// World placement of an extrusion's profile plane: columns u, v, axis (rotated), origin at (0, 0, start).
std::string placement(const ParametricModel& m, const ModelExtrusion& e) {
  const auto [au, av] = profile_axes(e.axis);
  auto unit = [](Axis a) {
    Vec3d d;
    d[int(a)] = 1;
    return d;
  };
  // Directions go through the orientation, then the transform's rotation (the input's pose when it
  // was aligned before voxelizing): each sketch stays in its own plane, turned with the part.
  const CanonicalTransform& t = m.transform;
  const Vec3d x = t.direction_to_world(recipe_dir_to_input(unit(au), m.orientation)),
              y = t.direction_to_world(recipe_dir_to_input(unit(av), m.orientation)),
              z = t.direction_to_world(recipe_dir_to_input(unit(e.axis), m.orientation));
  const Vec3d o = model_recipe_to_world(m, profile_point(e.axis, {0, 0}, e.start));
  std::string s = "App.Placement(App.Matrix(";
  for (int r = 0; r < 3; ++r)
    s += num(x[r]) + ", " + num(y[r]) + ", " + num(z[r]) + ", " + num(o[r]) + ", ";
  return s + "0, 0, 0, 1))";
}

// A sketch as written, for the bindings across extrusions.
struct WrittenSketch {
  std::string var, object, prefix;
  size_t extrusion = 0;
  const ModelExtrusion* e = nullptr;
  const ModelSketch* ms = nullptr;
  std::map<size_t, int> circle_geo;  // sketch circle index -> geometry id
  std::map<size_t, int> cons_of;     // model constraint -> FreeCAD constraint index
  int anchor_cons[2] = {-1, -1};
  PointId anchor;
  double k = 1;  // local = t + k * p_sketch
  Vec2d t;
  Vec2d local(Vec2d p) const { return t + p * k; }
};

// A circle loop of a written sketch, with its role (design_intent.h: a boss adds material, a cutter
// removes it).
struct WrittenCircle {
  size_t sketch = 0;  // index into the written sketches
  size_t circle = 0;  // sketch circle index
  Vec2d centre_vox;   // (u, v), voxels
  double r_vox = 0;
  bool boss = false, cutter = false;
};

std::vector<WrittenCircle> written_circles(const std::vector<WrittenSketch>& ws) {
  std::vector<WrittenCircle> out;
  for (size_t i = 0; i < ws.size(); ++i) {
    const ModelSketch& ms = *ws[i].ms;
    if (!sketch_describes_profile(ms)) continue;
    const bool adds = ws[i].e->op == BoolOp::New || ws[i].e->op == BoolOp::Join;
    for (size_t l = 0; l < ms.sketch.loops.size(); ++l) {
      const auto& cs = ms.sketch.loops[l].curves;
      if (cs.size() != 1 || cs[0].kind != EntityKind::Circle) continue;
      const SketchCircle& c = ms.sketch.circle(CircleId(cs[0].index));
      WrittenCircle w;
      w.sketch = i;
      w.circle = size_t(cs[0].index);
      w.centre_vox = ms.translation + ms.sketch.pos(c.center) * ms.scale;
      w.r_vox = c.radius * ms.scale;
      w.boss = l == 0 && adds;
      w.cutter = (l == 0 && ws[i].e->op == BoolOp::Cut) || (l > 0 && adds);
      out.push_back(w);
    }
  }
  return out;
}

// The Diameter / Radius constraint of circle `c` of a sketch, or -1.
int size_constraint(const Sketch& s, size_t c) {
  for (size_t ci = 0; ci < s.constraints.size(); ++ci) {
    const Constraint& k = s.constraints[ci];
    if ((k.kind == ConstraintKind::Diameter || k.kind == ConstraintKind::Radius) && !k.refs.empty() &&
        k.refs[0] == EntityRef(EntityKind::Circle, int32_t(c)))
      return int(ci);
  }
  return -1;
}

std::string plus_mm(double v) {
  if (v == 0) return "";
  return (v > 0 ? " + " : " - ") + num(std::fabs(v)) + " mm";
}

// Circles that coincide exactly across extrusions along one axis (design_intent.h: a bore concentric
// with a boss, a through hole's two circles): the later sketch's anchor follows the earlier circle's
// centre by expressions, and a through hole's later diameter follows the earlier one.
// Binds the size of circle cx of X to that of circle cy of Y: the constraint driving X's diameter (or
// radius) follows Y's by an expression (2 * or / 2 between a diameter and a radius); Y's constraint is
// named first when its dimension has none (`referenced` holds the names added, "<object><name>").
// False, with nothing written, when either size is not a constraint of its own.
bool bind_size(std::ostream& os, const WrittenSketch& X, size_t cx, const WrittenSketch& Y, size_t cy,
               std::set<std::string>& referenced) {
  const int kx = size_constraint(X.ms->sketch, cx), ky = size_constraint(Y.ms->sketch, cy);
  if (kx < 0 || ky < 0 || !X.cons_of.count(size_t(kx)) || !Y.cons_of.count(size_t(ky))) return false;
  const Constraint& ckx = X.ms->sketch.constraints[size_t(kx)];
  const Constraint& cky = Y.ms->sketch.constraints[size_t(ky)];
  std::string name;
  if (!cky.dimension.empty()) {
    name = Y.prefix + identifier(cky.dimension);
  } else {
    name = Y.prefix + "diameter_" + identifier(Y.ms->sketch.entity_name(CircleId(int32_t(cy))));
    if (!referenced.count(Y.object + name)) {
      referenced.insert(Y.object + name);
      os << Y.var << ".renameConstraint(" << Y.cons_of.at(size_t(ky)) << ", " << py_str(name) << ")\n";
    }
  }
  const bool xd = ckx.kind == ConstraintKind::Diameter, yd = cky.kind == ConstraintKind::Diameter;
  std::string expr = Y.object + ".Constraints." + name;
  if (xd && !yd) expr = "2 * " + expr;
  if (!xd && yd) expr = expr + " / 2";
  os << X.var << ".setExpression('Constraints[" << X.cons_of.at(size_t(kx)) << "]', " << py_str(expr) << ")\n";
  return true;
}

std::string cross_bindings(const std::vector<WrittenSketch>& ws, std::set<std::string>& referenced) {
  const std::vector<WrittenCircle> cs = written_circles(ws);
  std::ostringstream os;
  std::set<size_t> bound_anchor;
  for (const WrittenCircle& x : cs) {
    const WrittenSketch& X = ws[x.sketch];
    for (const WrittenCircle& y : cs) {
      const WrittenSketch& Y = ws[y.sketch];
      if (Y.extrusion >= X.extrusion || Y.e->axis != X.e->axis) continue;
      if (!((x.cutter && y.cutter) || (x.cutter && y.boss) || (x.boss && y.cutter))) continue;
      if (norm(x.centre_vox - y.centre_vox) > 1e-6) continue;
      const bool through = x.cutter && y.cutter && std::fabs(x.r_vox - y.r_vox) <= 1e-6;
      const std::string xn = X.ms->sketch.entity_name(CircleId(int32_t(x.circle)));
      const std::string yn = Y.ms->sketch.entity_name(CircleId(int32_t(y.circle)));
      os << "# " << X.object << " circle " << xn << (through ? " and " : " is concentric with ") << Y.object << " circle " << yn
         << (through ? " are one through hole" : "") << "\n";
      // Centre: X's anchor follows Y's circle centre.
      if (bound_anchor.count(x.sketch) || X.anchor_cons[0] < 0 || X.anchor_cons[1] < 0) {
        os << "#   (" << X.object << "'s position already follows another feature: not bound)\n";
      } else {
        bound_anchor.insert(x.sketch);
        const Sketch& ys = Y.ms->sketch;
        const PointId yc = ys.circle(CircleId(int32_t(y.circle))).center;
        const Vec2d cy = Y.local(ys.pos(yc));
        const Sketch& xs = X.ms->sketch;
        const Vec2d ax = X.local(xs.pos(X.anchor)), cx = X.local(xs.pos(xs.circle(CircleId(int32_t(x.circle))).center));
        for (int axis = 0; axis < 2; ++axis) {
          const char* kind = axis == 0 ? "DistanceX" : "DistanceY";
          const double sy = cy[axis] >= 0 ? 1.0 : -1.0, sx = ax[axis] >= 0 ? 1.0 : -1.0;
          std::string ref;
          if (yc == Y.anchor && Y.anchor_cons[axis] >= 0) {
            ref = Y.object + ".Constraints." + Y.prefix + (axis == 0 ? "anchor_x" : "anchor_y");
          } else {
            const std::string name = Y.prefix + "centre_" + identifier(yn) + (axis == 0 ? "_x" : "_y");
            ref = Y.object + ".Constraints." + name;
            if (!referenced.count(Y.object + name)) {
              referenced.insert(Y.object + name);
              const std::string v = std::to_string(Y.circle_geo.at(y.circle)) + ", 3";
              os << "i = " << Y.var << ".addConstraint(Sketcher.Constraint('" << kind << "', "
                 << (sy > 0 ? "-1, 1, " + v : v + ", -1, 1") << ", " << num(std::fabs(cy[axis])) << "))\n"
                 << Y.var << ".setDriving(i, False)\n"
                 << Y.var << ".renameConstraint(i, " << py_str(name) << ")\n";
            }
          }
          // X's anchor (signed) = Y's centre (signed) + (anchor - centre) of X.
          const double off = ax[axis] - cx[axis];
          os << X.var << ".setExpression('Constraints[" << X.anchor_cons[axis] << "]', "
             << py_str((sx * sy > 0 ? "" : "-") + ref + plus_mm(sx * off)) << ")\n";
        }
      }
      // Diameter of a through hole.
      if (through && !bind_size(os, X, x.circle, Y, y.circle, referenced))
        os << "#   (the diameter of " << xn << " is not driven by a constraint of its own: not bound)\n";
      break;  // one source per circle
    }
  }
  const std::string body = os.str();
  if (body.empty()) return body;
  return "\n# Design intent across extrusions: features that are one in the model are bound by expressions, so an\n"
         "# edit of the earlier sketch moves the later one.\n" + body;
}

// Hole features (the extrusions from `first_feature` on, core/infer/hole_features.h): one sketch per
// hole, so holes of one size in one feature are equal by an expression: the first one's diameter drives
// the others'.
std::string equal_hole_bindings(const std::vector<WrittenSketch>& ws, size_t first_feature, std::set<std::string>& referenced) {
  std::ostringstream os;
  for (size_t i = 0; i < ws.size(); ++i) {
    const WrittenSketch& X = ws[i];
    if (X.extrusion < first_feature || X.ms->sketch.circles.size() != 1) continue;
    const double rx = X.ms->sketch.circles[0].radius * X.k;
    for (size_t j = 0; j < i; ++j) {
      const WrittenSketch& Y = ws[j];
      if (Y.extrusion != X.extrusion || Y.ms->sketch.circles.size() != 1) continue;
      const double ry = Y.ms->sketch.circles[0].radius * Y.k;
      if (std::fabs(rx - ry) > 1e-6 * std::max(rx, ry)) continue;
      std::ostringstream bind;
      if (!bind_size(bind, X, 0, Y, 0, referenced)) continue;
      os << "# " << X.object << "'s hole is " << Y.object << "'s size\n" << bind.str();
      break;
    }
  }
  const std::string body = os.str();
  if (body.empty()) return body;
  return "\n# Hole features: holes of one size in one feature are equal; the first one's diameter drives the others.\n" + body;
}

}  // namespace

Expected<std::string> freecad_script(const ParametricModel& m, const FreeCadExportOptions& opt) {
  Status ok = validate_model(m, "FreeCAD export");
  if (!ok) return ok.error();
  const Recipe& rec = m.recipe_row();
  bool has_intersect = false;
  bool several_components = false;
  for (const ModelExtrusion& e : m.extrusions) {
    has_intersect |= e.op == BoolOp::Intersect;
    several_components |= e.sketches.size() > 1 && e.op != BoolOp::Cut;
  }
  // PartDesign bodies hold one solid: an intersection, an extrusion that adds several (possibly
  // disjoint) components, or a result of several solids (a join that does not touch the base, a cut
  // that splits it) goes through Part features instead. A cut of several components is a Pocket each.
  const bool part_design = opt.prefer_part_design && !has_intersect && !several_components && opt.solids <= 1;
  std::ostringstream os;
  os << "# FreeCAD (0.20) script written by prismcad: rebuilds a parametric model as an editable part.\n"
     << "# Recipe " << rec.id << " (" << rec.extrusions_text << (rec.shared_text.empty() ? "" : "; " + rec.shared_text)
     << "): " << rec.meaning << ".\n"
     << "# Run: freecadcmd THIS.py (set PRISMCAD_FCSTD=out.FCStd to save), or open it as a macro in FreeCAD.\n"
     << "# Edit a dimension: open a sketch and change a named constraint (e.g. 'width'), then recompute.\n"
     << "# Units: world units of the model (" << num(m.transform.scale) << " per voxel).\n"
     << "import os\nimport FreeCAD as App\nimport Part\nimport Sketcher\n"
     << (part_design ? "import PartDesign\n" : "") << "V = App.Vector\n"
     << "doc = App.newDocument(" << py_str(identifier(opt.document_name)) << ")\n";
  if (part_design) os << "body = doc.addObject('PartDesign::Body', 'Body')\n";
  std::string prev;
  std::vector<WrittenSketch> written;
  for (size_t i = 0; i < m.extrusions.size(); ++i) {
    const ModelExtrusion& e = m.extrusions[i];
    const double length = (e.end - e.start) * m.transform.scale;
    const bool several = e.sketches.size() > 1;
    os << "\n# Extrusion " << i << ": " << op_name(e.op) << " along " << axis_name(e.axis) << " from " << num(e.start)
       << " to " << num(e.end) << " voxels" << (several ? ", " + std::to_string(e.sketches.size()) + " components" : "")
       << (i >= rec.extrusions.size() ? " (a hole feature: a cut of its own after the recipe's)" : "") << "\n";
    // One sketch per component: the components' regions are united (they may overlap, which one
    // sketch's face maker would read as holes), so each is extruded on its own and the prisms fused.
    std::vector<std::string> prisms;
    for (size_t k = 0; k < e.sketches.size(); ++k) {
      const ModelSketch& ms = e.sketches[k];
      const std::string tag = std::to_string(i) + (several ? "_" + std::to_string(k) : "");
      const std::string sk = "sk" + tag;
      os << sk << " = " << (part_design ? "body.newObject" : "doc.addObject") << "('Sketcher::SketchObject', 'Sketch" << tag
         << "')\n";
      if (part_design) os << sk << ".MapMode = 'Deactivated'\n";
      os << sk << ".Placement = " << placement(m, e) << "\n";
      int geo = 0, cons = 0;
      std::ostringstream post;
      os << "geo, construction, cons = [], [], []\n";
      os << "# component " << k << ": template " << py_str(ms.template_name) << "\n";
      SketchWriter w(os, post, cons, sk, ms, m.transform.scale, several ? "s" + std::to_string(k) + "_" : "");
      Status st = w.write(geo);
      if (!st) return st.error();
      {
        WrittenSketch ws;
        ws.var = sk;
        ws.object = "Sketch" + tag;
        ws.prefix = several ? "s" + std::to_string(k) + "_" : "";
        ws.extrusion = i;
        ws.e = &e;
        ws.ms = &ms;
        for (size_t c = 0; c < ms.sketch.circles.size(); ++c)
          if (w.circle_geo(c) >= 0) ws.circle_geo[c] = w.circle_geo(c);
        for (size_t c = 0; c < ms.sketch.constraints.size(); ++c)
          if (w.constraint_index(c) >= 0) ws.cons_of[c] = w.constraint_index(c);
        ws.anchor_cons[0] = w.anchor_constraint(0);
        ws.anchor_cons[1] = w.anchor_constraint(1);
        ws.anchor = w.anchor();
        ws.k = ms.scale * m.transform.scale;
        ws.t = ms.translation * m.transform.scale;
        written.push_back(std::move(ws));
      }
      os << "for g, c in zip(geo, construction):\n"
         << "    " << sk << ".addGeometry(g, c)\n"
         << sk << ".addConstraint(cons)\n"
         << post.str();
      if (part_design) {
        const std::string f = "f" + tag;
        const bool cut = e.op == BoolOp::Cut;
        os << f << " = body.newObject('PartDesign::" << (cut ? "Pocket" : "Pad") << "', '" << (cut ? "Pocket" : "Pad") << tag
           << "')\n"
           << f << ".Profile = " << sk << "\n"
           << f << ".Type = 'Length'\n"
           << f << ".Length = " << num(length) << "\n";
        if (cut) os << f << ".Reversed = True  # cut along the sketch normal, from the start plane up\n";
        if (e.op == BoolOp::Join || e.op == BoolOp::New) os << f << ".Refine = True\n";
        prev = "body";
      } else {
        const std::string f = "x" + tag;
        os << f << " = doc.addObject('Part::Extrusion', 'Extrusion" << tag << "')\n"
           << f << ".Base = " << sk << "\n"
           << f << ".DirMode = 'Normal'\n"
           << f << ".LengthFwd = " << num(length) << "\n"
           << f << ".Solid = True\n"
           << f << ".FaceMakerClass = 'Part::FaceMakerBullseye'\n";
        prisms.push_back(f);
      }
    }
    if (part_design) continue;
    std::string f = prisms.front();
    if (prisms.size() > 1) {
      f = "u" + std::to_string(i);
      os << f << " = doc.addObject('Part::MultiFuse', 'Components" << i << "')\n" << f << ".Shapes = [";
      for (size_t k = 0; k < prisms.size(); ++k) os << (k ? ", " : "") << prisms[k];
      os << "]\n" << f << ".Refine = True\n";
    }
    if (prev.empty()) {
      prev = f;
    } else {
      const char* type = e.op == BoolOp::Join ? "Fuse" : e.op == BoolOp::Cut ? "Cut" : "Common";
      const std::string b = "b" + std::to_string(i);
      os << b << " = doc.addObject('Part::" << type << "', '" << type << i << "')\n"
         << b << ".Base = " << prev << "\n"
         << b << ".Tool = " << f << "\n"
         << b << ".Refine = True\n";
      prev = b;
    }
  }
  std::set<std::string> referenced;  // reference constraints and names the bindings add
  os << cross_bindings(written, referenced);
  os << equal_hole_bindings(written, rec.extrusions.size(), referenced);
  os << "\nresult = " << prev << "\n";
  if (opt.fillet_radius > 0 && !opt.fillet_points.empty()) {
    os << "\n# Fillets: the convex edges the rounded input shows round (prismcad --fillets). Edit fillet_r and\n"
       << "# recompute; delete the Fillet object for the sharp part.\n"
       << "doc.recompute()\n"
       << "fillet_r = " << num(opt.fillet_radius) << "\n"
       << "fillet_at = [";
    for (size_t k = 0; k < opt.fillet_points.size(); ++k) {
      const Vec3d& p = opt.fillet_points[k];
      os << (k ? ", " : "") << "V(" << num(p.x) << ", " << num(p.y) << ", " << num(p.z) << ")";
    }
    os << "]\n"
       << "fillet_tol = " << num(1e-3 * m.transform.scale) << "\n"
       << "fillet = doc.addObject('Part::Fillet', 'Fillet')\n"
       << "fillet.Base = result\n"
       << "fillet.Edges = [(i + 1, fillet_r, fillet_r) for i, e in enumerate(result.Shape.Edges)\n"
       << "                if min(e.distToShape(Part.Vertex(p))[0] for p in fillet_at) < fillet_tol]\n"
       << "result.Visibility = False\n"
       << "result = fillet\n";
  }
  os << "doc.recompute()\n"
     << "shape = result.Shape\n"
     << "valid = not shape.isNull() and shape.isValid()\n"
     << "print('prismcad: volume %.12g valid %s' % (shape.Volume if valid else 0.0, valid))\n"
     << "if os.environ.get('PRISMCAD_FCSTD'):\n"
     << "    doc.saveAs(os.environ['PRISMCAD_FCSTD'])\n";
  return os.str();
}

Status write_freecad_script(const std::string& path, const ParametricModel& m, const FreeCadExportOptions& opt) {
  Expected<std::string> s = freecad_script(m, opt);
  if (!s) return s.error().context(path);
  return write_file_atomic(path, *s);
}

}  // namespace prismcad
