// JSON round trips of sketches (every bundled template) and the enum codes in files.

#include <gtest/gtest.h>

#include <cstdio>

#include <nlohmann/json.hpp>

#include "core/sketch/sketch_json.h"
#include "sketch_test_util.h"

using namespace prismcad;

TEST(SketchJson, EveryTemplateRoundTripsExactly) {
  auto lib = load_template_library(test::templates_dir());
  ASSERT_TRUE(lib.has_value()) << lib.error().message;
  ASSERT_FALSE(lib->templates.empty());
  for (const auto& t : lib->templates) {
    std::string text = sketch_to_json_text(t);
    auto back = sketch_from_json_text(text, t.name);
    ASSERT_TRUE(back.has_value()) << back.error().message;
    EXPECT_TRUE(sketches_equal(t, *back)) << t.name;
    EXPECT_EQ(sketch_to_json_text(*back), text);
    EXPECT_EQ(back->points.size(), t.points.size());
    for (size_t i = 0; i < t.points.size(); ++i) EXPECT_EQ(back->points[i].p, t.points[i].p);  // bit exact
  }
}

TEST(SketchJson, EnumsAreWrittenAsTheirExplicitCodesAndNamesAreAccepted) {
  Sketch s;
  s.name = "codes";
  PointId a = s.add_point({0.1, 1.0 / 3.0}), b = s.add_point({10, 1e-17});
  LineId l = s.add_line(a, b);
  PointId c = s.add_point({5, 5});
  s.add_line(a, c);
  s.lines.back().construction = true;
  s.dimensions.push_back({"len", DimensionUnit::Length, 9.9, 1, 20, 0.5, "length"});
  s.dimensions.push_back({"ang", DimensionUnit::Angle, 30, 1, 90, 5, ""});
  s.constraints.push_back({ConstraintKind::Horizontal, {l}, "", 0});
  s.constraints.push_back({ConstraintKind::Distance, {l}, "len", 0});
  s.constraints.push_back({ConstraintKind::Angle, {l, LineId(1)}, "ang", 0});
  s.constraints.push_back({ConstraintKind::Distance, {c, l}, "", 4.25});
  s.loops.push_back({{l}});
  nlohmann::json j = sketch_to_json(s);
  EXPECT_EQ(j["constraints"][0]["type"], 2);
  EXPECT_EQ(j["constraints"][1]["type"], 13);
  EXPECT_EQ(j["constraints"][2]["type"], 16);
  EXPECT_EQ(j["dimensions"][1]["unit"], 1);
  EXPECT_EQ(j["lines"][1][3], "construction");
  auto back = sketch_from_json(j, "memory");
  // One open line is not a valid loop for a profile, but it is a valid sketch file.
  ASSERT_TRUE(back.has_value()) << back.error().message;
  EXPECT_TRUE(sketches_equal(s, *back));
  EXPECT_EQ(back->points[0].p.y, 1.0 / 3.0);
  EXPECT_EQ(back->constraints[3].value, 4.25);
  // Names instead of codes.
  j["constraints"][0]["type"] = "horizontal";
  j["dimensions"][1]["unit"] = "angle";
  auto named = sketch_from_json(j, "memory");
  ASSERT_TRUE(named.has_value());
  EXPECT_TRUE(sketches_equal(s, *named));
  // File round trip through the atomic writer.
  const std::string path = ::testing::TempDir() + "/sketch_json_test.json";
  ASSERT_TRUE(write_sketch_file(path, s).has_value());
  auto f = read_sketch_file(path);
  ASSERT_TRUE(f.has_value());
  EXPECT_TRUE(sketches_equal(s, *f));
  std::remove(path.c_str());
}

TEST(SketchJson, BadInputNamesTheProblem) {
  auto e1 = sketch_from_json_text("{", "f.json");
  ASSERT_FALSE(e1.has_value());
  EXPECT_NE(e1.error().message.find("f.json"), std::string::npos);
  auto e2 = sketch_from_json_text(R"({"points": [["p0", 0, 0]], "lines": [["l0", "p0", "p9"]]})", "g.json");
  ASSERT_FALSE(e2.has_value());
  EXPECT_NE(e2.error().message.find("p9"), std::string::npos);
  auto e3 = sketch_from_json_text(
      R"({"points": [["p0", 0, 0], ["p1", 1, 0]], "lines": [["l0", "p0", "p1"]], "constraints": [{"type": 999, "on": ["l0"]}], "loops": [["l0"]]})",
      "h.json");
  ASSERT_FALSE(e3.has_value());
  EXPECT_NE(e3.error().message.find("999"), std::string::npos);
  auto e4 = sketch_from_json_text(
      R"({"points": [["p0", 0, 0], ["p1", 1, 0]], "lines": [["l0", "p0", "p1"]], "constraints": [{"type": "tangent", "on": ["l0", "p0"]}], "loops": [["l0"]]})",
      "k.json");
  ASSERT_FALSE(e4.has_value());
  EXPECT_NE(e4.error().message.find("tangent"), std::string::npos);
}
