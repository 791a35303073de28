// JSON reading and writing of ParametricModel. See model_json.h and core/model/README.md.

#include "core/model/model_json.h"

#include <nlohmann/json.hpp>

#include "core/common/atomic_file.h"
#include "core/sketch/sketch_json.h"

namespace prismcad {

using nlohmann::json;

namespace {

constexpr const char* kFormat = "prismcad.parametric_model";
constexpr int kVersion = 1;

json vec2(Vec2d v) { return json::array({v.x, v.y}); }

json curve_to_json(const Curve2& c) {
  json j;
  j["kind"] = int(c.kind);
  if (c.kind == CurveKind::Line) {
    j["a"] = vec2(c.a);
    j["b"] = vec2(c.b);
  } else {
    j["center"] = vec2(c.center);
    j["radius"] = c.radius;
    j["angle0"] = c.angle0;  // also for circles: a reversed (clockwise) circle starts at 2 pi
    j["sweep"] = c.sweep;
  }
  return j;
}

// Field access with errors that name the source and the JSON path.
struct Reader {
  std::string source;
  Error fail(const std::string& path, const std::string& what) const {
    return Error(ErrorKind::Format, source + ": " + path + ": " + what);
  }
  Expected<const json*> field(const json& obj, const std::string& path, const char* key) const {
    if (!obj.is_object()) return fail(path, "expected an object");
    auto it = obj.find(key);
    if (it == obj.end()) return fail(path.empty() ? key : path + "." + key, "missing");
    return &*it;
  }
  Expected<double> number(const json& obj, const std::string& path, const char* key) const {
    auto f = field(obj, path, key);
    if (!f) return f.error();
    if (!(*f)->is_number()) return fail(path.empty() ? key : path + "." + key, "expected a number");
    return (*f)->get<double>();
  }
  Expected<int> integer(const json& obj, const std::string& path, const char* key) const {
    auto f = field(obj, path, key);
    if (!f) return f.error();
    if (!(*f)->is_number_integer()) return fail(path.empty() ? key : path + "." + key, "expected an integer");
    return (*f)->get<int>();
  }
  Expected<std::string> string(const json& obj, const std::string& path, const char* key) const {
    auto f = field(obj, path, key);
    if (!f) return f.error();
    if (!(*f)->is_string()) return fail(path.empty() ? key : path + "." + key, "expected a string");
    return (*f)->get<std::string>();
  }
  Expected<const json*> array(const json& obj, const std::string& path, const char* key) const {
    auto f = field(obj, path, key);
    if (!f) return f.error();
    if (!(*f)->is_array()) return fail(path.empty() ? key : path + "." + key, "expected an array");
    return *f;
  }
  Expected<Vec2d> v2(const json& obj, const std::string& path, const char* key) const {
    auto f = array(obj, path, key);
    if (!f) return f.error();
    const json& a = **f;
    if (a.size() != 2 || !a[0].is_number() || !a[1].is_number())
      return fail(path + "." + key, "expected [x, y] numbers");
    return Vec2d{a[0].get<double>(), a[1].get<double>()};
  }
};

#define PC_TRY(var, expr)            \
  auto var##_e = (expr);             \
  if (!var##_e) return var##_e.error(); \
  auto var = std::move(*var##_e)

Expected<Curve2> curve_from_json(const Reader& r, const json& j, const std::string& path) {
  PC_TRY(kind, r.integer(j, path, "kind"));
  if (kind == int(CurveKind::Line)) {
    PC_TRY(a, r.v2(j, path, "a"));
    PC_TRY(b, r.v2(j, path, "b"));
    return Curve2::line(a, b);
  }
  if (kind != int(CurveKind::Arc) && kind != int(CurveKind::Circle))
    return r.fail(path + ".kind", "unknown curve kind " + std::to_string(kind) + " (1 line, 2 arc, 3 circle)");
  PC_TRY(center, r.v2(j, path, "center"));
  PC_TRY(radius, r.number(j, path, "radius"));
  PC_TRY(sweep, r.number(j, path, "sweep"));
  if (!(radius > 0)) return r.fail(path + ".radius", "must be positive");
  PC_TRY(angle0, r.number(j, path, "angle0"));
  if (kind == int(CurveKind::Circle)) {
    Curve2 c = Curve2::circle(center, radius, sweep > 0);
    c.angle0 = angle0;
    c.sweep = sweep;
    return c;
  }
  return Curve2::arc(center, radius, angle0, sweep);
}

Expected<ModelSketch> sketch_entry_from_json(const Reader& r, const json& j, const std::string& path) {
  ModelSketch s;
  PC_TRY(name, r.string(j, path, "template"));
  s.template_name = name;
  PC_TRY(params, r.array(j, path, "parameters"));
  for (size_t i = 0; i < params->size(); ++i) {
    const std::string pp = path + ".parameters[" + std::to_string(i) + "]";
    PC_TRY(pn, r.string((*params)[i], pp, "name"));
    PC_TRY(pv, r.number((*params)[i], pp, "value"));
    s.parameters.emplace_back(pn, pv);
  }
  PC_TRY(placement, r.field(j, path, "placement"));
  PC_TRY(tr, r.v2(*placement, path + ".placement", "translation"));
  PC_TRY(sc, r.number(*placement, path + ".placement", "scale"));
  s.translation = tr;
  s.scale = sc;
  PC_TRY(iou, r.number(j, path, "fitted_iou"));
  s.fitted_iou = iou;
  PC_TRY(sk, r.field(j, path, "sketch"));
  Expected<Sketch> sketch = sketch_from_json(*sk, r.source + ": " + path + ".sketch");
  if (!sketch) return sketch.error();
  s.sketch = std::move(*sketch);
  PC_TRY(loops, r.array(j, path, "profile"));
  for (size_t l = 0; l < loops->size(); ++l) {
    const std::string lp = path + ".profile[" + std::to_string(l) + "]";
    const json& lj = (*loops)[l];
    if (!lj.is_array()) return r.fail(lp, "expected an array of curves");
    Loop2 loop;
    for (size_t c = 0; c < lj.size(); ++c) {
      PC_TRY(curve, curve_from_json(r, lj[c], lp + "[" + std::to_string(c) + "]"));
      loop.push_back(curve);
    }
    s.profile.loops.push_back(std::move(loop));
  }
  return s;
}

Expected<ParametricModel> parse_model(const Reader& r, const json& j) {
  if (!j.is_object()) return r.fail("(top level)", "expected a JSON object");
  PC_TRY(format, r.string(j, "", "format"));
  if (format != kFormat) return r.fail("format", "is '" + format + "', expected '" + kFormat + "'");
  PC_TRY(version, r.integer(j, "", "version"));
  if (version != kVersion)
    return r.fail("version", "version " + std::to_string(version) + " is not supported (this build reads 1)");
  ParametricModel m;
  PC_TRY(recipe, r.field(j, "", "recipe"));
  PC_TRY(index, r.integer(*recipe, "recipe", "index"));
  if (index < 0 || index >= recipe_count())
    return r.fail("recipe.index", std::to_string(index) + " is not in 0.." + std::to_string(recipe_count() - 1));
  m.recipe = index;
  if (recipe->contains("id")) {
    PC_TRY(id, r.string(*recipe, "recipe", "id"));
    if (id != std::string(1, recipe_at(index).id))
      return r.fail("recipe.id", "'" + id + "' does not match index " + std::to_string(index) + " (recipe " +
                                     std::string(1, recipe_at(index).id) + ")");
  }
  PC_TRY(orient, r.field(j, "", "orientation"));
  PC_TRY(src, r.array(*orient, "orientation", "src"));
  PC_TRY(flip, r.array(*orient, "orientation", "flip"));
  if (src->size() != 3 || flip->size() != 3) return r.fail("orientation", "src and flip need 3 entries each");
  for (int a = 0; a < 3; ++a) {
    if (!(*src)[size_t(a)].is_number_integer()) return r.fail("orientation.src", "expected integers");
    if (!(*flip)[size_t(a)].is_boolean()) return r.fail("orientation.flip", "expected booleans");
    m.orientation.src[size_t(a)] = (*src)[size_t(a)].get<int>();
    m.orientation.flip[size_t(a)] = (*flip)[size_t(a)].get<bool>();
  }
  PC_TRY(grid, r.number(j, "", "grid_size"));
  m.grid_size = grid;
  PC_TRY(tf, r.field(j, "", "transform"));
  PC_TRY(offset, r.array(*tf, "transform", "offset"));
  if (offset->size() != 3) return r.fail("transform.offset", "expected [x, y, z]");
  for (int a = 0; a < 3; ++a) {
    if (!(*offset)[size_t(a)].is_number()) return r.fail("transform.offset", "expected numbers");
    m.transform.offset[a] = (*offset)[size_t(a)].get<double>();
  }
  PC_TRY(tscale, r.number(*tf, "transform", "scale"));
  m.transform.scale = tscale;
  if (tf->contains("rotation")) {  // written only when not the identity (an aligned input)
    PC_TRY(rot, r.array(*tf, "transform", "rotation"));
    if (rot->size() != 9) return r.fail("transform.rotation", "expected 9 numbers (row-major 3x3)");
    for (size_t k = 0; k < 9; ++k) {
      if (!(*rot)[k].is_number()) return r.fail("transform.rotation", "expected numbers");
      m.transform.rotation.m[k] = (*rot)[k].get<double>();
    }
  }
  PC_TRY(exts, r.array(j, "", "extrusions"));
  for (size_t i = 0; i < exts->size(); ++i) {
    const json& ej = (*exts)[i];
    const std::string p = "extrusions[" + std::to_string(i) + "]";
    ModelExtrusion e;
    PC_TRY(axis, r.field(ej, p, "axis"));
    if (axis->is_number_integer()) {
      const int a = axis->get<int>();
      if (a < 0 || a > 2) return r.fail(p + ".axis", std::to_string(a) + " is not 0 (x), 1 (y) or 2 (z)");
      e.axis = Axis(a);
    } else {
      Expected<Axis> a = axis->is_string() ? parse_axis(axis->get<std::string>()) : Expected<Axis>(Error("not a string"));
      if (!a) return r.fail(p + ".axis", "expected 0, 1, 2 or x, y, z");
      e.axis = *a;
    }
    PC_TRY(op, r.field(ej, p, "op"));
    if (op->is_number_integer()) {
      const int o = op->get<int>();
      if (o < 0 || o > 3) return r.fail(p + ".op", std::to_string(o) + " is not 0 (new), 1 (join), 2 (cut) or 3 (intersect)");
      e.op = BoolOp(o);
    } else {
      Expected<BoolOp> o = op->is_string() ? parse_op(op->get<std::string>()) : Expected<BoolOp>(Error("not a string"));
      if (!o) return r.fail(p + ".op", "expected 0..3 or new, join, cut, intersect");
      e.op = *o;
    }
    PC_TRY(start, r.number(ej, p, "start"));
    PC_TRY(end, r.number(ej, p, "end"));
    e.start = start;
    e.end = end;
    PC_TRY(sks, r.array(ej, p, "sketches"));
    for (size_t k = 0; k < sks->size(); ++k) {
      PC_TRY(s, sketch_entry_from_json(r, (*sks)[k], p + ".sketches[" + std::to_string(k) + "]"));
      e.sketches.push_back(std::move(s));
    }
    m.extrusions.push_back(std::move(e));
  }
  Status ok = validate_model(m, r.source);
  if (!ok) return ok.error();
  return m;
}

}  // namespace

json model_to_json(const ParametricModel& m) {
  json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  const Recipe& rec = recipe_at(m.recipe < 0 || m.recipe >= recipe_count() ? 0 : m.recipe);
  j["recipe"] = {{"index", m.recipe}, {"id", std::string(1, rec.id)}};
  j["orientation"] = {{"src", m.orientation.src},
                      {"flip", {bool(m.orientation.flip[0]), bool(m.orientation.flip[1]), bool(m.orientation.flip[2])}},
                      {"name", m.orientation.name()}};
  j["grid_size"] = m.grid_size;
  j["transform"] = {{"offset", {m.transform.offset.x, m.transform.offset.y, m.transform.offset.z}},
                    {"scale", m.transform.scale}};
  if (!m.transform.axis_aligned()) j["transform"]["rotation"] = m.transform.rotation.m;
  json exts = json::array();
  for (const ModelExtrusion& e : m.extrusions) {
    json ej;
    ej["axis"] = int(e.axis);
    ej["op"] = int(e.op);
    ej["start"] = e.start;
    ej["end"] = e.end;
    json sks = json::array();
    for (const ModelSketch& s : e.sketches) {
      json sj;
      sj["template"] = s.template_name;
      json params = json::array();
      for (const auto& [name, value] : s.parameters) params.push_back({{"name", name}, {"value", value}});
      sj["parameters"] = params;
      sj["placement"] = {{"translation", vec2(s.translation)}, {"scale", s.scale}};
      sj["fitted_iou"] = s.fitted_iou;
      sj["sketch"] = sketch_to_json(s.sketch);
      json loops = json::array();
      for (const Loop2& loop : s.profile.loops) {
        json lj = json::array();
        for (const Curve2& c : loop) lj.push_back(curve_to_json(c));
        loops.push_back(lj);
      }
      sj["profile"] = loops;
      sks.push_back(sj);
    }
    ej["sketches"] = sks;
    exts.push_back(ej);
  }
  j["extrusions"] = exts;
  return j;
}

Expected<ParametricModel> model_from_json(const json& j, const std::string& source) {
  return parse_model(Reader{source}, j);
}

std::string model_to_json_text(const ParametricModel& m, bool pretty) {
  return model_to_json(m).dump(pretty ? 1 : -1) + (pretty ? "\n" : "");
}

Expected<ParametricModel> model_from_json_text(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    return Error(ErrorKind::Format, source + ": not valid JSON: " + e.what());
  }
  return model_from_json(j, source);
}

Expected<ParametricModel> read_model_file(const std::string& path) {
  Expected<std::string> bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  return model_from_json_text(*bytes, path);
}

Status write_model_file(const std::string& path, const ParametricModel& m) {
  return write_file_atomic(path, model_to_json_text(m));
}

}  // namespace prismcad
