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
    }
  }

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

}  // namespace

Expected<std::string> freecad_script(const ParametricModel& m, const FreeCadExportOptions& opt) {
  Status ok = validate_model(m, "FreeCAD export");
  if (!ok) return ok.error();
  const Recipe& rec = m.recipe_row();
  bool has_intersect = false;
  bool several_components = false;
  for (const ModelExtrusion& e : m.extrusions) {
    has_intersect |= e.op == BoolOp::Intersect;
    several_components |= e.sketches.size() > 1;
  }
  // PartDesign bodies hold one solid: an intersection, an extrusion with several (possibly disjoint)
  // components, or a result of several solids (a join that does not touch the base, a cut that splits
  // it) goes through Part features instead.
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
  for (size_t i = 0; i < m.extrusions.size(); ++i) {
    const ModelExtrusion& e = m.extrusions[i];
    const double length = (e.end - e.start) * m.transform.scale;
    const bool several = e.sketches.size() > 1;
    os << "\n# Extrusion " << i << ": " << op_name(e.op) << " along " << axis_name(e.axis) << " from " << num(e.start)
       << " to " << num(e.end) << " voxels" << (several ? ", " + std::to_string(e.sketches.size()) + " components" : "")
       << "\n";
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
