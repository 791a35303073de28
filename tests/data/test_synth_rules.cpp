// Synthetic data: rejection rules on constructed parts, loop geometry, the threaded sources, sample
// directories.
#include <gtest/gtest.h>

#include <cmath>

#include "core/data/synth.h"
#include "core/data/synth_source.h"
#include "core/sketch/geometry.h"

namespace prismcad::test {

std::shared_ptr<const LoopLibrary> exact_library();  // test_synth_fixture.cpp

namespace {

Loop2 rect(double x0, double y0, double x1, double y1) {
  return {Curve2::line({x0, y0}, {x1, y0}), Curve2::line({x1, y0}, {x1, y1}), Curve2::line({x1, y1}, {x0, y1}),
          Curve2::line({x0, y1}, {x0, y0})};
}

SynthExtrusion ext(Loop2 l, double s, double e) {
  SynthExtrusion x;
  x.loops.push_back({std::move(l), false, "rectangle", "rectangle"});
  x.start = s;
  x.end = e;
  return x;
}

Rejection check(const SynthModel& m) { return check_model(m, model_profile_images(m), RejectOptions{}); }

SynthModel plate_with_pocket(Loop2 pocket, double pocket_start) {
  SynthModel m;
  m.recipe = *recipe_index("C");
  m.extrusions = {ext(rect(10, 10, 54, 54), 20, 30), ext(std::move(pocket), pocket_start, 30)};
  return m;
}

TEST(SynthRules, AValidPocketIsAccepted) {
  EXPECT_EQ(check(plate_with_pocket(rect(20, 20, 40, 40), 25)), Rejection::None);
}

TEST(SynthRules, ACutOutsideThePartHasNoEffect) {
  EXPECT_EQ(check(plate_with_pocket(rect(2.5, 2.5, 8, 8), 25)), Rejection::NoEffect);
}

TEST(SynthRules, ABossHiddenInsideTheBaseHasNoEffect) {
  SynthModel m;
  m.recipe = *recipe_index("D");  // S1 = S0
  m.extrusions = {ext(rect(10, 10, 54, 54), 20, 30), ext(rect(20, 20, 30, 30), 20, 30)};
  EXPECT_EQ(check(m), Rejection::NoEffect);
  m.extrusions[1].end = 40;  // now it stands out
  EXPECT_EQ(check(m), Rejection::None);
}

TEST(SynthRules, AOneVoxelFloorIsThin) {
  EXPECT_EQ(check(plate_with_pocket(rect(20, 20, 40, 40), 21)), Rejection::Thin);
  EXPECT_EQ(check(plate_with_pocket(rect(20, 20, 40, 40), 22)), Rejection::None);  // two voxels: fine
}

TEST(SynthRules, AOneVoxelWallIsThin) {
  // Pocket leaving a wall 1 voxel wide along x = 53..54.
  EXPECT_EQ(check(plate_with_pocket(rect(20, 20, 53, 40), 24)), Rejection::Thin);
}

TEST(SynthRules, ShortExtrusionsAreRejected) {
  SynthModel m;
  m.recipe = 0;
  m.extrusions = {ext(rect(10, 10, 54, 54), 20, 21)};
  EXPECT_EQ(check(m), Rejection::Short);
}

TEST(SynthRules, LeavingTheMarginIsRejected) {
  SynthModel m;
  m.recipe = 0;
  m.extrusions = {ext(rect(1, 10, 54, 54), 20, 30)};
  EXPECT_EQ(check(m), Rejection::OutOfBounds);
  m.extrusions[0].loops[0].loop = rect(2, 10, 54, 54);
  EXPECT_EQ(check(m), Rejection::None);
}

TEST(SynthRules, APartInTwoPiecesIsDisconnected) {
  SynthModel m;
  m.recipe = *recipe_index("B");
  m.extrusions = {ext(rect(10, 10, 40, 40), 20, 30), ext(rect(46, 46, 58, 58), 30, 40)};
  EXPECT_EQ(check(m), Rejection::Disconnected);
  EXPECT_EQ(count_components(combine_occupancies(m.recipe, extrusion_occupancies(m, model_profile_images(m)))), 2);
}

TEST(SynthRules, SharedPlanesAreCopiedFromTheirOwner) {
  SynthModel m;
  m.recipe = *recipe_index("H");  // S1=E0, E2=E1
  m.extrusions = {ext(rect(10, 10, 54, 54), 20, 30), ext(rect(20, 20, 40, 40), 31, 40),
                  ext(rect(25, 25, 35, 35), 35, 41)};
  apply_shared_planes(m);
  EXPECT_EQ(m.extrusions[1].start, 30);
  EXPECT_EQ(m.extrusions[2].end, 40);
}

TEST(SynthLoops, PosesKeepAreaAndOrientation) {
  const Loop2 l = {Curve2::line({0, 0}, {30, 0}), Curve2::line({30, 0}, {30, 10}), Curve2::arc({20, 10}, 10, 0, M_PI),
                   Curve2::line({10, 10}, {10, 30}), Curve2::line({10, 30}, {0, 30}), Curve2::line({0, 30}, {0, 0})};
  const double area = loop_signed_area(l);
  ASSERT_GT(area, 0);
  for (int q = 0; q < 4; ++q)
    for (bool m : {false, true}) {
      const Loop2 p = pose_loop(l, q, m);
      EXPECT_NEAR(loop_signed_area(p), area, 1e-9) << q << m;
      EXPECT_NEAR(loop_signed_area(swap_loop_axes(p)), area, 1e-9);
      for (size_t i = 0; i < p.size(); ++i) {
        const Vec2d a = p[i].end(), b = p[(i + 1) % p.size()].start();
        EXPECT_NEAR(std::hypot(a.x - b.x, a.y - b.y), 0.0, 1e-9);
      }
    }
  // Mirroring flips x.
  const Box2d b = loop_bounds(pose_loop(l, 0, true));
  EXPECT_NEAR(b.lo.x, -30, 1e-9);
  EXPECT_NEAR(b.hi.x, 0, 1e-9);
  const Loop2 f = fit_loop(l, [] { Box2d x; x.add({0, 0}); x.add({10, 20}); return x; }());
  EXPECT_NEAR(loop_bounds(f).size().x, 10, 1e-9);
  EXPECT_NEAR(loop_bounds(f).center().y, 10, 1e-9);
}

TEST(SynthLoops, LoopDistanceIsZeroWhenLoopsCross) {
  // Regression: a circle poking through a straight edge, and two overlapping circles.
  const Loop2 square = rect(2, 2, 62, 62);
  const Loop2 poking = {Curve2::circle({42.34, 60.05}, 5.16)};
  EXPECT_EQ(loop_distance(square, poking), 0.0);
  const Loop2 big = {Curve2::circle({32, 32}, 30)}, small = {Curve2::circle({53.94, 19.58}, 10.87)};
  EXPECT_EQ(loop_distance(big, small), 0.0);
  const Loop2 inside = {Curve2::circle({32, 32}, 10)};
  EXPECT_NEAR(loop_distance(big, inside), 20.0, 1e-2);
  EXPECT_NEAR(loop_distance(square, {Curve2::circle({32, 32}, 10)}), 20.0, 1e-6);
}

TEST(SynthSource, ThreadsDoNotChangeTheStreamAndStateResumes) {
  SynthOptions opt;
  opt.rounding = 0;
  auto gen = std::make_shared<const SynthGenerator>(exact_library(), opt);
  SynthSourceOptions so;
  so.seed = 7;
  so.threads = 0;
  SynthSampleSource serial(gen, so);
  so.threads = 2;
  so.window = 3;
  SynthSampleSource threaded(gen, so);
  auto a = serial.next(4), b = threaded.next(4);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->size(), 4u);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ((*a)[i].target.values(), (*b)[i].target.values()) << i;
  const std::string st = threaded.state();
  EXPECT_EQ(st, "synth 7 4");
  auto c = threaded.next(2);
  ASSERT_TRUE(bool(threaded.restore(st)));
  auto d = threaded.next(2);
  ASSERT_TRUE(c && d);
  for (size_t i = 0; i < 2; ++i) EXPECT_EQ((*c)[i].input_sdf.values(), (*d)[i].input_sdf.values());
  EXPECT_FALSE(bool(threaded.restore("synth 8 0")));
  EXPECT_FALSE(bool(threaded.restore("garbage")));
  EXPECT_EQ(threaded.stats().samples, 8);
  // A finite source ends.
  so.count = 2;
  so.first = 10;
  SynthSampleSource finite(gen, so);
  auto e = finite.next(5);
  ASSERT_TRUE(bool(e));
  EXPECT_EQ(e->size(), 2u);
}

TEST(SynthSource, ProfileSamplesAreConsistentAndDeterministic) {
  auto gen = std::make_shared<const SynthGenerator>(exact_library(), SynthOptions{});
  ProfileSourceOptions po;
  po.mask_fraction = 0.5;
  SynthProfileSource src(gen, po);
  for (uint64_t i = 0; i < 12; ++i) {
    std::string fam;
    const ProfileSample s = src.generate(i, &fam);
    EXPECT_GE(exact_library()->find_family(fam), 0) << fam;
    ASSERT_EQ(s.sdf.nu(), 128);
    ASSERT_EQ(s.mask.nv(), 128);
    long inside = 0, border = 0;
    for (int p = 0; p < 128; ++p)
      for (int q = 0; q < 128; ++q) {
        EXPECT_EQ(s.mask(p, q) == 0.0f, s.sdf(p, q) < 0) << i;
        inside += s.mask(p, q) == 0.0f;
        if ((p < 3 || q < 3 || p > 124 || q > 124) && s.mask(p, q) == 0.0f) ++border;
      }
    EXPECT_GT(inside, 200) << i;
    EXPECT_EQ(border, 0) << i;
    EXPECT_EQ(src.generate(i).sdf.values(), s.sdf.values());
  }
  auto batch = src.next(2);
  ASSERT_TRUE(bool(batch));
  const std::string st = src.state();
  auto x = src.next(1);
  ASSERT_TRUE(bool(src.restore(st)));
  auto y = src.next(1);
  EXPECT_EQ((*x)[0].sdf.values(), (*y)[0].sdf.values());
}


}  // namespace
}  // namespace prismcad::test
