// Design intent (core/model/design_intent.h): each rule on hand-made models from the real templates,
// with holes merged into the plate's sketch as a reconstruction merges them (compose_sketch.h). Each
// rule fires where the relation nearly holds (and the constraint then holds exactly, and an edit of
// the driving dimension moves every bound hole), and not where it is off by more than its tolerance.

#include <gtest/gtest.h>

#include <cmath>

#include "core/infer/compose_sketch.h"
#include "core/model/design_intent.h"
#include "core/model/model_repair.h"
#include "core/sketch/solver.h"
#include "tests/model/model_fixtures.h"

namespace prismcad {
namespace {

using fixtures::at_center;
using fixtures::at_corner;
using fixtures::sketch;

// The 40 x 30 voxel plate at [12, 52] x [17, 47] (scale 0.5) with circle holes merged at the given
// centres (voxels) and diameters (voxels).
ModelSketch plate_with_holes(const std::vector<std::pair<Vec2d, double>>& holes) {
  ModelSketch s = at_corner(sketch("rectangle", {{"width", 80}, {"height", 60}}, {0, 0}, 0.5), 12, 17);
  int i = 1;
  for (const auto& [c, d] : holes) {
    ModelSketch h = at_center(sketch("circle", {{"diameter", 2 * d}}, {0, 0}, 0.5), c.x, c.y);
    Expected<ModelSketch> m = merge_hole_sketch(s, h, "hole" + std::to_string(i++) + "_");
    if (!m) throw std::runtime_error(m.error().message);
    s = std::move(*m);
  }
  return s;
}

ParametricModel plate_model(const std::vector<std::pair<Vec2d, double>>& holes) {
  ParametricModel m;
  m.recipe = 0;
  m.extrusions.push_back(fixtures::extrusion(Axis::Z, BoolOp::New, 10, 20, {plate_with_holes(holes)}));
  return m;
}

// Hole centres of the first sketch in (u, v) voxels.
std::vector<Vec2d> hole_centres(const ParametricModel& m, size_t e = 0) {
  const ModelSketch& s = m.extrusions[e].sketches[0];
  std::vector<Vec2d> out;
  for (size_t l = 1; l < s.profile.loops.size(); ++l) out.push_back(s.translation + s.profile.loops[l][0].center * s.scale);
  return out;
}

DesignIntentOptions only(const std::string& rule) {
  DesignIntentOptions o;
  o.symmetric = rule == "symmetric";
  o.aligned = rule == "aligned";
  o.edge_distance = rule == "edge_distance";
  o.concentric = rule == "concentric";
  o.through_holes = rule == "through_hole";
  return o;
}

// Sets a dimension of sketch (0, 0), re-solves it and re-evaluates the profile.
void edit(ParametricModel& m, const std::string& dim, double value) {
  ModelSketch& s = m.extrusions[0].sketches[0];
  ASSERT_TRUE(s.sketch.set_dimension(dim, value));
  Expected<SolveReport> r = solve_sketch(s.sketch);
  ASSERT_TRUE(r && r->solved()) << (r ? r->describe(s.sketch) : r.error().message);
  Expected<Profile> p = sketch_profile(s.sketch);
  ASSERT_TRUE(p);
  s.profile = std::move(*p);
}

TEST(DesignIntent, SymmetricHolesAboutTheCentreLine) {
  ParametricModel m = plate_model({{{22.0, 27.2}, 5.0}, {{42.3, 27.0}, 5.0}});
  const DesignIntentReport r = apply_design_intent(m, only("symmetric"));
  ASSERT_EQ(r.count("symmetric"), 1) << r.describe();
  EXPECT_NE(r.applied[0].what.find("vertical centre line"), std::string::npos) << r.applied[0].what;
  EXPECT_TRUE(validate_model(m));
  EXPECT_TRUE(sketch_describes_profile(m.extrusions[0].sketches[0]));
  std::vector<Vec2d> c = hole_centres(m);
  EXPECT_NEAR(c[0].x + c[1].x, 64.0, 1e-7);
  EXPECT_NEAR(c[0].y, c[1].y, 1e-7);
  EXPECT_NEAR(c[0].x, 22.0, 1e-7);  // the first hole stays, the second mirrors it
  // hole2's own offsets are gone; widening the plate keeps the pair symmetric about its new centre line.
  EXPECT_FALSE(m.extrusions[0].sketches[0].sketch.find_dimension("hole2_dx").valid());
  EXPECT_FALSE(m.extrusions[0].sketches[0].sketch.find_dimension("hole2_dy").valid());
  edit(m, "width", 100);
  c = hole_centres(m);
  EXPECT_NEAR(c[0].x + c[1].x, 2 * (12.0 + 25.0), 1e-6);  // the plate grows to the right of its corner anchor
  EXPECT_NEAR(c[0].y, c[1].y, 1e-7);
}

TEST(DesignIntent, NoSymmetryWhenThePairIsOffTheCentreLine) {
  ParametricModel m = plate_model({{{22.0, 27.0}, 5.0}, {{44.0, 27.3}, 5.0}});  // midpoint 1 voxel off the centre
  const DesignIntentReport r = apply_design_intent(m, only("symmetric"));
  EXPECT_EQ(r.count("symmetric"), 0) << r.describe();
  // Nor for holes of different sizes.
  ParametricModel d = plate_model({{{22.0, 27.2}, 5.0}, {{42.3, 27.0}, 8.0}});
  EXPECT_EQ(apply_design_intent(d, only("symmetric")).count("symmetric"), 0);
}

TEST(DesignIntent, HoleOnTheCentreLine) {
  // A hole 0.3 voxel right of the plate's vertical centre line (u = 32) goes on it; one 1.2 voxels off does not.
  ParametricModel m = plate_model({{{32.3, 25.0}, 4.0}, {{20.0, 40.0}, 3.0}, {{33.2, 41.0}, 3.0}});
  const DesignIntentReport r = apply_design_intent(m, only("symmetric"));
  ASSERT_EQ(r.count("symmetric"), 1) << r.describe();
  EXPECT_EQ(r.applied[0].detail, "on_vertical");
  std::vector<Vec2d> c = hole_centres(m);
  EXPECT_NEAR(c[0].x, 32.0, 1e-7);
  EXPECT_NEAR(c[2].x, 33.2, 1e-7);
  edit(m, "width", 100);  // the centre line moves to u = 37, the hole with it
  c = hole_centres(m);
  EXPECT_NEAR(c[0].x, 37.0, 1e-6);
  EXPECT_NEAR(c[1].x, 20.0, 1e-6);
}

TEST(DesignIntent, AlignedCentres) {
  ParametricModel m = plate_model({{{20.0, 25.0}, 4.0}, {{40.0, 25.3}, 4.0}});
  const DesignIntentReport r = apply_design_intent(m, only("aligned"));
  ASSERT_EQ(r.count("aligned"), 1) << r.describe();
  EXPECT_NE(r.applied[0].what.find("horizontal line"), std::string::npos);
  const std::vector<Vec2d> c = hole_centres(m);
  EXPECT_NEAR(c[0].y, c[1].y, 1e-7);
  EXPECT_NEAR(c[0].x, 20.0, 1e-7);
  EXPECT_NEAR(c[1].x, 40.0, 1e-7);
  EXPECT_NEAR(r.applied[0].magnitude, 0.3, 1e-6);
  // Moving the first hole up moves the second with it.
  edit(m, "hole1_dy", m.extrusions[0].sketches[0].sketch.dimensions[size_t(m.extrusions[0].sketches[0].sketch.find_dimension("hole1_dy").v)].value + 4);
  const std::vector<Vec2d> e = hole_centres(m);
  EXPECT_NEAR(e[0].y, c[0].y + 2.0, 1e-6);
  EXPECT_NEAR(e[1].y, e[0].y, 1e-7);
}

TEST(DesignIntent, NoAlignmentBeyondTheTolerance) {
  ParametricModel m = plate_model({{{20.0, 25.0}, 4.0}, {{40.0, 26.0}, 4.0}});
  EXPECT_EQ(apply_design_intent(m, only("aligned")).count("aligned"), 0);
  const std::vector<Vec2d> c = hole_centres(m);
  EXPECT_NEAR(c[1].y - c[0].y, 1.0, 1e-7);
}

TEST(DesignIntent, EqualEdgeDistancesShareOneDimension) {
  // Hole 1 is 6 voxels from the left edge, hole 2 6.2 from the right edge; no other distances match.
  ParametricModel m = plate_model({{{18.0, 38.0}, 3.0}, {{45.8, 21.0}, 3.0}});
  const DesignIntentReport r = apply_design_intent(m, only("edge_distance"));
  ASSERT_EQ(r.count("edge_distance"), 1) << r.describe();
  const Sketch& k = m.extrusions[0].sketches[0].sketch;
  const DimensionId d = k.find_dimension("hole_edge_distance");
  ASSERT_TRUE(d.valid());
  EXPECT_NEAR(k.dimensions[size_t(d.v)].value * 0.5, 6.1, 1e-9);
  std::vector<Vec2d> c = hole_centres(m);
  EXPECT_NEAR(c[0].x - 12.0, 52.0 - c[1].x, 1e-7);
  // One dimension drives both: 10 sketch units = 5 voxels from each edge.
  edit(m, "hole_edge_distance", 10.0);
  c = hole_centres(m);
  EXPECT_NEAR(c[0].x, 17.0, 1e-7);
  EXPECT_NEAR(c[1].x, 47.0, 1e-7);
  EXPECT_NEAR(c[0].y, 38.0, 1e-6);  // the other coordinates are the holes' own
  EXPECT_NEAR(c[1].y, 21.0, 1e-6);
}

TEST(DesignIntent, NoEqualEdgeDistanceBeyondTheTolerance) {
  ParametricModel m = plate_model({{{18.0, 38.0}, 3.0}, {{45.0, 21.0}, 3.0}});  // 6 and 7
  EXPECT_EQ(apply_design_intent(m, only("edge_distance")).count("edge_distance"), 0);
}

// Recipe C: a round boss z in [10, 30] with a bore cut from its top, z in [20, 30].
ParametricModel boss_with_bore(Vec2d bore, double bore_d) {
  ParametricModel m;
  m.recipe = 2;
  m.extrusions.push_back(fixtures::extrusion(Axis::Z, BoolOp::New, 10, 30, {at_center(sketch("circle", {{"diameter", 20}}), 32, 32)}));
  m.extrusions.push_back(fixtures::extrusion(Axis::Z, BoolOp::Cut, 20, 30, {at_center(sketch("circle", {{"diameter", bore_d}}), bore.x, bore.y)}));
  return m;
}

Vec2d outer_centre(const ParametricModel& m, size_t e) {
  const ModelSketch& s = m.extrusions[e].sketches[0];
  return s.translation + s.profile.loops[0][0].center * s.scale;
}

TEST(DesignIntent, BoreConcentricWithBoss) {
  ParametricModel m = boss_with_bore({32.5, 31.7}, 8);
  const DesignIntentReport r = apply_design_intent(m, only("concentric"));
  ASSERT_EQ(r.count("concentric"), 1) << r.describe();
  EXPECT_NEAR(norm(outer_centre(m, 1) - Vec2d{32, 32}), 0.0, 1e-9);
  EXPECT_NEAR(m.extrusions[1].sketches[0].profile.loops[0][0].radius, 4.0, 1e-9);  // size unchanged
  EXPECT_TRUE(validate_model(m));
  ParametricModel far = boss_with_bore({33.5, 32}, 8);  // 1.5 voxels off
  EXPECT_EQ(apply_design_intent(far, only("concentric")).count("concentric"), 0);
  EXPECT_NEAR(outer_centre(far, 1).x, 33.5, 1e-9);
}

// Recipe C: the plate z in [10, 30] with a hole, and a cut circle z in [20, 30].
ParametricModel plate_hole_and_cut(Vec2d cut, double cut_d) {
  ParametricModel m;
  m.recipe = 2;
  m.extrusions.push_back(fixtures::extrusion(Axis::Z, BoolOp::New, 10, 30, {plate_with_holes({{{32, 32}, 6}})}));
  m.extrusions.push_back(fixtures::extrusion(Axis::Z, BoolOp::Cut, 20, 30, {at_center(sketch("circle", {{"diameter", cut_d}}), cut.x, cut.y)}));
  return m;
}

TEST(DesignIntent, ThroughHoleBecomesOneFeature) {
  ParametricModel m = plate_hole_and_cut({32.3, 32.1}, 6.4);
  const DesignIntentReport r = apply_design_intent(m, only("through_hole"));
  ASSERT_EQ(r.count("through_hole"), 1) << r.describe();
  const ModelSketch& cut = m.extrusions[1].sketches[0];
  EXPECT_NEAR(norm(outer_centre(m, 1) - Vec2d{32, 32}), 0.0, 1e-9);
  EXPECT_NEAR(cut.profile.loops[0][0].radius * cut.scale, 3.0, 1e-7);
  EXPECT_TRUE(sketch_describes_profile(cut));  // the diameter is the sketch's own dimension
  EXPECT_NEAR(cut.sketch.dimensions[0].value * cut.scale, 6.0, 1e-7);
  ParametricModel other = plate_hole_and_cut({32.3, 32.1}, 7.6);  // diameters 6 and 7.6
  EXPECT_EQ(apply_design_intent(other, only("through_hole")).count("through_hole"), 0);
}

TEST(DesignIntent, ScoreGuardRejectsARelationThatCostsIoU) {
  ParametricModel m = plate_model({{{20.0, 25.0}, 4.0}, {{40.0, 25.3}, 4.0}});
  const ParametricModel before = m;
  // A score that drops by 0.01 as soon as a hole moves.
  auto score = [&](const ParametricModel& x) {
    const std::vector<Vec2d> a = hole_centres(x), b = hole_centres(before);
    return norm(a[0] - b[0]) + norm(a[1] - b[1]) > 1e-9 ? 0.99 : 1.0;
  };
  const DesignIntentReport r = apply_design_intent(m, only("aligned"), score);
  EXPECT_EQ(r.count("aligned"), 0);
  ASSERT_EQ(r.rejected.size(), 2u);  // moving the second hole, then the first
  EXPECT_NE(r.rejected[0].find("IoU"), std::string::npos);
  EXPECT_TRUE(models_equal(m, before));
  // Within the allowed drop it applies.
  DesignIntentOptions o = only("aligned");
  o.max_iou_drop = 0.02;
  EXPECT_EQ(apply_design_intent(m, o, score).count("aligned"), 1);
}

TEST(DesignIntent, AllRulesTogetherKeepTheModelValid) {
  // A bolt pattern: four holes near the corners, nearly symmetric both ways.
  ParametricModel m = plate_model({{{18.1, 23.0}, 3.0}, {{45.8, 23.2}, 3.0}, {{18.0, 41.1}, 3.0}, {{46.1, 40.8}, 3.0}});
  const DesignIntentReport r = apply_design_intent(m);
  EXPECT_GE(r.count("symmetric"), 2) << r.describe();
  EXPECT_TRUE(validate_model(m));
  EXPECT_TRUE(sketch_describes_profile(m.extrusions[0].sketches[0]));
  Sketch k = m.extrusions[0].sketches[0].sketch;
  Expected<SolveReport> s = solve_sketch(k);
  ASSERT_TRUE(s && s->solved());
  EXPECT_EQ(s->dof, 0);
}

}  // namespace
}  // namespace prismcad
