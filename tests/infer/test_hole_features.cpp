// Hole features (core/infer/hole_features.h) on a fine input made cell by cell: a through hole the
// recipe's plate cannot carry becomes a cut of its own; a hole the model has already does not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/infer/fine_refine.h"
#include "core/infer/hole_features.h"
#include "core/voxel/fine_grid.h"
#include "core/voxel/rounding.h"
#include "tests/model/model_fixtures.h"
#include "tests/infer/fine_cells.h"

namespace prismcad {
namespace {

namespace fx = fixtures;

// The fixtures' plate ([12, 52] x [17, 47] x [10, 20]) at 256³, less a hole of radius 3 along x
// through it at (y, z) = (32, 15) when `drilled`.
FineOccupancy plate_cells(bool drilled) {
  return test::fine_cells(256, [&](double x, double y, double z) {
    if (x < 12 || x > 52 || y < 17 || y > 47 || z < 10 || z > 20) return false;
    return !(drilled && (y - 32) * (y - 32) + (z - 15) * (z - 15) < 9);
  });
}

// The fixtures' plate sketch extruded along z from `lo` to `hi`.
ParametricModel plate_model(double lo = 10, double hi = 20) {
  ParametricModel m;
  m.recipe = 0;
  m.extrusions.push_back(fx::extrusion(Axis::Z, BoolOp::New, lo, hi, {fx::base_plate()}));
  return m;
}

// `loop` is one circle about `centre` (within 0.05 voxel) of `radius` (within 0.1: the disc of the
// cells' footprint).
void expect_circle(const Loop2& loop, Vec2d centre, double radius) {
  ASSERT_EQ(loop.size(), 1u);
  EXPECT_EQ(loop[0].kind, CurveKind::Circle);
  EXPECT_NEAR(loop[0].center.x, centre.x, 0.05);
  EXPECT_NEAR(loop[0].center.y, centre.y, 0.05);
  EXPECT_NEAR(loop[0].radius, radius, 0.1);
}

// `x` is a cut along x from `start` to `end` (within `tol`) of one `circle` sketch: radius 3 about
// (y, z) = (32, 15) (along x, (u, v) = (y, z)).
void expect_cut_along_x(const ModelExtrusion& x, double start, double end, double tol) {
  EXPECT_EQ(x.axis, Axis::X);
  EXPECT_EQ(x.op, BoolOp::Cut);
  EXPECT_NEAR(x.start, start, tol);
  EXPECT_NEAR(x.end, end, tol);
  ASSERT_EQ(x.sketches.size(), 1u);
  EXPECT_EQ(x.sketches[0].template_name, "circle");
  const Profile p = x.sketches[0].placed_profile();
  ASSERT_EQ(p.loops.size(), 1u);
  expect_circle(p.loops[0], {32.0, 15.0}, 3.0);
}

TEST(HoleFeatures, AThroughHoleAlongAnotherAxisBecomesACut) {
  const FineOccupancy fine = plate_cells(true);
  ParametricModel m = plate_model();
  auto rep = add_hole_features(m, fine);
  ASSERT_TRUE(rep) << rep.error().message;
  EXPECT_EQ(rep->features, 1);
  EXPECT_EQ(rep->holes, 1);
  EXPECT_GT(rep->iou_after, rep->iou_before + 0.01);
  ASSERT_EQ(m.extrusions.size(), 2u);
  EXPECT_TRUE(validate_model(m));
  // Through the wall, a voxel past each face; the disc of the footprint's area is within a cell of the
  // hole's.
  expect_cut_along_x(m.extrusions[1], 11.0, 53.0, 0.3);
  // Its IoU with the input is the voxelizer's.
  auto v = FineModelVoxelizer::create(m, fine);
  ASSERT_TRUE(v);
  EXPECT_DOUBLE_EQ(v->iou(), rep->iou_after);
}

// A rounded voxel model has no tessellation: its blind side hole is found as a cylinder its distances
// show (core/voxel/sdf_cylinders.h), and becomes a cut to the hole's floor. The plate [12, 52] x
// [17, 47] x [8, 22] with a hole of radius 3 along x about (y, z) = (32, 15) from x = 52 to its floor
// at x = 37, re-initialised and rounded by 1.6 as the paper rounds, fine input from the 64³ grid.
TEST(HoleFeatures, ARoundedGridsBlindSideHoleBecomesACutToItsFloor) {
  Grid3f g(64, 64, 64);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        const double x = i + 0.5, y = j + 0.5, z = k + 0.5;
        const double box = std::max({12 - x, x - 52, 17 - y, y - 47, 8 - z, z - 22});
        const double hole = std::max(std::hypot(y - 32, z - 15) - 3, 37 - x);
        g(i, j, k) = float(std::max(box, -hole));
      }
  auto fine = fine_from_sdf(round_sdf(redistance(g), 1.6), 256);
  ASSERT_TRUE(fine) << fine.error().message;
  ASSERT_TRUE(fine->cylinders_measured);
  ParametricModel m = plate_model(8, 22);
  auto rep = add_hole_features(m, *fine);
  ASSERT_TRUE(rep) << rep.error().message;
  EXPECT_EQ(rep->features, 1);
  EXPECT_GT(rep->iou_after, rep->iou_before);
  ASSERT_EQ(m.extrusions.size(), 2u);
  // From the floor (the cylinder's straight part ends within a voxel of it) to a voxel past the face.
  expect_cut_along_x(m.extrusions[1], 37.0, 53.0, 1.0);
  // Without the measured cylinder the grid has no through hole there and nothing is added.
  FineOccupancy bare = *fine;
  bare.cylinders = {};
  ParametricModel m2 = plate_model(8, 22);
  auto rep2 = add_hole_features(m2, bare);
  ASSERT_TRUE(rep2);
  EXPECT_EQ(rep2->features, 0);
}

TEST(HoleFeatures, AHoleThroughThePlateAlongItsAxisGoesIntoItsSketch) {
  // A hole of radius 1 through the plate along z (the recipe's own axis), which the model lacks (a hole
  // the profiles dropped as a speck): a hole loop of the plate's sketch, not a feature.
  FineOccupancy fine = plate_cells(false);
  const double h = fine.cell();
  for (int i = 0; i < fine.n; ++i)
    for (int j = 0; j < fine.n; ++j)
      if (std::hypot((i + 0.5) * h - 20.0, (j + 0.5) * h - 30.0) < 1.0)
        for (int k = 0; k < fine.n; ++k) fine.set(i, j, k, false);
  ParametricModel m = plate_model();
  auto rep = add_hole_features(m, fine);
  ASSERT_TRUE(rep) << rep.error().message;
  EXPECT_EQ(rep->features, 0);
  EXPECT_EQ(rep->holes, 1);
  EXPECT_EQ(rep->merged, 1);
  EXPECT_GT(rep->iou_after, rep->iou_before);
  ASSERT_EQ(m.extrusions.size(), 1u);
  EXPECT_TRUE(validate_model(m));
  const Profile p = m.extrusions[0].sketches[0].placed_profile();
  ASSERT_EQ(p.loops.size(), 2u);
  expect_circle(p.loops[1], {20.0, 30.0}, 1.0);
  // Its dimensions are the sketch's, named as a merged hole's.
  bool named = false;
  for (const Dimension& d : m.extrusions[0].sketches[0].sketch.dimensions) named = named || d.name == "hole1_diameter";
  EXPECT_TRUE(named);
  // Off: a cut of its own.
  ParametricModel c = plate_model();
  HoleFeatureOptions apart;
  apart.into_sketches = false;
  auto cut = add_hole_features(c, fine, apart);
  ASSERT_TRUE(cut);
  EXPECT_EQ(cut->features, 1);
  EXPECT_EQ(c.extrusions.size(), 2u);
}

TEST(HoleFeatures, EachSketchOfAnExtrusionTakesItsOwnHole) {
  // Two plates side by side in one extrusion ([12, 30] and [34, 52] along x), a hole of radius 1
  // through each along z.
  const FineOccupancy fine = test::fine_cells(256, [](double x, double y, double z) {
    if (y < 17 || y > 47 || z < 10 || z > 20 || !((x > 12 && x < 30) || (x > 34 && x < 52))) return false;
    return !(std::hypot(x - 20, y - 30) < 1.0 || std::hypot(x - 44, y - 30) < 1.0);
  });
  ParametricModel m;
  m.recipe = 0;
  m.extrusions.push_back(fx::extrusion(Axis::Z, BoolOp::New, 10, 20,
                                       {fx::at_corner(fx::sketch("rectangle", {{"width", 18}, {"height", 30}}), 12, 17),
                                        fx::at_corner(fx::sketch("rectangle", {{"width", 18}, {"height", 30}}), 34, 17)}));
  auto rep = add_hole_features(m, fine);
  ASSERT_TRUE(rep) << rep.error().message;
  EXPECT_EQ(rep->merged, 2);
  EXPECT_EQ(rep->features, 0);
  ASSERT_EQ(m.extrusions.size(), 1u);
  ASSERT_EQ(m.extrusions[0].sketches.size(), 2u);
  const Profile a = m.extrusions[0].sketches[0].placed_profile(), b = m.extrusions[0].sketches[1].placed_profile();
  ASSERT_EQ(a.loops.size(), 2u);
  ASSERT_EQ(b.loops.size(), 2u);
  expect_circle(a.loops[1], {20.0, 30.0}, 1.0);
  expect_circle(b.loops[1], {44.0, 30.0}, 1.0);
}

TEST(HoleFeatures, NothingWhereTheModelHasTheHoleOrTheInputHasNone) {
  {
    // The model has the hole already (a recipe E cut along x).
    ParametricModel m;
    m.recipe = 4;
    m.extrusions.push_back(fx::extrusion(Axis::Z, BoolOp::New, 10, 20, {fx::base_plate()}));
    m.extrusions.push_back(fx::extrusion(Axis::X, BoolOp::Cut, 0, 64, {fx::at_center(fx::sketch("circle", {{"diameter", 6}}), 32, 15)}));
    auto rep = add_hole_features(m, plate_cells(true));
    ASSERT_TRUE(rep) << rep.error().message;
    EXPECT_EQ(rep->features, 0);
    EXPECT_EQ(m.extrusions.size(), 2u);
  }
  {
    ParametricModel m = plate_model();
    auto rep = add_hole_features(m, plate_cells(false));
    ASSERT_TRUE(rep);
    EXPECT_EQ(rep->features, 0);
    EXPECT_FALSE(m.has_hole_features());
  }
  {
    // Off: the model as it was.
    ParametricModel m = plate_model();
    HoleFeatureOptions off;
    off.enabled = false;
    auto rep = add_hole_features(m, plate_cells(true), off);
    ASSERT_TRUE(rep);
    EXPECT_EQ(rep->features, 0);
    EXPECT_FALSE(m.has_hole_features());
  }
}

TEST(HoleFeatures, ACircleSketchHasTheLibrarysForm) {
  auto s = circle_sketch({10, 20}, 2.5);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->template_name, "circle");
  ASSERT_EQ(s->parameters.size(), 1u);
  EXPECT_EQ(s->parameters[0].first, "diameter");
  const Profile p = s->placed_profile();
  ASSERT_EQ(p.loops.size(), 1u);
  EXPECT_NEAR(p.loops[0][0].radius, 2.5, 1e-12);
  EXPECT_NEAR(p.loops[0][0].center.x, 10.0, 1e-12);
  EXPECT_FALSE(circle_sketch({0, 0}, 0.0));
  EXPECT_FALSE(circle_sketch({0, std::nan("")}, 1.0));
}

}  // namespace
}  // namespace prismcad
