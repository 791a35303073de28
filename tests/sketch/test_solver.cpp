// The libslvs adapter: result codes, DOF, failed constraints, warm-started re-solves, and concurrent use.

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "core/sketch/constraint_eval.h"
#include "core/sketch/solver.h"
#include "core/sketch/variations.h"
#include "sketch_test_util.h"

using namespace prismcad;

namespace {
// Rectangle drawn slightly off: bottom, right, top, left; H/V, width and height dimensions.
Sketch rough_rectangle(bool with_height = true) {
  Sketch s;
  s.name = "rough_rectangle";
  PointId a = s.add_point({0, 0}), b = s.add_point({9.5, 0.3}), c = s.add_point({10.2, 5.4}), d = s.add_point({-0.2, 4.9});
  LineId l0 = s.add_line(a, b), l1 = s.add_line(b, c), l2 = s.add_line(c, d), l3 = s.add_line(d, a);
  s.dimensions.push_back({"width", DimensionUnit::Length, 10, 1, 100, 1, ""});
  s.dimensions.push_back({"height", DimensionUnit::Length, 5, 1, 100, 1, ""});
  s.constraints.push_back({ConstraintKind::Horizontal, {l0}, "", 0});
  s.constraints.push_back({ConstraintKind::Vertical, {l1}, "", 0});
  s.constraints.push_back({ConstraintKind::Horizontal, {l2}, "", 0});
  s.constraints.push_back({ConstraintKind::Vertical, {l3}, "", 0});
  s.constraints.push_back({ConstraintKind::Distance, {l0}, "width", 0});
  if (with_height) s.constraints.push_back({ConstraintKind::Distance, {l1}, "height", 0});
  s.loops.push_back({{l0, l1, l2, l3}});
  return s;
}
}  // namespace

TEST(Solver, SolvesRoughGeometry) {
  Sketch s = rough_rectangle();
  auto rep = solve_sketch(s);
  ASSERT_TRUE(rep.has_value()) << rep.error().message;
  EXPECT_EQ(rep->status, SolveStatus::Ok);
  EXPECT_EQ(rep->dof, 0);
  EXPECT_LT(rep->max_residual, 1e-9);
  EXPECT_EQ(s.points[0].p, Vec2d(0, 0));  // the anchor stays
  EXPECT_NEAR(s.points[2].p.x, 10, 1e-9);
  EXPECT_NEAR(s.points[2].p.y, 5, 1e-9);
  EXPECT_NEAR(s.points[3].p.x, 0, 1e-9);
}

TEST(Solver, ReportsDegreesOfFreedom) {
  Sketch s = rough_rectangle(false);
  auto rep = solve_sketch(s);
  ASSERT_TRUE(rep.has_value());
  EXPECT_EQ(rep->status, SolveStatus::Ok);
  EXPECT_EQ(rep->dof, 1);  // the height is free
  SolveOptions free;
  free.anchor = false;
  Sketch t = rough_rectangle();
  auto rep2 = solve_sketch(t, free);
  ASSERT_TRUE(rep2.has_value());
  EXPECT_EQ(rep2->dof, 2);  // translation
}

TEST(Solver, InconsistentReportsFailedConstraintsAndKeepsGeometry) {
  Sketch s = rough_rectangle();
  s.constraints.push_back({ConstraintKind::Distance, {LineId(2)}, "", 12.0});  // top 12 but bottom 10
  Sketch before = s;
  auto rep = solve_sketch(s);
  ASSERT_TRUE(rep.has_value());
  EXPECT_FALSE(rep->solved());
  EXPECT_TRUE(rep->status == SolveStatus::Inconsistent || rep->status == SolveStatus::DidNotConverge)
      << solve_status_name(rep->status);
  EXPECT_FALSE(rep->failed.empty());
  for (ConstraintId id : rep->failed) EXPECT_LT(size_t(id.v), s.constraints.size());
  for (size_t i = 0; i < s.points.size(); ++i) EXPECT_EQ(s.points[i].p, before.points[i].p);
  EXPECT_NE(rep->describe(s).find("failing constraints"), std::string::npos);
}

TEST(Solver, RedundantButConsistentIsReported) {
  Sketch s = rough_rectangle();
  s.constraints.push_back({ConstraintKind::EqualLength, {LineId(0), LineId(2)}, "", 0});  // implied by H/V
  auto rep = solve_sketch(s);
  ASSERT_TRUE(rep.has_value());
  EXPECT_EQ(rep->status, SolveStatus::Redundant) << rep->describe(s);
  EXPECT_LT(max_relative_residual(s), 1e-9);
}

TEST(Solver, UnreachableDimensionFails) {
  Sketch s;
  s.name = "triangle";
  PointId a = s.add_point({0, 0}), b = s.add_point({4, 0}), c = s.add_point({2, 3});
  LineId l0 = s.add_line(a, b), l1 = s.add_line(b, c), l2 = s.add_line(c, a);
  s.constraints.push_back({ConstraintKind::Horizontal, {l0}, "", 0});
  s.constraints.push_back({ConstraintKind::Distance, {l0}, "", 10});
  s.constraints.push_back({ConstraintKind::Distance, {l1}, "", 2});
  s.constraints.push_back({ConstraintKind::Distance, {l2}, "", 2});  // 2 + 2 < 10
  s.loops.push_back({{l0, l1, l2}});
  auto rep = solve_sketch(s);
  ASSERT_TRUE(rep.has_value());
  EXPECT_FALSE(rep->solved());
}

TEST(Solver, WarmStartedResolveMovesSmoothly) {
  auto lib = load_template_library(test::templates_dir());
  ASSERT_TRUE(lib.has_value());
  const Sketch* t = lib->find("rounded_rectangle");
  ASSERT_NE(t, nullptr);
  Sketch s = *t;
  auto solver = SketchSolver::create(s);
  ASSERT_TRUE(solver.has_value());
  ASSERT_TRUE(solver->solve(s).solved());
  // Drag the width from 60 to 100 in 1 mm steps: each step moves points by at most the step.
  for (double w = 61; w <= 100; w += 1) {
    Sketch prev = s;
    ASSERT_TRUE(s.set_dimension("width", w).has_value());
    SolveReport rep = solver->solve(s);
    ASSERT_TRUE(rep.solved()) << rep.describe(s);
    double moved = 0;
    for (size_t i = 0; i < s.points.size(); ++i) moved = std::max(moved, norm(s.points[i].p - prev.points[i].p));
    EXPECT_LE(moved, 1.0 + 1e-9);
  }
  // The corners stayed rounded the same way (tangent joints, same turns) and the radius is unchanged.
  EXPECT_TRUE(check_design_intent(*t, s).has_value());
  EXPECT_NEAR(test::arc_radius(s, ArcId(0)), 8.0, 1e-9);
}

TEST(Solver, ConcurrentSolvesAgreeWithSerial) {
  auto lib = load_template_library(test::templates_dir());
  ASSERT_TRUE(lib.has_value());
  const auto& ts = lib->templates;
  std::vector<Sketch> serial;
  for (const auto& t : ts) {
    Sketch s = t;
    ASSERT_TRUE(s.set_dimension(s.dimensions[0].name, s.dimensions[0].value + s.dimensions[0].step).has_value());
    ASSERT_TRUE(solve_sketch(s).has_value());
    serial.push_back(s);
  }
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&, k] {
      for (int rep = 0; rep < 5; ++rep)
        for (size_t i = 0; i < ts.size(); ++i) {
          Sketch s = ts[i];
          (void)s.set_dimension(s.dimensions[0].name, s.dimensions[0].value + s.dimensions[0].step);
          auto r = solve_sketch(s);
          if (!r || !r->solved()) {
            ++mismatches[size_t(k)];
            continue;
          }
          for (size_t p = 0; p < s.points.size(); ++p)
            if (norm(s.points[p].p - serial[i].points[p].p) > 1e-9) ++mismatches[size_t(k)];
        }
    });
  for (auto& t : threads) t.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}

TEST(Solver, TopologyMismatchIsNotSolved) {
  Sketch s = rough_rectangle();
  auto solver = SketchSolver::create(s);
  ASSERT_TRUE(solver.has_value());
  Sketch other = rough_rectangle(false);
  SolveReport rep = solver->solve(other);
  EXPECT_FALSE(rep.solved());
}

TEST(Solver, InvalidSketchIsAnError) {
  Sketch s = rough_rectangle();
  s.constraints.push_back({ConstraintKind::Tangent, {LineId(0), LineId(1)}, "", 0});  // needs an arc
  auto rep = solve_sketch(s);
  ASSERT_FALSE(rep.has_value());
  EXPECT_EQ(rep.error().kind, ErrorKind::Format);
}

// Kinds the bundled templates do not use: symmetric, coincident, perpendicular, point on line,
// arc-arc tangent. Solved from rough geometry, each must hold afterwards.
TEST(Solver, SymmetricCoincidentPerpendicularPointOnLine) {
  Sketch s;
  s.name = "symmetric_triangle";
  PointId l = s.add_point({0, 0}), r = s.add_point({9, 0.4}), a = s.add_point({4.3, 7.7}), m = s.add_point({4.6, 0.1});
  PointId q = s.add_point({4.0, 7.0}), t = s.add_point({0.3, 3.1});
  LineId base = s.add_line(l, r), s1 = s.add_line(r, a), s2 = s.add_line(a, l);
  LineId axis = s.add_line(m, a);
  s.lines.back().construction = true;
  LineId stick = s.add_line(l, t);
  s.lines.back().construction = true;
  s.constraints.push_back({ConstraintKind::Horizontal, {base}, "", 0});
  s.constraints.push_back({ConstraintKind::Symmetric, {l, r, axis}, "", 0});
  s.constraints.push_back({ConstraintKind::PointOnLine, {m, base}, "", 0});
  s.constraints.push_back({ConstraintKind::Distance, {base}, "", 10});
  s.constraints.push_back({ConstraintKind::Distance, {a, base}, "", 8});
  s.constraints.push_back({ConstraintKind::Coincident, {q, a}, "", 0});
  s.constraints.push_back({ConstraintKind::Perpendicular, {stick, base}, "", 0});
  s.constraints.push_back({ConstraintKind::Distance, {l, t}, "", 3});
  s.loops.push_back({{base, s1, s2}});
  SolveOptions free;
  free.anchor = false;
  Sketch f = s;
  auto rep = solve_sketch(f, free);
  ASSERT_TRUE(rep.has_value()) << rep.error().message;
  ASSERT_EQ(rep->status, SolveStatus::Ok) << rep->describe(f);
  EXPECT_EQ(rep->dof, 2);
  EXPECT_LT(max_relative_residual(f), 1e-7);
  Vec2d L = f.pos(l), R = f.pos(r), A = f.pos(a), Q = f.pos(q), T = f.pos(t);
  EXPECT_NEAR(A.x, (L.x + R.x) / 2, 1e-7);  // apex over the middle: L and R mirror about the axis
  EXPECT_NEAR(norm(A - L), norm(A - R), 1e-7);
  EXPECT_NEAR(norm(Q - A), 0, 1e-7);
  EXPECT_NEAR(T.x, L.x, 1e-7);  // the stick is perpendicular to the horizontal base
  EXPECT_NEAR(std::fabs(T.y - L.y), 3, 1e-7);
}

TEST(Solver, ArcArcTangent) {
  // An S curve: two arcs meeting tangentially at j, curving opposite ways, closed by a line.
  Sketch s;
  s.name = "s_curve";
  PointId c0 = s.add_point({0, 0}), st = s.add_point({-5, 0}), j = s.add_point({0.2, 5.1});
  PointId c1 = s.add_point({0.1, 10.3}), e = s.add_point({5.2, 10});
  ArcId a0 = s.add_arc(c0, j, st);  // CCW from j to st (left quarter, upper)
  ArcId a1 = s.add_arc(c1, e, j);   // CCW from e to j
  LineId l = s.add_line(st, e);
  s.constraints.push_back({ConstraintKind::Tangent, {a0, a1}, "", 0});
  s.constraints.push_back({ConstraintKind::Radius, {a0}, "", 5});
  s.constraints.push_back({ConstraintKind::Radius, {a1}, "", 5});
  s.loops.push_back({{a0, a1, l}});
  auto rep = solve_sketch(s);
  ASSERT_TRUE(rep.has_value()) << rep.error().message;
  ASSERT_EQ(rep->status, SolveStatus::Ok) << rep->describe(s);
  EXPECT_LT(max_relative_residual(s), 1e-7);
  // Tangent at j: both radii through j are collinear (the centres and j on one line).
  Vec2d u = s.pos(j) - s.pos(c0), w = s.pos(c1) - s.pos(j);
  EXPECT_NEAR(cross(normalized(u), normalized(w)), 0, 1e-7);
}
