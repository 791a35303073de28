#include "core/document/command_json.h"

#include <nlohmann/json.hpp>

#include "core/common/atomic_file.h"
#include "core/recipe/recipe.h"

namespace prismcad {
namespace {

using nlohmann::json;

Expected<PanelId> panel_from(const std::string& s) {
  std::string names;
  for (int i = 0; i <= int(PanelId::Frame); ++i) {
    PanelId p = PanelId(i);
    if (s == panel_name(p)) return p;
    names += std::string(names.empty() ? "" : ", ") + panel_name(p);
  }
  return Error(ErrorKind::InvalidValue, "unknown panel '" + s + "' (" + names + ")");
}

Expected<ViewPreset> view_from(const std::string& s) {
  for (ViewPreset v : {ViewPreset::Top, ViewPreset::Front, ViewPreset::Side, ViewPreset::Iso, ViewPreset::Fit})
    if (s == view_preset_name(v)) return v;
  return Error(ErrorKind::InvalidValue, "unknown view '" + s + "' (top, front, side, iso, fit)");
}

Expected<Command> parse_one(const json& e) {
  if (!e.is_object() || e.size() != 1)
    return Error(ErrorKind::Format, "each command must be an object with exactly one key");
  const std::string key = e.begin().key();
  const json& v = e.begin().value();
  auto want = [&](bool ok, const char* what) -> Status {
    if (ok) return {};
    return Error(ErrorKind::Format, "\"" + key + "\" expects " + what);
  };
  if (key == "open") {
    if (auto s = want(v.is_string(), "a file path"); !s) return s.error();
    return Command{cmd::Open{v.get<std::string>()}};
  }
  if (key == "frames") {
    if (auto s = want(v.is_number_integer() && v.get<long long>() >= 0 && v.get<long long>() <= 100000,
                      "a frame count in [0, 100000]"); !s)
      return s.error();
    return Command{cmd::Frames{v.get<int>()}};
  }
  if (key == "rounding_preview") {
    if (auto s = want(v.is_number(), "a radius in voxels"); !s) return s.error();
    return Command{cmd::SetRoundingPreview{v.get<double>()}};
  }
  if (key == "panel") {
    std::string name;
    bool open = true;
    if (v.is_string()) {
      name = v.get<std::string>();
    } else if (v.is_object() && v.contains("name") && v["name"].is_string()) {
      name = v["name"].get<std::string>();
      if (v.contains("open")) {
        if (!v["open"].is_boolean()) return Error(ErrorKind::Format, "\"panel\": \"open\" must be true or false");
        open = v["open"].get<bool>();
      }
    } else {
      return Error(ErrorKind::Format, "\"panel\" expects a panel name or {\"name\": ..., \"open\": bool}");
    }
    auto p = panel_from(name);
    if (!p) return p.error();
    return Command{cmd::Panel{*p, open}};
  }
  if (key == "view") {
    if (auto s = want(v.is_string(), "top, front, side, iso or fit"); !s) return s.error();
    auto p = view_from(v.get<std::string>());
    if (!p) return p.error();
    return Command{cmd::View{*p}};
  }
  if (key == "wireframe" || key == "transparency") {
    if (auto s = want(v.is_boolean(), "true or false"); !s) return s.error();
    if (key == "wireframe") return Command{cmd::SetWireframe{v.get<bool>()}};
    return Command{cmd::SetTransparency{v.get<bool>()}};
  }
  if (key == "select_head") {
    // {"recipe": "B" or 1, "orientation": 2}; null clears the override.
    if (v.is_null()) return Command{cmd::SelectHead{-1, 0}};
    if (auto s = want(v.is_object() && v.contains("recipe"), "{\"recipe\": \"A\"..\"R\" or 0..17, \"orientation\": 0..11}");
        !s)
      return s.error();
    cmd::SelectHead sh;
    const json& r = v["recipe"];
    if (r.is_string()) {
      auto idx = recipe_index(r.get<std::string>());
      if (!idx) return idx.error().context("\"select_head\"");
      sh.recipe = *idx;
    } else if (r.is_number_integer()) {
      sh.recipe = r.get<int>();
    } else {
      return Error(ErrorKind::Format, "\"select_head\": \"recipe\" must be a recipe id or index");
    }
    if (v.contains("orientation")) {
      if (!v["orientation"].is_number_integer())
        return Error(ErrorKind::Format, "\"select_head\": \"orientation\" must be an integer index");
      sh.orientation = v["orientation"].get<int>();
    }
    return Command{sh};
  }
  if (key == "swap_sketch") {
    if (auto s = want(v.is_object() && v.contains("loop") && v["loop"].is_number_integer() && v.contains("candidate") &&
                          v["candidate"].is_number_integer(),
                      "{\"loop\": int, \"candidate\": int}");
        !s)
      return s.error();
    return Command{cmd::SwapSketch{v["loop"].get<int>(), v["candidate"].get<int>()}};
  }
  if (key == "set_parameter" || key == "preview_parameter") {
    if (auto s = want(v.is_object() && v.contains("loop") && v["loop"].is_number_integer() && v.contains("name") &&
                          v["name"].is_string() && v.contains("value") && v["value"].is_number(),
                      "{\"loop\": int, \"name\": dimension name, \"value\": number}");
        !s)
      return s.error();
    if (key == "preview_parameter")
      return Command{cmd::PreviewParameter{v["loop"].get<int>(), v["name"].get<std::string>(), v["value"].get<double>()}};
    return Command{cmd::SetParameter{v["loop"].get<int>(), v["name"].get<std::string>(), v["value"].get<double>()}};
  }
  if (key == "export_interpolation") {
    if (auto s = want(v.is_object() && v.contains("dir") && v["dir"].is_string() &&
                          (!v.contains("frames") || v["frames"].is_number_integer()),
                      "{\"dir\": directory, \"frames\": count (default 10)}");
        !s)
      return s.error();
    cmd::ExportInterpolation c;
    c.dir = v["dir"].get<std::string>();
    if (v.contains("frames")) {
      const long long n = v["frames"].get<long long>();
      if (n < 2 || n > 1000) return Error(ErrorKind::InvalidValue, "\"export_interpolation\": frames must be in [2, 1000]");
      c.frames = int(n);
    }
    return Command{c};
  }
  if (key == "cad_overlay") {
    if (auto s = want(v.is_string(), "off, solid or deviation"); !s) return s.error();
    for (CadOverlay o : {CadOverlay::Off, CadOverlay::Solid, CadOverlay::Deviation})
      if (v.get<std::string>() == cad_overlay_name(o)) return Command{cmd::SetCadOverlay{o}};
    return Error(ErrorKind::InvalidValue, "unknown cad_overlay '" + v.get<std::string>() + "' (off, solid, deviation)");
  }
  if (key == "export") {
    if (auto s = want(v.is_object() && v.contains("format") && v["format"].is_string() && v.contains("path") &&
                          v["path"].is_string(),
                      "{\"format\": step|stl|json|freecad, \"path\": file}");
        !s)
      return s.error();
    for (ExportFormat f : {ExportFormat::Step, ExportFormat::Stl, ExportFormat::ModelJson, ExportFormat::FreeCad})
      if (v["format"].get<std::string>() == export_format_name(f)) return Command{cmd::Export{f, v["path"].get<std::string>()}};
    return Error(ErrorKind::InvalidValue, "unknown export format '" + v["format"].get<std::string>() + "' (step, stl, json, freecad)");
  }
  if (key == "interpolate") {
    if (auto s = want(v.is_object() && v.contains("t") && v["t"].is_number(), "{\"a\": loop, \"b\": loop, \"t\": 0..1}"); !s)
      return s.error();
    cmd::Interpolate c;
    c.t = v["t"].get<double>();
    for (const char* k : {"a", "b"}) {
      if (!v.contains(k)) continue;
      if (!v[k].is_number_integer()) return Error(ErrorKind::Format, std::string("\"interpolate\": \"") + k + "\" must be a loop index");
      (k[0] == 'a' ? c.a : c.b) = v[k].get<int>();
    }
    return Command{c};
  }
  if (key == "turn_frame") {
    if (auto s = want(v.is_object() && v.contains("axis") && v["axis"].is_string() &&
                          (!v.contains("quarters") || v["quarters"].is_number_integer()),
                      "{\"axis\": \"x\"|\"y\"|\"z\", \"quarters\": int (default 1)}");
        !s)
      return s.error();
    const std::string a = v["axis"].get<std::string>();
    if (a != "x" && a != "y" && a != "z")
      return Error(ErrorKind::InvalidValue, "\"turn_frame\": unknown axis '" + a + "' (x, y, z)");
    cmd::TurnFrame c;
    c.axis = a[0] - 'x';
    if (v.contains("quarters")) c.quarters = v["quarters"].get<int>();
    return Command{c};
  }
  if (key == "snap_frame") {
    if (auto s = want(v.is_array() && v.size() == 3 && v[0].is_number() && v[1].is_number() && v[2].is_number(),
                      "a face normal [x, y, z]");
        !s)
      return s.error();
    return Command{cmd::SnapFrame{{v[0].get<double>(), v[1].get<double>(), v[2].get<double>()}}};
  }
  if (key == "set_frame") {
    if (auto s = want(v.is_string(), "\"auto\", \"none\" or a rotation (9 numbers, or ax,ay,az,degrees) as text"); !s)
      return s.error();
    return Command{cmd::SetFrame{v.get<std::string>()}};
  }
  if (key == "fine") {
    // 0 / "off", or the cells per axis (a multiple of 64); the Document checks the range.
    if (v.is_string() && v.get<std::string>() == "off") return Command{cmd::SetFineResolution{0}};
    if (auto s = want(v.is_number_integer(), "0 (\"off\") or cells per axis, a multiple of 64 (128, 256, 512)"); !s)
      return s.error();
    return Command{cmd::SetFineResolution{v.get<int>()}};
  }
  if (key == "network_grid") {
    if (auto s = want(v.is_boolean(), "true or false"); !s) return s.error();
    return Command{cmd::SetNetworkGrid{v.get<bool>()}};
  }
  if (key == "undo") return Command{cmd::Undo{}};
  if (key == "redo") return Command{cmd::Redo{}};
  if (key == "cancel") return Command{cmd::Cancel{}};
  if (key == "dismiss_error") return Command{cmd::DismissError{}};
  return Error(ErrorKind::Format, "unknown command \"" + key + "\"");
}

}  // namespace

Expected<std::vector<Command>> parse_script(const std::string& text) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) return Error(ErrorKind::Format, "script is not valid JSON");
  if (!j.is_array()) return Error(ErrorKind::Format, "script must be a JSON list of commands");
  std::vector<Command> out;
  for (size_t i = 0; i < j.size(); ++i) {
    auto c = parse_one(j[i]);
    if (!c) return c.error().context("script entry " + std::to_string(i));
    out.push_back(std::move(*c));
  }
  return out;
}

Expected<std::vector<Command>> read_script(const std::string& path) {
  auto bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  auto r = parse_script(*bytes);
  if (!r) return r.error().context(path);
  return r;
}

std::string command_to_json(const Command& c) {
  json j;
  const char* name = command_name(kind_of(c));
  struct V {
    json operator()(const cmd::Open& o) const { return o.path; }
    json operator()(const cmd::Frames& f) const { return f.count; }
    json operator()(const cmd::SetRoundingPreview& r) const { return r.radius; }
    json operator()(const cmd::Panel& p) const { return json{{"name", panel_name(p.id)}, {"open", p.open}}; }
    json operator()(const cmd::View& v) const { return view_preset_name(v.preset); }
    json operator()(const cmd::SetWireframe& w) const { return w.on; }
    json operator()(const cmd::SetTransparency& t) const { return t.on; }
    json operator()(const cmd::Undo&) const { return nullptr; }
    json operator()(const cmd::Redo&) const { return nullptr; }
    json operator()(const cmd::Cancel&) const { return nullptr; }
    json operator()(const cmd::DismissError&) const { return nullptr; }
    json operator()(const cmd::SelectHead& h) const {
      if (h.recipe < 0) return nullptr;
      if (h.recipe >= recipe_count()) return json{{"recipe", h.recipe}, {"orientation", h.orientation}};
      return json{{"recipe", std::string(1, recipe_at(h.recipe).id)}, {"orientation", h.orientation}};
    }
    json operator()(const cmd::Interpolate& i) const { return json{{"a", i.a}, {"b", i.b}, {"t", i.t}}; }
    json operator()(const cmd::SetCadOverlay& o) const { return cad_overlay_name(o.mode); }
    json operator()(const cmd::Export& e) const { return json{{"format", export_format_name(e.format)}, {"path", e.path}}; }
    json operator()(const cmd::SwapSketch& w) const { return json{{"loop", w.loop}, {"candidate", w.candidate}}; }
    json operator()(const cmd::SetParameter& p) const {
      return json{{"loop", p.loop}, {"name", p.name}, {"value", p.value}};
    }
    json operator()(const cmd::PreviewParameter& p) const {
      return json{{"loop", p.loop}, {"name", p.name}, {"value", p.value}};
    }
    json operator()(const cmd::ExportInterpolation& e) const { return json{{"dir", e.dir}, {"frames", e.frames}}; }
    json operator()(const cmd::TurnFrame& t) const {
      const char* axes[] = {"x", "y", "z"};
      return json{{"axis", t.axis >= 0 && t.axis < 3 ? axes[t.axis] : "?"}, {"quarters", t.quarters}};
    }
    json operator()(const cmd::SnapFrame& f) const { return json::array({f.normal[0], f.normal[1], f.normal[2]}); }
    json operator()(const cmd::SetFrame& f) const { return f.align; }
    json operator()(const cmd::SetFineResolution& f) const { return f.cells; }
    json operator()(const cmd::SetNetworkGrid& g) const { return g.on; }
  };
  j[name] = std::visit(V{}, c);
  return j.dump();
}

}  // namespace prismcad
