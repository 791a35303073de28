// FreeCAD Python script export of a ParametricModel. See freecad_export.h.

#include "core/cad/freecad_export.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "core/common/atomic_file.h"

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
  SketchWriter(std::ostringstream& os, const std::string& sk, const ModelSketch& ms, double world_scale,
               const std::string& prefix)
      : os_(os), sk_(sk), s_(ms.sketch), k_(ms.scale * world_scale), t_(ms.translation * world_scale),
        prefix_(prefix) {}

  Status write(int& geo_count) {
    geo_ = geo_count;
    add_geometry();
    add_coincidences();
    Status st = add_constraints();
    if (!st) return st;
    add_anchor();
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

  void add_geometry() {
    auto note = [&](PointId p, int pos) { occ_[p.v].push_back({geo_, pos}); };
    for (size_t i = 0; i < s_.lines.size(); ++i) {
      const SketchLine& l = s_.lines[i];
      os_ << sk_ << ".addGeometry(Part.LineSegment(" << vec(s_.pos(l.a)) << ", " << vec(s_.pos(l.b)) << "), "
          << cons_flag(l.construction) << ")  # " << s_.entity_name(LineId(int32_t(i))) << "\n";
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
      os_ << sk_ << ".addGeometry(Part.ArcOfCircle(Part.Circle(" << vec(c) << ", V(0, 0, 1), " << num(r) << "), "
          << num(a0) << ", " << num(a1) << "), " << cons_flag(a.construction) << ")  # "
          << s_.entity_name(ArcId(int32_t(i))) << "\n";
      arc_geo_[i] = geo_;
      note(a.start, 1);
      note(a.end, 2);
      note(a.center, 3);
      ++geo_;
    }
    for (size_t i = 0; i < s_.circles.size(); ++i) {
      const SketchCircle& c = s_.circles[i];
      os_ << sk_ << ".addGeometry(Part.Circle(" << vec(s_.pos(c.center)) << ", V(0, 0, 1), " << num(c.radius * k_)
          << "), " << cons_flag(c.construction) << ")  # " << s_.entity_name(CircleId(int32_t(i))) << "\n";
      circle_geo_[i] = geo_;
      note(c.center, 3);
      ++geo_;
    }
    for (size_t i = 0; i < s_.points.size(); ++i) {
      if (occ_.count(int(i))) continue;  // a free point: a construction point geometry
      os_ << sk_ << ".addGeometry(Part.Point(" << vec(s_.points[i].p) << "), True)  # "
          << s_.entity_name(PointId(int32_t(i))) << "\n";
      occ_[int(i)].push_back({geo_, 1});
      ++geo_;
    }
  }

  void add_coincidences() {
    for (const auto& [p, refs] : occ_)
      for (size_t j = 1; j < refs.size(); ++j)
        emit("Sketcher.Constraint('Coincident', " + vr(refs[0]) + ", " + vr(refs[j]) + ")", "");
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
  void emit(const std::string& expr, const std::string& dimension) {
    os_ << "c = " << sk_ << ".addConstraint(" << expr << ")\n";
    if (dimension.empty()) return;
    const std::string name = prefix_ + identifier(dimension);
    auto it = named_.find(name);
    if (it == named_.end()) {
      os_ << sk_ << ".renameConstraint(c, " << py_str(name) << ")\n";
      named_[name] = true;
    } else {
      os_ << sk_ << ".setExpression('Constraints[' + str(c) + ']', " << py_str("." + std::string("Constraints.") + name)
          << ")\n";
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
          e = "Sketcher.Constraint('Angle', " + std::to_string(curve(r[0])) + ", " + std::to_string(curve(r[1])) + ", " +
              num(v * kPi / 180.0) + ")";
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
        os_ << "c = " << sk_ << ".addConstraint(Sketcher.Constraint('" << kind << "', -1, 1, " << vr(ref) << ", " << num(d) << "))\n";
      else
        os_ << "c = " << sk_ << ".addConstraint(Sketcher.Constraint('" << kind << "', " << vr(ref) << ", -1, 1, " << num(-d) << "))\n";
      os_ << sk_ << ".renameConstraint(c, " << py_str(name) << ")\n";
    }
  }

  std::ostringstream& os_;
  std::string sk_;
  const Sketch& s_;
  double k_;
  Vec2d t_;
  std::string prefix_;
  int geo_ = 0;
  std::map<int, std::vector<VertexRef>> occ_;
  std::map<size_t, int> line_geo_, arc_geo_, circle_geo_;
  std::map<std::string, bool> named_;
};

// World placement of an extrusion's profile plane: columns u, v, axis (rotated), origin at (0, 0, start).
std::string placement(const ParametricModel& m, const ModelExtrusion& e) {
  const auto [au, av] = profile_axes(e.axis);
  auto unit = [](Axis a) {
    Vec3d d;
    d[int(a)] = 1;
    return d;
  };
  const Vec3d x = recipe_dir_to_input(unit(au), m.orientation), y = recipe_dir_to_input(unit(av), m.orientation),
              z = recipe_dir_to_input(unit(e.axis), m.orientation);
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
  for (const ModelExtrusion& e : m.extrusions) has_intersect |= e.op == BoolOp::Intersect;
  const bool part_design = opt.prefer_part_design && !has_intersect;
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
    const std::string sk = "sk" + std::to_string(i);
    const double length = (e.end - e.start) * m.transform.scale;
    os << "\n# Extrusion " << i << ": " << op_name(e.op) << " along " << axis_name(e.axis) << " from " << num(e.start)
       << " to " << num(e.end) << " voxels\n";
    os << sk << " = " << (part_design ? "body.newObject" : "doc.addObject") << "('Sketcher::SketchObject', 'Sketch"
       << i << "')\n";
    if (part_design) os << sk << ".MapMode = 'Deactivated'\n";
    os << sk << ".Placement = " << placement(m, e) << "\n";
    int geo = 0;
    for (size_t k = 0; k < e.sketches.size(); ++k) {
      const ModelSketch& ms = e.sketches[k];
      os << "# component " << k << ": template " << py_str(ms.template_name) << "\n";
      SketchWriter w(os, sk, ms, m.transform.scale, e.sketches.size() > 1 ? "s" + std::to_string(k) + "_" : "");
      Status st = w.write(geo);
      if (!st) return st.error();
    }
    const std::string f = "f" + std::to_string(i);
    if (part_design) {
      const bool cut = e.op == BoolOp::Cut;
      os << f << " = body.newObject('PartDesign::" << (cut ? "Pocket" : "Pad") << "', '" << (cut ? "Pocket" : "Pad") << i
         << "')\n"
         << f << ".Profile = " << sk << "\n"
         << f << ".Type = 'Length'\n"
         << f << ".Length = " << num(length) << "\n";
      if (cut) os << f << ".Reversed = True  # cut along the sketch normal, from the start plane up\n";
      if (e.op == BoolOp::Join || e.op == BoolOp::New) os << f << ".Refine = True\n";
      prev = "body";
    } else {
      os << f << " = doc.addObject('Part::Extrusion', 'Extrusion" << i << "')\n"
         << f << ".Base = " << sk << "\n"
         << f << ".DirMode = 'Normal'\n"
         << f << ".LengthFwd = " << num(length) << "\n"
         << f << ".Solid = True\n"
         << f << ".FaceMakerClass = 'Part::FaceMakerBullseye'\n";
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
  }
  os << "\nresult = " << prev << "\n"
     << "doc.recompute()\n"
     << "shape = result.Shape\n"
     << "print('prismcad: volume %.12g valid %s' % (shape.Volume, shape.isValid()))\n"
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
