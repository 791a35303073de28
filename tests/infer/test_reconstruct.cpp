// End to end with the shipped weights, index and templates: the bundled samples reconstruct to valid
// solids that line up with their input, the report names what was chosen, overrides and swaps work.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <nlohmann/json.hpp>

#include "core/cad/cad_export.h"
#include "core/cad/freecad_export.h"
#include "core/infer/fine_refine.h"
#include "core/infer/polygon_sketch.h"
#include "core/infer/reconstruct.h"
#include "core/input/load_input.h"
#include "core/mesh/mesh_io.h"
#include "core/model/model_json.h"
#include "core/mesh/voxelize.h"
#include "core/sketch/constraint_eval.h"
#include "core/sketch/geometry.h"
#include "core/sketch/rasterize.h"
#include "core/sketch/variations_io.h"
#include "core/voxel/normalize.h"
#include "tests/mesh/mesh_fixtures.h"

namespace prismcad {
namespace {

std::string asset(const std::string& rel) { return std::string(PRISMCAD_ASSETS_DIR) + "/" + rel; }

ReconstructAssets assets() {
  return {asset("weights/extrusion_net.pt"), asset("weights/profile_ae.pt"), asset("templates/retrieval_index.bin"),
          asset("templates")};
}

const Reconstructor& reconstructor() {
  static const Reconstructor* r = [] {
    auto x = Reconstructor::load(assets());
    EXPECT_TRUE(x) << (x ? "" : x.error().message);
    return x ? new Reconstructor(*x) : nullptr;
  }();
  return *r;
}

struct Canon {
  Grid3f sdf;                    ///< canonical frame
  CanonicalTransform transform;  ///< canonical -> the file's frame
  Grid3f input;                  ///< the file's own grid (bare .npy: voxel (i, j, k) covers [i, i+1] ...)
};
Canon canonical(const std::string& path) {
  auto in = load_input(path);
  EXPECT_TRUE(in);
  auto c = to_canonical(in->sdf);
  EXPECT_TRUE(c);
  return {c->sdf, c->transform, in->sdf};
}

/// The solid voxelized on the 64³ grid covering `bounds`.
Grid3f voxelized(const CadSolid& solid, const Box3d& bounds) {
  auto mesh = tessellate(solid);
  EXPECT_TRUE(mesh);
  auto v = voxelize_in_bounds(*mesh, bounds, 64);
  EXPECT_TRUE(v);
  return v ? v->sdf : Grid3f();
}

/// IoU of the solid voxelized on a bare 64³ input's grid with the input's occupancy.
double solid_iou(const CadSolid& solid, const Grid3f& sdf) {
  Box3d b;
  b.add({0, 0, 0});
  b.add({64, 64, 64});
  const Grid3f vs = voxelized(solid, b);
  const Grid3f* v = &vs;
  EXPECT_TRUE(v);
  long inter = 0, uni = 0;
  for (size_t i = 0; i < sdf.size(); ++i) {
    const bool a = sdf.data()[i] < 0, c = v->data()[i] < 0;
    inter += a && c;
    uni += a || c;
  }
  return uni ? double(inter) / double(uni) : 1.0;
}

TEST(Reconstruct, MissingAssetsAreNamed) {
  ReconstructAssets a = assets();
  a.retrieval_index = "/nonexistent/index.bin";
  auto r = Reconstructor::load(a);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("/nonexistent/index.bin"), std::string::npos);
}

TEST(Reconstruct, BundledSamplesGiveValidSolidsThatLineUpWithTheInput) {
  for (const char* name : {"samples/bracket.npy", "samples/angle.npy"}) {
    const Canon c = canonical(asset(name));
    auto res = reconstructor().run(c.sdf, c.transform);
    ASSERT_TRUE(res) << res.error().message;
    ASSERT_TRUE(res->valid) << name;
    EXPECT_TRUE(res->solid.validity().valid);
    EXPECT_GT(res->solid.volume(), 0.0);
    EXPECT_FALSE(res->loops.empty());
    for (const auto& l : res->loops) {
      ASSERT_FALSE(l.candidates.empty());
      // Best score first, but for the loop choice's winner (loop_choice.h), moved to the front.
      const size_t from = l.candidates[0].boundary_cost >= 0 ? 2 : 1;
      for (size_t i = from; i < l.candidates.size(); ++i) EXPECT_GE(l.candidates[i - 1].score, l.candidates[i].score);
    }
    for (const auto& e : res->model.extrusions)
      for (const auto& s : e.sketches) EXPECT_LT(max_relative_residual(s.sketch), 1e-6) << name;  // constraints hold
    const double iou = solid_iou(res->solid, c.input);
    std::printf("%s: recipe %c, %zu loops, CAD IoU %.3f, %.0f ms\n", name, recipe_at(res->model.recipe).id, res->loops.size(),
                iou, res->timings.total_ms);
    // Measured with the shipped weights (step 12,500): 0.917 (bracket) and 0.839 (angle); those of
    // step 4,170 gave 0.919 and 0.525.
    EXPECT_GT(iou, std::string(name) == "samples/bracket.npy" ? 0.85 : 0.75) << name;
    auto j = nlohmann::json::parse(res->report_json());
    EXPECT_EQ(j["valid"], true);
    EXPECT_EQ(j["chosen"]["recipe_index"], res->ranking.pairs[size_t(res->pair)].result.recipe);
    EXPECT_EQ(j["model_recipe"], std::string(1, recipe_at(res->model.recipe).id));  // the pair's, or a reduction
    EXPECT_EQ(j["loops"].size(), res->loops.size());
    EXPECT_TRUE(j["timings_ms"].contains("fit"));
    EXPECT_TRUE(j["timings_ms"].contains("refine"));
    EXPECT_GE(double(j["refine"]["iou_after"]), double(j["refine"]["iou_before"]));
  }
}

/// Diameters (placed, voxel units) of the circles of a model's sketches, ascending.
std::vector<double> circle_diameters(const ParametricModel& m) {
  std::vector<double> d;
  for (const auto& e : m.extrusions)
    for (const auto& s : e.sketches)
      for (const Loop2& l : s.placed_profile().loops)
        if (l.size() == 1 && l[0].kind == CurveKind::Circle) d.push_back(2 * l[0].radius);
  std::sort(d.begin(), d.end());
  return d;
}

/// EqualRadius constraints between two circles in the model's sketches.
int equal_radius_constraints(const ParametricModel& m) {
  int n = 0;
  for (const auto& e : m.extrusions)
    for (const auto& s : e.sketches)
      for (const Constraint& c : s.sketch.constraints)
        n += c.kind == ConstraintKind::EqualRadius && c.refs.size() == 2 && c.refs[0].kind == EntityKind::Circle &&
             c.refs[1].kind == EntityKind::Circle;
  return n;
}

TEST(Reconstruct, TheBracketsRoundHolesAreCircles) {
  // The plate's two holes and the bore (all of radius 3.5 in the sample's own voxels) are round; a
  // pixel IoU on their ~50-pixel masks chose a D shape and an octagon for two of them. By their
  // boundaries' distance to the input's surface (loop_choice.h) every hole is a circle. Ranked by
  // synthesis (the default) the bracket is a plate (its two holes and the bore through it, one size by
  // EqualRadius constraints: model_repair.h equal_circle_holes) and a bored round boss. Run as the CLI
  // runs it, with the fine input.
  auto in = load_input(asset("samples/bracket.npy"));
  ASSERT_TRUE(in && in->canonical && in->fine);
  auto res = reconstructor().run(in->canonical->sdf, in->canonical->transform, ReconstructOptions(), nullptr, in->fine);
  ASSERT_TRUE(res && res->valid);
  int holes = 0;
  for (const auto& l : res->loops) {
    if (!l.hole) continue;
    ++holes;
    EXPECT_EQ(l.candidates[size_t(l.chosen)].template_name, "circle") << "hole of extrusion " << l.extrusion;
    EXPECT_GE(l.candidates[size_t(l.chosen)].boundary_rms, 0.0);
    EXPECT_LT(l.candidates[size_t(l.chosen)].boundary_rms, 0.1);  // measured 0.02 voxels
  }
  EXPECT_EQ(holes, 4);  // the plate's two, the bore through the plate, the bore through the boss
  const std::vector<double> d = circle_diameters(res->model);
  ASSERT_EQ(d.size(), 5u);  // and the boss
  for (double x : d) std::printf("bracket circle diameter %.3f\n", x);
  // The four holes are one size (7 voxels of the file, 8.08 of the canonical frame): the plate's three
  // by constraint, one dimension driving them; the boss's bore within 5 % of them.
  int equal_to_most = 0;
  for (int i = 0; i < 4; ++i) {
    int same = 0;
    for (int j = 0; j < 4; ++j) same += std::abs(d[size_t(i)] - d[size_t(j)]) <= 1e-6 * d[size_t(j)];
    equal_to_most = std::max(equal_to_most, same);
    EXPECT_NEAR(d[size_t(i)], d[0], 0.05 * d[0]);
  }
  EXPECT_EQ(equal_to_most, 3);
  EXPECT_GT(d[4], 2 * d[3]);
  EXPECT_EQ(equal_radius_constraints(res->model), 2);
  // FreeCAD's sketch carries it as an Equal constraint between the two circles.
  auto script = freecad_script(res->model);
  ASSERT_TRUE(script) << script.error().message;
  EXPECT_NE(script->find("Sketcher.Constraint('Equal'"), std::string::npos);
}

/// A plate (48 x 30 x 6 voxels, the proportions of an 80 x 50 x 10 part) with two holes through it
/// along z, 7.2 voxels across (Ø12 at that scale), round or square: the exact SDF of the box minus
/// the holes (max of the box's and the negated holes'), voxel centres at i + 0.5.
Grid3f plate_with_holes(bool square) {
  Grid3f g(64, 64, 64, 0.0f);
  const double lo[3] = {8, 17, 29}, hi[3] = {56, 47, 35}, r = 3.6;
  const double hx[2] = {20, 44}, hy = 32;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        const double p[3] = {i + 0.5, j + 0.5, k + 0.5};
        double q[3], out = 0, in = -1e9;
        for (int a = 0; a < 3; ++a) {
          q[a] = std::max(lo[a] - p[a], p[a] - hi[a]);
          out += std::max(q[a], 0.0) * std::max(q[a], 0.0);
          in = std::max(in, q[a]);
        }
        double d = std::sqrt(out) + std::min(in, 0.0);
        for (double x : hx) {
          double h;  // the hole's SDF (negative inside the hole)
          if (square) {
            const double ax = std::abs(p[0] - x) - r, ay = std::abs(p[1] - hy) - r;
            h = std::hypot(std::max(ax, 0.0), std::max(ay, 0.0)) + std::min(std::max(ax, ay), 0.0);
          } else {
            h = std::hypot(p[0] - x, p[1] - hy) - r;
          }
          d = std::max(d, -h);
        }
        g(i, j, k) = float(d);
      }
  return g;
}

TEST(Reconstruct, APlatesRoundHolesAreCirclesAndItsSquareHolesRectangles) {
  for (bool square : {false, true}) {
    auto c = to_canonical(plate_with_holes(square));
    ASSERT_TRUE(c);
    auto res = reconstructor().run(c->sdf, c->transform);
    ASSERT_TRUE(res && res->valid);
    int holes = 0;
    for (const auto& l : res->loops) {
      if (!l.hole) continue;
      ++holes;
      const std::string& t = l.candidates[size_t(l.chosen)].template_name;
      std::printf("%s hole: %s (boundary RMS %.3f)\n", square ? "square" : "round", t.c_str(), l.candidates[size_t(l.chosen)].boundary_rms);
      if (square) {
        EXPECT_EQ(reconstructor().template_family(t), "rectangle") << t;
      } else {
        EXPECT_EQ(t, "circle");
      }
    }
    EXPECT_EQ(holes, 2) << (square ? "square" : "round");
    const std::vector<double> d = circle_diameters(res->model);
    ASSERT_EQ(d.size(), square ? 0u : 2u);
    if (!square) {
      // Equal by constraint: one dimension drives both.
      EXPECT_EQ(equal_radius_constraints(res->model), 1);
      EXPECT_NEAR(d[0], d[1], 1e-6 * d[1]);
    }
  }
}

// SDF of a box [lo, hi] (voxel units, negative inside).
double box_sdf(const double p[3], const double lo[3], const double hi[3]) {
  double out = 0, in = -1e9;
  for (int a = 0; a < 3; ++a) {
    const double q = std::max(lo[a] - p[a], p[a] - hi[a]);
    out += std::max(q, 0.0) * std::max(q, 0.0);
    in = std::max(in, q);
  }
  return std::sqrt(out) + std::min(in, 0.0);
}

/// The SDF at p (voxel units) of a plate (as plate_with_holes) with two rectangular holes through it
/// along z, 16 x 12 voxels, with corners of radius 1.5 voxels: all four of the first hole's, the two on
/// the +y side of the second's (the union of a rounded rectangle and a sharp one over its -y half);
/// and a slot 36 x 3 voxels below them, its ends of the same radius. Corners this small next to the
/// hole's size retrieve rectangles only, and so does the slot.
double plate_with_rounded_holes(const double p[3]) {
  const double lo[3] = {8, 17, 29}, hi[3] = {56, 47, 35}, r = 1.5, hw = 8, hh = 6, hy = 32;
  // The SDF of an axis-aligned rectangle centred at c with half sides (a, b) and corners of radius rr.
  auto rect = [&](Vec2d c, double a, double b, double rr) {
    const double qx = std::abs(p[0] - c.x) - (a - rr), qy = std::abs(p[1] - c.y) - (b - rr);
    return std::hypot(std::max(qx, 0.0), std::max(qy, 0.0)) + std::min(std::max(qx, qy), 0.0) - rr;
  };
  double d = box_sdf(p, lo, hi);
  d = std::max(d, -rect({20, hy}, hw, hh, r));
  d = std::max(d, -rect({32, 21}, 18, r, r));  // the slot
  return std::max(d, -std::min(rect({44, hy}, hw, hh, r), rect({44, hy - hh / 2}, hw, hh / 2, 0)));
}

TEST(Reconstruct, RectangularHolesWithRoundCornersKeepThem) {
  // The part as a mesh or STEP file gives it: its 64³ SDF, its cells at 256³ and its faces. Cell
  // (i, j, k) of an n³ grid has its centre at ((i, j, k) + 0.5) * 64 / n.
  const int n = 256;
  Grid3f sdf(64, 64, 64, 0.0f);
  auto fine = std::make_shared<FineOccupancy>(n);
  for (int cells : {64, n})
    for (int i = 0; i < cells; ++i)
      for (int j = 0; j < cells; ++j)
        for (int k = 0; k < cells; ++k) {
          const double c = 64.0 / cells, p[3] = {(i + 0.5) * c, (j + 0.5) * c, (k + 0.5) * c};
          const double d = plate_with_rounded_holes(p);
          if (cells == 64) sdf(i, j, k) = float(d);
          else if (d < 0) fine->set(i, j, k);
        }
  // The plate's faces normal to z, as a mesh's triangles give them: the input is a surface.
  fine->faces[2] = {{29.0, -1, 48.0 * 30.0}, {35.0, 1, 48.0 * 30.0}};
  auto res = reconstructor().run(sdf, CanonicalTransform{}, {}, nullptr, fine);
  ASSERT_TRUE(res && res->valid);
  std::multiset<std::string> holes;
  for (const auto& l : res->loops)
    if (l.hole) {
      const LoopCandidate& cd = l.candidates[size_t(l.chosen)];
      holes.insert(cd.template_name);
      for (const auto& [n, v] : cd.sketch.parameters)
        std::printf("%s %s %.3f (boundary RMS %.3f)\n", cd.template_name.c_str(), n.c_str(), v * cd.sketch.scale, cd.boundary_rms);
    }
  EXPECT_EQ(holes, (std::multiset<std::string>{"rounded_rectangle", "rounded_rectangle_two_corners", "slot"}));
  // Eight arcs in the model (six corners, two ends), each of the input's radius (voxels, within 15 %);
  // the plate's own corners stay sharp. Without the rounded candidates
  // (ReconstructOptions::round_corners) the three holes come back as rectangles.
  std::vector<double> radii;
  for (const auto& e : res->model.extrusions)
    for (const auto& s : e.sketches)
      for (const Loop2& l : s.placed_profile().loops)
        for (const Curve2& cv : l)
          if (cv.kind == CurveKind::Arc) radii.push_back(cv.radius);
  ASSERT_EQ(radii.size(), 8u);
  for (double r : radii) EXPECT_NEAR(r, 1.5, 0.225);

  // The same part as a voxel grid gives it (no faces): a grid's round corners may be its rounding, so
  // no loop gets round corners it was not retrieved with.
  fine->faces = {};
  auto grid = reconstructor().run(sdf, CanonicalTransform{}, {}, nullptr, fine);
  ASSERT_TRUE(grid && grid->valid);
  const std::vector<std::string> tried = ReconstructOptions{}.always_try;
  for (const auto& l : grid->loops)
    for (const auto& cd : l.candidates)
      EXPECT_TRUE(cd.retrieved || std::count(tried.begin(), tried.end(), cd.template_name) || cd.template_name == polygon_template_name())
          << cd.template_name;
}

TEST(Reconstruct, RefinementAndInputProfilesBringTheModelCloserToTheInput) {
  const Canon c = canonical(asset("samples/bracket.npy"));
  // The network's path (--rank bce): decoded loops, then the refinement, then the input's profiles.
  ReconstructOptions paper;
  paper.rank = RankCriterion::Bce;
  paper.refine = false;
  paper.input_profiles = false;
  paper.snap = false;
  auto base = reconstructor().run(c.sdf, c.transform, paper);
  ASSERT_TRUE(base && base->valid);
  EXPECT_EQ(base->refine.evaluations, 0);
  for (const auto& l : base->loops) EXPECT_FALSE(l.from_input);
  ReconstructOptions refine_only = paper;
  refine_only.refine = true;
  auto refined = reconstructor().run(c.sdf, c.transform, refine_only);
  ASSERT_TRUE(refined && refined->valid);
  EXPECT_GT(refined->refine.evaluations, 0);
  EXPECT_GT(refined->model_iou, base->model_iou + 0.05);  // measured 0.57 -> 0.84 (weights of step 4,170: 0.44 -> 0.69)
  EXPECT_NEAR(refined->refine.iou_after, refined->model_iou, 1e-9);
  ReconstructOptions network = ReconstructOptions();
  network.rank = RankCriterion::Bce;
  auto full = reconstructor().run(c.sdf, c.transform, network);  // input profiles, refinement, snapping
  ASSERT_TRUE(full && full->valid);
  EXPECT_GT(full->model_iou, refined->model_iou + 0.05);  // measured 0.91: the plate's holes come from the input
  bool from_input = false;
  for (const auto& l : full->loops) from_input = from_input || l.from_input;
  EXPECT_TRUE(from_input);
  // The model the result holds is the one its loops assemble to, refined: rebuilding from the
  // loops gives the same model IoU.
  auto again = rebuild_with_candidate(*full, 0, full->loops[0].chosen);
  ASSERT_TRUE(again && again->valid);
  EXPECT_NEAR(*model_input_iou(again->model, c.sdf), full->model_iou, 0.02);
}

TEST(Reconstruct, AFineInputRefinesTheModelAndWithoutItNothingChanges) {
  // A box whose faces lie between voxel boundaries: its exact 64³ SDF, and its cells at 256³.
  const double lo[3] = {12.3, 17.2, 20.0}, hi[3] = {51.6, 46.9, 40.37};
  Grid3f sdf(64, 64, 64, 0.0f);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        const double p[3] = {i + 0.5, j + 0.5, k + 0.5};
        double out2 = 0, in = -1e9;
        for (int a = 0; a < 3; ++a) {
          const double d = std::max(lo[a] - p[a], p[a] - hi[a]);
          if (d > 0) out2 += d * d;
          in = std::max(in, d);
        }
        sdf(i, j, k) = float(out2 > 0 ? std::sqrt(out2) : in);
      }
  const int n = 256;
  auto fine = std::make_shared<FineOccupancy>(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const double p[3] = {(i + 0.5) / 4, (j + 0.5) / 4, (k + 0.5) / 4};
        bool in = true;
        for (int a = 0; a < 3; ++a) in = in && p[a] >= lo[a] && p[a] <= hi[a];
        if (in) fine->set(i, j, k);
      }
  auto plain = reconstructor().run(sdf, CanonicalTransform{});
  ASSERT_TRUE(plain && plain->valid);
  EXPECT_EQ(plain->refine.fine.n, 0);
  EXPECT_EQ(plain->timings.fine_ms, 0.0);
  // Switched off (the refinement and the fine profiles), the fine input changes nothing.
  ReconstructOptions off;
  off.fine_refine.enabled = false;
  off.fine_profiles = false;
  auto same = reconstructor().run(sdf, CanonicalTransform{}, off, nullptr, fine);
  ASSERT_TRUE(same && same->valid);
  EXPECT_EQ(same->refine.fine.n, 0);
  EXPECT_EQ(model_to_json_text(same->model), model_to_json_text(plain->model));
  // On (the default), the model built is refined against it: every face within a fine cell.
  auto refined = reconstructor().run(sdf, CanonicalTransform{}, ReconstructOptions{}, nullptr, fine);
  ASSERT_TRUE(refined && refined->valid);
  EXPECT_EQ(refined->refine.fine.n, n);
  EXPECT_GT(refined->timings.fine_ms, 0.0);
  EXPECT_GE(refined->refine.fine.iou_after, refined->refine.fine.iou_before);
  EXPECT_GT(refined->refine.fine.iou_after, 0.995);
  auto v = FineModelVoxelizer::create(refined->model, *fine);
  ASSERT_TRUE(v);
  EXPECT_GT(v->iou(), 0.995);
  auto v0 = FineModelVoxelizer::create(plain->model, *fine);
  ASSERT_TRUE(v0);
  EXPECT_GE(v->iou(), v0->iou());
  const Box3d b = refined->solid.bounds();
  EXPECT_NEAR(b.lo.x, lo[0], 0.25);
  EXPECT_NEAR(b.lo.y, lo[1], 0.25);
  EXPECT_NEAR(b.lo.z, lo[2], 0.25);
  EXPECT_NEAR(b.hi.x, hi[0], 0.25);
  EXPECT_NEAR(b.hi.y, hi[1], 0.25);
  EXPECT_NEAR(b.hi.z, hi[2], 0.25);
  const auto report = nlohmann::json::parse(refined->report_json());
  ASSERT_TRUE(report["refine"].contains("fine"));
  EXPECT_EQ(report["refine"]["fine"]["n"], n);
  EXPECT_TRUE(report["timings_ms"].contains("fine"));
}

TEST(Reconstruct, HeadOverrideIsHonouredAndOrientationsOutsideTheSetAreDecoded) {
  const Canon c = canonical(asset("samples/bracket.npy"));
  ReconstructOptions opt;
  opt.orientations = OrientationSet::Paper3;
  opt.head = 0;          // recipe A: one extrusion
  opt.orientation = 11;  // not among the paper's 3
  auto res = reconstructor().run(c.sdf, c.transform, opt);
  ASSERT_TRUE(res) << res.error().message;
  const RankedHead& p = res->ranking.pairs[size_t(res->pair)];
  EXPECT_EQ(p.result.recipe, 0);
  EXPECT_EQ(p.orientation_index, 11);
  EXPECT_EQ(res->model.recipe, 0);
  opt.head = 40;
  EXPECT_FALSE(reconstructor().run(c.sdf, c.transform, opt));
}

TEST(Reconstruct, SwappingACandidateRebuildsTheSolid) {
  const Canon c = canonical(asset("samples/angle.npy"));
  auto res = reconstructor().run(c.sdf, c.transform);
  ASSERT_TRUE(res && res->valid);
  int loop = -1;
  for (size_t i = 0; i < res->loops.size() && loop < 0; ++i)
    if (res->loops[i].candidates.size() > 1 && !res->loops[i].hole) loop = int(i);
  ASSERT_GE(loop, 0);
  const int other = res->loops[size_t(loop)].chosen == 0 ? 1 : 0;
  auto swapped = rebuild_with_candidate(*res, loop, other);
  ASSERT_TRUE(swapped) << swapped.error().message;
  EXPECT_EQ(swapped->loops[size_t(loop)].chosen, other);
  const std::string want = swapped->loops[size_t(loop)].candidates[size_t(other)].template_name;
  bool found = false;
  for (const auto& e : swapped->model.extrusions)
    for (const auto& s : e.sketches) found = found || s.template_name == want;
  EXPECT_TRUE(found) << want;
  if (swapped->valid) EXPECT_GT(swapped->solid.volume(), 0.0);
  EXPECT_FALSE(rebuild_with_candidate(*res, loop, 1000));
  EXPECT_FALSE(rebuild_with_candidate(*res, -1, 0));
}

TEST(Reconstruct, AnEmptyOrMisshapenInputIsAnError) {
  Grid3f empty(64, 64, 64, 10.0f);  // everything outside
  auto res = reconstructor().run(empty, CanonicalTransform{});
  ASSERT_FALSE(res);
  EXPECT_NE(res.error().message.find("no inside voxel"), std::string::npos);
  res = reconstructor().run(Grid3f(32, 32, 32, -1.0f), CanonicalTransform{});
  ASSERT_FALSE(res);
  EXPECT_NE(res.error().message.find("64^3"), std::string::npos);
}

TEST(Reconstruct, ModelIouIsOneForTheModelsOwnVoxelization) {
  const Canon c = canonical(asset("samples/bracket.npy"));
  auto res = reconstructor().run(c.sdf, c.transform);
  ASSERT_TRUE(res && res->valid);
  EXPECT_GT(res->model_iou, 0.0);
  EXPECT_NEAR(*model_input_iou(res->model, c.sdf), res->model_iou, 1e-12);
  // The CAD solid (in the file's frame) voxelized on the canonical grid agrees with the model's own
  // voxelization.
  Box3d b;
  b.add(c.transform.to_world(Vec3d{0, 0, 0}));
  b.add(c.transform.to_world(Vec3d{64, 64, 64}));
  auto self = model_input_iou(res->model, voxelized(res->solid, b));
  ASSERT_TRUE(self);
  EXPECT_GT(*self, 0.97);
}

TEST(Reconstruct, CancelledProgressStops) {
  const Canon c = canonical(asset("samples/bracket.npy"));
  Progress p;
  p.cancel();
  auto res = reconstructor().run(c.sdf, c.transform, {}, &p);
  ASSERT_FALSE(res);
  EXPECT_EQ(res.error().kind, ErrorKind::Cancelled);
}

/// Input axes of the model's extrusions that have a sketch, one entry per extrusion.
std::vector<int> extrusion_axes(const ParametricModel& m) {
  std::vector<int> axes;
  for (const ModelExtrusion& x : m.extrusions)
    if (!x.sketches.empty()) axes.push_back(int(m.orientation.src[size_t(int(x.axis))]));
  return axes;
}

TEST(Reconstruct, APlateWithAHoledRibAcrossItIsTwoExtrusions) {
  // A plate (z 40-46) with a rib hanging below it (y 28-34, z 6-40) through which two round holes run
  // along y: the plate along z and the holed rib along another axis.
  Grid3f g(64, 64, 64, 0.0f);
  const double plo[3] = {4, 4, 40}, phi[3] = {60, 60, 46}, rlo[3] = {6, 28, 6}, rhi[3] = {58, 34, 40};
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        const double p[3] = {i + 0.5, j + 0.5, k + 0.5};
        double rib = box_sdf(p, rlo, rhi);
        for (double x : {20.0, 44.0}) rib = std::max(rib, -(std::hypot(p[0] - x, p[2] - 22.0) - 5.0));
        g(i, j, k) = float(std::min(box_sdf(p, plo, phi), rib));
      }
  auto c = to_canonical(g);
  ASSERT_TRUE(c);
  auto first = reconstructor().run(c->sdf, c->transform);
  ASSERT_TRUE(first && first->valid);
  std::printf("recipe %c, model IoU %.4f\n", first->model.recipe_row().id, first->model_iou);
  EXPECT_GT(first->model_iou, 0.95);
  const std::vector<int> along = extrusion_axes(first->model);
  EXPECT_GE(std::set<int>(along.begin(), along.end()).size(), 2u);  // the plate's axis and the rib's
  // A search told that no model explains the input well enough (synthesis_retry_below above 1) runs
  // again wider; a model no better than the first by the margin leaves the first in place.
  ReconstructOptions always;
  always.synthesis_retry_below = 1.5;
  auto again = reconstructor().run(c->sdf, c->transform, always);
  ASSERT_TRUE(again && again->valid);
  bool searched = false, first_kept = false, wider_kept = false;
  for (const std::string& r : again->repairs) {
    searched = searched || r.find("the pair search again with up to 256 plane assignments") != std::string::npos;
    first_kept = first_kept || r.find("the first model kept") != std::string::npos;
    wider_kept = wider_kept || r.find("kept from the wider search") != std::string::npos;
  }
  EXPECT_TRUE(searched);
  EXPECT_NE(first_kept, wider_kept);
  if (first_kept) {
    EXPECT_EQ(again->model.recipe, first->model.recipe);
    EXPECT_DOUBLE_EQ(again->model_iou, first->model_iou);
  } else {
    EXPECT_GT(again->model_iou, first->model_iou + always.synthesis_retry_margin);
  }
}

TEST(Reconstruct, APlateWithANotchInOneEdgeIsOneExtrusion) {
  // A 56 x 44 x 8 plate with a 14 deep, 16 wide notch in one edge: its outline, an 8-sided polygon,
  // extruded through the thickness. A rectangle covers that outline with IoU 0.91; without the
  // polygon candidate the plate came back as a box with a cut.
  Grid3f g(64, 64, 64, 0.0f);
  const double lo[3] = {4, 10, 28}, hi[3] = {60, 54, 36}, notch_lo[3] = {-100, 24, -100}, notch_hi[3] = {18, 40, 100};
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        const double p[3] = {i + 0.5, j + 0.5, k + 0.5};
        g(i, j, k) = float(std::max(box_sdf(p, lo, hi), -box_sdf(p, notch_lo, notch_hi)));
      }
  auto c = to_canonical(g);
  ASSERT_TRUE(c);
  auto res = reconstructor().run(c->sdf, c->transform);
  ASSERT_TRUE(res && res->valid);
  std::printf("recipe %c, model IoU %.4f\n", res->model.recipe_row().id, res->model_iou);
  for (const std::string& r : res->repairs) std::printf("  %s\n", r.c_str());
  EXPECT_GT(res->model_iou, 0.97);
  EXPECT_EQ(extrusion_axes(res->model), std::vector<int>{2});
}

TEST(Reconstruct, ALoopNoTemplateFitsComesBackAsAPolygonSketch) {
  // A trough: half an annulus (radii 14 and 18 about (32, 40) in x, z) with a lip on one side, 50
  // voxels long along y. No template is such a section; its outline is.
  Grid3f g(64, 64, 64, 0.0f);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        const double p[3] = {i + 0.5, j + 0.5, k + 0.5};
        const double r = std::hypot(p[0] - 32, p[2] - 40);
        double d = std::max(std::abs(r - 16.0) - 2.0, p[2] - 40.0);  // the lower half annulus
        const double lip_lo[3] = {46, -100, 40}, lip_hi[3] = {58, 100, 44};
        d = std::min(d, box_sdf(p, lip_lo, lip_hi));
        d = std::max(d, std::max(7.0 - p[1], p[1] - 57.0));
        g(i, j, k) = float(d);
      }
  auto c = to_canonical(g);
  ASSERT_TRUE(c);
  auto res = reconstructor().run(c->sdf, c->transform);
  ASSERT_TRUE(res && res->valid);
  std::printf("recipe %c, model IoU %.4f\n", res->model.recipe_row().id, res->model_iou);
  EXPECT_GT(res->model_iou, 0.9);
  int polygons = 0;
  for (const ModelExtrusion& x : res->model.extrusions)
    for (const ModelSketch& s : x.sketches) {
      std::printf("  sketch %s, %zu dimensions\n", s.template_name.c_str(), s.parameters.size());
      if (s.template_name == polygon_template_name()) {
        ++polygons;
        EXPECT_LE(int(s.sketch.lines.size()), ReconstructOptions{}.polygon.max_vertices + 1);
      }
    }
  EXPECT_GE(polygons, 1);
}

TEST(Reconstruct, SheetsComeBackAtTheirThicknessFromTheExactFaces) {
  // Sheets 100 x 60 mm as STL, 0.8 mm thick (0.48 voxels at 64³, two fine cells at 256³) and 0.05 mm
  // (0.03 voxels, a fifth of a fine cell: the cells keep it one cell thick). The 0.8 mm sheet is
  // extruded along its thickness and the fine input's exact faces (FineOccupancy::faces) put both
  // planes where the faces are. The 0.05 mm one is extruded along its length (a tie the BCE breaks), so
  // its thickness is a sketch's width: the exact faces put the sketch's edges where the faces are
  // (within a tenth of a fine cell, the refit's tolerance).
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "prismcad_test_sheets";
  std::filesystem::create_directories(dir);
  for (double t : {0.8, 0.05}) {
    const TriMesh sheet = test::make_box({0, 0, 0}, {100, 60, t});
    const std::string path = (dir / ("sheet_" + std::to_string(t) + ".stl")).string();
    ASSERT_TRUE(write_mesh(path, sheet));
    auto in = load_input(path);
    ASSERT_TRUE(in) << in.error().message;
    ASSERT_TRUE(in->fine);
    EXPECT_FALSE(in->fine->faces[0].empty());
    auto canon = canonical_grid(*in);
    ASSERT_TRUE(canon);
    auto r = reconstructor().run(canon->sdf, input_transform(*in, canon->transform), ReconstructOptions{}, nullptr, in->fine);
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_TRUE(r->valid) << t;
    const Box3d b = r->solid.bounds();
    const double thickness = b.hi.z - b.lo.z, cell = canon->transform.scale * 64.0 / in->fine->n;
    std::printf("sheet %.2f mm: %.4f mm thick, %d exact faces, volume %.1f mm³\n", t, thickness, r->refine.fine.exact_faces, r->solid.volume());
    if (t > 0.5) {
      EXPECT_GE(r->refine.fine.exact_faces, 2);
      // OCCT's bounds carry the shape's tolerance (1e-7) on each side.
      EXPECT_NEAR(thickness, t, 1e-4);
      EXPECT_NEAR(b.lo.z, 0.0, 1e-4);
      EXPECT_NEAR(r->solid.volume(), 100 * 60 * t, 100 * 60 * t * 0.03);
    } else {
      EXPECT_GE(r->refine.fine.exact_edges, 2);
      EXPECT_NEAR(thickness, t, 0.2 * cell);
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace prismcad

namespace prismcad {
namespace {

// A template variation rasterised into a profile image at a known pose: its loop is retrieved and fitted.
TEST(ReconstructLoops, RasterisedVariationIsRetrievedAndFittedWithItsSize) {
  auto vars = read_variations(asset("templates/variations.json"));
  ASSERT_TRUE(vars);
  struct Case {
    const char* name;
    int variation;
  };
  for (const Case& cs : {Case{"rectangle", 40}, Case{"circle", 0}, Case{"l_shape", 5}, Case{"slot", 3}, Case{"u_shape", 2}}) {
    const SketchVariation* v = nullptr;
    for (const auto& x : vars->variations)
      if (x.template_name == cs.name && x.index == cs.variation) v = &x;
    ASSERT_NE(v, nullptr) << cs.name;
    // Placed in the profile plane so that its longer side spans 30 voxels, centred at (30, 34).
    const Box2d b = profile_bounds(v->profile);
    const double s = 30.0 / std::max(b.size().x, b.size().y);
    const Vec2d t = Vec2d{30, 34} - b.center() * s;
    const Profile placed = transform_profile(v->profile, t, s);
    RasterFrame pf;  // profile pixels: (u, v) = 0.25 + 0.5 p at pixel centres
    pf.width = pf.height = 128;
    pf.scale = 0.5;
    Grid2u8 region = rasterize_mask(placed, pf);
    ProfileLoop loop;
    loop.mask = region;
    ASSERT_TRUE(make_loop_query(region, reconstruct_loop_options(), &loop));
    Reconstructor::LoopTimings tm;
    auto lr = reconstructor().fit_loop(loop.query_mask, loop.query_sdf, loop.frame, {}, &tm);
    ASSERT_TRUE(lr) << lr.error().message;
    ASSERT_FALSE(lr->candidates.empty());
    const LoopCandidate& best = lr->candidates.front();
    std::string families;
    bool family_found = false;
    for (const auto& c : lr->candidates) {
      families += c.template_name + " ";
      family_found = family_found || reconstructor().template_family(c.template_name) == reconstructor().template_family(cs.name);
    }
    std::printf("%s: best %s IoU %.3f; candidates %s; %.1f ms fit\n", cs.name, best.template_name.c_str(), best.fitted_iou,
                families.c_str(), tm.fit_ms);
    EXPECT_GE(best.fitted_iou, 0.97) << cs.name;
    EXPECT_TRUE(family_found) << cs.name << ": " << families;
    // The fitted sketch has the size of the truth (placed bounding box within a voxel).
    const Box2d fb = profile_bounds(best.sketch.placed_profile());
    const Box2d tb = profile_bounds(placed);
    EXPECT_NEAR(fb.size().x, tb.size().x, 1.0) << cs.name;
    EXPECT_NEAR(fb.size().y, tb.size().y, 1.0) << cs.name;
    EXPECT_NEAR(fb.center().x, tb.center().x, 0.5) << cs.name;
    EXPECT_NEAR(fb.center().y, tb.center().y, 0.5) << cs.name;
  }
}

}  // namespace
}  // namespace prismcad

namespace prismcad {
namespace {

TEST(ReducedRecipe, ExtrusionsThatDecodeNothingAreDroppedWhenTheRestIsARecipe) {
  auto idx = [](char id) { return int(id - 'A'); };
  EXPECT_EQ(reduced_recipe(idx('F'), {0}), idx('A'));        // orthogonal join without the join
  EXPECT_EQ(reduced_recipe(idx('E'), {0}), idx('A'));        // orthogonal cut without the cut
  EXPECT_EQ(reduced_recipe(idx('B'), {0, 1}), idx('B'));     // nothing dropped
  EXPECT_EQ(reduced_recipe(idx('M'), {0, 1}), idx('B'));     // boss on top, the orthogonal cut empty
  EXPECT_EQ(reduced_recipe(idx('Q'), {0, 1}), idx('D'));     // common-base join: keeps S1 = S0
  EXPECT_EQ(reduced_recipe(idx('J'), {0, 2}), -1);           // z+, y- is none of the 18
  EXPECT_EQ(reduced_recipe(idx('L'), {0}), -1);              // intersecting with nothing is nothing
  EXPECT_EQ(reduced_recipe(idx('F'), {1}), -1);              // the base must stay
  EXPECT_EQ(reduced_recipe(40, {0}), -1);
}

}  // namespace
}  // namespace prismcad
