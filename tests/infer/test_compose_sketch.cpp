#include <gtest/gtest.h>

#include <cmath>

#include "core/infer/compose_sketch.h"
#include "core/sketch/constraint_eval.h"
#include "core/sketch/geometry.h"
#include "core/sketch/solver.h"
#include "core/sketch/template_library.h"
#include "tests/model/model_fixtures.h"

namespace prismcad {
namespace {

using fixtures::library;  // the bundled template library (tests/model/model_fixtures.h)

Sketch solved(const std::string& name, const std::vector<std::pair<std::string, double>>& values) {
  const Sketch* t = library().find(name);
  EXPECT_NE(t, nullptr) << name;
  if (!t) return {};
  auto s = instantiate_template(*t, values);
  EXPECT_TRUE(s) << (s ? "" : s.error().message);
  return s ? *s : Sketch{};
}

double dimension(const Sketch& s, const std::string& name) {
  const DimensionId d = s.find_dimension(name);
  EXPECT_TRUE(d.valid()) << name;
  return d.valid() ? s.dimensions[size_t(d.v)].value : 0.0;
}

TEST(TurnSketch, QuarterTurnSwapsWidthAndHeightExtentsAndStillSolves) {
  const Sketch l = solved("l_shape", {});
  const Box2d b0 = profile_bounds(*sketch_profile(l));
  for (int q = 1; q < 4; ++q) {
    Sketch t = turn_sketch(l, q);
    auto rep = solve_sketch(t);
    ASSERT_TRUE(rep);
    EXPECT_TRUE(rep->solved()) << q << ": " << rep->describe(t);
    EXPECT_LT(max_relative_residual(t), 1e-7) << q;
    const Box2d b = profile_bounds(*sketch_profile(t));
    const Vec2d s0 = b0.size(), s = b.size();
    if (q % 2 == 1) {
      EXPECT_NEAR(s.x, s0.y, 1e-6);
      EXPECT_NEAR(s.y, s0.x, 1e-6);
    } else {
      EXPECT_NEAR(s.x, s0.x, 1e-6);
      EXPECT_NEAR(s.y, s0.y, 1e-6);
    }
    // Same dimensions, and changing one re-solves into the turned shape (the design intent holds).
    ASSERT_TRUE(t.set_dimension("width", dimension(t, "width") * 1.2));
    rep = solve_sketch(t);
    ASSERT_TRUE(rep);
    EXPECT_TRUE(rep->solved()) << q;
    const Vec2d s2 = profile_bounds(*sketch_profile(t)).size();
    EXPECT_NEAR(q % 2 == 1 ? s2.y : s2.x, 1.2 * s0.x, 1e-6) << q;
  }
}

ModelSketch placed(const Sketch& s, Vec2d t, double scale) {
  auto ms = make_model_sketch(s, t, scale, 0.9);
  EXPECT_TRUE(ms);
  return ms ? *ms : ModelSketch{};
}

TEST(MergeHole, CircleIntoRectangleKeepsBothLoopsWhereTheyWereAndSolves) {
  const ModelSketch outer = placed(solved("rectangle", {{"width", 50}, {"height", 30}}), {10, 12}, 0.5);
  const ModelSketch hole = placed(solved("circle", {{"diameter", 40}}), {20, 18}, 0.2);
  auto m = merge_hole_sketch(outer, hole, "hole1_");
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->profile.loops.size(), 2u);
  EXPECT_EQ(m->template_name, "rectangle");
  EXPECT_EQ(m->translation.x, outer.translation.x);
  EXPECT_EQ(m->scale, outer.scale);
  // The hole is a circle of placed diameter 40 * 0.2 = 8 centred where the hole sketch put it.
  const Profile p = m->placed_profile();
  const Curve2& c = p.loops[1][0];
  ASSERT_EQ(c.kind, CurveKind::Circle);
  const Profile hp = hole.placed_profile();
  EXPECT_NEAR(c.radius, 4.0, 1e-6);
  EXPECT_NEAR(c.center.x, hp.loops[0][0].center.x, 1e-6);
  EXPECT_NEAR(c.center.y, hp.loops[0][0].center.y, 1e-6);
  EXPECT_LT(loop_signed_area(p.loops[1]), 0.0);  // holes are clockwise
  EXPECT_NEAR(profile_area(p), 25.0 * 15.0 - M_PI * 16.0, 1e-6);
  // The hole's dimension is renamed and scaled into the outer sketch's units; offsets are dimensioned.
  EXPECT_NEAR(dimension(m->sketch, "hole1_diameter"), 40 * 0.2 / 0.5, 1e-9);
  EXPECT_TRUE(m->sketch.find_dimension("hole1_dx").valid());
  EXPECT_TRUE(m->sketch.find_dimension("hole1_dy").valid());
  EXPECT_LT(max_relative_residual(m->sketch), 1e-7);
  EXPECT_EQ(m->sketch.free_dof, outer.sketch.free_dof);

  // Editing the hole's offset moves the hole and nothing else; the constraints still solve.
  Sketch s = m->sketch;
  const double dx = dimension(s, "hole1_dx");
  ASSERT_TRUE(s.set_dimension("hole1_dx", dx + 4.0));
  auto rep = solve_sketch(s);
  ASSERT_TRUE(rep);
  ASSERT_TRUE(rep->solved()) << rep->describe(s);
  auto moved = sketch_profile(s);
  ASSERT_TRUE(moved);
  EXPECT_NEAR(std::abs(moved->loops[1][0].center.x - m->profile.loops[1][0].center.x), 4.0, 1e-6);
  EXPECT_NEAR(profile_area(*moved), profile_area(m->profile), 1e-6);
}

TEST(MergeHole, ConcentricCirclesBecomeCoincidentCentres) {
  const ModelSketch outer = placed(solved("circle", {{"diameter", 40}}), {32, 32}, 0.5);
  const ModelSketch hole = placed(solved("circle", {{"diameter", 40}}), {32.05, 31.98}, 0.2);
  auto m = merge_hole_sketch(outer, hole, "hole1_");
  ASSERT_TRUE(m) << m.error().message;
  const Profile p = m->placed_profile();
  ASSERT_EQ(p.loops.size(), 2u);
  EXPECT_NEAR(p.loops[1][0].center.x, 32.0, 1e-9);
  EXPECT_NEAR(p.loops[1][0].center.y, 32.0, 1e-9);
  EXPECT_FALSE(m->sketch.find_dimension("hole1_dx").valid());
  bool coincident = false;
  for (const auto& c : m->sketch.constraints) coincident = coincident || c.kind == ConstraintKind::Coincident;
  EXPECT_TRUE(coincident);
}

TEST(MergeHole, TwoHolesGetTheirOwnNames) {
  const ModelSketch outer = placed(solved("rectangle", {{"width", 60}, {"height", 30}}), {0, 0}, 1.0);
  const ModelSketch h1 = placed(solved("circle", {{"diameter", 8}}), {-15, 3}, 1.0);
  const ModelSketch h2 = placed(solved("circle", {{"diameter", 8}}), {15, 3}, 1.0);
  auto m1 = merge_hole_sketch(outer, h1, "hole1_");
  ASSERT_TRUE(m1) << m1.error().message;
  auto m2 = merge_hole_sketch(*m1, h2, "hole2_");
  ASSERT_TRUE(m2) << m2.error().message;
  EXPECT_EQ(m2->profile.loops.size(), 3u);
  EXPECT_TRUE(m2->sketch.find_dimension("hole1_diameter").valid());
  EXPECT_TRUE(m2->sketch.find_dimension("hole2_diameter").valid());
  EXPECT_LT(max_relative_residual(m2->sketch), 1e-7);
}

TEST(MergeHole, HoleSketchWithoutLoopIsAnError) {
  const ModelSketch outer = placed(solved("rectangle", {}), {0, 0}, 1.0);
  ModelSketch hole = outer;
  hole.sketch.loops.clear();
  auto m = merge_hole_sketch(outer, hole, "hole1_");
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("no loop"), std::string::npos);
}

}  // namespace
}  // namespace prismcad
