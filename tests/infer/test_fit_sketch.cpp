#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "core/infer/fit_sketch.h"
#include "core/infer/profile_loops.h"
#include "core/sketch/constraint_eval.h"
#include "core/sketch/geometry.h"
#include "core/sketch/solver.h"
#include "core/sketch/template_library.h"
#include "tests/model/model_fixtures.h"

namespace prismcad {
namespace {

using fixtures::library;  // the bundled template library (tests/model/model_fixtures.h)

// Target frame: 128² pixels covering [0, 32]² voxel units of the profile plane.
RasterFrame target_frame() {
  RasterFrame f;
  f.offset = {0, 0};
  f.scale = 0.25;
  return f;
}

// Mask of a template variation placed at (u, v) = t + s * p in target_frame().
Grid2u8 placed_mask(const Sketch& solved, Vec2d t, double s) {
  auto prof = sketch_profile(solved);
  EXPECT_TRUE(prof);
  const Profile placed = transform_profile(*prof, t, s);
  return rasterize_mask(placed, target_frame());
}

double value(const ModelSketch& ms, const std::string& name) {
  for (const auto& [n, v] : ms.parameters) {
    if (n == name) return v;
  }
  ADD_FAILURE() << "no parameter " << name;
  return 0;
}

void expect_fit(const std::string& name, const std::vector<std::pair<std::string, double>>& truth, Vec2d t, double s) {
  const Sketch* tmpl = library().find(name);
  ASSERT_NE(tmpl, nullptr) << name;
  auto truth_sketch = instantiate_template(*tmpl, truth);
  ASSERT_TRUE(truth_sketch) << truth_sketch.error().message;
  const Grid2u8 target = placed_mask(*truth_sketch, t, s);
  auto fit = fit_sketch(*tmpl, target, target_frame());
  ASSERT_TRUE(fit) << fit.error().message;
  std::printf("%s: IoU %.4f (start %.4f), %d evaluations, %d failed solves, %.1f ms\n", name.c_str(), fit->iou,
              fit->start_iou, fit->evaluations, fit->failed_solves, 1e3 * fit->seconds);
  EXPECT_GE(fit->iou, 0.97) << name;
  EXPECT_EQ(fit->sketch.fitted_iou, fit->iou);
  EXPECT_EQ(fit->sketch.template_name, name);
  // Placed sizes (dimension * scale, voxel units) match the truth within 3% of the part size.
  const double size = 0.03 * std::max(value(fit->sketch, truth[0].first) * fit->sketch.scale, truth[0].second * s);
  for (const auto& [n, v] : truth) {
    EXPECT_NEAR(value(fit->sketch, n) * fit->sketch.scale, v * s, std::max(size, 0.3)) << name << " " << n;
  }
  // The solved sketch keeps its constraints, and its parameters are its dimensions.
  EXPECT_LT(max_relative_residual(fit->sketch.sketch), 1e-6) << name;
  for (const Dimension& d : fit->sketch.sketch.dimensions) EXPECT_EQ(value(fit->sketch, d.name), d.value);
  // The placed profile rasterises to the reported IoU.
  const Grid2u8 back = rasterize_mask(fit->sketch.placed_profile(), target_frame());
  EXPECT_NEAR(mask_iou(back, target), fit->iou, 0.01);
}

TEST(FitSketch, LShapeFromDefaults) {
  ASSERT_FALSE(library().templates.empty());
  expect_fit("l_shape", {{"width", 80}, {"height", 60}, {"leg_y", 22}, {"leg_x", 30}}, {4.0, 5.0}, 0.3);
}

TEST(FitSketch, RoundedRectangleFromDefaults) {
  expect_fit("rounded_rectangle", {{"width", 100}, {"height", 60}, {"radius", 16}}, {3.0, 6.0}, 0.25);
}

TEST(FitSketch, RectangleScoresBelowCircleOnACircle) {
  const Sketch* circle = library().find("circle");
  const Sketch* rect = library().find("rectangle");
  ASSERT_TRUE(circle && rect);
  auto truth = instantiate_template(*circle, {{"diameter", 90}});
  ASSERT_TRUE(truth);
  const Grid2u8 target = placed_mask(*truth, {16.0, 15.0}, 0.28);
  auto fc = fit_sketch(*circle, target, target_frame());
  auto fr = fit_sketch(*rect, target, target_frame());
  ASSERT_TRUE(fc && fr);
  EXPECT_GE(fc->iou, 0.98);
  EXPECT_LT(fr->iou, fc->iou - 0.05);
  EXPECT_NEAR(value(fc->sketch, "diameter") * fc->sketch.scale, 90 * 0.28, 0.3);
}

TEST(FitSketch, ThroughProfileLoops) {
  // A rasterised variation in a 128² profile image (recipe frame) goes through loop extraction and is
  // fitted in its query frame; the placement is in the profile plane's voxel units.
  const Sketch* tmpl = library().find("l_shape");
  ASSERT_NE(tmpl, nullptr);
  auto truth = instantiate_template(*tmpl, {{"width", 70}, {"height", 90}, {"leg_y", 20}, {"leg_x", 25}});
  ASSERT_TRUE(truth);
  auto prof = sketch_profile(*truth);
  ASSERT_TRUE(prof);
  const Profile placed = transform_profile(*prof, {20.0, 12.0}, 0.4);  // 28 x 36 voxel units
  RasterFrame image_frame;
  image_frame.offset = {0.25, 0.25};
  image_frame.scale = 0.5;
  const Grid2u8 m = rasterize_mask(placed, image_frame);
  Grid2f img(128, 128, 1.0f);
  for (size_t i = 0; i < m.size(); ++i) img[i] = m[i] ? -1.0f : 1.0f;
  auto loops = extract_profile_loops(img);
  ASSERT_TRUE(loops);
  ASSERT_EQ(loops->loops.size(), 1u);
  const ProfileLoop& loop = loops->loops[0];
  auto fit = fit_sketch(*tmpl, loop.query_mask, loop.frame);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_GE(fit->iou, 0.96);
  const Box2d fb = profile_bounds(fit->sketch.placed_profile());
  std::printf("loop frame %g %g %g, fit IoU %.4f, bbox %g %g - %g %g, truth %g %g - %g %g\n", loop.frame.offset.x, loop.frame.offset.y,
              loop.frame.scale, fit->iou, fb.lo.x, fb.lo.y, fb.hi.x, fb.hi.y, profile_bounds(placed).lo.x, profile_bounds(placed).lo.y,
              profile_bounds(placed).hi.x, profile_bounds(placed).hi.y);
  EXPECT_NEAR(value(fit->sketch, "height") * fit->sketch.scale, 36.0, 0.75);
  EXPECT_NEAR(value(fit->sketch, "width") * fit->sketch.scale, 28.0, 0.75);
  const Box2d b = profile_bounds(fit->sketch.placed_profile());
  EXPECT_NEAR(b.lo.x, profile_bounds(placed).lo.x, 0.5);
  EXPECT_NEAR(b.lo.y, profile_bounds(placed).lo.y, 0.5);
}

TEST(FitSketch, StartsFromGivenParameters) {
  // A retrieved variation near the truth: the fit starts there (start IoU above the defaults').
  const Sketch* tmpl = library().find("l_shape");
  ASSERT_NE(tmpl, nullptr);
  const std::vector<std::pair<std::string, double>> truth = {{"width", 60}, {"height", 90}, {"leg_y", 40}, {"leg_x", 12}};
  auto solved = instantiate_template(*tmpl, truth);
  ASSERT_TRUE(solved);
  const Grid2u8 target = placed_mask(*solved, {4.0, 2.0}, 0.3);
  auto from_defaults = fit_sketch(*tmpl, target, target_frame());
  auto from_near = fit_sketch(*tmpl, {{"width", 62}, {"height", 88}, {"leg_y", 38}, {"leg_x", 13}}, target, target_frame());
  ASSERT_TRUE(from_defaults && from_near);
  EXPECT_GT(from_near->start_iou, from_defaults->start_iou);
  EXPECT_GE(from_near->iou, 0.97);
  std::printf("from defaults: IoU %.4f in %d evaluations; from a near variation: IoU %.4f in %d\n", from_defaults->iou,
              from_defaults->evaluations, from_near->iou, from_near->evaluations);
  // Values out of range are clamped into it, not rejected.
  auto clamped = fit_sketch(*tmpl, {{"width", 1e6}}, target, target_frame());
  EXPECT_TRUE(clamped);
}

TEST(FitSketch, ARefitShrinksAWidthPastItsBoundAtTheOldScale) {
  // A rectangle at the least width its template allows (2.5) at scale 1.6: 4 x 60 voxels placed. The
  // part is 1.5 voxels wide. At scale 1.6 the width cannot go below 4 voxels; refit_sketch re-scales the
  // sketch first (rescale_for_room), so the width follows the part and the placed height stays.
  ModelSketch start = fixtures::at_corner(fixtures::sketch("rectangle", {{"width", 2.5}, {"height", 37.5}}, {0, 0}, 1.6), 10, 2);
  const Sketch* tmpl = library().find("rectangle");
  ASSERT_NE(tmpl, nullptr);
  EXPECT_NEAR(tmpl->dimensions[size_t(tmpl->find_dimension("width").v)].min, 2.5, 1e-9);
  const double k = rescale_for_room(start.sketch, start.parameters);
  EXPECT_LT(k, 1.0);
  EXPECT_EQ(rescale_for_room(start.sketch, {{"width", 40}, {"height", 37.5}}), 1.0);  // room on both sides
  const Box2d part{{10, 2}, {11.5, 62}};
  const PlacedProfileScore score = [&](const Profile& p, Vec2d t, double sc) {
    const Box2d b = profile_bounds(transform_profile(p, t, sc));
    const double ix = std::max(0.0, std::min(b.hi.x, part.hi.x) - std::max(b.lo.x, part.lo.x));
    const double iy = std::max(0.0, std::min(b.hi.y, part.hi.y) - std::max(b.lo.y, part.lo.y));
    const double inter = ix * iy, uni = b.size().x * b.size().y + part.size().x * part.size().y - inter;
    return uni > 0 ? inter / uni : 0.0;
  };
  FitOptions fo;
  fo.max_evaluations = 400;
  auto r = refit_sketch(start, score, fo);
  ASSERT_TRUE(r) << r.error().message;
  const Box2d b = profile_bounds(r->sketch.placed_profile());
  EXPECT_NEAR(b.size().x, 1.5, 0.1);
  EXPECT_NEAR(b.size().y, 60, 0.5);
  EXPECT_GT(r->iou, 0.93);
  EXPECT_LT(max_relative_residual(r->sketch.sketch), 1e-6);
}

TEST(FitSketch, Errors) {
  const Sketch* rect = library().find("rectangle");
  ASSERT_NE(rect, nullptr);
  Grid2u8 empty(128, 128, 0);
  EXPECT_FALSE(fit_sketch(*rect, empty, target_frame()));
  Grid2u8 one(128, 128, 0);
  one(10, 10) = 1;
  EXPECT_FALSE(fit_sketch(*rect, {{"no_such", 1.0}}, one, target_frame()));
}

}  // namespace
}  // namespace prismcad
