// Fillets for rounded inputs (core/cad/fillets.h): the rounding radius estimated from a grid, the
// edges chosen, the OCCT fillets made. The solids are OCCT boxes; the inputs exact signed distance
// grids of the same box, sharp or opened by a radius (the paper's rounding).
#include <BRepPrimAPI_MakeBox.hxx>
#include <TopoDS_Shape.hxx>
#include <gp_Pnt.hxx>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/cad/fillets.h"
#include "core/cad/occt_shape.h"

namespace prismcad {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Exact signed distance of the box [lo, hi] opened by r (its edges and corners rounded with r).
double rounded_box_sdf(const Vec3d& p, const Vec3d& lo, const Vec3d& hi, double r) {
  const Vec3d c = (lo + hi) * 0.5;
  const Vec3d h = (hi - lo) * 0.5 - Vec3d{r, r, r};
  const Vec3d q{std::fabs(p.x - c.x) - h.x, std::fabs(p.y - c.y) - h.y, std::fabs(p.z - c.z) - h.z};
  const Vec3d qp{std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0)};
  return norm(qp) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0) - r;
}

std::shared_ptr<const Grid3f> box_grid(const Vec3d& lo, const Vec3d& hi, double r) {
  auto g = std::make_shared<Grid3f>(64, 64, 64);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) (*g)(i, j, k) = float(rounded_box_sdf({i + 0.5, j + 0.5, k + 0.5}, lo, hi, r));
  return g;
}

CadSolid box_solid(const Vec3d& lo, const Vec3d& hi) {
  BRepPrimAPI_MakeBox mk(gp_Pnt(lo.x, lo.y, lo.z), gp_Pnt(hi.x, hi.y, hi.z));
  return make_cad_solid(mk.Shape());
}

// Volume of the box [lo, hi] with every edge rounded by r: the inner box grown by a ball of radius r.
double rounded_box_volume(const Vec3d& lo, const Vec3d& hi, double r) {
  const double a = hi.x - lo.x - 2 * r, b = hi.y - lo.y - 2 * r, c = hi.z - lo.z - 2 * r;
  return a * b * c + 2 * r * (a * b + b * c + c * a) + kPi * r * r * (a + b + c) + 4.0 / 3.0 * kPi * r * r * r;
}

const Vec3d kLo{10.3, 14.6, 20.2}, kHi{50.7, 41.35, 37.9};

TEST(Fillets, SharpInputGetsNone) {
  auto plan = plan_fillets(box_solid(kLo, kHi), FilletInput{box_grid(kLo, kHi, 0), CanonicalTransform{}});
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_EQ(plan->convex_edges, 12);
  EXPECT_LT(plan->estimate_voxels, 0.4);
  EXPECT_TRUE(plan->edge_indices.empty());
  EXPECT_EQ(plan->radius, 0);
}

TEST(Fillets, ModelOffsetFromASharpInputGetsNone) {
  // A fitted model is a fraction of a voxel off the input's faces; that alone is no rounding.
  const Vec3d lo = kLo - Vec3d{0.3, -0.2, 0.25}, hi = kHi + Vec3d{0.35, 0.3, -0.2};
  auto plan = plan_fillets(box_solid(lo, hi), FilletInput{box_grid(kLo, kHi, 0), CanonicalTransform{}});
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_LT(plan->estimate_voxels, 0.4);
  EXPECT_TRUE(plan->edge_indices.empty());
}

class FilletsRounded : public ::testing::TestWithParam<double> {};

TEST_P(FilletsRounded, RadiusEstimatedAndAllEdgesFilleted) {
  const double r = GetParam();
  const CadSolid sharp = box_solid(kLo, kHi);
  auto plan = plan_fillets(sharp, FilletInput{box_grid(kLo, kHi, r), CanonicalTransform{}});
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_TRUE(plan->estimated);
  EXPECT_NEAR(plan->radius, r, 0.15 * r);
  EXPECT_EQ(plan->edge_indices.size(), 12u);
  auto done = apply_fillets(sharp, *plan);
  ASSERT_TRUE(done) << done.error().message;
  EXPECT_EQ(done->filleted, 12);
  EXPECT_EQ(done->failed, 0);
  ASSERT_TRUE(done->solid.validity().valid) << done->solid.validity().failed_check;
  const double want = rounded_box_volume(kLo, kHi, plan->radius);
  EXPECT_NEAR(done->solid.volume(), want, 1e-3 * want);
  // Closer to the rounded part than the sharp solid was.
  const double truth = rounded_box_volume(kLo, kHi, r);
  EXPECT_LT(std::fabs(done->solid.volume() - truth), std::fabs(sharp.volume() - truth));
}

INSTANTIATE_TEST_SUITE_P(Radii, FilletsRounded, ::testing::Values(1.6, 2.5, 3.7));

TEST(Fillets, GivenRadiusFilletsEveryConvexEdge) {
  FilletOptions opt;
  opt.radius = 1.0;
  const CadSolid sharp = box_solid(kLo, kHi);
  auto plan = plan_fillets(sharp, FilletInput{box_grid(kLo, kHi, 0), CanonicalTransform{}}, opt);
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_FALSE(plan->estimated);
  EXPECT_EQ(plan->edge_indices.size(), 12u);
  auto done = apply_fillets(sharp, *plan);
  ASSERT_TRUE(done) << done.error().message;
  EXPECT_NEAR(done->solid.volume(), rounded_box_volume(kLo, kHi, 1.0), 1e-3 * sharp.volume());
}

TEST(Fillets, RadiusTooLargeForTheFacesLeavesTheSolidSharp) {
  FilletOptions opt;
  opt.radius = 30.0;  // larger than half the box's smallest side
  const CadSolid sharp = box_solid(kLo, kHi);
  auto plan = plan_fillets(sharp, FilletInput{box_grid(kLo, kHi, 0), CanonicalTransform{}}, opt);
  ASSERT_TRUE(plan) << plan.error().message;
  auto done = apply_fillets(sharp, *plan);
  ASSERT_TRUE(done) << done.error().message;
  EXPECT_EQ(done->filleted, 0);
  EXPECT_NEAR(done->solid.volume(), sharp.volume(), 1e-9 * sharp.volume());
  EXPECT_FALSE(done->note.empty());
}

TEST(Fillets, EmptyInputsAreErrors) {
  EXPECT_FALSE(plan_fillets(CadSolid(), FilletInput{box_grid(kLo, kHi, 0), CanonicalTransform{}}));
  EXPECT_FALSE(plan_fillets(box_solid(kLo, kHi), FilletInput{nullptr, CanonicalTransform{}}));
}

}  // namespace
}  // namespace prismcad
