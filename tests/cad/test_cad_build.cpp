// CAD solids from parametric models: analytic volumes, frames, STEP/STL round trips, repair.

#include <gtest/gtest.h>

#include <filesystem>

#include <unistd.h>

#include "core/cad/build_repair.h"
#include "core/cad/cad_export.h"
#include "core/cad/cad_solid.h"
#include "core/cad/step_read.h"
#include "core/mesh/mesh_io.h"
#include "core/mesh/voxelize.h"
#include "tests/model/model_fixtures.h"

namespace prismcad {
namespace {

namespace fs = std::filesystem;

std::string temp_dir(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / ("pc_cad_" + tag + "_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d.string();
}

struct Case {
  const char* name;
  ParametricModel (*make)(double*);
  Box3d box;  // expected bounds (identity frames)
};

std::vector<Case> cases() {
  auto box = [](Vec3d lo, Vec3d hi) {
    Box3d b;
    b.add(lo);
    b.add(hi);
    return b;
  };
  return {{"plate_with_hole", fixtures::plate_with_hole, box({12, 17, 10}, {52, 47, 20})},
          {"boss_on_base", fixtures::boss_on_base, box({12, 17, 10}, {52, 47, 30})},
          {"cut_from_top", fixtures::cut_from_top, box({12, 17, 10}, {52, 47, 30})},
          {"orthogonal_cut", fixtures::orthogonal_cut, box({12, 17, 10}, {52, 47, 30})},
          {"side_holes", fixtures::side_holes, box({12, 17, 10}, {52, 47, 20})}};
}

void expect_box(const Box3d& got, const Box3d& want, double tol) {
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(got.lo[a], want.lo[a], tol) << "axis " << a;
    EXPECT_NEAR(got.hi[a], want.hi[a], tol) << "axis " << a;
  }
}

TEST(CadBuild, KnownModelsHaveAnalyticVolume) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    double volume = 0;
    const ParametricModel m = c.make(&volume);
    Expected<CadSolid> s = build_solid(m);
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_TRUE(s->validity().valid) << s->validity().failed_check;
    EXPECT_FALSE(s->validity().shape_fixed);
    EXPECT_EQ(s->validity().solids, 1);
    EXPECT_NEAR(s->volume(), volume, 1e-6 * volume);
    expect_box(s->bounds(), c.box, 1e-6);
    EXPECT_GE(s->timings().total_ms(), 0.0);
  }
}

TEST(CadBuild, CoplanarFacesAreMerged) {
  // Recipe D (two joined, common start) with the same outline twice -> a plain box of 6 faces.
  ParametricModel m;
  m.recipe = 3;
  m.extrusions.push_back(fixtures::extrusion(Axis::Z, BoolOp::New, 10, 20, {fixtures::base_plate()}));
  m.extrusions.push_back(fixtures::extrusion(Axis::Z, BoolOp::Join, 10, 25, {fixtures::base_plate()}));
  Expected<CadSolid> s = build_solid(m);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_TRUE(s->validity().valid);
  EXPECT_EQ(s->validity().faces, 6);
  EXPECT_NEAR(s->volume(), 1200.0 * 15.0, 1e-6 * 18000);
}

TEST(CadBuild, IntersectionRecipe) {
  // Recipe L: the plate z in [10, 30] intersected with a circle of diameter 20 along x (y = 32, z = 20).
  ParametricModel m;
  m.recipe = 11;
  m.extrusions.push_back(fixtures::extrusion(Axis::Z, BoolOp::New, 10, 30, {fixtures::base_plate()}));
  m.extrusions.push_back(fixtures::extrusion(
      Axis::X, BoolOp::Intersect, 20, 40, {fixtures::at_center(fixtures::sketch("circle", {{"diameter", 20}}), 32, 20)}));
  Expected<CadSolid> s = build_solid(m);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_TRUE(s->validity().valid);
  EXPECT_NEAR(s->volume(), fixtures::kPi * 100.0 * 20.0, 1e-6 * 6283);
}

TEST(CadBuild, OrientationAndTransformPlaceTheSolid) {
  double volume = 0;
  ParametricModel m = fixtures::cut_from_top(&volume);
  // Recipe z is the input's -x, and so on: a proper rotation with a flip.
  const Orientation* o = nullptr;
  for (const Orientation& cand : all_orientations())
    if (cand.flip[2] && cand.src[2] == 0) o = &cand;
  ASSERT_NE(o, nullptr);
  m.orientation = *o;
  m.transform.offset = {100, -5, 3};
  m.transform.scale = 0.25;
  Expected<CadSolid> s = build_solid(m);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_TRUE(s->validity().valid) << s->validity().failed_check;
  EXPECT_NEAR(s->volume(), volume * 0.25 * 0.25 * 0.25, 1e-6 * volume / 64);
  // Expected bounds: the recipe-frame box's corners mapped point by point.
  Box3d want;
  for (int i = 0; i < 8; ++i) {
    const Vec3d p{i & 1 ? 52.0 : 12.0, i & 2 ? 47.0 : 17.0, i & 4 ? 30.0 : 10.0};
    want.add(m.transform.to_world(recipe_point_to_input(p, m.orientation, 64)));
  }
  expect_box(s->bounds(), want, 1e-6);
  // The pocket (recipe-frame top, z in [20, 30]) lands where the mapped points say: a point inside the
  // pocket is outside the solid, a point below it inside. Checked through the tessellation's bounds and
  // the volume above; here through the model helper, which must agree with recipe_point_to_input.
  const Vec3d top = model_recipe_to_world(m, {32, 32, 30});
  EXPECT_NEAR(top.x, 100 + 0.25 * (64 - 30), 1e-12);  // recipe z = 30 -> input x = 64 - 30
}

// Inside test of the model itself, in the input canonical frame (identity transform).
bool model_contains(const ParametricModel& m, const Vec3d& p_input) {
  const Vec3d p = input_point_to_recipe(p_input, m.orientation, m.grid_size);
  bool inside = false;
  for (const ModelExtrusion& e : m.extrusions) {
    const auto [au, av] = profile_axes(e.axis);
    const double w = p[int(e.axis)];
    bool in = false;
    if (w > e.start && w < e.end)
      for (const ModelSketch& s : e.sketches) in |= point_in_profile(s.placed_profile(), {p[int(au)], p[int(av)]});
    switch (e.op) {
      case BoolOp::New: inside = in; break;
      case BoolOp::Join: inside = inside || in; break;
      case BoolOp::Cut: inside = inside && !in; break;
      case BoolOp::Intersect: inside = inside && in; break;
    }
  }
  return inside;
}

TEST(CadBuild, VoxelizedSolidLinesUpWithTheGrid) {
  // A bare .npy input: identity transform, so the solid voxelized over [0, 64]^3 must match the model's
  // own inside test voxel by voxel, also under a non-identity orientation.
  for (int oi : {0, 3, 8}) {
    SCOPED_TRACE(oi);
    ParametricModel m = fixtures::orthogonal_cut();
    m.orientation = all_orientations()[size_t(oi)];
    Expected<CadSolid> s = build_solid(m);
    ASSERT_TRUE(s) << s.error().message;
    Expected<TriMesh> mesh = tessellate(*s);
    ASSERT_TRUE(mesh);
    Box3d grid;
    grid.add({0, 0, 0});
    grid.add({64, 64, 64});
    Expected<VoxelizeResult> v = voxelize_in_bounds(*mesh, grid, 64);
    ASSERT_TRUE(v) << v.error().message;
    int mismatches = 0, inside = 0;
    for (int i = 0; i < 64; ++i)
      for (int j = 0; j < 64; ++j)
        for (int k = 0; k < 64; ++k) {
          const bool want = model_contains(m, {i + 0.5, j + 0.5, k + 0.5});
          inside += want;
          mismatches += want != (v->sdf(i, j, k) < 0);
        }
    EXPECT_GT(inside, 20000);
    EXPECT_LE(mismatches, 16) << "of " << inside << " inside voxels";  // tessellated circle vs exact
  }
}

TEST(CadBuild, ErrorsNameTheStage) {
  ParametricModel m = fixtures::plate_with_hole();
  m.extrusions[0].sketches[0].profile.loops[0].pop_back();  // open the outer loop
  Expected<CadSolid> s = build_solid(m);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("faces"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("extrusion 0"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("loop 0"), std::string::npos) << s.error().message;

  ParametricModel bad = fixtures::boss_on_base();
  bad.extrusions[1].start = 21;  // breaks S1 = E0
  Expected<CadSolid> b = build_solid(bad);
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().message.find("S1=E0"), std::string::npos);
}

TEST(CadBuild, CutThatRemovesEverythingIsInvalidNotAnError) {
  ParametricModel m = fixtures::cut_from_top();
  m.extrusions[1].sketches[0] = fixtures::at_corner(fixtures::sketch("rectangle", {{"width", 60}, {"height", 60}}), 0, 0);
  m.extrusions[1].start = 5;
  m.extrusions[0].start = 10;
  Expected<CadSolid> s = build_solid(m);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_FALSE(s->validity().valid);
  EXPECT_NE(s->validity().failed_check.find("no solid"), std::string::npos) << s->validity().failed_check;
}

TEST(CadExport, StepRoundTripKeepsVolumeAndBounds) {
  const std::string dir = temp_dir("step");
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    Expected<CadSolid> s = build_solid(c.make(nullptr));
    ASSERT_TRUE(s) << s.error().message;
    const std::string path = dir + "/" + c.name + ".step";
    Status w = write_step(*s, path);
    ASSERT_TRUE(w) << w.error().message;
    Expected<StepModel> r = read_step(path);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->solid_count, 1);
    EXPECT_NEAR(r->volume, s->volume(), 1e-6 * s->volume());
    expect_box(r->bounds, s->bounds(), 1e-5);
    EXPECT_TRUE(r->edges.closed());
  }
  // Only the target remains in the folder (no temporary files left behind).
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(e.path().extension(), ".step") << e.path();
  }
  EXPECT_EQ(files, int(cases().size()));
  // An unknown schema is an error and leaves no file.
  Expected<CadSolid> s = build_solid(fixtures::plate_with_hole());
  ASSERT_TRUE(s);
  StepWriteOptions o;
  o.schema = "AP999";
  EXPECT_FALSE(write_step(*s, dir + "/bad.step", o));
  EXPECT_FALSE(fs::exists(dir + "/bad.step"));
  EXPECT_FALSE(write_step(*s, dir + "/no/such/dir/x.step"));
  fs::remove_all(dir);
}

TEST(CadExport, StlIsClosedWithTheSolidsVolume) {
  const std::string dir = temp_dir("stl");
  Expected<CadSolid> s = build_solid(fixtures::boss_on_base());
  ASSERT_TRUE(s);
  Expected<TriMesh> mesh = tessellate(*s);
  ASSERT_TRUE(mesh) << mesh.error().message;
  EXPECT_TRUE(is_closed(*mesh)) << edge_report(*mesh).summary();
  EXPECT_NEAR(signed_volume(*mesh), s->volume(), 2e-3 * s->volume());
  const std::string path = dir + "/boss.stl";
  ASSERT_TRUE(write_stl(*s, path));
  Expected<TriMesh> back = read_mesh(path);
  ASSERT_TRUE(back) << back.error().message;
  weld_vertices(*back, 1e-4);
  EXPECT_NEAR(signed_volume(*back), s->volume(), 2e-3 * s->volume());
  fs::remove_all(dir);
}

TEST(CadRepair, TouchingHoleIsShrunkAndReported) {
  // A 40 x 15 plate (scale 0.5) with a hole of diameter 17: the hole crosses both long sides.
  ParametricModel m;
  m.recipe = 0;
  m.extrusions.push_back(fixtures::extrusion(
      Axis::Z, BoolOp::New, 10, 20,
      {fixtures::at_corner(fixtures::sketch("plate_with_hole", {{"width", 80}, {"height", 30}, {"hole_diameter", 34}}, {0, 0}, 0.5), 12, 17)}));
  Expected<CadSolid> raw = build_solid(m);
  EXPECT_TRUE(!raw || !raw->validity().valid) << "the unrepaired model must not pass";
  Expected<RepairedBuild> r = build_solid_repaired(m);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(r->solid.validity().valid);
  EXPECT_TRUE(r->repaired());
  EXPECT_NE(r->describe().find("shrunk"), std::string::npos) << r->describe();
  EXPECT_GE(r->attempts.size(), 2u);
  const double hole_r = r->model.extrusions[0].sketches[0].placed_profile().loops[1][0].radius;
  EXPECT_LT(hole_r, 7.5);
  EXPECT_NEAR(r->solid.volume(), (40.0 * 15.0 - fixtures::kPi * hole_r * hole_r) * 10.0, 1e-6 * 6000);
}

TEST(CadRepair, UnrepairableModelIsRejectedWithAReport) {
  ParametricModel m;
  m.recipe = 0;
  m.extrusions.push_back(fixtures::extrusion(
      Axis::Z, BoolOp::New, 10, 20,
      {fixtures::at_corner(fixtures::sketch("plate_with_hole", {{"width", 80}, {"height", 30}, {"hole_diameter", 60}}, {0, 0}, 0.5), 12, 17)}));
  RepairBuildOptions o;
  o.loops.max_tries = 1;
  o.loops.drop_uncleared_holes = false;
  o.max_attempts = 2;
  Expected<RepairedBuild> r = build_solid_repaired(m, o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("no valid solid"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("attempt 1"), std::string::npos) << r.error().message;
  // A valid model passes at the first attempt with nothing changed.
  Expected<RepairedBuild> ok = build_solid_repaired(fixtures::plate_with_hole());
  ASSERT_TRUE(ok);
  EXPECT_FALSE(ok->repaired());
  EXPECT_EQ(ok->attempts.size(), 1u);
}

}  // namespace
}  // namespace prismcad
