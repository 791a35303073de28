#include "core/sketch/variations_io.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "core/common/atomic_file.h"

namespace prismcad {

using nlohmann::json;

namespace {
double r6(double v) {
  double r = std::round(v * 1e6) / 1e6;
  return r == 0.0 ? 0.0 : r;  // no "-0.0"
}

json curve_to_json(const Curve2& c) {
  switch (c.kind) {
    case CurveKind::Line: return {1, r6(c.a.x), r6(c.a.y), r6(c.b.x), r6(c.b.y)};
    case CurveKind::Arc: return {2, r6(c.center.x), r6(c.center.y), r6(c.radius), r6(c.angle0), r6(c.sweep)};
    case CurveKind::Circle: return {3, r6(c.center.x), r6(c.center.y), r6(c.radius)};
  }
  return json::array();
}

Expected<Curve2> curve_from_json(const json& j) {
  if (!j.is_array() || j.empty()) return Error(ErrorKind::Format, "curve is not an array");
  int k = j[0].get<int>();
  if (k == 1 && j.size() == 5) return Curve2::line({j[1].get<double>(), j[2].get<double>()}, {j[3].get<double>(), j[4].get<double>()});
  if (k == 2 && j.size() == 6)
    return Curve2::arc({j[1].get<double>(), j[2].get<double>()}, j[3].get<double>(), j[4].get<double>(), j[5].get<double>());
  if (k == 3 && j.size() == 4) return Curve2::circle({j[1].get<double>(), j[2].get<double>()}, j[3].get<double>());
  return Error(ErrorKind::Format, "unknown curve code or wrong length");
}
}  // namespace

std::string variations_to_text(const VariationSet& set) {
  std::string out = "{\"format\": \"prismcad.sketch_variations\", \"version\": 1,\n\"templates\": [\n";
  for (size_t i = 0; i < set.templates.size(); ++i) {
    const auto& t = set.templates[i];
    json units = json::array();
    for (auto u : t.units) units.push_back(int(u));
    json e = {{"name", t.name}, {"family", t.family}, {"parameters", t.parameters}, {"units", units}, {"count", t.count}};
    out += " " + e.dump() + (i + 1 < set.templates.size() ? ",\n" : "\n");
  }
  out += "],\n\"variations\": [\n";
  for (size_t i = 0; i < set.variations.size(); ++i) {
    const auto& v = set.variations[i];
    json p = json::array();
    for (double x : v.parameters) p.push_back(r6(x));
    json loops = json::array();
    for (const auto& loop : v.profile.loops) {
      json l = json::array();
      for (const auto& c : loop) l.push_back(curve_to_json(c));
      loops.push_back(l);
    }
    json e = {{"t", v.template_name}, {"i", v.index}, {"p", p}, {"loops", loops}};
    out += " " + e.dump() + (i + 1 < set.variations.size() ? ",\n" : "\n");
  }
  out += "]}\n";
  return out;
}

Status write_variations(const std::string& path, const VariationSet& set) {
  return write_file_atomic(path, variations_to_text(set));
}

Expected<VariationSet> variations_from_text(const std::string& text, const std::string& src) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) return Error(ErrorKind::Format, src + ": not valid JSON");
  try {
    if (j.value("format", std::string()) != "prismcad.sketch_variations")
      return Error(ErrorKind::Format, src + ": format is not prismcad.sketch_variations");
    if (j.value("version", 0) != 1) return Error(ErrorKind::Format, src + ": unsupported version");
    VariationSet set;
    for (const auto& t : j.at("templates")) {
      VariationTemplateInfo info;
      info.name = t.at("name").get<std::string>();
      info.family = t.value("family", std::string());
      info.parameters = t.at("parameters").get<std::vector<std::string>>();
      for (const auto& u : t.value("units", json::array())) info.units.push_back(DimensionUnit(u.get<int>()));
      info.count = t.value("count", 0);
      set.templates.push_back(std::move(info));
    }
    size_t k = 0;
    for (const auto& v : j.at("variations")) {
      SketchVariation sv;
      sv.template_name = v.at("t").get<std::string>();
      sv.index = v.at("i").get<int>();
      sv.parameters = v.at("p").get<std::vector<double>>();
      for (const auto& l : v.at("loops")) {
        Loop2 loop;
        for (const auto& c : l) {
          auto curve = curve_from_json(c);
          if (!curve) return curve.error().context(src + ": variation " + std::to_string(k));
          loop.push_back(*curve);
        }
        sv.profile.loops.push_back(std::move(loop));
      }
      set.variations.push_back(std::move(sv));
      ++k;
    }
    return set;
  } catch (const std::exception& e) {
    return Error(ErrorKind::Format, src + ": " + e.what());
  }
}

Expected<VariationSet> read_variations(const std::string& path) {
  auto bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  return variations_from_text(*bytes, path);
}

}  // namespace prismcad
