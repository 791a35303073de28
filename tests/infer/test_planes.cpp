#include <gtest/gtest.h>

#include <cmath>

#include "core/infer/planes.h"
#include "core/recipe/assemble.h"

namespace prismcad {
namespace {

std::vector<float> tanh_start(double plane, double width) {
  std::vector<float> a(64);
  for (int k = 0; k < 64; ++k) a[size_t(k)] = float(std::tanh((plane - (k + 0.5)) / width));
  return a;
}
std::vector<float> tanh_end(double plane, double width) {
  std::vector<float> a(64);
  for (int k = 0; k < 64; ++k) a[size_t(k)] = float(std::tanh(((k + 0.5) - plane) / width));
  return a;
}

TEST(Planes, BinaryEnvelopesWithinHalfVoxel) {
  const Recipe& a = recipe_at(0);  // one extrusion along z
  ASSERT_EQ(a.num_arrays(), 2);
  for (double s : {3.0, 7.3, 12.8}) {
    for (double e : {40.0, 51.6, 60.2}) {
      std::vector<std::vector<float>> arrays(2);
      // Decoded array order follows recipe.arrays: extrusion 0 start channel, then end channel.
      for (int i = 0; i < 2; ++i) {
        arrays[size_t(i)] = a.arrays[size_t(i)].side == PlaneSide::Start ? signed_from_binary(start_array_from_plane(s))
                                                                          : signed_from_binary(end_array_from_plane(e));
      }
      auto p = extrusion_planes(a, arrays);
      ASSERT_TRUE(p) << p.error().message;
      EXPECT_NEAR(p->extrusions[0].first, s, 0.5);
      EXPECT_NEAR(p->extrusions[0].second, e, 0.5);
    }
  }
}

TEST(Planes, SmoothLogitsSubVoxel) {
  const Recipe& a = recipe_at(0);
  std::vector<std::vector<float>> arrays(2);
  for (int i = 0; i < 2; ++i) {
    arrays[size_t(i)] = a.arrays[size_t(i)].side == PlaneSide::Start ? tanh_start(9.37, 2.0) : tanh_end(47.81, 2.0);
  }
  auto p = extrusion_planes(a, arrays);
  ASSERT_TRUE(p) << p.error().message;
  EXPECT_NEAR(p->extrusions[0].first, 9.37, 0.05);
  EXPECT_NEAR(p->extrusions[0].second, 47.81, 0.05);
}

TEST(Planes, SeveralCrossingsTakeTheLongest) {
  // Start array inside from 5, outside again in [20, 25], inside from 25: candidates 5 and 25.
  std::vector<float> s(64), e(64);
  for (int k = 0; k < 64; ++k) {
    const double c = k + 0.5;
    s[size_t(k)] = (c < 5 || (c > 20 && c < 25)) ? 1.0f : -1.0f;
    e[size_t(k)] = ((c > 30 && c < 35) || c > 50) ? 1.0f : -1.0f;  // end candidates 30 and 50
  }
  EXPECT_EQ(start_plane_candidates(s).size(), 2u);
  EXPECT_EQ(end_plane_candidates(e).size(), 2u);
  const Recipe& a = recipe_at(0);
  std::vector<std::vector<float>> arrays(2);
  for (int i = 0; i < 2; ++i) arrays[size_t(i)] = a.arrays[size_t(i)].side == PlaneSide::Start ? s : e;
  auto p = extrusion_planes(a, arrays);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->extrusions[0].first, 5.0, 0.5);
  EXPECT_NEAR(p->extrusions[0].second, 50.0, 0.5);
  // All outside: no plane pair, an error naming the extrusion.
  std::vector<std::vector<float>> outside(2, std::vector<float>(64, 1.0f));
  auto bad = extrusion_planes(a, outside);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("extrusion 0"), std::string::npos);
}

TEST(Planes, SharedPlanesStayShared) {
  // Every recipe with a shared plane: build arrays from true planes and check shared ends agree.
  for (const Recipe& r : all_recipes()) {
    if (r.shared_text.empty()) continue;
    // True planes per extrusion, consistent with the sharing: resolve each array's plane.
    std::vector<double> plane(size_t(r.num_arrays()), -1.0);
    std::vector<std::vector<float>> arrays(size_t(r.num_arrays()));
    for (int i = 0; i < r.num_extrusions(); ++i) {
      const ExtrusionSpec& ex = r.extrusions[size_t(i)];
      double& ps = plane[size_t(ex.start.array)];
      double& pe = plane[size_t(ex.end.array)];
      if (ps < 0 && pe >= 0) ps = pe - 12.1;
      if (ps < 0) ps = 20.3 + 9.0 * i;
      if (pe < 0) pe = ps + 10.3;
      ASSERT_GT(ps, 0.0) << r.id;
      ASSERT_LT(pe, 64.0) << r.id;
      ASSERT_LT(ps, pe) << r.id;
    }
    // Each array is decoded as the side of the extrusion it belongs to; write it in that role.
    for (int a = 0; a < r.num_arrays(); ++a) {
      const EnvelopeArraySpec& spec = r.arrays[size_t(a)];
      const ExtrusionSpec& ex = r.extrusions[size_t(spec.extrusion)];
      const PlaneRef& ref = spec.side == PlaneSide::Start ? ex.start : ex.end;
      ASSERT_EQ(ref.array, a) << r.id;
      std::vector<float> v = spec.side == PlaneSide::Start ? tanh_start(plane[size_t(a)], 1.5) : tanh_end(plane[size_t(a)], 1.5);
      for (float& x : v) x *= ref.sign;
      arrays[size_t(a)] = v;
    }
    auto p = extrusion_planes(r, arrays);
    ASSERT_TRUE(p) << r.id << ": " << p.error().message;
    for (int i = 0; i < r.num_extrusions(); ++i) {
      const ExtrusionSpec& ex = r.extrusions[size_t(i)];
      EXPECT_NEAR(p->extrusions[size_t(i)].first, plane[size_t(ex.start.array)], 0.1) << r.id << " extrusion " << i;
      EXPECT_NEAR(p->extrusions[size_t(i)].second, plane[size_t(ex.end.array)], 0.1) << r.id << " extrusion " << i;
      EXPECT_EQ(p->extrusions[size_t(i)].first, p->array_planes[size_t(ex.start.array)]);
      EXPECT_EQ(p->extrusions[size_t(i)].second, p->array_planes[size_t(ex.end.array)]);
    }
  }
}

}  // namespace
}  // namespace prismcad
