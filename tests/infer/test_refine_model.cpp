// Refinement against the input (core/infer/refine_model.h): the bit-packed voxelization agrees with
// the ground-truth voxelizer of core/recipe, the optimal profile of an extrusion is the true profile,
// and refine_model brings perturbed planes and sketches back onto the part while keeping each
// sketch's constraints.
#include <gtest/gtest.h>

#include <cmath>

#include "core/infer/refine_model.h"
#include "core/recipe/assemble.h"
#include "core/recipe/orientation.h"
#include "core/sketch/rasterize.h"
#include "core/sketch/solver.h"
#include "tests/model/model_fixtures.h"

using namespace prismcad;
namespace fx = prismcad::fixtures;

namespace {

/// Ground truth through core/recipe: profiles rasterised at the 128² profile image's pixel centres
/// (origin 0.25, spacing 0.5: pixel 2o is the centre of voxel o), voxelize_recipe's centre sampling.
Grid3u8 reference_occupancy(const ParametricModel& m) {
  RasterFrame f;
  f.width = f.height = 128;
  f.offset = {profile_image_origin(), profile_image_origin()};
  f.scale = profile_image_spacing();
  std::vector<Grid2f> profiles;
  std::vector<std::pair<double, double>> planes;
  for (const ModelExtrusion& e : m.extrusions) {
    Grid2f img(128, 128, 1.0f);
    for (const ModelSketch& s : e.sketches) {
      const Grid2u8 mask = rasterize_mask(s.placed_profile(), f);
      for (size_t i = 0; i < mask.size(); ++i)
        if (mask.data()[i]) img.data()[i] = 0.0f;
    }
    profiles.push_back(img);
    planes.emplace_back(e.start, e.end);
  }
  auto occ = voxelize_recipe(m.recipe_row(), profiles, planes);
  EXPECT_TRUE(occ) << occ.error().message;
  return *occ;
}

/// The model's occupancy as a canonical-frame SDF-like input (-1 inside, +1 outside).
Grid3f input_of(const ParametricModel& m) {
  const Grid3u8 rec = reference_occupancy(m);
  const Grid3u8 canon = from_recipe_frame(rec, m.orientation);
  Grid3f sdf(64, 64, 64, 1.0f);
  for (size_t i = 0; i < sdf.size(); ++i) sdf.data()[i] = canon.data()[i] ? -1.0f : 1.0f;
  return sdf;
}

long count(const Grid3u8& g) {
  long n = 0;
  for (size_t i = 0; i < g.size(); ++i) n += g.data()[i] != 0;
  return n;
}

/// Recipe N (z+ xu yu): a plate with a rib along x and one along y, joins along all three axes.
ParametricModel three_axes() {
  ParametricModel m;
  m.recipe = 13;
  m.extrusions.push_back(fx::extrusion(Axis::Z, BoolOp::New, 10, 20, {fx::base_plate()}));
  // Along x the profile is (u, v) = (y, z); along y it is (z, x).
  m.extrusions.push_back(fx::extrusion(Axis::X, BoolOp::Join, 14, 50,
                                       {fx::at_corner(fx::sketch("rectangle", {{"width", 6}, {"height", 12}}), 29, 18)}));
  m.extrusions.push_back(fx::extrusion(Axis::Y, BoolOp::Join, 20, 44,
                                       {fx::at_corner(fx::sketch("rectangle", {{"width", 8}, {"height", 5}}), 18, 40)}));
  return m;
}

std::vector<ParametricModel> models() {
  std::vector<ParametricModel> out = {fx::plate_with_hole(), fx::boss_on_base(), fx::cut_from_top(), fx::orthogonal_cut(),
                                      three_axes()};
  for (auto& m : out) {
    m.grid_size = 64;
    EXPECT_EQ(int(m.extrusions.size()), m.recipe_row().num_extrusions());
  }
  return out;
}

}  // namespace

TEST(ModelVoxelizer, MatchesTheRecipeVoxelizerOnEveryAxis) {
  for (const ParametricModel& m : models()) {
    auto v = ModelVoxelizer::create(m, input_of(m));
    ASSERT_TRUE(v) << v.error().message;
    const Grid3u8 ref = reference_occupancy(m);
    const Grid3u8 got = v->occupancy();
    long diff = 0;
    for (size_t i = 0; i < ref.size(); ++i) diff += (ref.data()[i] != 0) != (got.data()[i] != 0);
    EXPECT_EQ(diff, 0) << "recipe " << m.recipe_row().id;
    EXPECT_GT(count(got), 1000);
    EXPECT_DOUBLE_EQ(v->iou(), 1.0) << "recipe " << m.recipe_row().id;
  }
}

TEST(ModelVoxelizer, FollowsTheOrientation) {
  for (const Orientation& o : all_orientations()) {
    ParametricModel m = three_axes();
    m.orientation = o;
    const Grid3f input = input_of(m);
    auto v = ModelVoxelizer::create(m, input);
    ASSERT_TRUE(v) << v.error().message;
    EXPECT_DOUBLE_EQ(v->iou(), 1.0) << o.name();
    // Against the identity's input the turned model no longer matches (the part is not symmetric).
    if (!o.is_identity()) {
      ParametricModel id = three_axes();
      auto w = ModelVoxelizer::create(m, input_of(id));
      ASSERT_TRUE(w);
      EXPECT_LT(w->iou(), 0.95) << o.name();
    }
  }
}

TEST(ModelVoxelizer, RejectsWrongInputs) {
  ParametricModel m = fx::plate_with_hole();
  EXPECT_FALSE(ModelVoxelizer::create(m, Grid3f(32, 32, 32, 1.0f)));
  m.extrusions.push_back(m.extrusions.front());  // two extrusions for recipe A
  auto v = ModelVoxelizer::create(m, Grid3f(64, 64, 64, 1.0f));
  ASSERT_FALSE(v);
  EXPECT_NE(v.error().message.find("extrusions"), std::string::npos);
}

TEST(ModelVoxelizer, HoleFeaturesCutAfterTheRecipe) {
  // The side holes' voxels are the input's: the model with its hole feature explains it exactly, the
  // plate alone does not, and refine_model refuses a model that has hole features.
  ParametricModel m = fx::side_holes();
  ParametricModel plate = m;
  plate.extrusions.pop_back();
  // The plate's voxels less those whose centres lie in a hole (x in [8, 22], (y, z) within 2 of
  // (25, 15) or (39, 15)); the identity orientation, so canonical is the recipe frame.
  Grid3f input = input_of(plate);
  long drilled = 0;
  for (int i = 8; i < 22; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k)
        for (double yc : {25.0, 39.0}) {
          const double dy = j + 0.5 - yc, dz = k + 0.5 - 15.0;
          if (dy * dy + dz * dz < 4.0 && input(i, j, k) < 0) {
            input(i, j, k) = 1.0f;
            ++drilled;
          }
        }
  ASSERT_GT(drilled, 100);
  auto with = ModelVoxelizer::create(m, input);
  ASSERT_TRUE(with) << with.error().message;
  EXPECT_DOUBLE_EQ(with->iou(), 1.0);
  auto without = ModelVoxelizer::create(plate, input);
  ASSERT_TRUE(without);
  EXPECT_LT(without->iou(), 0.999);
  EXPECT_FALSE(refine_model(m, input));
}

TEST(ModelVoxelizer, OptimalProfileIsTheTrueProfile) {
  for (const ParametricModel& truth : models()) {
    const Grid3f input = input_of(truth);
    for (size_t e = 0; e < truth.extrusions.size(); ++e) {
      // Extrusion e's sketch replaced by a wrong one (a small square in a corner): the optimal profile
      // given the input and the other extrusions is the true profile wherever it matters.
      ParametricModel wrong = truth;
      wrong.extrusions[e].sketches = {fx::at_corner(fx::sketch("rectangle", {{"width", 4}, {"height", 4}}), 2, 2)};
      auto v = ModelVoxelizer::create(wrong, input);
      ASSERT_TRUE(v);
      EXPECT_LT(v->iou(), 0.999);
      const std::vector<uint8_t> best = v->optimal_profile(int(e));
      v->set_profile(int(e), best);
      EXPECT_DOUBLE_EQ(v->iou(), 1.0) << "recipe " << truth.recipe_row().id << " extrusion " << e;
      // For the base of a recipe the optimal profile is exactly the true one.
      if (e == 0) {
        const std::vector<uint8_t> mask = ModelVoxelizer::extrusion_mask(truth.extrusions[0]);
        EXPECT_EQ(best, mask) << "recipe " << truth.recipe_row().id;
      }
    }
  }
}

TEST(RefineModel, BringsPerturbedPlanesAndSketchesBack) {
  for (const ParametricModel& truth : models()) {
    const Grid3f input = input_of(truth);
    ParametricModel m = truth;
    // Planes off by up to 3 voxels (shared planes stay shared), sketches moved and resized.
    const Recipe& r = m.recipe_row();
    for (size_t e = 0; e < m.extrusions.size(); ++e) {
      ModelExtrusion& x = m.extrusions[e];
      if (r.extrusions[e].start.array == r.extrusions[e].end.array) continue;
      x.start += (e % 2 ? -2.0 : 2.5);
      x.end += (e % 2 ? 3.0 : -1.5);
      for (ModelSketch& s : x.sketches) {
        s.translation = s.translation + Vec2d{1.5, -1.0};
        for (auto& [name, value] : s.parameters) value *= 0.92;
        for (Dimension& d : s.sketch.dimensions) d.value *= 0.92;
        ASSERT_TRUE(SketchSolver::create(s.sketch)->solve(s.sketch).solved());
        auto p = sketch_profile(s.sketch);
        ASSERT_TRUE(p);
        s.profile = *p;
      }
    }
    // Shared planes equal again (the perturbation above moved only unshared ones, but a shared
    // plane of one extrusion may be another's unshared end).
    for (size_t e = 0; e < m.extrusions.size(); ++e)
      for (size_t f = 0; f < m.extrusions.size(); ++f) {
        if (r.extrusions[f].start.array == r.extrusions[e].end.array) m.extrusions[f].start = m.extrusions[e].end;
        if (r.extrusions[f].start.array == r.extrusions[e].start.array) m.extrusions[f].start = m.extrusions[e].start;
        if (r.extrusions[f].end.array == r.extrusions[e].end.array) m.extrusions[f].end = m.extrusions[e].end;
      }
    RefineOptions opt;
    opt.sketch_evaluations = 300;
    opt.rounds = 4;
    auto rep = refine_model(m, input, opt);
    ASSERT_TRUE(rep) << rep.error().message;
    EXPECT_LT(rep->iou_before, 0.9) << "recipe " << r.id;
    EXPECT_GT(rep->iou_after, 0.97) << "recipe " << r.id;
    if (rep->iou_after < 0.97) for (auto& c : rep->changes) std::printf("%s\n", c.c_str());
    EXPECT_FALSE(rep->changes.empty());
    EXPECT_GT(rep->evaluations, 0);
    // The model is what the report says, and its sketches still solve with their own constraints.
    auto v = ModelVoxelizer::create(m, input);
    ASSERT_TRUE(v);
    EXPECT_DOUBLE_EQ(v->iou(), rep->iou_after);
    for (size_t e = 0; e < m.extrusions.size(); ++e) {
      EXPECT_NEAR(m.extrusions[e].start, truth.extrusions[e].start, 1.0) << "recipe " << r.id << " extrusion " << e;
      EXPECT_NEAR(m.extrusions[e].end, truth.extrusions[e].end, 1.0) << "recipe " << r.id << " extrusion " << e;
      for (size_t s = 0; s < m.extrusions[e].sketches.size(); ++s) {
        const ModelSketch& got = m.extrusions[e].sketches[s];
        const ModelSketch& want = truth.extrusions[e].sketches[s];
        EXPECT_EQ(got.template_name, want.template_name);
        EXPECT_EQ(got.sketch.constraints.size(), want.sketch.constraints.size());
        EXPECT_EQ(got.parameters.size(), want.parameters.size());
        Sketch copy = got.sketch;
        auto solver = SketchSolver::create(copy);
        ASSERT_TRUE(solver);
        EXPECT_TRUE(solver->solve(copy).solved());
      }
    }
  }
}

TEST(RefineModel, KeepsAModelThatIsAlreadyRight) {
  ParametricModel m = fx::cut_from_top();
  const ParametricModel before = m;
  auto rep = refine_model(m, input_of(m));
  ASSERT_TRUE(rep);
  EXPECT_DOUBLE_EQ(rep->iou_before, 1.0);
  EXPECT_DOUBLE_EQ(rep->iou_after, 1.0);
  EXPECT_TRUE(rep->changes.empty());
  for (size_t e = 0; e < m.extrusions.size(); ++e) {
    EXPECT_EQ(m.extrusions[e].start, before.extrusions[e].start);
    EXPECT_EQ(m.extrusions[e].end, before.extrusions[e].end);
    EXPECT_EQ(m.extrusions[e].sketches[0].translation.x, before.extrusions[e].sketches[0].translation.x);
  }
}

// The mask fit expresses each model with its own recipe, in three orientations, from the occupancy
// alone (no planes given), and it is what tells an equivalent recipe from a wrong one: a plate with a
// hole is a recipe B (boss on top) whose boss is empty, but a boss on a base is not a single extrusion.
TEST(FitRecipeMasks, ExpressesEachModelWithItsOwnRecipe) {
  for (const ParametricModel& truth : models()) {
    for (const Orientation& o : {all_orientations()[0], all_orientations()[5], all_orientations()[11]}) {
      ParametricModel m = truth;
      m.orientation = o;
      auto fit = fit_recipe_masks(m.recipe, o, input_of(m));
      ASSERT_TRUE(fit) << fit.error().message;
      EXPECT_GT(fit->iou, 0.999) << "recipe " << m.recipe_row().id << " " << o.name();
      ASSERT_EQ(fit->planes.size(), m.extrusions.size());
      ASSERT_EQ(fit->profiles.size(), m.extrusions.size());
      // Shared planes stay shared.
      const Recipe& r = m.recipe_row();
      for (int e = 0; e < r.num_extrusions(); ++e)
        for (int f = 0; f < r.num_extrusions(); ++f) {
          if (r.extrusions[size_t(e)].start.array == r.extrusions[size_t(f)].end.array) {
            EXPECT_EQ(fit->planes[size_t(e)].first, fit->planes[size_t(f)].second) << r.id;
          }
        }
    }
  }
}

TEST(FitRecipeMasks, TellsAnEquivalentRecipeFromAWrongOne) {
  const ParametricModel plate = fx::plate_with_hole();  // recipe A
  auto id = [](const char* r) { return *recipe_index(r); };
  const int b = id("B"), k = id("K"), e = id("E");
  for (int r : {b, k, e}) {
    auto fit = fit_recipe_masks(r, plate.orientation, input_of(plate));
    ASSERT_TRUE(fit) << fit.error().message;
    EXPECT_GT(fit->iou, 0.999) << recipe_at(r).id;  // the extra extrusions stay empty
  }
  const ParametricModel boss = fx::boss_on_base();  // recipe B
  auto a = fit_recipe_masks(id("A"), boss.orientation, input_of(boss));
  ASSERT_TRUE(a);
  EXPECT_LT(a->iou, 0.95);
  // Turned on its side, recipe B cannot put the boss on the base's top face.
  for (const Orientation& o : all_orientations()) {
    if (o.src[2] == 2) continue;
    auto side = fit_recipe_masks(b, o, input_of(boss));
    ASSERT_TRUE(side);
    EXPECT_LT(side->iou, 0.99) << o.name();
  }
  // Start planes given: they are used (and a wrong count is an error).
  auto given = fit_recipe_masks(b, boss.orientation, input_of(boss), {{boss.extrusions[0].start, boss.extrusions[0].end},
                                                                     {boss.extrusions[1].start, boss.extrusions[1].end}});
  ASSERT_TRUE(given);
  EXPECT_GT(given->iou, 0.999);
  EXPECT_EQ(given->planes[1].first, boss.extrusions[1].start);  // already right: the shared plane stays
  auto bad = fit_recipe_masks(b, boss.orientation, input_of(boss), {{0, 10}});
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("plane pairs"), std::string::npos);
  EXPECT_FALSE(fit_recipe_masks(99, boss.orientation, input_of(boss)));
}

namespace prismcad {
namespace {

TEST(SimplifyFreeColumns, FreeHolesAreFilledAndFreeIslandsClearedOthersKept) {
  const int n = 10;
  auto at = [&](int u, int v) { return size_t(u) * size_t(n) + size_t(v); };
  // A ring around a 2x2 hole (free), a ring around a 2x2 hole with one column that matters, and a
  // free island; the outside (touching the border) is free too.
  std::vector<uint8_t> mask(size_t(n * n), 0), free(size_t(n * n), 1);
  for (int u = 0; u < 4; ++u)
    for (int v = 0; v < 4; ++v) mask[at(u + 1, v + 1)] = !(u >= 1 && u <= 2 && v >= 1 && v <= 2);
  for (int u = 0; u < 4; ++u)
    for (int v = 0; v < 4; ++v) mask[at(u + 5, v + 5)] = !(u >= 1 && u <= 2 && v >= 1 && v <= 2);
  for (size_t c = 0; c < free.size(); ++c) free[c] = 0;  // the rings matter
  for (int u = 2; u <= 3; ++u)
    for (int v = 2; v <= 3; ++v) free[at(u, v)] = 1;  // first hole: free
  for (int u = 6; u <= 7; ++u)
    for (int v = 6; v <= 7; ++v) free[at(u, v)] = u != 7 || v != 7;  // second hole: one column matters
  mask[at(8, 1)] = 1;  // an island, free
  free[at(8, 1)] = 1;
  free[at(0, 9)] = 1;  // outside, on the border
  simplify_free_columns(mask, n, free);
  EXPECT_EQ(mask[at(2, 2)], 1);  // filled
  EXPECT_EQ(mask[at(3, 3)], 1);
  EXPECT_EQ(mask[at(6, 6)], 0);  // kept: one of its columns matters
  EXPECT_EQ(mask[at(8, 1)], 0);  // cleared
  EXPECT_EQ(mask[at(0, 9)], 0);  // outside stays outside
  EXPECT_EQ(mask[at(1, 1)], 1);  // the rings stay
  EXPECT_EQ(mask[at(5, 5)], 1);
}

}  // namespace
}  // namespace prismcad
