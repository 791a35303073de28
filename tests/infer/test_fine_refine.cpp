// Refinement against a fine input (core/infer/fine_refine.h): the n³ voxelization agrees with the
// 64³ one at n = 64 in every orientation, the fine input is permuted into the recipe frame as grids
// are, the column gains predict the IoU, and fine_refine puts a plane, a plate's edges and a hole's
// diameter that lie between voxel boundaries within one fine cell of where they are, keeping the
// sketch's constraints, and with the input SDF onto its surface within those cells. The fine inputs
// are set cell by cell from analytic shapes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "core/infer/edge_moves.h"
#include "core/infer/fine_refine.h"
#include "core/infer/refine_model.h"
#include "core/recipe/orientation.h"
#include "core/sketch/geometry.h"
#include "core/sketch/solver.h"
#include "tests/model/model_fixtures.h"
#include "tests/infer/fine_cells.h"

using namespace prismcad;
namespace fx = prismcad::fixtures;

namespace {

/// Recipe N (z+ xu yu): a plate with a rib along x and one along y, joins along all three axes.
ParametricModel three_axes() {
  ParametricModel m;
  m.recipe = 13;
  m.extrusions.push_back(fx::extrusion(Axis::Z, BoolOp::New, 10, 20, {fx::base_plate()}));
  m.extrusions.push_back(fx::extrusion(Axis::X, BoolOp::Join, 14, 50,
                                       {fx::at_corner(fx::sketch("rectangle", {{"width", 6}, {"height", 12}}), 29, 18)}));
  m.extrusions.push_back(fx::extrusion(Axis::Y, BoolOp::Join, 20, 44,
                                       {fx::at_corner(fx::sketch("rectangle", {{"width", 8}, {"height", 5}}), 18, 40)}));
  return m;
}

std::vector<ParametricModel> models() {
  return {fx::plate_with_hole(), fx::boss_on_base(), fx::cut_from_top(), fx::orthogonal_cut(), three_axes()};
}

/// The 64³ model voxelization (refine_model.h) as a 64³ FineOccupancy in the canonical frame of the
/// model's orientation.
struct Inputs {
  FineOccupancy fine{64};
};
Inputs inputs_of(const ParametricModel& m) {
  Inputs in;
  Grid3f blank(64, 64, 64, 1.0f);
  auto v = ModelVoxelizer::create(m, blank);
  EXPECT_TRUE(v);
  const Grid3u8 canon = from_recipe_frame(v->occupancy(), m.orientation);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k)
        if (canon(i, j, k)) in.fine.set(i, j, k);
  return in;
}

}  // namespace

TEST(FineToRecipeFrame, PermutesAsGridsArePermuted) {
  std::mt19937 rng(7);
  for (int n : {64, 128}) {
    FineOccupancy f(n);
    Grid3u8 g(n, n, n, 0);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          if (rng() % 3 == 0) {
            f.set(i, j, k);
            g(i, j, k) = 1;
          }
    for (const Orientation& o : all_orientations()) {
      const FineOccupancy fr = fine_to_recipe_frame(f, o);
      const Grid3u8 gr = to_recipe_frame(g, o);
      long diff = 0;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          for (int k = 0; k < n; ++k) diff += fr.at(i, j, k) != (gr(i, j, k) != 0);
      EXPECT_EQ(diff, 0) << o.name() << " n " << n;
      EXPECT_EQ(fr.count(), f.count()) << o.name() << " n " << n;
    }
  }
}

TEST(FineModelVoxelizer, AtSixtyFourMatchesTheVoxelModelInEveryOrientation) {
  for (const ParametricModel& base : models()) {
    for (const Orientation& o : all_orientations()) {
      ParametricModel m = base;
      m.orientation = o;
      const Inputs in = inputs_of(m);
      auto v = FineModelVoxelizer::create(m, in.fine);
      ASSERT_TRUE(v) << v.error().message;
      EXPECT_DOUBLE_EQ(v->iou(), 1.0) << "recipe " << m.recipe_row().id << " " << o.name();
      EXPECT_GT(v->occupancy().count(), 1000);
    }
  }
}

TEST(FineModelVoxelizer, AtOneTwentyEightIsThePointSampledModel) {
  // Each cell centre tested against each extrusion's placed profiles (point_in_profile) and planes,
  // combined by the recipe's Booleans, for models along every axis (columns of two words).
  const int n = std::getenv("FINE_N") ? std::atoi(std::getenv("FINE_N")) : 128;
  const double h = 64.0 / n;
  for (const ParametricModel& m : models()) {
    auto v = FineModelVoxelizer::create(m, FineOccupancy(n));
    ASSERT_TRUE(v);
    const FineOccupancy got = v->occupancy();
    long diff = 0, inside = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          const double p[3] = {(i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h};
          bool in = false;
          for (const ModelExtrusion& x : m.extrusions) {
            const int a = int(x.axis);
            const Vec2d uv = a == int(Axis::Z) ? Vec2d{p[0], p[1]} : a == int(Axis::X) ? Vec2d{p[1], p[2]} : Vec2d{p[2], p[0]};
            bool e = p[a] >= x.start && p[a] <= x.end;
            if (e) {
              bool any = false;
              for (const ModelSketch& s : x.sketches) any = any || point_in_profile(s.placed_profile(), uv);
              e = any;
            }
            switch (x.op) {
              case BoolOp::New:
              case BoolOp::Join: in = in || e; break;
              case BoolOp::Cut: in = in && !e; break;
              case BoolOp::Intersect: in = in && e; break;
            }
          }
          inside += in;
          diff += in != got.at(i, j, k);
        }
    EXPECT_GT(inside, 10000) << "recipe " << m.recipe_row().id;
    // Cells whose centre lies within the flattening tolerance of a curved edge may differ.
    EXPECT_LE(diff, inside / 500) << "recipe " << m.recipe_row().id;
  }
}

TEST(FineModelVoxelizer, ColumnGainsPredictTheIouAndGiveTheOptimalProfile) {
  for (const ParametricModel& truth : models()) {
    const Inputs in = inputs_of(truth);
    for (size_t e = 0; e < truth.extrusions.size(); ++e) {
      ParametricModel wrong = truth;
      wrong.extrusions[e].sketches = {fx::at_corner(fx::sketch("rectangle", {{"width", 4}, {"height", 4}}), 2, 2)};
      auto v = FineModelVoxelizer::create(wrong, in.fine);
      ASSERT_TRUE(v);
      const auto g = v->column_gains(int(e));
      long inter = g.inter, uni = g.uni;
      const std::vector<uint8_t>& p = v->profile(int(e));
      for (size_t c = 0; c < p.size(); ++c)
        if (p[c]) {
          inter += g.di[c];
          uni += g.du[c];
        }
      const auto [vi, vu] = v->counts();
      EXPECT_EQ(inter, vi) << "recipe " << truth.recipe_row().id << " extrusion " << e;
      EXPECT_EQ(uni, vu) << "recipe " << truth.recipe_row().id << " extrusion " << e;
      v->set_profile(int(e), v->optimal_profile(int(e)));
      EXPECT_DOUBLE_EQ(v->iou(), 1.0) << "recipe " << truth.recipe_row().id << " extrusion " << e;
    }
  }
}

TEST(FineModelVoxelizer, RejectsWrongInputs) {
  ParametricModel m = fx::plate_with_hole();
  EXPECT_FALSE(FineModelVoxelizer::create(m, FineOccupancy()));
  FineOccupancy bad(128);
  bad.bits.resize(10);
  auto b = FineModelVoxelizer::create(m, bad);
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().message.find("words"), std::string::npos);
  m.extrusions.push_back(m.extrusions.front());
  auto v = FineModelVoxelizer::create(m, FineOccupancy(128));
  ASSERT_FALSE(v);
  EXPECT_NE(v.error().message.find("extrusions"), std::string::npos);
}

TEST(FineRefine, PutsATopFaceBetweenVoxelBoundariesWithinAFineCell) {
  // A box whose faces lie between voxel boundaries; the model is where a 64³ refinement leaves it
  // (every plane and edge on a voxel boundary).
  const double x0 = 12.3, x1 = 51.6, y0 = 17.2, y1 = 46.9, z0 = 10.0, z1 = 40.37;
  const int n = 256;
  const double h = 64.0 / n;
  const FineOccupancy fine =
      test::fine_cells(n, [&](double x, double y, double z) { return x >= x0 && x <= x1 && y >= y0 && y <= y1 && z >= z0 && z <= z1; });
  ParametricModel m;
  m.recipe = 0;
  m.extrusions.push_back(fx::extrusion(Axis::Z, BoolOp::New, 10, 40, {fx::at_corner(fx::sketch("rectangle", {{"width", 39}, {"height", 30}}), 12, 17)}));
  auto rep = fine_refine(m, fine);
  ASSERT_TRUE(rep) << rep.error().message;
  EXPECT_EQ(rep->n, n);
  EXPECT_LT(rep->iou_before, 0.985);
  EXPECT_GT(rep->iou_after, 0.998);
  EXPECT_FALSE(rep->changes.empty());
  const ModelExtrusion& x = m.extrusions[0];
  EXPECT_NEAR(x.end, z1, h);
  EXPECT_NEAR(x.start, z0, h);
  const Box2d b = profile_bounds(x.sketches[0].placed_profile());
  EXPECT_NEAR(b.lo.x, x0, h);
  EXPECT_NEAR(b.hi.x, x1, h);
  EXPECT_NEAR(b.lo.y, y0, h);
  EXPECT_NEAR(b.hi.y, y1, h);
  // The report's IoU is the model's.
  auto v = FineModelVoxelizer::create(m, fine);
  ASSERT_TRUE(v);
  EXPECT_DOUBLE_EQ(v->iou(), rep->iou_after);
}

TEST(FineRefine, FitsAHoleDiameterBetweenVoxelsAndKeepsTheConstraints) {
  // plate_with_hole (hole at the plate's centre): 39.7 x 29.5 voxels, hole diameter 10.7, z in
  // [10.6, 20.2]; the model starts from the fixture's 40 x 30, hole 10, z in [10, 20].
  const double x0 = 12.4, x1 = 52.1, y0 = 17.3, y1 = 46.8, z0 = 10.6, z1 = 20.2, d = 10.7;
  const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  for (int n : {128, 256}) {
    const double h = 64.0 / n;
    const FineOccupancy fine = test::fine_cells(n, [&](double x, double y, double z) {
      return x >= x0 && x <= x1 && y >= y0 && y <= y1 && z >= z0 && z <= z1 && std::hypot(x - cx, y - cy) > d / 2;
    });
    ParametricModel m = fx::plate_with_hole();
    const ModelSketch start = m.extrusions[0].sketches[0];
    auto rep = fine_refine(m, fine);
    ASSERT_TRUE(rep) << rep.error().message;
    EXPECT_GT(rep->iou_after, rep->iou_before);
    EXPECT_GT(rep->iou_after, 0.995) << "n " << n;
    const ModelExtrusion& x = m.extrusions[0];
    EXPECT_NEAR(x.start, z0, h) << "n " << n;
    EXPECT_NEAR(x.end, z1, h) << "n " << n;
    const ModelSketch& s = x.sketches[0];
    double width = 0, height = 0, hole = 0;
    for (const auto& [name, value] : s.parameters) {
      if (name == "width") width = value * s.scale;
      if (name == "height") height = value * s.scale;
      if (name == "hole_diameter") hole = value * s.scale;
    }
    // Each edge within a fine cell of the part's (the cells fix it no closer), so a size within two.
    const Box2d b = profile_bounds(s.placed_profile());
    EXPECT_NEAR(b.lo.x, x0, h) << "n " << n;
    EXPECT_NEAR(b.hi.x, x1, h) << "n " << n;
    EXPECT_NEAR(b.lo.y, y0, h) << "n " << n;
    EXPECT_NEAR(b.hi.y, y1, h) << "n " << n;
    EXPECT_NEAR(width, x1 - x0, 2 * h) << "n " << n;
    EXPECT_NEAR(height, y1 - y0, 2 * h) << "n " << n;
    EXPECT_NEAR(hole, d, 2 * h) << "n " << n;
    EXPECT_GT(std::abs(hole - 10.0), 0.4) << "n " << n;  // the start's diameter moved toward 10.7
    // Still the template with its constraints, and it solves.
    EXPECT_EQ(s.template_name, start.template_name);
    EXPECT_EQ(s.sketch.constraints.size(), start.sketch.constraints.size());
    Sketch copy = s.sketch;
    auto solver = SketchSolver::create(copy);
    ASSERT_TRUE(solver);
    EXPECT_TRUE(solver->solve(copy).solved());
  }
}

TEST(FineRefine, KeepsAModelThatIsAlreadyRight) {
  // The fine input of the model's own n = 128 voxelization: nothing can raise its IoU of 1.
  ParametricModel truth = fx::boss_on_base();
  auto own = FineModelVoxelizer::create(truth, FineOccupancy(128));
  ASSERT_TRUE(own);
  const FineOccupancy fine = own->occupancy();
  ParametricModel m = truth;
  auto rep = fine_refine(m, fine);
  ASSERT_TRUE(rep);
  EXPECT_DOUBLE_EQ(rep->iou_before, 1.0);
  EXPECT_DOUBLE_EQ(rep->iou_after, 1.0);
  EXPECT_TRUE(rep->changes.empty());
  for (size_t e = 0; e < m.extrusions.size(); ++e) {
    EXPECT_EQ(m.extrusions[e].start, truth.extrusions[e].start);
    EXPECT_EQ(m.extrusions[e].end, truth.extrusions[e].end);
  }
}

TEST(FineRefine, PutsBothFacesOfASheetThinnerThanACellOnItsExactFaces) {
  // A sheet 0.05 voxels thick at recipe z in [31.51, 31.56], a fifth of a 256³ cell: the cells keep it
  // one cell thick (as fine_voxelize does), the exact faces (FineOccupancy::faces) say where it is. In
  // the identity orientation and with recipe z along the input's -y (positions and normals reversed).
  // A face of the right direction but too small (a tenth of the profile) is not taken.
  const int n = 256;
  const double h = 64.0 / n;
  const Vec3d rlo{12.3, 17.2, 31.51}, rhi{51.6, 46.9, 31.56};
  for (const char* name : {"z=+z x=+x", "z=-y x=+x"}) {
    auto o = parse_orientation(name);
    ASSERT_TRUE(o) << name;
    const Vec3d a = recipe_point_to_input(rlo, *o), b = recipe_point_to_input(rhi, *o);
    const Vec3d lo{std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}, hi{std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
    const int thin = o->src[2];  // the input axis of recipe z
    FineOccupancy fine(n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          const int c[3] = {i, j, k};
          bool in = true;
          for (int ax = 0; ax < 3; ++ax) {
            const double p = (c[ax] + 0.5) * h;
            in = in && (ax == thin ? c[ax] == int(0.5 * (lo[ax] + hi[ax]) / h) : p >= lo[ax] && p <= hi[ax]);
          }
          if (in) fine.set(i, j, k);
        }
    const double area = (rhi.x - rlo.x) * (rhi.y - rlo.y);
    fine.faces[size_t(thin)] = {{lo[thin] - 0.1, -1, 0.1 * area}, {lo[thin], -1, area}, {hi[thin], 1, area}};
    ParametricModel m;
    m.recipe = 0;
    m.orientation = *o;
    // Where the cells leave it: one cell thick, on its boundaries.
    m.extrusions.push_back(fx::extrusion(Axis::Z, BoolOp::New, 31.5, 31.75, {fx::at_corner(fx::sketch("rectangle", {{"width", 39.25}, {"height", 29.75}}), 12.25, 17.25)}));
    auto rep = fine_refine(m, fine);
    ASSERT_TRUE(rep) << rep.error().message;
    EXPECT_EQ(rep->exact_faces, 2) << name;
    EXPECT_NEAR(m.extrusions[0].start, rlo.z, 1e-9) << name;
    EXPECT_NEAR(m.extrusions[0].end, rhi.z, 1e-9) << name;
    // Without the faces the cells keep the sheet a cell thick.
    ParametricModel cells = m;
    cells.extrusions[0].start = 31.5;
    cells.extrusions[0].end = 31.75;
    FineOccupancy bare = fine;
    bare.faces = {};
    auto rep0 = fine_refine(cells, bare);
    ASSERT_TRUE(rep0);
    EXPECT_EQ(rep0->exact_faces, 0);
    EXPECT_NEAR(cells.extrusions[0].end - cells.extrusions[0].start, h, 1e-9) << name;
  }
}

TEST(FineRefine, PutsASketchsEdgesOnTheExactFacesOfAWallThinnerThanACell) {
  // A wall along x, 0.05 voxels thick (y in [17.31, 17.36]), z in [10, 20]: the cells keep it one
  // cell thick, the exact faces say where its sides are. The model extrudes a rectangle 3 cells wide
  // along z: its long edges go onto the faces, its short ones stay on their lines.
  const int n = 256;
  const double h = 64.0 / n;
  const double x0 = 12.3, x1 = 51.6, y0 = 17.31, y1 = 17.36, z0 = 10.0, z1 = 20.0;
  FineOccupancy fine(n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      const double x = (i + 0.5) * h, z = (k + 0.5) * h;
      if (x >= x0 && x <= x1 && z >= z0 && z <= z1) fine.set(i, int(0.5 * (y0 + y1) / h), k);
    }
  const double side = (x1 - x0) * (z1 - z0);
  fine.faces[1] = {{y0, -1, side}, {y1, 1, side}};
  fine.faces[2] = {{z0, -1, (x1 - x0) * (y1 - y0)}, {z1, 1, (x1 - x0) * (y1 - y0)}};
  ParametricModel m;
  m.recipe = 0;
  m.extrusions.push_back(fx::extrusion(Axis::Z, BoolOp::New, 10, 20, {fx::at_corner(fx::sketch("rectangle", {{"width", 157}, {"height", 3}}, {0, 0}, 0.25), 12.25, 17.0)}));
  auto rep = fine_refine(m, fine);
  ASSERT_TRUE(rep) << rep.error().message;
  EXPECT_EQ(rep->exact_edges, 2);
  const Box2d b = profile_bounds(m.extrusions[0].sketches[0].placed_profile());
  EXPECT_NEAR(b.lo.y, y0, 0.1 * h);
  EXPECT_NEAR(b.hi.y, y1, 0.1 * h);
  EXPECT_NEAR(b.lo.x, x0, h);  // the short edges: within the cells, no faces to go to
  EXPECT_NEAR(b.hi.x, x1, h);
  // Without exact_edges the cells leave the wall a cell thick or more.
  ParametricModel plain = m;
  plain.extrusions[0].sketches[0] = fx::at_corner(fx::sketch("rectangle", {{"width", 157}, {"height", 3}}, {0, 0}, 0.25), 12.25, 17.0);
  FineRefineOptions off;
  off.exact_edges = false;
  auto rep0 = fine_refine(plain, fine, off);
  ASSERT_TRUE(rep0);
  EXPECT_EQ(rep0->exact_edges, 0);
  EXPECT_GT(profile_bounds(plain.extrusions[0].sketches[0].placed_profile()).size().y, 0.5 * h);
}

TEST(FineRefine, WithTheInputSdfPutsFacesAndEdgesOnItsSurfaceWithinTheCells) {
  // The plate with a hole of FitsAHoleDiameterBetweenVoxels at n = 128 (cells of half a voxel), with
  // its 64³ SDF (the box's distance, the hole's by max: exact on the faces' level set): the faces and
  // the hole go to the SDF's zero level set, well inside the half-voxel cells.
  const double x0 = 12.4, x1 = 52.1, y0 = 17.3, y1 = 46.8, z0 = 10.6, z1 = 20.2, d = 10.7;
  const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  auto sdf_at = [&](double x, double y, double z) {
    const double q[3] = {std::max(x0 - x, x - x1), std::max(y0 - y, y - y1), std::max(z0 - z, z - z1)};
    double out2 = 0, in = -1e9;
    for (double v : q) {
      if (v > 0) out2 += v * v;
      in = std::max(in, v);
    }
    const double box = out2 > 0 ? std::sqrt(out2) : in;
    return std::max(box, d / 2 - std::hypot(x - cx, y - cy));
  };
  const int n = 128;
  const FineOccupancy fine = test::fine_cells(n, [&](double x, double y, double z) { return sdf_at(x, y, z) < 0; });
  Grid3f sdf(64, 64, 64, 0.0f);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) sdf(i, j, k) = float(sdf_at(i + 0.5, j + 0.5, k + 0.5));
  ParametricModel cells_only = fx::plate_with_hole(), with_sdf = cells_only;
  FineRefineOptions opt;
  auto a = fine_refine(cells_only, fine, opt);
  auto b = fine_refine(with_sdf, fine, opt, &sdf);
  ASSERT_TRUE(a && b);
  EXPECT_DOUBLE_EQ(b->iou_after, a->iou_after);  // the SDF moves nothing out of its cells
  auto err = [&](const ParametricModel& m) {
    const ModelExtrusion& x = m.extrusions[0];
    const ModelSketch& s = x.sketches[0];
    const Box2d bb = profile_bounds(s.placed_profile());
    double hole = 0;
    for (const auto& [name, value] : s.parameters)
      if (name == "hole_diameter") hole = value * s.scale;
    return std::vector<double>{std::abs(x.start - z0), std::abs(x.end - z1), std::abs(bb.lo.x - x0), std::abs(bb.hi.x - x1),
                               std::abs(bb.lo.y - y0), std::abs(bb.hi.y - y1), std::abs(hole - d)};
  };
  const std::vector<double> ea = err(cells_only), eb = err(with_sdf);
  for (size_t i = 0; i < eb.size(); ++i) {
    EXPECT_LT(ea[i], 64.0 / n * 2) << i;  // within the cells (a size: two)
    EXPECT_LT(eb[i], 0.05) << i;          // on the SDF's surface (measured: at most 0.008)
  }
  EXPECT_GT(*std::max_element(ea.begin(), ea.end()), 0.1);  // cells alone leave a face 0.1-0.35 off
  Sketch copy = with_sdf.extrusions[0].sketches[0].sketch;
  auto solver = SketchSolver::create(copy);
  ASSERT_TRUE(solver);
  EXPECT_TRUE(solver->solve(copy).solved());
  // An SDF of another size is an error, not a crash.
  ParametricModel m = fx::plate_with_hole();
  Grid3f small(32, 32, 32, 1.0f);
  EXPECT_FALSE(fine_refine(m, fine, opt, &small));
}

TEST(MoveSketchArcs, PutsARoundedRectanglesCornersOnTheirCirclesAndRefusesWhatItsConstraintsForbid) {
  // A rounded rectangle 20 x 12 with corners of radius 3 at (10, 10), scale 0.5; the input's corners are
  // radius 1.25 (voxels) with the box 0.2 larger on every side: its four arcs go there, its sides follow.
  const ModelSketch s = fx::at_corner(fx::sketch("rounded_rectangle", {{"width", 20}, {"height", 12}, {"radius", 3}}, {0, 0}, 0.5), 10, 10);
  const Profile p0 = s.placed_profile();
  ASSERT_EQ(p0.loops.size(), 1u);
  const double lo_u = 9.8, lo_v = 9.8, hi_u = 20.2, hi_v = 16.2, r = 1.25;
  std::vector<SketchArcMove> moves;
  for (size_t c = 0; c < p0.loops[0].size(); ++c) {
    const Curve2& cv = p0.loops[0][c];
    if (cv.kind != CurveKind::Arc) continue;
    const Vec2d centre{cv.center.x < 15 ? lo_u + r : hi_u - r, cv.center.y < 13 ? lo_v + r : hi_v - r};
    moves.push_back({0, c, centre, r});
  }
  ASSERT_EQ(moves.size(), 4u);
  int moved = 0, evaluations = 0;
  auto out = move_sketch_arcs(s, moves, 0.25, &moved, &evaluations);
  ASSERT_TRUE(out) << out.error().message;
  EXPECT_EQ(moved, 4);
  EXPECT_GT(evaluations, 0);
  EXPECT_EQ(out->template_name, "rounded_rectangle");
  const Profile p1 = out->placed_profile();
  for (const SketchArcMove& mv : moves) {
    const Curve2& a = p1.loops[0][mv.curve];
    EXPECT_NEAR(a.radius, r, 1e-4 * 0.25);
    EXPECT_NEAR(norm(a.center - mv.centre), 0.0, 1e-4 * 0.25);
  }
  const Box2d b = profile_bounds(p1);
  EXPECT_NEAR(b.lo.x, lo_u, 1e-3);
  EXPECT_NEAR(b.hi.y, hi_v, 1e-3);
  // The template's corners share one radius: one corner alone cannot go to another radius.
  std::vector<SketchArcMove> one{moves[0]};
  one[0].radius = 2.0;
  one[0].centre = p0.loops[0][one[0].curve].center;
  EXPECT_FALSE(move_sketch_arcs(s, one, 0.25, &moved));
  EXPECT_EQ(moved, 0);
  // A line is no arc to move.
  EXPECT_FALSE(move_sketch_arcs(s, {{0, p0.loops[0][0].kind == CurveKind::Line ? 0u : 1u, {0, 0}, 1}}, 0.25, &moved));
}

TEST(ExtendCutsToFaces, ACutShortOfThePlatesTopGoesThroughItAndNothingElseMoves) {
  // A window cut along x through the plate (z 10..30, y 17..47): its top edge a tenth of a voxel under
  // the plate's top would leave a fin there. It goes a cell through the top; its other edges stay.
  ParametricModel m = fx::orthogonal_cut();
  m.extrusions[1].sketches[0] = fx::at_corner(fx::sketch("rectangle", {{"width", 10}, {"height", 7.8}}), 25, 22.1);
  const double cell = 0.25;
  const std::vector<std::string> notes = extend_cuts_to_faces(m, cell, cell);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("1 cut edges onto the body's faces"), std::string::npos) << notes[0];
  const ModelSketch& s = m.extrusions[1].sketches[0];
  EXPECT_EQ(s.template_name, "rectangle");
  const Box2d b = profile_bounds(s.placed_profile());
  EXPECT_NEAR(b.hi.y, 30 + cell, 0.1 * cell);
  EXPECT_NEAR(b.lo.y, 22.1, 0.1 * cell);
  EXPECT_NEAR(b.lo.x, 25, 0.1 * cell);
  EXPECT_NEAR(b.hi.x, 35, 0.1 * cell);
  EXPECT_TRUE(validate_model(m));
  // Through already: nothing more to do. Half a voxel short is more than the tolerance: a wall stays.
  EXPECT_TRUE(extend_cuts_to_faces(m, cell, cell).empty());
  m.extrusions[1].sketches[0] = fx::at_corner(fx::sketch("rectangle", {{"width", 10}, {"height", 7.4}}), 25, 22.1);
  EXPECT_TRUE(extend_cuts_to_faces(m, cell, cell).empty());
}

