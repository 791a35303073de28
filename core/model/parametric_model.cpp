// ParametricModel helpers: validation against the recipe, frames, equality. See parametric_model.h.

#include "core/model/parametric_model.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/sketch/sketch_json.h"

namespace prismcad {

Profile ModelSketch::placed_profile() const { return transform_profile(profile, translation, scale); }

Vec3d profile_point(Axis axis, Vec2d uv, double w) {
  const auto [au, av] = profile_axes(axis);
  Vec3d p;
  p[int(au)] = uv.x;
  p[int(av)] = uv.y;
  p[int(axis)] = w;
  return p;
}

Vec3d model_recipe_to_world(const ParametricModel& m, const Vec3d& p_recipe) {
  return m.transform.to_world(recipe_point_to_input(p_recipe, m.orientation, m.grid_size));
}

namespace {

bool finite2(Vec2d v) { return std::isfinite(v.x) && std::isfinite(v.y); }

bool curve_finite(const Curve2& c) {
  return finite2(c.a) && finite2(c.b) && finite2(c.center) && std::isfinite(c.radius) && std::isfinite(c.angle0) &&
         std::isfinite(c.sweep);
}

}  // namespace

Status hole_features_follow_recipe(const ParametricModel& m, const std::string& source) {
  if (m.recipe < 0 || m.recipe >= recipe_count()) return Error(ErrorKind::InvalidValue, source + ": recipe out of range");
  const Recipe& r = m.recipe_row();
  if (m.extrusions.size() < size_t(r.num_extrusions()))
    return Error(ErrorKind::InvalidValue, source + ": " + std::to_string(m.extrusions.size()) + " extrusions for recipe " + r.id + " of " +
                                              std::to_string(r.num_extrusions()));
  for (size_t i = size_t(r.num_extrusions()); i < m.extrusions.size(); ++i)
    if (m.extrusions[i].op != BoolOp::Cut)
      return Error(ErrorKind::InvalidValue, source + ": extrusion " + std::to_string(i) + " follows recipe " + r.id +
                                                "'s extrusions and is not a cut (a hole feature)");
  return {};
}

Status validate_model(const ParametricModel& m, const std::string& source, const ModelValidateOptions& opt) {
  auto fail = [&](const std::string& what) { return Error(ErrorKind::InvalidValue, source + ": " + what); };
  if (m.recipe < 0 || m.recipe >= recipe_count())
    return fail("recipe: index " + std::to_string(m.recipe) + " is not in 0.." + std::to_string(recipe_count() - 1));
  const Recipe& r = recipe_at(m.recipe);
  {
    bool seen[3] = {false, false, false};
    for (int a = 0; a < 3; ++a) {
      const int s = m.orientation.src[size_t(a)];
      if (s < 0 || s > 2 || seen[s]) return fail("orientation: src is not a permutation of {0, 1, 2}");
      seen[s] = true;
    }
    if (orientation_determinant(m.orientation) != 1)
      return fail("orientation: '" + m.orientation.name() + "' is a mirror (determinant -1); only rotations are allowed");
  }
  if (!(m.grid_size > 0) || !std::isfinite(m.grid_size)) return fail("grid_size: must be a positive number");
  if (!(m.transform.scale > 0) || !std::isfinite(m.transform.scale))
    return fail("transform.scale: must be positive and finite (got " + std::to_string(m.transform.scale) + ")");
  if (!std::isfinite(m.transform.offset.x) || !std::isfinite(m.transform.offset.y) ||
      !std::isfinite(m.transform.offset.z))
    return fail("transform.offset: not finite");
  if (!m.transform.axis_aligned()) {
    const Mat3d& q = m.transform.rotation;
    for (double v : q.m)
      if (!std::isfinite(v)) return fail("transform.rotation: not finite");
    const Mat3d qtq = q.transposed() * q;
    double worst = 0;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(qtq(r, c) - (r == c ? 1.0 : 0.0)));
    if (worst > 1e-6) return fail("transform.rotation: not orthonormal (|R^T R - I| = " + std::to_string(worst) + ")");
    if (!(q.determinant() > 0)) return fail("transform.rotation: a mirror (determinant -1); only rotations are allowed");
  }
  if (m.extrusions.size() < size_t(r.num_extrusions()))
    return fail(std::string("extrusions: recipe ") + r.id + " has " + std::to_string(r.num_extrusions()) +
                " extrusions, the model " + std::to_string(m.extrusions.size()));
  for (size_t i = 0; i < m.extrusions.size(); ++i) {
    const ModelExtrusion& e = m.extrusions[i];
    const std::string at = "extrusions[" + std::to_string(i) + "]";
    if (i < r.extrusions.size()) {
      const ExtrusionSpec& spec = r.extrusions[i];
      if (e.axis != spec.axis)
        return fail(at + ".axis: recipe " + std::string(1, r.id) + " extrudes along " + axis_name(spec.axis) +
                    ", the model along " + axis_name(e.axis));
      if (e.op != spec.op)
        return fail(at + ".op: recipe " + std::string(1, r.id) + " has '" + op_name(spec.op) + "', the model '" +
                    op_name(e.op) + "'");
    } else {
      if (int(e.axis) < 0 || int(e.axis) > 2) return fail(at + ".axis: not 0, 1 or 2");
      if (e.op != BoolOp::Cut)
        return fail(at + ".op: recipe " + std::string(1, r.id) + " has " + std::to_string(r.num_extrusions()) +
                    (r.num_extrusions() == 1 ? " extrusion" : " extrusions") +
                    "; an extrusion after the recipe's is a hole feature, a cut, not '" + op_name(e.op) + "'");
    }
    if (!std::isfinite(e.start) || !std::isfinite(e.end) || !(e.start < e.end))
      return fail(at + ": start (" + std::to_string(e.start) + ") must be below end (" + std::to_string(e.end) + ")");
    if (e.sketches.empty()) return fail(at + ".sketches: an extrusion needs at least one sketch");
    for (size_t k = 0; k < e.sketches.size(); ++k) {
      const ModelSketch& s = e.sketches[k];
      const std::string sat = at + ".sketches[" + std::to_string(k) + "]";
      if (!(s.scale > 0) || !std::isfinite(s.scale)) return fail(sat + ".scale: must be positive and finite");
      if (!finite2(s.translation)) return fail(sat + ".translation: not finite");
      if (opt.check_profiles) {
        if (s.profile.loops.empty()) return fail(sat + ".profile: no loop");
        for (size_t l = 0; l < s.profile.loops.size(); ++l) {
          if (s.profile.loops[l].empty())
            return fail(sat + ".profile.loops[" + std::to_string(l) + "]: empty loop");
          for (const Curve2& c : s.profile.loops[l])
            if (!curve_finite(c)) return fail(sat + ".profile.loops[" + std::to_string(l) + "]: a curve is not finite");
        }
      }
    }
  }
  // Shared planes: every (extrusion, side) that reads the same envelope array is the same plane.
  for (int a = 0; a < r.num_arrays(); ++a) {
    double first = 0;
    std::string first_name;
    for (size_t i = 0; i < r.extrusions.size(); ++i)
      for (int side = 0; side < 2; ++side) {
        const PlaneRef& ref = side == 0 ? r.extrusions[i].start : r.extrusions[i].end;
        if (ref.array != a) continue;
        const double w = side == 0 ? m.extrusions[i].start : m.extrusions[i].end;
        const std::string name = std::string(side == 0 ? "S" : "E") + std::to_string(i);
        if (first_name.empty()) {
          first = w;
          first_name = name;
        } else if (std::fabs(w - first) > opt.shared_plane_tolerance) {
          return fail(std::string("recipe ") + r.id + " shares plane " + name + "=" + first_name + " but " + name +
                      " = " + std::to_string(w) + " and " + first_name + " = " + std::to_string(first));
        }
      }
  }
  return {};
}

namespace {

bool bits_equal(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }
bool v2_equal(Vec2d a, Vec2d b) { return bits_equal(a.x, b.x) && bits_equal(a.y, b.y); }

bool curves_equal(const Curve2& a, const Curve2& b) {
  return a.kind == b.kind && v2_equal(a.a, b.a) && v2_equal(a.b, b.b) && v2_equal(a.center, b.center) &&
         bits_equal(a.radius, b.radius) && bits_equal(a.angle0, b.angle0) && bits_equal(a.sweep, b.sweep);
}

bool profiles_equal(const Profile& a, const Profile& b) {
  if (a.loops.size() != b.loops.size()) return false;
  for (size_t l = 0; l < a.loops.size(); ++l) {
    if (a.loops[l].size() != b.loops[l].size()) return false;
    for (size_t c = 0; c < a.loops[l].size(); ++c)
      if (!curves_equal(a.loops[l][c], b.loops[l][c])) return false;
  }
  return true;
}

bool sketches_model_equal(const ModelSketch& a, const ModelSketch& b) {
  if (a.template_name != b.template_name || a.parameters.size() != b.parameters.size()) return false;
  for (size_t i = 0; i < a.parameters.size(); ++i)
    if (a.parameters[i].first != b.parameters[i].first || !bits_equal(a.parameters[i].second, b.parameters[i].second))
      return false;
  return sketches_equal(a.sketch, b.sketch) && profiles_equal(a.profile, b.profile) &&
         v2_equal(a.translation, b.translation) && bits_equal(a.scale, b.scale) && bits_equal(a.fitted_iou, b.fitted_iou);
}

}  // namespace

bool models_equal(const ParametricModel& a, const ParametricModel& b) {
  if (a.recipe != b.recipe || !(a.orientation == b.orientation) || !bits_equal(a.grid_size, b.grid_size) ||
      !bits_equal(a.transform.scale, b.transform.scale) || !bits_equal(a.transform.offset.x, b.transform.offset.x) ||
      !bits_equal(a.transform.offset.y, b.transform.offset.y) || !bits_equal(a.transform.offset.z, b.transform.offset.z) ||
      !std::equal(a.transform.rotation.m.begin(), a.transform.rotation.m.end(), b.transform.rotation.m.begin(),
                  [](double x, double y) { return bits_equal(x, y); }) ||
      a.extrusions.size() != b.extrusions.size())
    return false;
  for (size_t i = 0; i < a.extrusions.size(); ++i) {
    const ModelExtrusion& x = a.extrusions[i];
    const ModelExtrusion& y = b.extrusions[i];
    if (x.axis != y.axis || x.op != y.op || !bits_equal(x.start, y.start) || !bits_equal(x.end, y.end) ||
        x.sketches.size() != y.sketches.size())
      return false;
    for (size_t k = 0; k < x.sketches.size(); ++k)
      if (!sketches_model_equal(x.sketches[k], y.sketches[k])) return false;
  }
  return true;
}

Expected<ModelSketch> make_model_sketch(const Sketch& solved, Vec2d translation, double scale, double fitted_iou) {
  ModelSketch ms;
  ms.template_name = solved.name;
  for (const Dimension& d : solved.dimensions) ms.parameters.emplace_back(d.name, d.value);
  ms.sketch = solved;
  Expected<Profile> p = sketch_profile(solved);
  if (!p) return p.error().context("sketch '" + solved.name + "'");
  ms.profile = std::move(*p);
  ms.translation = translation;
  ms.scale = scale;
  ms.fitted_iou = fitted_iou;
  return ms;
}

}  // namespace prismcad
