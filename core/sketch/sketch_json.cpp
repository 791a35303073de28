#include "core/sketch/sketch_json.h"

#include <nlohmann/json.hpp>

#include "core/common/atomic_file.h"

namespace prismcad {

using nlohmann::json;

json sketch_to_json(const Sketch& s) {
  json j;
  j["format"] = "prismcad.sketch";
  j["version"] = 1;
  j["name"] = s.name;
  j["family"] = s.family;
  j["description"] = s.description;
  j["free_dof"] = s.free_dof;
  if (s.anchor.valid()) j["anchor"] = s.entity_name(s.anchor);
  json pts = json::array();
  for (size_t i = 0; i < s.points.size(); ++i)
    pts.push_back({s.entity_name(PointId(int32_t(i))), s.points[i].p.x, s.points[i].p.y});
  j["points"] = pts;
  json lines = json::array();
  for (size_t i = 0; i < s.lines.size(); ++i) {
    const auto& l = s.lines[i];
    json e = {s.entity_name(LineId(int32_t(i))), s.entity_name(l.a), s.entity_name(l.b)};
    if (l.construction) e.push_back("construction");
    lines.push_back(e);
  }
  j["lines"] = lines;
  json arcs = json::array();
  for (size_t i = 0; i < s.arcs.size(); ++i) {
    const auto& a = s.arcs[i];
    json e = {s.entity_name(ArcId(int32_t(i))), s.entity_name(a.center), s.entity_name(a.start), s.entity_name(a.end)};
    if (a.construction) e.push_back("construction");
    arcs.push_back(e);
  }
  j["arcs"] = arcs;
  json circles = json::array();
  for (size_t i = 0; i < s.circles.size(); ++i) {
    const auto& c = s.circles[i];
    json e = {s.entity_name(CircleId(int32_t(i))), s.entity_name(c.center), c.radius};
    if (c.construction) e.push_back("construction");
    circles.push_back(e);
  }
  j["circles"] = circles;
  json dims = json::array();
  for (const auto& d : s.dimensions)
    dims.push_back({{"name", d.name}, {"unit", int(d.unit)}, {"value", d.value}, {"min", d.min},
                    {"max", d.max}, {"step", d.step}, {"description", d.description}});
  j["dimensions"] = dims;
  json cons = json::array();
  for (const auto& c : s.constraints) {
    json e;
    e["type"] = int(c.kind);
    json on = json::array();
    for (const auto& r : c.refs) on.push_back(s.entity_name(r));
    e["on"] = on;
    if (!c.dimension.empty()) e["dim"] = c.dimension;
    else if (is_dimensional(c.kind)) e["value"] = c.value;
    cons.push_back(e);
  }
  j["constraints"] = cons;
  json loops = json::array();
  for (const auto& l : s.loops) {
    json e = json::array();
    for (const auto& r : l.curves) e.push_back(s.entity_name(r));
    loops.push_back(e);
  }
  j["loops"] = loops;
  return j;
}

namespace {
Expected<Sketch> parse(const json& j, const std::string& src) {
  auto fail = [&](const std::string& m) { return Error(ErrorKind::Format, src + ": " + m); };
  if (!j.is_object()) return fail("not a JSON object");
  if (j.value("format", std::string("prismcad.sketch")) != "prismcad.sketch") return fail("format is not prismcad.sketch");
  if (j.value("version", 1) != 1) return fail("unsupported sketch version");
  Sketch s;
  s.name = j.value("name", std::string());
  s.family = j.value("family", std::string());
  s.description = j.value("description", std::string());
  s.free_dof = j.value("free_dof", 2);
  std::map<std::string, EntityRef> names;
  auto declare = [&](const std::string& n, EntityRef r) -> Status {
    if (n.empty()) return fail("empty entity name");
    if (!names.emplace(n, r).second) return fail("entity name '" + n + "' used twice");
    return {};
  };
  auto lookup = [&](const json& v, EntityKind want, bool any) -> Expected<EntityRef> {
    std::string n = v.get<std::string>();
    auto it = names.find(n);
    if (it == names.end()) return fail("unknown entity '" + n + "'");
    if (!any && it->second.kind != want) return fail("entity '" + n + "' has the wrong kind");
    return it->second;
  };
  auto construction = [](const json& e, size_t at) { return e.size() > at && e[at].is_string() && e[at] == "construction"; };
  for (const auto& e : j.value("points", json::array())) {
    if (!e.is_array() || e.size() != 3) return fail("a point must be [name, x, y]");
    PointId p = s.add_point({e[1].get<double>(), e[2].get<double>()}, e[0].get<std::string>());
    if (auto st = declare(s.points.back().name, p); !st) return st.error();
  }
  for (const auto& e : j.value("lines", json::array())) {
    if (!e.is_array() || e.size() < 3) return fail("a line must be [name, point, point]");
    auto a = lookup(e[1], EntityKind::Point, false);
    auto b = lookup(e[2], EntityKind::Point, false);
    if (!a) return a.error();
    if (!b) return b.error();
    LineId l = s.add_line(PointId(a->index), PointId(b->index), e[0].get<std::string>());
    s.lines.back().construction = construction(e, 3);
    if (auto st = declare(s.lines.back().name, l); !st) return st.error();
  }
  for (const auto& e : j.value("arcs", json::array())) {
    if (!e.is_array() || e.size() < 4) return fail("an arc must be [name, centre, start, end]");
    auto c = lookup(e[1], EntityKind::Point, false);
    auto a = lookup(e[2], EntityKind::Point, false);
    auto b = lookup(e[3], EntityKind::Point, false);
    if (!c) return c.error();
    if (!a) return a.error();
    if (!b) return b.error();
    ArcId id = s.add_arc(PointId(c->index), PointId(a->index), PointId(b->index), e[0].get<std::string>());
    s.arcs.back().construction = construction(e, 4);
    if (auto st = declare(s.arcs.back().name, id); !st) return st.error();
  }
  for (const auto& e : j.value("circles", json::array())) {
    if (!e.is_array() || e.size() < 3) return fail("a circle must be [name, centre, radius]");
    auto c = lookup(e[1], EntityKind::Point, false);
    if (!c) return c.error();
    CircleId id = s.add_circle(PointId(c->index), e[2].get<double>(), e[0].get<std::string>());
    s.circles.back().construction = construction(e, 3);
    if (auto st = declare(s.circles.back().name, id); !st) return st.error();
  }
  if (j.contains("anchor")) {
    auto a = lookup(j["anchor"], EntityKind::Point, false);
    if (!a) return a.error();
    s.anchor = PointId(a->index);
  }
  for (const auto& e : j.value("dimensions", json::array())) {
    Dimension d;
    d.name = e.at("name").get<std::string>();
    const json& u = e.value("unit", json(0));
    if (u.is_string()) {
      std::string us = u.get<std::string>();
      if (us == "length") d.unit = DimensionUnit::Length;
      else if (us == "angle") d.unit = DimensionUnit::Angle;
      else return fail("dimension '" + d.name + "': unknown unit '" + us + "'");
    } else {
      int ui = u.get<int>();
      if (ui != 0 && ui != 1) return fail("dimension '" + d.name + "': unknown unit code");
      d.unit = DimensionUnit(ui);
    }
    d.value = e.at("value").get<double>();
    d.min = e.at("min").get<double>();
    d.max = e.at("max").get<double>();
    d.step = e.value("step", 0.0);
    d.description = e.value("description", std::string());
    if (!(d.min <= d.value && d.value <= d.max)) return fail("dimension '" + d.name + "': value outside [min, max]");
    s.dimensions.push_back(d);
  }
  for (const auto& e : j.value("constraints", json::array())) {
    Constraint c;
    const json& t = e.at("type");
    auto kind = t.is_string() ? constraint_kind_from_name(t.get<std::string>()) : constraint_kind_from_int(t.get<int>());
    if (!kind) return kind.error().context(src);
    c.kind = *kind;
    for (const auto& r : e.at("on")) {
      auto ref = lookup(r, EntityKind::Point, true);
      if (!ref) return ref.error();
      c.refs.push_back(*ref);
    }
    c.dimension = e.value("dim", std::string());
    c.value = e.value("value", 0.0);
    s.constraints.push_back(c);
  }
  for (const auto& e : j.value("loops", json::array())) {
    SketchLoop loop;
    for (const auto& r : e) {
      auto ref = lookup(r, EntityKind::Line, true);
      if (!ref) return ref.error();
      loop.curves.push_back(*ref);
    }
    s.loops.push_back(loop);
  }
  if (auto st = s.validate(); !st) return st.error().context(src);
  return s;
}
}  // namespace

Expected<Sketch> sketch_from_json(const json& j, const std::string& src) {
  try {
    return parse(j, src);
  } catch (const std::exception& e) {
    return Error(ErrorKind::Format, src + ": " + e.what());
  }
}

std::string sketch_to_json_text(const Sketch& s, bool pretty) { return sketch_to_json(s).dump(pretty ? 1 : -1); }

Expected<Sketch> sketch_from_json_text(const std::string& text, const std::string& src) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) return Error(ErrorKind::Format, src + ": not valid JSON");
  return sketch_from_json(j, src);
}

Expected<Sketch> read_sketch_file(const std::string& path) {
  auto bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  return sketch_from_json_text(*bytes, path);
}

Status write_sketch_file(const std::string& path, const Sketch& s) {
  return write_file_atomic(path, sketch_to_json_text(s) + "\n");
}

bool sketches_equal(const Sketch& a, const Sketch& b) { return sketch_to_json(a) == sketch_to_json(b); }

}  // namespace prismcad
