#pragma once
// A DeepCAD JSON file written by the tests (metres, as DeepCAD's): one sketch on the xy plane with a
// circle profile, extruded once (a cylinder), optionally followed by a cut that removes everything.
#include <nlohmann/json.hpp>
#include <string>

namespace prismcad::test {

inline std::string deepcad_cylinder_json(double radius_m, double height_m, bool cut_everything = false) {
  using nlohmann::json;
  auto circle = [](const std::string& curve, double r) {
    return json{{"loops",
                 {{{"is_outer", true},
                   {"profile_curves",
                    {{{"type", "Circle3D"},
                      {"curve", curve},
                      {"radius", r},
                      {"center_point", {{"x", 0.0}, {"y", 0.0}, {"z", 0.0}}},
                      {"normal", {{"x", 0.0}, {"y", 0.0}, {"z", 1.0}}}}}}}}},
                {"properties", json::object()}};
  };
  auto param = [](const char* role, double v) {
    return json{{"type", "ModelParameter"}, {"role", role}, {"name", "none"}, {"value", v}};
  };
  auto extrude = [&](const std::string& name, const std::string& profile, double d, const std::string& op,
                     const std::string& extent) {
    return json{{"type", "ExtrudeFeature"},
                {"name", name},
                {"profiles", {{{"profile", profile}, {"sketch", "S"}}}},
                {"extent_one", {{"type", "DistanceExtentDefinition"}, {"distance", param("AlongDistance", d)},
                                {"taper_angle", param("TaperAngle", 0.0)}}},
                {"extent_two", {{"type", "DistanceExtentDefinition"}, {"distance", param("AgainstDistance", 0.0)},
                                {"taper_angle", param("Side2TaperAngle", 0.0)}}},
                {"extent_type", extent},
                {"operation", op},
                {"start_extent", {{"type", "ProfilePlaneStartDefinition"}}}};
  };
  json ents;
  ents["S"] = {{"type", "Sketch"},
               {"name", "Sketch 1"},
               {"reference_plane", json::object()},
               {"profiles", {{"A", circle("c1", radius_m)}, {"B", circle("c2", radius_m * 2)}}},
               {"transform", {{"origin", {{"x", 0.0}, {"y", 0.0}, {"z", 0.0}}},
                              {"x_axis", {{"x", 1.0}, {"y", 0.0}, {"z", 0.0}}},
                              {"y_axis", {{"x", 0.0}, {"y", 1.0}, {"z", 0.0}}},
                              {"z_axis", {{"x", 0.0}, {"y", 0.0}, {"z", 1.0}}}}}};
  ents["E1"] = extrude("Body", "A", height_m, "NewBodyFeatureOperation", "OneSideFeatureExtentType");
  json seq = json::array({{{"index", 0}, {"type", "Sketch"}, {"entity", "S"}},
                          {{"index", 1}, {"type", "ExtrudeFeature"}, {"entity", "E1"}}});
  if (cut_everything) {
    ents["E2"] = extrude("Cut all", "B", height_m * 4, "CutFeatureOperation", "SymmetricFeatureExtentType");
    seq.push_back({{"index", 2}, {"type", "ExtrudeFeature"}, {"entity", "E2"}});
  }
  return json{{"entities", ents}, {"sequence", seq}}.dump();
}

}  // namespace prismcad::test
