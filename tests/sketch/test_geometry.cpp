// Profile geometry and the exact intersection tests.

#include <gtest/gtest.h>

#include <cmath>

#include "core/sketch/geometry.h"
#include "core/sketch/intersect.h"

using namespace prismcad;

namespace {
Loop2 square(double x0, double y0, double s) {
  return {Curve2::line({x0, y0}, {x0 + s, y0}), Curve2::line({x0 + s, y0}, {x0 + s, y0 + s}),
          Curve2::line({x0 + s, y0 + s}, {x0, y0 + s}), Curve2::line({x0, y0 + s}, {x0, y0})};
}
}  // namespace

TEST(Intersect, SegmentSegment) {
  auto x = curve_intersections(Curve2::line({0, 0}, {2, 2}), Curve2::line({0, 2}, {2, 0}), 1e-12);
  ASSERT_EQ(x.size(), 1u);
  EXPECT_NEAR(x[0].x, 1.0, 1e-12);
  EXPECT_NEAR(x[0].y, 1.0, 1e-12);
  EXPECT_TRUE(curve_intersections(Curve2::line({0, 0}, {1, 0}), Curve2::line({0, 1}, {1, 1}), 1e-9).empty());
  // T contact: an endpoint on the other segment.
  EXPECT_EQ(curve_intersections(Curve2::line({0, 0}, {2, 0}), Curve2::line({1, 0}, {1, 1}), 1e-12).size(), 1u);
  // Stops just short: no contact, distance exact.
  Curve2 a = Curve2::line({0, 0}, {2, 0}), b = Curve2::line({1, 0.25}, {1, 1});
  EXPECT_TRUE(curve_intersections(a, b, 1e-9).empty());
  EXPECT_NEAR(curve_distance(a, b), 0.25, 1e-12);
  // Collinear overlap.
  EXPECT_FALSE(curve_intersections(Curve2::line({0, 0}, {2, 0}), Curve2::line({1, 0}, {3, 0}), 1e-9).empty());
}

TEST(Intersect, SegmentArc) {
  Curve2 upper = Curve2::arc({0, 0}, 1.0, 0.0, M_PI);  // upper half circle, CCW
  auto x = curve_intersections(Curve2::line({-2, 0.5}, {2, 0.5}), upper, 1e-12);
  ASSERT_EQ(x.size(), 2u);
  for (auto p : x) EXPECT_NEAR(norm(p), 1.0, 1e-12);
  // The lower half of the circle is not part of the arc.
  EXPECT_TRUE(curve_intersections(Curve2::line({-2, -0.5}, {2, -0.5}), upper, 1e-9).empty());
  // Tangent line touches once.
  EXPECT_EQ(curve_intersections(Curve2::line({-2, 1}, {2, 1}), upper, 1e-9).size(), 1u);
  EXPECT_NEAR(curve_distance(Curve2::line({-2, 1.5}, {2, 1.5}), upper), 0.5, 1e-12);
  EXPECT_NEAR(curve_distance(Curve2::line({-2, -0.5}, {2, -0.5}), upper), 0.5, 1e-12);  // to the arc's ends
}

TEST(Intersect, ArcArc) {
  Curve2 a = Curve2::circle({0, 0}, 1.0), b = Curve2::circle({1.5, 0}, 1.0);
  EXPECT_EQ(curve_intersections(a, b, 1e-12).size(), 2u);
  Curve2 c = Curve2::circle({2, 0}, 1.0);
  EXPECT_EQ(curve_intersections(a, c, 1e-9).size(), 1u);  // touching circles
  Curve2 d = Curve2::circle({3, 0}, 1.0);
  EXPECT_TRUE(curve_intersections(a, d, 1e-9).empty());
  EXPECT_NEAR(curve_distance(a, d), 1.0, 1e-12);
  // Concentric: no contact, distance = radius difference.
  EXPECT_NEAR(curve_distance(Curve2::circle({0, 0}, 2.0), a), 1.0, 1e-12);
  // Arcs of the two intersecting circles that avoid the crossings.
  Curve2 left = Curve2::arc({0, 0}, 1.0, M_PI / 2, M_PI);       // left half of a
  Curve2 right = Curve2::arc({1.5, 0}, 1.0, -M_PI / 2, M_PI);   // right half of b
  EXPECT_TRUE(curve_intersections(left, right, 1e-9).empty());
}

TEST(Intersect, LoopChecks) {
  Loop2 sq = square(0, 0, 1);
  EXPECT_FALSE(loop_self_intersects(sq, 1e-9));
  // Bow tie: the diagonals cross.
  Loop2 bow = {Curve2::line({0, 0}, {1, 1}), Curve2::line({1, 1}, {1, 0}), Curve2::line({1, 0}, {0, 1}),
               Curve2::line({0, 1}, {0, 0})};
  EXPECT_TRUE(loop_self_intersects(bow, 1e-9));
  // Fold back: a segment doubling back over its neighbour.
  Loop2 fold = {Curve2::line({0, 0}, {2, 0}), Curve2::line({2, 0}, {1, 0}), Curve2::line({1, 0}, {1, 1}),
                Curve2::line({1, 1}, {0, 0})};
  EXPECT_TRUE(loop_self_intersects(fold, 1e-9));
  // Tangent line-arc joints are not intersections (an obround).
  Loop2 slot = {Curve2::line({0, -1}, {2, -1}), Curve2::arc({2, 0}, 1, -M_PI / 2, M_PI), Curve2::line({2, 1}, {0, 1}),
                Curve2::arc({0, 0}, 1, M_PI / 2, M_PI)};
  EXPECT_FALSE(loop_self_intersects(slot, 1e-9));

  Profile p;
  p.loops = {square(0, 0, 10), {Curve2::circle({5, 5}, 2, false)}};
  EXPECT_TRUE(check_profile(p).has_value());
  p.loops[1] = {Curve2::circle({5, 8}, 2, false)};  // touches the top side
  EXPECT_FALSE(check_profile(p).has_value());
  p.loops[1] = {Curve2::circle({15, 5}, 2, false)};  // outside
  EXPECT_FALSE(check_profile(p).has_value());
  EXPECT_TRUE(loops_touch(square(0, 0, 1), square(1, 0, 1), 1e-9));
  EXPECT_FALSE(loops_touch(square(0, 0, 1), square(1.5, 0, 1), 1e-9));
}

TEST(Geometry, AreaBoundsInsideDistance) {
  Profile p;
  p.loops = {square(0, 0, 10), {Curve2::circle({5, 5}, 2, false)}};
  EXPECT_NEAR(profile_area(p), 100 - M_PI * 4, 1e-12);
  EXPECT_GT(loop_signed_area(p.loops[0]), 0);
  EXPECT_LT(loop_signed_area(p.loops[1]), 0);
  EXPECT_TRUE(point_in_profile(p, {1, 1}));
  EXPECT_FALSE(point_in_profile(p, {5, 5}));  // in the hole
  EXPECT_FALSE(point_in_profile(p, {11, 5}));
  EXPECT_NEAR(profile_distance(p, {5, 5}), 2.0, 1e-12);
  EXPECT_NEAR(profile_distance(p, {12, 5}), 2.0, 1e-12);
  Box2d b = profile_bounds(p);
  EXPECT_EQ(b.lo.x, 0);
  EXPECT_EQ(b.hi.y, 10);
  // A semicircle's bounds include the arc's top, not only its ends.
  Profile half;
  half.loops = {{Curve2::line({-1, 0}, {1, 0}), Curve2::arc({0, 0}, 1, 0, M_PI)}};
  EXPECT_NEAR(profile_bounds(half).hi.y, 1.0, 1e-12);
  EXPECT_NEAR(profile_area(half), M_PI / 2, 1e-12);
  // Flattening keeps every chord within the tolerance of the arc.
  auto pts = flatten_curve(Curve2::arc({0, 0}, 10, 0, M_PI), 0.01, true);
  for (size_t i = 0; i + 1 < pts.size(); ++i) EXPECT_GT(norm((pts[i] + pts[i + 1]) * 0.5), 10 - 0.0100001);
}

TEST(Geometry, SketchProfileOrientsLoops) {
  Sketch s;
  s.name = "square_with_hole";
  PointId a = s.add_point({0, 0}), b = s.add_point({0, 4}), c = s.add_point({4, 4}), d = s.add_point({4, 0});
  // Drawn clockwise, with the second line reversed.
  LineId l0 = s.add_line(a, b), l1 = s.add_line(c, b), l2 = s.add_line(c, d), l3 = s.add_line(d, a);
  s.loops.push_back({{l0, l1, l2, l3}});
  CircleId k = s.add_circle(s.add_point({2, 2}), 1);
  s.loops.push_back({{k}});
  auto p = sketch_profile(s);
  ASSERT_TRUE(p.has_value()) << p.error().message;
  EXPECT_NEAR(loop_signed_area(p->loops[0]), 16, 1e-12);
  EXPECT_NEAR(loop_signed_area(p->loops[1]), -M_PI, 1e-12);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(p->loops[0][i].end(), p->loops[0][(i + 1) % 4].start());
  // An open loop is an error naming the sketch.
  s.loops[0].curves.pop_back();
  auto bad = sketch_profile(s);
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().message.find("square_with_hole"), std::string::npos);
}

// Regression: a circle crossing a segment has distance 0 to it, even when the computed crossing points
// are off the curves by rounding error (the distance once came out as |d - r|).
TEST(Intersect, CurveDistanceOfCrossingCurvesIsZero) {
  Curve2 seg = Curve2::line({0, 0}, {80, 0});
  Curve2 circ = Curve2::circle({40, 15}, 16.15);
  EXPECT_EQ(curve_distance(seg, circ), 0.0);
  EXPECT_EQ(curve_distance(circ, seg), 0.0);
  Curve2 circ2 = Curve2::circle({40.3, 2.9}, 3.2);
  EXPECT_EQ(curve_distance(seg, circ2), 0.0);
  // Disjoint curves keep their true distance.
  Curve2 away = Curve2::circle({40, 15}, 10);
  EXPECT_NEAR(curve_distance(seg, away), 5.0, 1e-12);
}
