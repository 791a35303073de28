// EvalRecord <-> one JSON line: see eval_record.h.
#include "core/eval/eval_record.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace prismcad {

std::string record_key(const std::string& input, double round, const std::optional<uint64_t>& rotate) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "\t%.6f", std::round(round * 1e6) / 1e6 + 0.0);  // + 0.0: no "-0"
  std::string k = input + buf;
  if (rotate) k += "\trotate " + std::to_string(*rotate);
  return k;
}

namespace {

nlohmann::json optional_number(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return nullptr;
  return *v;
}

std::optional<double> read_optional_number(const nlohmann::json& j, const char* key) {
  auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

}  // namespace

std::string record_to_json_line(const EvalRecord& r) {
  nlohmann::json j;
  j["input"] = r.input;
  j["round"] = r.round;
  j["source"] = r.source;
  j["valid"] = r.valid;
  j["cad_iou"] = optional_number(r.cad_iou);
  j["voxel_iou"] = optional_number(r.voxel_iou);
  j["chamfer"] = optional_number(r.chamfer);
  j["seconds"] = r.seconds;
  nlohmann::json t = nlohmann::json::object();
  for (const auto& [k, v] : r.timings_ms) t[k] = v;
  j["timings"] = t;
  if (!r.recipe.empty()) {
    j["recipe"] = r.recipe;
    j["orientation"] = r.orientation;
  }
  if (!r.gt_recipe.empty()) j["gt_recipe"] = r.gt_recipe;
  if (r.gt_extrusions) j["gt_extrusions"] = *r.gt_extrusions;
  if (r.gt_axis_aligned) j["gt_axis_aligned"] = *r.gt_axis_aligned;
  j["subset"] = r.subset;
  if (r.thin) j["thin"] = true;
  if (r.polygons > 0) j["polygons"] = r.polygons;
  if (!r.stage.empty()) j["stage"] = r.stage;
  if (!r.error.empty()) j["error"] = r.error;
  if (!r.ground_truth.empty()) j["ground_truth"] = r.ground_truth;
  j["exact_iou"] = optional_number(r.exact_iou);
  if (!r.exact_error.empty()) j["exact_error"] = r.exact_error;
  j["cd"] = optional_number(r.cd);
  if (!r.cd_reference.empty()) j["cd_reference"] = r.cd_reference;
  if (!r.failure.empty()) j["failure"] = r.failure;
  if (r.fillet_radius) {
    j["fillet_radius"] = *r.fillet_radius;
    j["fillets"] = r.fillets;
  }
  if (r.intent) {
    const IntentScore& s = *r.intent;
    auto opt_int = [](const std::optional<int>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
    j["intent"] = {{"gt_circles", s.gt_circles},       {"circles", s.circles},
                   {"gt_cylinders", s.gt_cylinders},   {"cylinders", s.cylinders},
                   {"gt_extrusions", s.gt_extrusions}, {"extrusions", opt_int(s.extrusions)},
                   {"gt_holes", opt_int(s.gt_holes)},  {"holes", opt_int(s.holes)},
                   {"gt_equal_pairs", s.gt_equal_pairs}, {"equal_pairs", s.equal_pairs},
                   {"missed_off", s.missed_off},       {"missed_shape", s.missed_shape},
                   {"missed_none", s.missed_none},     {"missed_axis", s.missed_axis}};
  }
  if (r.rotate) j["rotate"] = *r.rotate;
  if (r.rotation) j["rotation"] = *r.rotation;
  if (r.align_error) j["align_error"] = optional_number(r.align_error);
  if (r.align_angle) j["align_angle"] = optional_number(r.align_angle);
  if (!r.align_method.empty()) j["align_method"] = r.align_method;
  if (r.align_axes) j["align_axes"] = *r.align_axes;
  // Invalid UTF-8 in a path or message must not make the line unwritable: replace it.
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

Expected<EvalRecord> record_from_json_line(const std::string& line) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(line);
  } catch (const nlohmann::json::exception& e) {
    return Error(ErrorKind::Format, std::string("not a JSON line: ") + e.what());
  }
  if (!j.is_object()) return Error(ErrorKind::Format, "not a JSON object");
  auto in = j.find("input");
  auto rd = j.find("round");
  if (in == j.end() || !in->is_string()) return Error(ErrorKind::Format, "no \"input\" string");
  if (rd == j.end() || !rd->is_number()) return Error(ErrorKind::Format, "no \"round\" number");
  EvalRecord r;
  try {
    r.input = in->get<std::string>();
    r.round = rd->get<double>();
    r.source = j.value("source", std::string());
    r.valid = j.value("valid", false);
    r.cad_iou = read_optional_number(j, "cad_iou");
    r.voxel_iou = read_optional_number(j, "voxel_iou");
    r.chamfer = read_optional_number(j, "chamfer");
    r.seconds = j.value("seconds", 0.0);
    if (auto t = j.find("timings"); t != j.end() && t->is_object())
      for (auto it = t->begin(); it != t->end(); ++it)
        if (it->is_number()) r.timings_ms[it.key()] = it->get<double>();
    r.recipe = j.value("recipe", std::string());
    r.polygons = j.value("polygons", 0);
    r.orientation = j.value("orientation", -1);
    r.gt_recipe = j.value("gt_recipe", std::string());
    if (auto e = j.find("gt_extrusions"); e != j.end() && e->is_number_integer()) r.gt_extrusions = e->get<int>();
    if (auto a = j.find("gt_axis_aligned"); a != j.end() && a->is_boolean()) r.gt_axis_aligned = a->get<bool>();
    r.subset = j.value("subset", false);
    r.thin = j.value("thin", false);
    r.stage = j.value("stage", std::string());
    r.error = j.value("error", std::string());
    r.ground_truth = j.value("ground_truth", std::string());
    r.exact_iou = read_optional_number(j, "exact_iou");
    r.exact_error = j.value("exact_error", std::string());
    r.cd = read_optional_number(j, "cd");
    r.cd_reference = j.value("cd_reference", std::string());
    r.failure = j.value("failure", std::string());
    r.fillet_radius = read_optional_number(j, "fillet_radius");
    r.fillets = j.value("fillets", 0);
    if (auto it = j.find("intent"); it != j.end() && it->is_object()) {
      auto count = [&](const char* k) {
        auto f = it->find(k);
        if (f == it->end() || !f->is_number_integer()) return std::optional<int>();
        return std::optional<int>(f->get<int>());
      };
      IntentScore s;
      s.gt_circles = count("gt_circles").value_or(0);
      s.circles = count("circles").value_or(0);
      s.gt_cylinders = count("gt_cylinders").value_or(0);
      s.cylinders = count("cylinders").value_or(0);
      s.gt_extrusions = count("gt_extrusions").value_or(0);
      s.extrusions = count("extrusions");
      s.gt_holes = count("gt_holes");
      s.holes = count("holes");
      s.gt_equal_pairs = count("gt_equal_pairs").value_or(0);
      s.equal_pairs = count("equal_pairs").value_or(0);
      s.missed_off = count("missed_off").value_or(0);
      s.missed_shape = count("missed_shape").value_or(0);
      s.missed_none = count("missed_none").value_or(0);
      s.missed_axis = count("missed_axis").value_or(0);
      r.intent = s;
    }
    if (auto t = j.find("rotate"); t != j.end() && t->is_number_unsigned()) r.rotate = t->get<uint64_t>();
    if (auto t = j.find("rotation"); t != j.end() && t->is_array() && t->size() == 9) {
      std::array<double, 9> m{};
      for (size_t k = 0; k < 9; ++k) m[k] = (*t)[k].get<double>();
      r.rotation = m;
    }
    r.align_error = read_optional_number(j, "align_error");
    r.align_angle = read_optional_number(j, "align_angle");
    r.align_method = j.value("align_method", std::string());
    if (auto t = j.find("align_axes"); t != j.end() && t->is_number_integer()) r.align_axes = t->get<int>();
  } catch (const nlohmann::json::exception& e) {
    return Error(ErrorKind::Format, std::string("a field of the wrong type: ") + e.what());
  }
  return r;
}

std::string failure_cause(const EvalRecord& r) {
  if (!r.failure.empty()) return r.failure;
  if (r.valid && r.stage.empty()) return {};
  auto has = [&](const char* t) { return r.error.find(t) != std::string::npos; };
  if (r.stage == "input") {
    if (has("vanishes at voxelization") || has("rounding by 0 voxels leaves nothing inside")) return "voxelization";
    if (has("leaves nothing inside") || has("removes the whole part")) return "rounded_away";
    return "load";
  }
  if (r.stage == "reconstruct") {
    if (has("timed out") || has("cancelled")) return "timeout";
    if (has("no retrieved template fits")) return "fit";
    if (has("decodes no loop") || has("no pair decodes") || has("ranked no pair") || has("no inside voxel")) return "network";
    return "cad";
  }
  if (r.stage == "score") return "score";
  if (r.stage == "internal") return "internal";
  return r.valid ? std::string() : "cad";
}

std::string ground_truth_of_source(const std::string& source) {
  if (source == "deepcad" || source == "fusion" || source == "step" || source == "json") return "solid";
  if (source == "mesh") return "mesh";
  if (source == "synthetic" || source == "voxel") return "grid";
  return {};
}

}  // namespace prismcad
