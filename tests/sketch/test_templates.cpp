// Every template of the bundled library: solves with its documented DOF, every constraint holds after
// solving (checked geometrically here), and each parameter drives exactly the dimension it names.

#include <gtest/gtest.h>

#include <cmath>

#include "core/sketch/constraint_eval.h"
#include "core/sketch/geometry.h"
#include "core/sketch/intersect.h"
#include "core/sketch/solver.h"
#include "sketch_test_util.h"

using namespace prismcad;
using namespace prismcad::test;

namespace {
const TemplateLibrary& library() {
  static TemplateLibrary lib = [] {
    auto l = load_template_library(templates_dir());
    EXPECT_TRUE(l.has_value()) << (l ? "" : l.error().message);
    return l ? *l : TemplateLibrary{};
  }();
  return lib;
}

double line_len(const Sketch& s, EntityRef r) {
  const auto& l = s.line(LineId(r.index));
  return norm(s.pos(l.b) - s.pos(l.a));
}
Vec2d line_dir(const Sketch& s, EntityRef r) {
  const auto& l = s.line(LineId(r.index));
  return normalized(s.pos(l.b) - s.pos(l.a));
}

// Checks each constraint geometrically (not through constraint_eval) with tolerance eps * size.
void expect_constraints_hold(const Sketch& s) {
  const double size = sketch_size(s), eps = 1e-7 * size;
  for (size_t i = 0; i < s.constraints.size(); ++i) {
    const Constraint& c = s.constraints[i];
    const auto& r = c.refs;
    SCOPED_TRACE(s.name + " constraint " + std::to_string(i) + " " + constraint_kind_name(c.kind));
    auto ends = [&](EntityRef e) -> std::pair<Vec2d, Vec2d> {
      if (e.kind == EntityKind::Line) return {s.pos(s.line(LineId(e.index)).a), s.pos(s.line(LineId(e.index)).b)};
      return {pt(s, r[0]), pt(s, r[1])};
    };
    switch (c.kind) {
      case ConstraintKind::Horizontal: {
        auto [a, b] = r.size() == 1 ? ends(r[0]) : std::pair<Vec2d, Vec2d>{pt(s, r[0]), pt(s, r[1])};
        EXPECT_NEAR(a.y, b.y, eps);
        break;
      }
      case ConstraintKind::Vertical: {
        auto [a, b] = r.size() == 1 ? ends(r[0]) : std::pair<Vec2d, Vec2d>{pt(s, r[0]), pt(s, r[1])};
        EXPECT_NEAR(a.x, b.x, eps);
        break;
      }
      case ConstraintKind::EqualLength: EXPECT_NEAR(line_len(s, r[0]), line_len(s, r[1]), eps); break;
      case ConstraintKind::EqualRadius: EXPECT_NEAR(arc_radius(s, r[0]), arc_radius(s, r[1]), eps); break;
      case ConstraintKind::Parallel: EXPECT_NEAR(cross(line_dir(s, r[0]), line_dir(s, r[1])), 0.0, 1e-7); break;
      case ConstraintKind::Perpendicular: EXPECT_NEAR(dot(line_dir(s, r[0]), line_dir(s, r[1])), 0.0, 1e-7); break;
      case ConstraintKind::Coincident: EXPECT_NEAR(norm(pt(s, r[0]) - pt(s, r[1])), 0.0, eps); break;
      case ConstraintKind::Midpoint: {
        auto [a, b] = ends(r[1]);
        EXPECT_NEAR(norm(pt(s, r[0]) - (a + b) * 0.5), 0.0, eps);
        break;
      }
      case ConstraintKind::PointOnLine: {
        auto [a, b] = ends(r[1]);
        EXPECT_NEAR(cross(normalized(b - a), pt(s, r[0]) - a), 0.0, eps);
        break;
      }
      case ConstraintKind::PointOnCircle: {
        Vec2d ctr = r[1].kind == EntityKind::Arc ? s.pos(s.arc(ArcId(r[1].index)).center)
                                                 : s.pos(s.circle(CircleId(r[1].index)).center);
        EXPECT_NEAR(norm(pt(s, r[0]) - ctr), arc_radius(s, r[1]), eps);
        break;
      }
      case ConstraintKind::Symmetric: {
        auto [a, b] = ends(r[2]);
        Vec2d p = pt(s, r[0]), q = pt(s, r[1]), u = normalized(b - a);
        EXPECT_NEAR(dot(p - q, u), 0.0, eps);
        EXPECT_NEAR(cross(u, (p + q) * 0.5 - a), 0.0, eps);
        break;
      }
      case ConstraintKind::Tangent: break;  // checked on the profile below: directions match
      default: EXPECT_NEAR(measure(s, c), s.constraint_value(c), c.kind == ConstraintKind::Angle ? 1e-6 : eps);
    }
  }
  for (size_t i = 0; i < s.arcs.size(); ++i) EXPECT_LT(arc_radius_residual(s, ArcId(int32_t(i))), eps);
  // Tangent joints: the directions of the two curves match at the joint (same sense, G1).
  auto prof = sketch_profile(s);
  ASSERT_TRUE(prof.has_value()) << prof.error().message;
  int tangent_joints = 0;
  for (const auto& c : s.constraints) tangent_joints += c.kind == ConstraintKind::Tangent;
  int smooth = 0;
  for (const auto& loop : prof->loops)
    for (size_t i = 0; i < loop.size() && loop.size() > 1; ++i) {
      Vec2d t0 = loop[i].tangent(1.0), t1 = loop[(i + 1) % loop.size()].tangent(0.0);
      if (std::fabs(cross(t0, t1)) < 1e-6 && dot(t0, t1) > 0) ++smooth;
    }
  EXPECT_EQ(smooth, tangent_joints) << s.name << ": every tangent constraint is a smooth joint, and only those";
}
}  // namespace

TEST(Templates, LibraryHasAtLeast49CoveringTheFamilies) {
  const auto& lib = library();
  EXPECT_GE(lib.templates.size(), 49u);
  for (const char* fam : {"circle", "rectangle", "crescent", "hexagon", "rounded_rectangle", "u_shape", "l_shape", "slot",
                          "tapered_slot", "v_shape", "i_shape", "d_shape", "t_shape", "cross", "c_shape", "e_shape",
                          "h_shape", "z_shape", "stepped_rectangle", "chamfered_rectangle", "triangle", "trapezoid",
                          "pentagon", "octagon", "half_disc", "sector", "keyhole", "arch", "bracket"}) {
    bool found = false;
    for (const auto& t : lib.templates) found = found || t.family == fam;
    EXPECT_TRUE(found) << "no template of family " << fam;
  }
}

TEST(Templates, EachSolvesWithItsDocumentedDofAndConstraintsHold) {
  for (const auto& tmpl : library().templates) {
    SCOPED_TRACE(tmpl.name);
    Sketch s = tmpl;
    auto rep = solve_sketch(s);
    ASSERT_TRUE(rep.has_value()) << rep.error().message;
    EXPECT_EQ(rep->status, SolveStatus::Ok) << rep->describe(s);
    EXPECT_EQ(rep->dof, 0) << "anchored: fully constrained";
    // The template's own coordinates already satisfy its constraints: solving moves nothing.
    double moved = 0;
    for (size_t i = 0; i < s.points.size(); ++i) moved = std::max(moved, norm(s.points[i].p - tmpl.points[i].p));
    EXPECT_LT(moved, 1e-6 * sketch_size(tmpl));
    expect_constraints_hold(s);
    // Without the anchor, only the documented freedom (translation) is left.
    Sketch free = tmpl;
    SolveOptions opt;
    opt.anchor = false;
    auto rep2 = solve_sketch(free, opt);
    ASSERT_TRUE(rep2.has_value());
    EXPECT_EQ(rep2->status, SolveStatus::Ok) << rep2->describe(free);
    EXPECT_EQ(rep2->dof, tmpl.free_dof);
    EXPECT_EQ(tmpl.free_dof, 2);
    auto prof = sketch_profile(s);
    ASSERT_TRUE(prof.has_value()) << prof.error().message;
    EXPECT_TRUE(check_profile(*prof).has_value());
  }
}

TEST(Templates, EachParameterDrivesOnlyItsDimension) {
  for (const auto& tmpl : library().templates) {
    for (size_t di = 0; di < tmpl.dimensions.size(); ++di) {
      const Dimension& d = tmpl.dimensions[di];
      SCOPED_TRACE(tmpl.name + "." + d.name);
      double step = d.step > 0 ? d.step : (d.max - d.min) / 20;
      double v = d.value + step <= d.max ? d.value + step : d.value - step;
      auto s = instantiate_template(tmpl, {{d.name, v}});
      ASSERT_TRUE(s.has_value()) << s.error().message;
      for (const auto& c : tmpl.constraints) {
        if (c.dimension.empty()) continue;
        double before = measure(tmpl, c), after = measure(*s, c);
        if (c.dimension == d.name) {
          EXPECT_NEAR(after, v, 1e-6 * std::max(1.0, v));
          EXPECT_GT(std::fabs(after - before), 0.5 * step);
        } else {
          EXPECT_NEAR(after, before, 1e-6 * std::max(1.0, before)) << "dimension " << c.dimension << " moved";
        }
      }
      expect_constraints_hold(*s);
    }
  }
}

TEST(Templates, LShapeLegWidthLeavesHeightAlone) {
  const Sketch* l = library().find("l_shape");
  ASSERT_NE(l, nullptr);
  auto s = instantiate_template(*l, {{"leg_x", 18}});
  ASSERT_TRUE(s.has_value()) << s.error().message;
  auto p0 = sketch_profile(*l), p1 = sketch_profile(*s);
  ASSERT_TRUE(p0 && p1);
  Box2d b0 = profile_bounds(*p0), b1 = profile_bounds(*p1);
  EXPECT_NEAR(b1.size().y, b0.size().y, 1e-9);  // height unchanged
  EXPECT_NEAR(b1.size().x, b0.size().x, 1e-9);  // width unchanged
  EXPECT_NE(profile_area(*p0), profile_area(*p1));
}

TEST(Templates, UnknownParameterAndOutOfRangeValueAreErrors) {
  const Sketch* r = library().find("rectangle");
  ASSERT_NE(r, nullptr);
  auto a = instantiate_template(*r, {{"depth", 3}});
  ASSERT_FALSE(a.has_value());
  EXPECT_EQ(a.error().kind, ErrorKind::InvalidValue);
  EXPECT_NE(a.error().message.find("depth"), std::string::npos);
  auto b = instantiate_template(*r, {{"width", 1e6}});
  ASSERT_FALSE(b.has_value());
  EXPECT_NE(b.error().message.find("outside"), std::string::npos);
}
