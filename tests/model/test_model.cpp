// ParametricModel: validation, JSON round trip, file errors, repair and snapping helpers.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "core/model/model_json.h"
#include "core/model/model_repair.h"
#include "tests/model/model_fixtures.h"

namespace prismcad {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("pc_model_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d.string();
}

TEST(Model, FixturesValidate) {
  for (const ParametricModel& m : {fixtures::plate_with_hole(), fixtures::boss_on_base(), fixtures::cut_from_top(),
                                   fixtures::orthogonal_cut(), fixtures::side_holes()}) {
    Status s = validate_model(m);
    EXPECT_TRUE(s) << (s ? "" : s.error().message);
  }
}

TEST(Model, PlacedProfileIsInVoxelUnits) {
  const ParametricModel m = fixtures::plate_with_hole();
  const Box2d b = profile_bounds(m.extrusions[0].sketches[0].placed_profile());
  EXPECT_NEAR(b.lo.x, 12, 1e-9);
  EXPECT_NEAR(b.lo.y, 17, 1e-9);
  EXPECT_NEAR(b.hi.x, 52, 1e-9);
  EXPECT_NEAR(b.hi.y, 47, 1e-9);
  EXPECT_NEAR(profile_area(m.extrusions[0].sketches[0].placed_profile()), 1200 - 25 * fixtures::kPi, 1e-9);
}

TEST(Model, ProfilePointFollowsProfileAxes) {
  // Along x: u = y, v = z.
  const Vec3d p = profile_point(Axis::X, {1, 2}, 3);
  EXPECT_EQ(p, (Vec3d{3, 1, 2}));
  const Vec3d q = profile_point(Axis::Y, {1, 2}, 3);  // u = z, v = x
  EXPECT_EQ(q, (Vec3d{2, 3, 1}));
}

TEST(Model, ValidationNamesTheField) {
  ParametricModel m = fixtures::boss_on_base();
  m.extrusions[1].start = 20.5;  // S1 = E0 in recipe B
  Status s = validate_model(m, "b.json");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("b.json"), std::string::npos);
  EXPECT_NE(s.error().message.find("S1=E0"), std::string::npos) << s.error().message;

  m = fixtures::boss_on_base();
  m.extrusions[1].axis = Axis::X;
  s = validate_model(m);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("extrusions[1].axis"), std::string::npos) << s.error().message;

  m = fixtures::plate_with_hole();
  m.extrusions[0].end = 5;
  s = validate_model(m);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("start"), std::string::npos);

  m = fixtures::plate_with_hole();
  m.orientation.flip = {true, false, false};  // a mirror
  s = validate_model(m);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("mirror"), std::string::npos);

  m = fixtures::plate_with_hole();
  m.extrusions.push_back(m.extrusions[0]);
  s = validate_model(m);
  ASSERT_FALSE(s) << "an extrusion after the recipe's is a hole feature, a cut";
  EXPECT_NE(s.error().message.find("extrusions[1].op"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("hole feature"), std::string::npos) << s.error().message;
}

TEST(Model, HoleFeaturesFollowTheRecipe) {
  ParametricModel m = fixtures::side_holes();
  EXPECT_EQ(m.recipe_extrusions(), 1u);
  EXPECT_TRUE(m.has_hole_features());
  EXPECT_TRUE(hole_features_follow_recipe(m, "side_holes"));
  EXPECT_FALSE(fixtures::plate_with_hole().has_hole_features());
  // Any axis, no recipe plane: the feature may start and end anywhere, but it must be a cut.
  m.extrusions[1].axis = Axis::Y;
  m.extrusions[1].start = -3.5;
  EXPECT_TRUE(validate_model(m));
  m.extrusions[1].op = BoolOp::Join;
  Status s = hole_features_follow_recipe(m, "side_holes");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("side_holes"), std::string::npos);
  EXPECT_FALSE(validate_model(m));
}

ParametricModel rich_model() {
  ParametricModel m = fixtures::boss_on_base();
  m.orientation = all_orientations()[7];
  m.transform.offset = {0.1, -2.0 / 3.0, 1e-17};
  m.transform.scale = 0.123456789012345678;
  m.extrusions[1].sketches[0].fitted_iou = 0.9731234567;
  m.extrusions[0].sketches[0].translation.x += 1.0 / 3.0;
  return m;
}

TEST(ModelJson, RoundTripIsExact) {
  for (const ParametricModel& m : {rich_model(), fixtures::plate_with_hole(), fixtures::cut_from_top(),
                                   fixtures::orthogonal_cut(), fixtures::side_holes()}) {
    const std::string text = model_to_json_text(m);
    Expected<ParametricModel> back = model_from_json_text(text, "mem.json");
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_TRUE(models_equal(m, *back));
    EXPECT_EQ(model_to_json_text(*back), text);
  }
  // A change is seen by models_equal (the comparison can fail).
  ParametricModel a = rich_model(), b = rich_model();
  b.extrusions[1].sketches[0].profile.loops[0][0].radius += 1e-12;
  EXPECT_FALSE(models_equal(a, b));
}

TEST(ModelJson, RotationIsWrittenOnlyWhenNotTheIdentityAndReadsBack) {
  // The identity (every model made before alignment existed): no "rotation" key, as before.
  ParametricModel m = fixtures::plate_with_hole();
  EXPECT_EQ(model_to_json(m)["transform"].count("rotation"), 0u);
  // An aligned input's model: the rotation (canonical -> world) is written and read back bit for bit.
  const double c = std::cos(0.4), s = std::sin(0.4);
  m.transform.rotation.m = {c, -s, 0, s, c, 0, 0, 0, 1};
  m.transform.offset = {3, -2, 1.5};
  const json j = model_to_json(m);
  ASSERT_EQ(j["transform"]["rotation"].size(), 9u);
  EXPECT_DOUBLE_EQ(double(j["transform"]["rotation"][1]), -s);
  Expected<ParametricModel> back = model_from_json(j, "mem.json");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_TRUE(models_equal(m, *back));
  EXPECT_FALSE(models_equal(fixtures::plate_with_hole(), *back));  // the rotation counts in the comparison
  // Recipe points go to the world through the rotation: x_world = offset + R (scale p).
  const Vec3d w = model_recipe_to_world(m, {1, 0, 0});
  const Vec3d w0 = model_recipe_to_world(m, {0, 0, 0});
  const Vec3d d = w - w0;
  EXPECT_NEAR(norm(d), m.transform.scale, 1e-12);
  // A rotation that is not orthonormal, or a mirror, is refused.
  json bad = j;
  bad["transform"]["rotation"] = {1, 0, 0, 0, 1, 0, 0, 0, 2};
  Expected<ParametricModel> r1 = model_from_json(bad, "mem.json");
  ASSERT_FALSE(r1);
  EXPECT_NE(r1.error().message.find("transform.rotation"), std::string::npos);
  bad["transform"]["rotation"] = {1, 0, 0, 0, 1, 0, 0, 0, -1};
  Expected<ParametricModel> r2 = model_from_json(bad, "mem.json");
  ASSERT_FALSE(r2);
  EXPECT_NE(r2.error().message.find("mirror"), std::string::npos);
  bad["transform"]["rotation"] = {1, 0, 0};
  EXPECT_FALSE(model_from_json(bad, "mem.json"));
}

TEST(CanonicalTransform, RotationComposesAndInverts) {
  CanonicalTransform t;
  t.offset = {1, 2, 3};
  t.scale = 2.5;
  t.rotation = Mat3d::rotation({1, 2, -1}, 0.7);
  const Vec3d p{4, -1, 7};
  const Vec3d w = t.to_world(p);
  const Vec3d back = t.to_canonical(w);
  EXPECT_NEAR(norm(back - p), 0, 1e-12);
  const Vec3d inv = t.inverse().to_world(w);
  EXPECT_NEAR(norm(inv - p), 0, 1e-12);
  CanonicalTransform u;
  u.offset = {-5, 0, 1};
  u.scale = 0.5;
  u.rotation = Mat3d::rotation({0, 1, 1}, -0.3);
  EXPECT_NEAR(norm(t.compose(u).to_world(p) - t.to_world(u.to_world(p))), 0, 1e-12);
  // The box of a rotated box holds its 8 rotated corners.
  Box3d b;
  b.add({0, 0, 0});
  b.add({1, 2, 3});
  const Box3d wb = t.to_world(b);
  const Vec3d corner = t.to_world(Vec3d{1, 0, 3});
  for (int a = 0; a < 3; ++a) {
    EXPECT_LE(wb.lo[a], corner[a] + 1e-12);
    EXPECT_GE(wb.hi[a], corner[a] - 1e-12);
  }
  EXPECT_TRUE(CanonicalTransform{}.axis_aligned());
  EXPECT_FALSE(t.axis_aligned());
}

TEST(ModelJson, SchemaFields) {
  const json j = model_to_json(rich_model());
  EXPECT_EQ(j["format"], "prismcad.parametric_model");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["recipe"]["id"], "B");
  EXPECT_EQ(j["recipe"]["index"], 1);
  EXPECT_EQ(j["extrusions"][1]["op"], 1);    // BoolOp::Join
  EXPECT_EQ(j["extrusions"][1]["axis"], 2);  // Axis::Z
  EXPECT_EQ(j["extrusions"][1]["sketches"][0]["template"], "circle");
  EXPECT_EQ(j["extrusions"][1]["sketches"][0]["profile"][0][0]["kind"], 3);  // circle
  EXPECT_TRUE(j["orientation"]["name"].is_string());
}

TEST(ModelJson, FileRoundTripAndErrors) {
  const std::string dir = temp_dir();
  const std::string path = dir + "/m.json";
  ASSERT_TRUE(write_model_file(path, rich_model()));
  Expected<ParametricModel> back = read_model_file(path);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_TRUE(models_equal(rich_model(), *back));

  auto expect_error = [&](const json& j, const std::string& needle) {
    const std::string p = dir + "/bad.json";
    std::ofstream(p) << j.dump();
    Expected<ParametricModel> r = read_model_file(p);
    ASSERT_FALSE(r) << needle;
    EXPECT_NE(r.error().message.find(p), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(needle), std::string::npos) << r.error().message;
  };
  const json good = model_to_json(rich_model());
  json j = good;
  j["format"] = "something.else";
  expect_error(j, "format");
  j = good;
  j["version"] = 2;
  expect_error(j, "version");
  j = good;
  j["extrusions"][1].erase("start");
  expect_error(j, "extrusions[1].start: missing");
  j = good;
  j["extrusions"][0]["sketches"][0]["placement"]["scale"] = "big";
  expect_error(j, "extrusions[0].sketches[0].placement.scale: expected a number");
  j = good;
  j["extrusions"][0]["sketches"][0]["profile"][0][1]["kind"] = 9;
  expect_error(j, "extrusions[0].sketches[0].profile[0][1].kind");
  j = good;
  j["recipe"]["id"] = "C";
  expect_error(j, "recipe.id");
  j = good;
  j["extrusions"][1]["op"] = 2;  // cut where recipe B joins
  expect_error(j, "extrusions[1].op");
  j = good;
  j["transform"]["scale"] = -1;
  expect_error(j, "transform.scale");
  j = good;
  j["extrusions"][0]["sketches"][0]["sketch"]["loops"] = json::array({json::array({"nope"})});
  expect_error(j, "extrusions[0].sketches[0].sketch");

  {
    std::ofstream(dir + "/notjson.json") << "{ not json";
    Expected<ParametricModel> r = read_model_file(dir + "/notjson.json");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("notjson.json"), std::string::npos);
  }
  Expected<ParametricModel> missing = read_model_file(dir + "/does_not_exist.json");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("does_not_exist.json"), std::string::npos);
  fs::remove_all(dir);
}

TEST(ModelRepair, ShrinksATouchingHole) {
  // Hole of diameter 34 in a 80 x 30 plate: it crosses both long sides.
  ModelSketch s = fixtures::sketch("plate_with_hole", {{"width", 80}, {"height", 30}, {"hole_diameter", 34}}, {0, 0});
  const double r0 = s.profile.loops[1][0].radius;
  RepairReport rep = repair_sketch_loops(s, "s");
  EXPECT_TRUE(rep.clean);
  ASSERT_EQ(rep.actions.size(), 1u) << rep.describe();
  EXPECT_NE(rep.actions[0].what.find("shrunk"), std::string::npos);
  ASSERT_EQ(s.profile.loops.size(), 2u);
  const double r1 = s.profile.loops[1][0].radius;
  EXPECT_LT(r1, 15.0 - 0.05 + 1e-9);
  EXPECT_GT(r1, 15.0 * 0.9);  // shrunk no more than needed (5% steps)
  EXPECT_GT(rep.actions[0].magnitude, r0 - 15.0);
  // The shrink is in the sketch: its hole_diameter dimension, so the constrained sketch (what the
  // FreeCAD script and the editors use) still describes the profile (what is built).
  EXPECT_NE(rep.actions[0].what.find("in the sketch: hole_diameter 34 -> "), std::string::npos) << rep.actions[0].what;
  EXPECT_TRUE(sketch_describes_profile(s));
  EXPECT_NEAR(s.sketch.dimensions[size_t(s.sketch.find_dimension("hole_diameter").v)].value, 2 * r1, 1e-7);
  bool mirrored = false;
  for (const auto& [name, value] : s.parameters) mirrored |= name == "hole_diameter" && std::fabs(value - 2 * r1) < 1e-7;
  EXPECT_TRUE(mirrored);
  // A clean sketch is left alone.
  ModelSketch ok = fixtures::sketch("plate_with_hole", {{"width", 80}, {"height", 30}, {"hole_diameter", 10}}, {0, 0});
  EXPECT_TRUE(repair_sketch_loops(ok, "ok").actions.empty());
}

TEST(ModelRepair, DropsDegenerateAndUnclearableHoles) {
  ModelSketch s = fixtures::sketch("plate_with_hole", {{"width", 80}, {"height", 30}, {"hole_diameter", 0.5}}, {0, 0});
  RepairReport rep = repair_sketch_loops(s, "s");  // area pi / 16 < 0.25 voxel²
  ASSERT_EQ(rep.actions.size(), 1u);
  EXPECT_NE(rep.actions[0].what.find("degenerate"), std::string::npos);
  EXPECT_EQ(s.profile.loops.size(), 1u);
  // The sketch drops it too: its circle stays, as construction geometry.
  EXPECT_TRUE(sketch_describes_profile(s));
  ASSERT_EQ(s.sketch.circles.size(), 1u);
  EXPECT_TRUE(s.sketch.circles[0].construction);

  ModelSketch t = fixtures::sketch("plate_with_hole", {{"width", 80}, {"height", 30}, {"hole_diameter", 60}}, {0, 0});
  LoopRepairOptions o;
  o.max_tries = 2;
  o.drop_uncleared_holes = false;
  RepairReport r2 = repair_sketch_loops(t, "t", o);
  EXPECT_FALSE(r2.clean);
  EXPECT_NE(r2.remaining.find("still touches"), std::string::npos);
  o.drop_uncleared_holes = true;
  RepairReport r3 = repair_sketch_loops(t, "t", o);
  EXPECT_TRUE(r3.clean);
  EXPECT_EQ(t.profile.loops.size(), 1u);
}

TEST(ModelRepair, HolesSharingADimensionShrinkTogether) {
  // Two holes driven by one hole_diameter, both crossing the plate's long sides: shrinking one alone is
  // not a change of any dimension of the sketch, but both shrunk alike are: hole_diameter.
  ModelSketch s = fixtures::sketch("plate_with_two_holes", {{"width", 90}, {"height", 24}, {"hole_diameter", 26}, {"hole_spacing", 44}});
  RepairReport rep = repair_sketch_loops(s, "s");
  ASSERT_EQ(rep.actions.size(), 2u) << rep.describe();
  for (const RepairAction& a : rep.actions) {
    EXPECT_NE(a.what.find("shrunk"), std::string::npos) << a.what;
    EXPECT_NE(a.what.find("in the sketch, with loops 1, 2: hole_diameter 26 -> 23.46"), std::string::npos) << a.what;
  }
  EXPECT_TRUE(sketch_describes_profile(s));
}

TEST(ModelRepair, ShrinkTheSketchCannotCarryIsReported) {
  // Two holes driven by one hole_diameter that overlap: the first is shrunk until it clears the second,
  // which is then clear. Shrinking one alone is not a change of any dimension of the sketch, so the
  // profile alone changes and the action says so.
  ModelSketch s = fixtures::sketch("plate_with_two_holes", {{"width", 90}, {"height", 24}, {"hole_diameter", 16}, {"hole_spacing", 14}});
  const ModelSketch before = s;
  RepairReport rep = repair_sketch_loops(s, "s");
  ASSERT_EQ(rep.actions.size(), 1u) << rep.describe();
  EXPECT_NE(rep.actions[0].what.find("loop 1: touching hole shrunk"), std::string::npos) << rep.actions[0].what;
  EXPECT_NE(rep.actions[0].what.find("not expressible"), std::string::npos) << rep.actions[0].what;
  EXPECT_FALSE(sketch_describes_profile(s));
  EXPECT_EQ(profile_loop_sources(s), (std::vector<int>{0, -1, 2}));
  EXPECT_EQ(s.sketch.dimensions[size_t(s.sketch.find_dimension("hole_diameter").v)].value, 16.0);
  EXPECT_TRUE(sketch_describes_profile(before));
}

TEST(ModelRepair, ExpressesALoopChangeInTheSketch) {
  // A hole moved by its own position dimensions: plate_with_hole centres it (no position dimension),
  // so a move is refused; a diameter change is expressed.
  ModelSketch s = fixtures::sketch("plate_with_hole", {{"width", 80}, {"height", 30}, {"hole_diameter", 10}});
  Loop2 moved = s.profile.loops[1];
  moved[0].center = moved[0].center + Vec2d{1, 0};
  EXPECT_FALSE(express_loop_in_sketch(s, 1, moved));
  EXPECT_TRUE(sketch_describes_profile(s));
  Loop2 bigger = s.profile.loops[1];
  bigger[0].radius = 6;
  Expected<std::string> how = express_loop_in_sketch(s, 1, bigger);
  ASSERT_TRUE(how) << how.error().message;
  EXPECT_NE(how->find("hole_diameter 10 -> 12"), std::string::npos) << *how;
  EXPECT_NEAR(s.profile.loops[1][0].radius, 6, 1e-7);
  EXPECT_TRUE(sketch_describes_profile(s));
}

TEST(ModelRepair, SnapsPlanes) {
  ParametricModel m = fixtures::cut_from_top();
  m.extrusions[1].end = 30.2;  // E1 = E0 in recipe C
  m.extrusions[1].start = 10.3;  // near the base's start plane S0 = 10
  EXPECT_FALSE(validate_model(m));
  RepairReport rep = snap_planes(m);
  EXPECT_TRUE(validate_model(m));
  EXPECT_EQ(m.extrusions[1].end, 30.0);
  EXPECT_EQ(m.extrusions[1].start, 10.0);
  ASSERT_EQ(rep.actions.size(), 2u) << rep.describe();
  EXPECT_NEAR(rep.actions[0].magnitude, 0.2, 1e-12);
  EXPECT_NEAR(rep.actions[1].magnitude, 0.3, 1e-12);
  // Far planes are left alone.
  m.extrusions[1].start = 21;
  EXPECT_TRUE(snap_planes(m).actions.empty());
}

TEST(ModelRepair, SnapsACutOntoTheFacesItStopsShortOf) {
  // A hole cut along x through a plate whose x faces are its sketch's edges (x = 12 and 52): ending a
  // hundredth of a voxel inside them, it would leave a skin over each end of the hole.
  ParametricModel m = fixtures::orthogonal_cut();
  m.extrusions[1].start = 12.01;
  m.extrusions[1].end = 51.99;
  RepairReport rep = snap_planes_to_faces(m);
  ASSERT_EQ(rep.actions.size(), 2u) << rep.describe();
  EXPECT_EQ(m.extrusions[1].start, 12.0);
  EXPECT_EQ(m.extrusions[1].end, 52.0);
  EXPECT_NEAR(rep.actions[0].magnitude, 0.01, 1e-9);
  EXPECT_NE(rep.actions[0].what.find("side face of extrusion 0"), std::string::npos) << rep.describe();
  EXPECT_TRUE(validate_model(m));
  EXPECT_TRUE(snap_planes_to_faces(m).actions.empty());
  // With cut_through, a cut that meets the outermost faces goes that far through them.
  SnapOptions through;
  through.cut_through = 0.25;
  m.extrusions[1].start = 12.01;
  m.extrusions[1].end = 52.0;
  rep = snap_planes_to_faces(m, through);
  ASSERT_EQ(rep.actions.size(), 2u) << rep.describe();
  EXPECT_EQ(m.extrusions[1].start, 11.75);
  EXPECT_EQ(m.extrusions[1].end, 52.25);
  // A blind cut, a voxel short of the face, stays blind; a plane on no face's value stays.
  m.extrusions[1].start = 13;
  m.extrusions[1].end = 40;
  EXPECT_TRUE(snap_planes_to_faces(m).actions.empty());
  EXPECT_EQ(m.extrusions[1].start, 13.0);
}

TEST(ModelRepair, MakesCirclesConcentric) {
  ParametricModel m = fixtures::boss_on_base();
  // Base: plate with a hole centred at (32, 32); boss circle off by (0.3, -0.4).
  m.extrusions[0].sketches[0] = fixtures::at_corner(
      fixtures::sketch("plate_with_hole", {{"width", 40}, {"height", 30}, {"hole_diameter", 6}}, {0, 0}), 12, 17);
  m.extrusions[1].sketches[0] = fixtures::at_center(m.extrusions[1].sketches[0], 32.3, 31.6);
  RepairReport rep = snap_concentric_circles(m);
  ASSERT_EQ(rep.actions.size(), 1u) << rep.describe();
  EXPECT_NEAR(rep.actions[0].magnitude, 0.5, 1e-9);
  const ModelSketch& boss = m.extrusions[1].sketches[0];
  const Vec2d c = boss.translation + boss.profile.loops[0][0].center * boss.scale;
  EXPECT_NEAR(c.x, 32, 1e-9);
  EXPECT_NEAR(c.y, 32, 1e-9);
  EXPECT_TRUE(snap_concentric_circles(m).actions.empty());
}

}  // namespace
}  // namespace prismcad
