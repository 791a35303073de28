// The design-intent score (core/eval/intent_score.h) on hand-made DeepCAD fixtures whose score is known
// exactly: the plate with two equal holes (tests/data/cad_json/deepcad_plate_holes.json) against the
// template that rebuilds it (everything found), against a result with a rectangle where a hole is (a
// miss of that circle, its cylinder and the equal pair; an extrusion too many), and as a failure (every
// item missed); the bushing's truth (merged circles, blind bore); the tolerances of the circle test;
// the JSON line and the summary table.
#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "core/cad/cad_solid.h"
#include "core/eval/eval_inputs.h"
#include "core/eval/eval_job.h"
#include "core/eval/intent_score.h"
#include "core/eval/summary_table.h"
#include "tests/eval/eval_test_util.h"
#include "tests/model/model_fixtures.h"

namespace prismcad {
namespace {

const std::string kFixtures = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/cad_json/";

EvalInput load_fixture(const std::string& name) {
  auto in = load_eval_input({kFixtures + name, 0, true});
  EXPECT_TRUE(in) << (in ? "" : in.error().message);
  return in ? std::move(*in) : EvalInput{};
}

// Canonical point of a source point (mm) of `in`.
Vec3d canonical(const EvalInput& in, Vec3d mm) { return in.to_source.to_canonical(mm); }

// A template placed so that its profile's lower-left corner sits at the source point `corner_mm`,
// sized in mm (sketch units) and scaled into voxels.
ModelSketch placed(const EvalInput& in, const std::string& name, const std::vector<std::pair<std::string, double>>& values,
                   Vec3d corner_mm) {
  ModelSketch s = fixtures::sketch(name, values, {0, 0}, 1.0 / in.to_source.scale);
  const Vec3d c = canonical(in, corner_mm);
  return fixtures::at_corner(std::move(s), c.x, c.y);
}

double z_of(const EvalInput& in, double z_mm) { return canonical(in, {0, 0, z_mm}).z; }

IntentScore score(const EvalInput& in, const ParametricModel& m) {
  auto solid = build_solid(m);
  EXPECT_TRUE(solid) << (solid ? "" : solid.error().message);
  auto moved = reference_solid(*solid, in.to_source);
  EXPECT_TRUE(moved);
  const IntentGeometry g = model_intent(m, in.to_source, &*moved);
  return score_intent(*in.intent_truth, &g);
}

// A score through an eval line's JSON and back (nullopt when the line or its intent does not read).
std::optional<IntentScore> through_json_line(const IntentScore& s) {
  EvalRecord rec;
  rec.input = "plate";
  rec.intent = s;
  auto back = record_from_json_line(record_to_json_line(rec));
  if (!back || !back->intent) return std::nullopt;
  return back->intent;
}

TEST(IntentScore, PlateWithHolesTruth) {
  const EvalInput in = load_fixture("deepcad_plate_holes.json");
  ASSERT_TRUE(in.intent_truth);
  const IntentTruth& t = *in.intent_truth;
  EXPECT_NEAR(t.size, 70.0, 1e-6);
  ASSERT_EQ(t.geometry.circles.size(), 2u);
  for (const IntentCircle& c : t.geometry.circles) {
    EXPECT_NEAR(c.radius, 5.0, 1e-9);
    EXPECT_NEAR(std::fabs(c.normal.z), 1.0, 1e-12);
    EXPECT_NEAR(c.center.y, 17.5, 1e-9);
  }
  ASSERT_EQ(t.geometry.cylinders.size(), 2u);
  for (const SolidCylinder& c : t.geometry.cylinders) EXPECT_NEAR(c.radius, 5.0, 1e-9);
  EXPECT_EQ(t.geometry.extrusions, 1);
  EXPECT_EQ(t.geometry.through_holes, 2);
}

TEST(IntentScore, BushingTruthMergesOneCircleSketchedTwice) {
  // The disk r = 10 mm is extruded and cut again on the same axis: one circle; rings 14 and 20 mm.
  const EvalInput in = load_fixture("deepcad_bushing.json");
  ASSERT_TRUE(in.intent_truth);
  const IntentGeometry& g = in.intent_truth->geometry;
  std::vector<double> radii;
  for (const IntentCircle& c : g.circles) radii.push_back(c.radius);
  std::sort(radii.begin(), radii.end());
  ASSERT_EQ(radii.size(), 3u);
  EXPECT_NEAR(radii[0], 10.0, 1e-9);
  EXPECT_NEAR(radii[1], 14.0, 1e-9);
  EXPECT_NEAR(radii[2], 20.0, 1e-9);
  // Faces: the bore (r 10), the wall above the flange (r 14), the flange's rim (r 20).
  std::vector<double> cyl;
  for (const SolidCylinder& c : g.cylinders) cyl.push_back(c.radius);
  std::sort(cyl.begin(), cyl.end());
  ASSERT_EQ(cyl.size(), 3u);
  EXPECT_NEAR(cyl[0], 10.0, 1e-9);
  EXPECT_NEAR(cyl[1], 14.0, 1e-9);
  EXPECT_NEAR(cyl[2], 20.0, 1e-9);
  EXPECT_EQ(g.extrusions, 3);
  EXPECT_EQ(g.through_holes, 0);  // the bore is blind
  const IntentScore none = score_intent(*in.intent_truth, nullptr);
  EXPECT_EQ(none.gt_equal_pairs, 0);
}

TEST(IntentScore, ACircleTheSolidDoesNotShowIsNoCircle) {
  // A square with a hole and the disk that fills it, extruded one after the other: a box.
  const EvalInput in = load_fixture("deepcad_filled_hole.json");
  ASSERT_TRUE(in.intent_truth);
  const IntentGeometry& g = in.intent_truth->geometry;
  EXPECT_TRUE(g.circles.empty());
  EXPECT_TRUE(g.cylinders.empty());
  EXPECT_EQ(g.extrusions, 2);
  EXPECT_EQ(g.through_holes, 0);
}

TEST(IntentScore, TheRightTemplateFindsEverything) {
  const EvalInput in = load_fixture("deepcad_plate_holes.json");
  ASSERT_TRUE(in.intent_truth);
  ParametricModel m;
  m.recipe = 0;
  m.extrusions.push_back(fixtures::extrusion(
      Axis::Z, BoolOp::New, z_of(in, 0), z_of(in, 10),
      {placed(in, "plate_with_two_holes", {{"width", 70}, {"height", 35}, {"hole_diameter", 10}, {"hole_spacing", 40}}, {0, 0, 0})}));
  const IntentScore s = score(in, m);
  EXPECT_EQ(s.gt_circles, 2);
  EXPECT_EQ(s.circles, 2);
  EXPECT_EQ(s.gt_cylinders, 2);
  EXPECT_EQ(s.cylinders, 2);
  EXPECT_EQ(s.gt_extrusions, 1);
  EXPECT_EQ(s.extrusions, 1);
  EXPECT_EQ(s.gt_holes, 2);
  EXPECT_EQ(s.holes, 2);
  EXPECT_EQ(s.gt_equal_pairs, 1);
  EXPECT_EQ(s.equal_pairs, 1);

  // Holes 16 % too large: the circles and cylinders are missed, the pair stays equal but unmatched.
  ParametricModel big = m;
  big.extrusions[0].sketches[0] =
      placed(in, "plate_with_two_holes", {{"width", 70}, {"height", 35}, {"hole_diameter", 11.6}, {"hole_spacing", 40}}, {0, 0, 0});
  const IntentScore b = score(in, big);
  EXPECT_EQ(b.circles, 0);
  EXPECT_EQ(b.cylinders, 0);
  EXPECT_EQ(b.equal_pairs, 0);
  EXPECT_EQ(b.holes, 2);
  // Where the misses went: both circles came back at the wrong size.
  EXPECT_EQ(b.missed_off, 2);
  EXPECT_EQ(b.missed_shape, 0);
  EXPECT_EQ(b.missed_none, 0);
  // A plate without holes: no loop for either circle.
  ParametricModel bare = m;
  bare.extrusions[0].sketches[0] = placed(in, "rectangle", {{"width", 70}, {"height", 35}}, {0, 0, 0});
  const IntentScore n = score(in, bare);
  EXPECT_EQ(n.circles, 0);
  EXPECT_EQ(n.missed_none, 2);
  EXPECT_EQ(n.missed_off + n.missed_shape, 0);
  EXPECT_EQ(n.missed_axis, 0);  // the plate is extruded along the holes' axis
  // The same box extruded along x (a 35 x 10 rectangle in y-z): no extrusion along the holes at all.
  // Recipe z is the input's x (recipe x its y, recipe y its z).
  ParametricModel side;
  side.recipe = 0;
  for (const Orientation& o : all_orientations())
    if (o.src == std::array<int, 3>{1, 2, 0} && !o.flip[0] && !o.flip[1] && !o.flip[2]) side.orientation = o;
  ASSERT_EQ(side.orientation.src[2], 0);
  const Vec3d lo = canonical(in, {0, 0, 0}), hi = canonical(in, {70, 0, 0});
  side.extrusions.push_back(fixtures::extrusion(
      Axis::Z, BoolOp::New, lo.x, hi.x,
      {fixtures::at_corner(fixtures::sketch("rectangle", {{"width", 35}, {"height", 10}}, {0, 0}, 1.0 / in.to_source.scale), lo.y, lo.z)}));
  const IntentScore x = score(in, side);
  EXPECT_EQ(x.circles, 0);
  EXPECT_EQ(x.missed_none, 2);
  EXPECT_EQ(x.missed_axis, 2);
  const std::optional<IntentScore> xback = through_json_line(x);
  ASSERT_TRUE(xback);
  EXPECT_EQ(xback->missed_axis, 2);

  // Through score_reconstruction: the same counts land in the record and survive its JSON line.
  ReconstructResult r;
  auto solid = build_solid(m);
  ASSERT_TRUE(solid);
  r.solid = *solid;
  r.valid = true;
  r.model = m;
  EvalRecord rec;
  rec.input = "plate";
  score_intent_into(r, in, IntentOptions{}, rec);
  ASSERT_TRUE(rec.intent);
  EXPECT_EQ(rec.intent->circles, 2);
  auto back = record_from_json_line(record_to_json_line(rec));
  ASSERT_TRUE(back);
  ASSERT_TRUE(back->intent);
  EXPECT_EQ(back->intent->gt_circles, 2);
  EXPECT_EQ(back->intent->circles, 2);
  EXPECT_EQ(back->intent->cylinders, 2);
  EXPECT_EQ(back->intent->extrusions, 1);
  EXPECT_EQ(back->intent->holes, 2);
  EXPECT_EQ(back->intent->equal_pairs, 1);
}

TEST(IntentScore, ARectangleForAHoleIsAMiss) {
  // The plate as a rectangle, the holes cut by a second extrusion: a circle where the first hole is and
  // a 10 x 10 square where the second is. The volume is close, the intent is not: one circle and one
  // cylinder of two, no equal pair, two extrusions for one; the through holes are still two.
  const EvalInput in = load_fixture("deepcad_plate_holes.json");
  ASSERT_TRUE(in.intent_truth);
  ParametricModel m;
  m.recipe = 2;  // C: new, then cut along z
  m.extrusions.push_back(fixtures::extrusion(Axis::Z, BoolOp::New, z_of(in, 0), z_of(in, 10),
                                             {placed(in, "rectangle", {{"width", 70}, {"height", 35}}, {0, 0, 0})}));
  m.extrusions.push_back(fixtures::extrusion(Axis::Z, BoolOp::Cut, z_of(in, 0), z_of(in, 10),
                                             {placed(in, "circle", {{"diameter", 10}}, {10, 12.5, 0}),
                                              placed(in, "rectangle", {{"width", 10}, {"height", 10}}, {50, 12.5, 0})}));
  const IntentScore s = score(in, m);
  EXPECT_EQ(s.circles, 1);
  EXPECT_EQ(s.cylinders, 1);
  EXPECT_EQ(s.extrusions, 2);
  EXPECT_EQ(s.holes, 2);
  EXPECT_EQ(s.gt_equal_pairs, 1);
  EXPECT_EQ(s.equal_pairs, 0);
  // The missed circle had a loop of another shape at its place; the class survives the JSON line.
  EXPECT_EQ(s.missed_shape, 1);
  EXPECT_EQ(s.missed_off + s.missed_none, 0);
  const std::optional<IntentScore> back = through_json_line(s);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->missed_shape, 1);
}

TEST(IntentScore, AFailureMissesEverythingAndGridsHaveNoScore) {
  const EvalInput in = load_fixture("deepcad_plate_holes.json");
  ASSERT_TRUE(in.intent_truth);
  ReconstructResult failed;  // no solid
  EvalRecord rec;
  score_intent_into(failed, in, IntentOptions{}, rec);
  ASSERT_TRUE(rec.intent);
  EXPECT_EQ(rec.intent->gt_circles, 2);
  EXPECT_EQ(rec.intent->circles, 0);
  EXPECT_EQ(rec.intent->cylinders, 0);
  EXPECT_FALSE(rec.intent->extrusions);
  EXPECT_FALSE(rec.intent->holes);
  EXPECT_EQ(rec.intent->equal_pairs, 0);

  const std::string dir = testing::TempDir() + "pc_intent_sample";
  test::write_box_sample(dir);
  auto grid = load_eval_input({dir, 0, false});
  ASSERT_TRUE(grid);
  EXPECT_FALSE(grid->intent_truth);
  EvalRecord g;
  score_intent_into(failed, *grid, IntentOptions{}, g);
  EXPECT_FALSE(g.intent);
}

TEST(IntentScore, CircleTolerances) {
  const IntentCircle t{{10, 20, 0}, {0, 0, 1}, 5.0};
  const double size = 100;  // centres within 2 mm, radii within 0.75 mm
  auto with = [&](Vec3d c, Vec3d n, double r) { return circle_matches(t, {c, n, r}, size); };
  EXPECT_TRUE(with({10, 20, 0}, {0, 0, -1}, 5.0));        // the normal's sign does not matter
  EXPECT_TRUE(with({10, 20, 37}, {0, 0, 1}, 5.0));        // nor the plane's offset along it
  EXPECT_TRUE(with({11.9, 20, 0}, {0, 0, 1}, 5.0));
  EXPECT_FALSE(with({12.1, 20, 0}, {0, 0, 1}, 5.0));
  EXPECT_TRUE(with({10, 20, 0}, {0, 0, 1}, 5.7));
  EXPECT_FALSE(with({10, 20, 0}, {0, 0, 1}, 5.8));
  EXPECT_TRUE(with({10, 20, 0}, {0, 0, 1}, 4.3));
  EXPECT_FALSE(with({10, 20, 0}, {0, 0, 1}, 4.2));
  EXPECT_FALSE(with({10, 20, 0}, {0, std::sin(0.06), std::cos(0.06)}, 5.0));  // 3.4° off parallel
  EXPECT_FALSE(with({10, 20, 0}, {1, 0, 0}, 5.0));

  // Loops of arcs on one centre are circles; a slot (arcs and lines) is not.
  Profile p;
  p.loops.push_back({Curve2::arc({1, 2}, 3, 0, 3.14159265358979), Curve2::arc({1, 2}, 3, 3.14159265358979, 3.14159265358979)});
  p.loops.push_back({Curve2::circle({5, 5}, 1, false)});
  p.loops.push_back({Curve2::arc({0, 0}, 1, 0, 3.14159265358979), Curve2::line({-1, 0}, {1, 0})});
  const auto loops = circular_loops(p);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_NEAR(loops[0].second, 3.0, 1e-12);
  EXPECT_NEAR(loops[1].second, 1.0, 1e-12);
}

TEST(IntentScore, SummaryTableHasTheIntentColumns) {
  EvalRecord a, b, grid;
  a.input = "a.json";
  a.source = "deepcad";
  a.valid = true;
  a.intent = IntentScore{2, 2, 2, 1, 1, 1, 2, 2, 1, 1};
  b.input = "b.json";
  b.source = "deepcad";
  b.intent = IntentScore{10, 0, 4, 0, 3, std::nullopt, 1, std::nullopt, 6, 0};  // a failure
  grid.input = "g.npy";
  grid.source = "voxel";
  grid.valid = true;
  const std::string t = summary_markdown({a, b, grid});
  EXPECT_NE(t.find("#### Design intent"), std::string::npos) << t;
  EXPECT_NE(t.find("| circles found | circles, parts with ≤ 8 | cylindrical faces found | extrusion count right | "
                   "multi-extrusion parts multi | through-hole count right | equal pairs kept |"),
            std::string::npos)
      << t;
  // all: 2 parts; circles 2 / 12; ≤ 8 circles: a only, 2 / 2; cylinders 1 / 6; extrusions a right;
  // multi: b only (3 extrusions), missed; holes: a right, b missed; pairs 1 / 7.
  EXPECT_NE(t.find("| all | 2 | 2 / 12 (16.7%) | 2 / 2 (100.0%) | 1 / 6 (16.7%) | 1 / 2 (50.0%) | 0 / 1 (0.0%) | "
                   "1 / 2 (50.0%) | 1 / 7 (14.3%) |"),
            std::string::npos)
      << t;
  EXPECT_EQ(summary_markdown({grid}).find("Design intent"), std::string::npos);
}

}  // namespace
}  // namespace prismcad
