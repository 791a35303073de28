#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/infer/compose_sketch.h"
#include "core/infer/fine_refine.h"
#include "core/infer/fit_sketch.h"
#include "core/infer/hole_features.h"
#include "core/infer/polygon_sketch.h"
#include "core/sketch/geometry.h"
#include "core/sketch/intersect.h"
#include "core/sketch/rasterize.h"
#include "core/sketch/solver.h"
#include "tests/infer/fine_cells.h"
#include "tests/model/model_fixtures.h"

namespace prismcad {
namespace {

// 128² pixels covering [0, 32]² voxel units, as a ProfileLoop's query frame does.
RasterFrame frame() {
  RasterFrame f;
  f.offset = {0, 0};
  f.scale = 0.25;
  return f;
}

Profile polygon_profile(const std::vector<Vec2d>& c) {
  Profile p;
  Loop2 loop;
  for (size_t i = 0; i < c.size(); ++i) loop.push_back(Curve2::line(c[i], c[(i + 1) % c.size()]));
  p.loops.push_back(loop);
  return p;
}

double nearest_corner(const Sketch& s, Vec2d q) {
  double best = 1e300;
  for (const SketchLine& l : s.lines)
    if (!l.construction) best = std::min(best, norm(s.pos(l.a) - q));
  return best;
}

int count(const Sketch& s, ConstraintKind k) {
  int n = 0;
  for (const Constraint& c : s.constraints) n += c.kind == k;
  return n;
}

// The polygon sketch of `corners`' outline as the pipeline places it (ModelSketch, scale 1, at
// `translation`), traced with `opt`, with its dimension values in `values`.
ModelSketch traced(const std::vector<Vec2d>& corners, std::vector<std::pair<std::string, double>>& values, Vec2d translation = {0, 0},
                   const PolygonSketchOptions& opt = {}) {
  auto s = polygon_sketch(rasterize_sdf(polygon_profile(corners), frame()), frame(), opt, &values);
  EXPECT_TRUE(s) << s.error().message;
  ModelSketch ms;
  if (!s) return ms;
  ms.template_name = polygon_template_name();
  ms.sketch = *s;
  ms.parameters = values;
  ms.translation = translation;
  ms.scale = 1.0;
  auto prof = sketch_profile(*s);
  EXPECT_TRUE(prof);
  if (prof) ms.profile = *prof;
  return ms;
}

double iou_with(const Sketch& s, const Profile& truth) {
  auto prof = sketch_profile(s);
  EXPECT_TRUE(prof);
  if (!prof) return 0;
  return mask_iou(rasterize_mask(*prof, frame()), rasterize_mask(truth, frame()));
}

// A rectangle 24 x 14 at (4, 6) whose top right corner is rounded with radius 5 (about (23, 15)).
std::vector<Vec2d> rounded_corner_outline() {
  std::vector<Vec2d> c{{4, 6}, {28, 6}, {28, 15}};
  for (int k = 1; k < 32; ++k) {
    const double a = 0.5 * M_PI * k / 32.0;
    c.push_back({23 + 5 * std::cos(a), 15 + 5 * std::sin(a)});
  }
  c.push_back({23, 20});
  c.push_back({4, 20});
  return c;
}

// The index of the outline's (last) arc among its curves; the number of curves when it has none.
size_t outline_arc(const Sketch& s) {
  size_t arc = s.loops[0].curves.size();
  for (size_t i = 0; i < s.loops[0].curves.size(); ++i)
    if (s.loops[0].curves[i].kind == EntityKind::Arc) arc = i;
  return arc;
}

// The sketch solves as it stands, with no degree of freedom left (translation is the anchor's).
void expect_exactly_constrained(const Sketch& s) {
  Sketch again = s;
  auto r = solve_sketch(again);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->solved());
  EXPECT_EQ(r->dof, 0);
}

TEST(PolygonSketch, LShapeGivesItsSixCornersHorizontalAndVertical) {
  const std::vector<Vec2d> corners{{4.3, 5.1}, {27.6, 5.1}, {27.6, 11.2}, {12.4, 11.2}, {12.4, 26.8}, {4.3, 26.8}};
  const Profile truth = polygon_profile(corners);
  std::vector<std::pair<std::string, double>> values;
  auto s = polygon_sketch(rasterize_sdf(truth, frame()), frame(), {}, &values);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->name, polygon_template_name());
  ASSERT_EQ(s->loops.size(), 1u);
  EXPECT_EQ(s->loops[0].curves.size(), 6u);
  for (const Vec2d& c : corners) EXPECT_LT(nearest_corner(*s, c), 0.06) << c.x << " " << c.y;
  // Every edge is horizontal or vertical; the last edge's constraint replaces one length.
  EXPECT_EQ(count(*s, ConstraintKind::Horizontal) + count(*s, ConstraintKind::Vertical), 6);
  EXPECT_EQ(count(*s, ConstraintKind::Angle), 0);
  EXPECT_EQ(values.size(), 4u);
  EXPECT_GT(iou_with(*s, truth), 0.98);
  // Exactly constrained but for the translation, and a dimension drives the shape.
  Sketch edited = *s;
  auto r = solve_sketch(edited);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->dof, 0);  // the anchor holds the translation
  const std::string side = values.front().first;
  ASSERT_TRUE(edited.set_dimension(side, values.front().second + 3.0));
  r = solve_sketch(edited);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->solved());
  const SketchLine& e1 = edited.lines[0];
  EXPECT_NEAR(norm(edited.pos(e1.b) - edited.pos(e1.a)), values.front().second + 3.0, 1e-6);
  EXPECT_NEAR(edited.pos(e1.b).y, edited.pos(e1.a).y, 1e-6);  // still horizontal
}

TEST(PolygonSketch, AStrapWithSevenNotchesKeepsItsThirtyTwoCorners) {
  // A strap 24 x 8 with seven notches 1.5 wide and 2 deep along its top edge: 32 corners, more than
  // the 24 the outline was once simplified to (it then lost notches).
  std::vector<Vec2d> corners{{4, 12}, {28, 12}, {28, 20}};
  for (int n = 6; n >= 0; --n) {
    const double x0 = 6.0 + 3.0 * n, x1 = x0 + 1.5;
    for (const Vec2d& c : {Vec2d{x1, 20}, Vec2d{x1, 18}, Vec2d{x0, 18}, Vec2d{x0, 20}}) corners.push_back(c);
  }
  corners.push_back({4, 20});
  ASSERT_EQ(corners.size(), 32u);
  const Profile truth = polygon_profile(corners);
  auto s = polygon_sketch(rasterize_sdf(truth, frame()), frame(), {}, nullptr);
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->loops.size(), 1u);
  EXPECT_EQ(s->loops[0].curves.size(), 32u);
  for (const Vec2d& c : corners) EXPECT_LT(nearest_corner(*s, c), 0.1) << c.x << " " << c.y;
  EXPECT_GT(iou_with(*s, truth), 0.98);
}

TEST(PolygonSketch, TurnedTriangleUsesAnglesToAHorizontalReference) {
  const std::vector<Vec2d> corners{{6.0, 8.0}, {25.0, 12.5}, {11.0, 26.0}};
  const Profile truth = polygon_profile(corners);
  std::vector<std::pair<std::string, double>> values;
  auto s = polygon_sketch(rasterize_sdf(truth, frame()), frame(), {}, &values);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->loops[0].curves.size(), 3u);
  for (const Vec2d& c : corners) EXPECT_LT(nearest_corner(*s, c), 0.1) << c.x << " " << c.y;
  EXPECT_EQ(count(*s, ConstraintKind::Angle), 2);  // the first edge to the reference, the second to the first
  int construction = 0;
  for (const SketchLine& l : s->lines) construction += l.construction;
  EXPECT_EQ(construction, 1);
  EXPECT_EQ(values.size(), 4u);  // two sides, two angles
  EXPECT_GT(iou_with(*s, truth), 0.97);
  Sketch again = *s;
  auto r = solve_sketch(again);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->dof, 0);
}

TEST(PolygonSketch, ACurvedTroughIsTwoArcsAndTwoEdges) {
  // A half annulus (a trough's section): outer radius 12, inner 9, about (16, 20).
  std::vector<Vec2d> c;
  for (int k = 0; k <= 64; ++k) {
    const double a = M_PI + M_PI * k / 64.0;
    c.push_back({16 + 12 * std::cos(a), 20 + 12 * std::sin(a)});
  }
  for (int k = 64; k >= 0; --k) {
    const double a = M_PI + M_PI * k / 64.0;
    c.push_back({16 + 9 * std::cos(a), 20 + 9 * std::sin(a)});
  }
  const Profile truth = polygon_profile(c);
  PolygonSketchOptions opt;
  opt.arcs = true;
  std::vector<std::pair<std::string, double>> values;
  auto s = polygon_sketch(rasterize_sdf(truth, frame()), frame(), opt, &values);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->loops[0].curves.size(), 4u);
  ASSERT_EQ(s->arcs.size(), 2u);
  std::vector<double> radii;
  for (const SketchArc& a : s->arcs) {
    radii.push_back(norm(s->pos(a.start) - s->pos(a.center)));
    EXPECT_LT(norm(s->pos(a.center) - Vec2d{16, 20}), 0.15);
  }
  std::sort(radii.begin(), radii.end());
  EXPECT_NEAR(radii[0], 9.0, 0.1);
  EXPECT_NEAR(radii[1], 12.0, 0.1);
  EXPECT_GT(iou_with(*s, truth), 0.98);
  expect_exactly_constrained(*s);
  // Without arcs (--no-polygon-arcs): straight edges within the corner budget.
  opt.arcs = false;
  auto flat = polygon_sketch(rasterize_sdf(truth, frame()), frame(), opt, nullptr);
  ASSERT_TRUE(flat) << flat.error().message;
  EXPECT_TRUE(flat->arcs.empty());
  EXPECT_LE(int(flat->loops[0].curves.size()), opt.max_vertices);
  EXPECT_GE(int(flat->loops[0].curves.size()), 8);
  EXPECT_GT(iou_with(*flat, truth), 0.9);
}

TEST(PolygonSketch, ARoundedCornerIsAnArcTangentToItsEdges) {
  const std::vector<Vec2d> c = rounded_corner_outline();
  const Profile truth = polygon_profile(c);
  PolygonSketchOptions opt;
  opt.arcs = true;
  auto s = polygon_sketch(rasterize_sdf(truth, frame()), frame(), opt, nullptr);
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->arcs.size(), 1u);
  EXPECT_EQ(s->loops[0].curves.size(), 5u);
  const SketchArc& a = s->arcs[0];
  EXPECT_NEAR(norm(s->pos(a.start) - s->pos(a.center)), 5.0, 0.15);
  EXPECT_GE(count(*s, ConstraintKind::Tangent), 1);
  EXPECT_GT(iou_with(*s, truth), 0.98);
}

TEST(PolygonSketch, AnArcGoesOntoItsFaceAsTheFilletOfItsEdges) {
  // The rounded rectangle above, placed at (1, 2): its traced arc (radius within 0.15 of 5) goes onto
  // the exact circle of radius 5 about (23, 15) (placed (24, 17)): the radius becomes 5, the arc stays
  // tangent to both edges, and the corners slide along them to the tangent points.
  const std::vector<Vec2d> c = rounded_corner_outline();
  std::vector<std::pair<std::string, double>> values;
  const ModelSketch ms = traced(c, values, {1.0, 2.0});
  ASSERT_EQ(ms.sketch.arcs.size(), 1u);
  const size_t arc = outline_arc(ms.sketch);
  ASSERT_LT(arc, ms.sketch.loops[0].curves.size());
  int moved = 0;
  auto r = move_polygon_arcs(ms, {{arc, {24, 17}, 5.0}}, 0.25, &moved);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(moved, 1);
  const Sketch& k = r->sketch;
  const SketchArc& a = k.arcs[0];
  EXPECT_NEAR(norm(k.pos(a.start) - k.pos(a.center)), 5.0, 1e-6);
  EXPECT_NEAR(norm(k.pos(a.end) - k.pos(a.center)), 5.0, 1e-6);
  EXPECT_LT(norm(k.pos(a.center) - Vec2d{23, 15}), 0.1);
  // Tangent: each end's radius is square to the edge that meets it there.
  for (const EntityRef& e : k.loops[0].curves) {
    if (e.kind != EntityKind::Line) continue;
    const SketchLine& l = k.line(LineId(e.index));
    for (PointId end : {a.start, a.end})
      if (l.a == end || l.b == end) {
        EXPECT_NEAR(dot(k.pos(l.b) - k.pos(l.a), k.pos(end) - k.pos(a.center)), 0.0, 1e-6);
      }
  }
  EXPECT_EQ(r->parameters.size(), values.size());
  expect_exactly_constrained(k);
  // A circle that does not touch the edges (radius 3 about the same centre) is not the arc's fillet.
  auto off = move_polygon_arcs(ms, {{arc, {24, 17}, 3.0}}, 0.25);
  EXPECT_FALSE(off);
}

TEST(PolygonSketch, ATabsRoundEndGoesOntoTheCircleBetweenItsEdges) {
  // A tab: sides x = 4 and x = 20 from y = 6 up to 18, a round end of radius 8 about (12, 18). The end
  // goes onto its exact circle: the radius is half the gap between the sides, the centre on their
  // mid-line at the face's height.
  std::vector<Vec2d> c{{4, 6}, {20, 6}};
  for (int k = 0; k <= 48; ++k) {
    const double t = M_PI * k / 48.0;
    c.push_back({12 + 8 * std::cos(t), 18 + 8 * std::sin(t)});
  }
  std::vector<std::pair<std::string, double>> values;
  const ModelSketch ms = traced(c, values);
  ASSERT_EQ(ms.sketch.arcs.size(), 1u);
  const size_t arc = outline_arc(ms.sketch);
  ASSERT_LT(arc, ms.sketch.loops[0].curves.size());
  int moved = 0;
  auto r = move_polygon_arcs(ms, {{arc, {12, 18}, 8.0}}, 0.25, &moved);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(moved, 1);
  const SketchArc& a = r->sketch.arcs[0];
  const Vec2d ctr = r->sketch.pos(a.center);
  EXPECT_NEAR(norm(r->sketch.pos(a.start) - ctr), 8.0, 0.05);
  EXPECT_NEAR(norm(r->sketch.pos(a.end) - ctr), 8.0, 0.05);
  EXPECT_NEAR(ctr.x, 12.0, 0.05);
  EXPECT_NEAR(ctr.y, 18.0, 1e-6);
  expect_exactly_constrained(r->sketch);
}

TEST(PolygonSketch, CornersThatTraceAFaceBecomeItsArc) {
  // The rounded rectangle above traced with straight edges only: its round corner is a run of short
  // edges. Given the exact face (radius 5 about (23, 15), a quarter turn, the material inside it),
  // the run becomes one arc of that circle, tangent to the edges beside it, and the outline matches
  // the truth better than the traced edges did.
  const std::vector<Vec2d> c = rounded_corner_outline();
  const Profile truth = polygon_profile(c);
  PolygonSketchOptions straight;
  straight.arcs = false;
  std::vector<std::pair<std::string, double>> values;
  const ModelSketch ms = traced(c, values, {1, 2}, straight);
  ASSERT_FALSE(ms.sketch.loops.empty());
  ASSERT_TRUE(ms.sketch.arcs.empty());
  ASSERT_GE(ms.sketch.loops[0].curves.size(), 7u);  // the corner took three or more edges
  int made = 0;
  auto r = polygon_arcs_onto_faces(ms, {{{24, 17}, 5.0, 0.5 * M_PI, 1}}, 0.25, {}, &made);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(made, 1);
  const Sketch& k = r->sketch;
  ASSERT_EQ(k.arcs.size(), 1u);
  EXPECT_EQ(k.loops[0].curves.size(), 5u);
  EXPECT_NEAR(norm(k.pos(k.arcs[0].start) - k.pos(k.arcs[0].center)), 5.0, 0.02);
  EXPECT_LT(norm(k.pos(k.arcs[0].center) - Vec2d{23, 15}), 0.05);
  EXPECT_GE(count(k, ConstraintKind::Tangent), 1);
  EXPECT_GT(iou_with(k, truth), iou_with(ms.sketch, truth));
  expect_exactly_constrained(k);
  // A face the outline does not trace (radius 5 about (12, 12)) makes nothing.
  EXPECT_FALSE(polygon_arcs_onto_faces(ms, {{{13, 14}, 5.0, 0.5 * M_PI, 1}}, 0.25, {}));

  // With a hole of radius 2 about (10, 12) merged into the outline (placed (11, 14)): the hole comes
  // along where it was, tied to the rebuilt outline, and the sketch stays exactly constrained.
  auto hole = circle_sketch({11, 14}, 2.0);
  ASSERT_TRUE(hole) << hole.error().message;
  auto holed = merge_hole_sketch(ms, *hole, "hole1_");
  ASSERT_TRUE(holed) << holed.error().message;
  auto rh = polygon_arcs_onto_faces(*holed, {{{24, 17}, 5.0, 0.5 * M_PI, 1}}, 0.25, {}, &made);
  ASSERT_TRUE(rh) << rh.error().message;
  EXPECT_EQ(made, 1);
  const Profile placed = rh->placed_profile();
  ASSERT_EQ(placed.loops.size(), 2u);
  ASSERT_EQ(placed.loops[1].size(), 1u);
  EXPECT_NEAR(placed.loops[1][0].radius, 2.0, 1e-6);
  EXPECT_LT(norm(placed.loops[1][0].center - Vec2d{11, 14}), 1e-6);
  EXPECT_EQ(rh->sketch.arcs.size(), 1u);
  expect_exactly_constrained(rh->sketch);
}

TEST(PolygonSketch, FineRefineTakesTheOutlinesFacesOneByOneWhereTogetherTheyAreRefused) {
  // The rounded rectangle of CornersThatTraceAFaceBecomeItsArc traced straight, extruded along z in
  // [10, 20], against its fine input with two cylinders: its round corner (radius 5 about (23, 15)), and
  // a circle through three of its other corners ((4, 20), (4, 6), (28, 6): radius 13.9 about (16, 13)),
  // which would make the outline's lower left a half disc. Together the fine IoU falls and both are
  // refused; one by one the corner's is kept and the other refused.
  const std::vector<Vec2d> c = rounded_corner_outline();
  PolygonSketchOptions straight;
  straight.arcs = false;
  std::vector<std::pair<std::string, double>> values;
  ParametricModel m;
  m.recipe = 0;
  m.extrusions.push_back(fixtures::extrusion(Axis::Z, BoolOp::New, 10, 20, {traced(c, values, {0, 0}, straight)}));
  FineOccupancy fine = test::fine_cells(128, [&](double px, double py, double pz) {
    if (pz < 10 || pz > 20 || px < 4 || px > 28 || py < 6 || py > 20) return false;
    return !(px > 23 && py > 15) || std::hypot(px - 23, py - 15) <= 5;
  });
  const double bogus = std::hypot(12.0, 7.0);
  fine.cylinders[2] = {{23, 15, 5, 1, 10, 20, 0.5 * M_PI, 0.5 * M_PI * 5 * 10}, {16, 13, bogus, 1, 10, 20, M_PI, M_PI * bogus * 10}};
  auto rep = fine_refine(m, fine);
  ASSERT_TRUE(rep) << rep.error().message;
  EXPECT_GE(rep->exact_arcs, 1);
  const Sketch& k = m.extrusions[0].sketches[0].sketch;
  ASSERT_EQ(k.arcs.size(), 1u);
  EXPECT_NEAR(norm(k.pos(k.arcs[0].start) - k.pos(k.arcs[0].center)), 5.0, 0.05);
  EXPECT_LT(norm(k.pos(k.arcs[0].center) - Vec2d{23, 15}), 0.1);
  expect_exactly_constrained(k);
}

TEST(PolygonSketch, ARoundCornerTracedAsAChamferBecomesTheFilletOfItsSides) {
  // A rectangle 24 x 14 at (4, 6) whose top right corner is rounded with radius 2.5 about (25.5, 17.5),
  // traced as one chamfer edge between the fillet's tangent points. Given the face, the chamfer becomes
  // the fillet of the two sides at the face's radius; the sides stay where they are.
  const std::vector<Vec2d> c{{4, 6}, {28, 6}, {28, 17.5}, {25.5, 20}, {4, 20}};
  std::vector<Vec2d> round{{4, 6}, {28, 6}, {28, 17.5}};
  for (int k = 1; k < 16; ++k) round.push_back({25.5 + 2.5 * std::cos(0.5 * M_PI * k / 16), 17.5 + 2.5 * std::sin(0.5 * M_PI * k / 16)});
  round.push_back({25.5, 20});
  round.push_back({4, 20});
  const Profile truth = polygon_profile(round);
  PolygonSketchOptions straight;
  straight.arcs = false;
  std::vector<std::pair<std::string, double>> values;
  const ModelSketch ms = traced(c, values, {0, 0}, straight);
  ASSERT_EQ(ms.sketch.loops[0].curves.size(), 5u);
  const PolygonFace face{{25.5, 17.5}, 2.5, 0.5 * M_PI, 1};
  int made = 0;
  auto r = polygon_arcs_onto_faces(ms, {face}, 0.25, {}, &made);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(made, 1);
  const Sketch& k = r->sketch;
  ASSERT_EQ(k.arcs.size(), 1u);
  EXPECT_NEAR(norm(k.pos(k.arcs[0].start) - k.pos(k.arcs[0].center)), 2.5, 1e-6);
  EXPECT_LT(norm(k.pos(k.arcs[0].center) - Vec2d{25.5, 17.5}), 0.1);
  EXPECT_EQ(count(k, ConstraintKind::Tangent), 2);
  const Box2d b = profile_bounds(r->placed_profile());
  const Box2d b0 = profile_bounds(ms.placed_profile());
  EXPECT_NEAR(b.hi.x, b0.hi.x, 1e-6);  // the sides did not move
  EXPECT_NEAR(b.hi.y, b0.hi.y, 1e-6);
  EXPECT_GT(iou_with(k, truth), iou_with(ms.sketch, truth));
  expect_exactly_constrained(k);
  // Off, a chamfer is no run.
  PolygonSketchOptions no_chamfers;
  no_chamfers.chamfer_arcs = false;
  EXPECT_FALSE(polygon_arcs_onto_faces(ms, {face}, 0.25, no_chamfers));
  // A circle through both of the chamfer's corners that the sides beside it do not touch (about
  // (22, 14), radius 6.95: the sides lie 6 from its centre) is no fillet of theirs.
  EXPECT_FALSE(polygon_arcs_onto_faces(ms, {{{22, 14}, std::hypot(6.0, 3.5), 0.5 * M_PI, 1}}, 0.25, {}));
}

TEST(PolygonSketch, AChamferBetweenAnArcAndASideBecomesTheirFillet) {
  // A plate 28 x 12 at (2, 4) with a lobe of radius 5 about (16, 16) on its top edge, joined to the
  // edge by concave fillets of radius 2 (centres (16 +- sqrt(45), 18): 2 above the edge, 7 from the
  // lobe's centre). Traced, the lobe is a run of corners and each fillet one chamfer between the lobe
  // and the edge. Given the faces, the lobe becomes an arc and each chamfer the fillet of the lobe's
  // circle and the edge's line: tangent to both, the edge where it was.
  const double h = std::sqrt(45.0), a0 = std::atan2(2.0 * 5 / 7, h * 5 / 7);
  const Vec2d lobe{16, 16}, f1{16 + h, 18}, f2{16 - h, 18};
  auto on_lobe = [&](double a) { return lobe + Vec2d{5 * std::cos(a), 5 * std::sin(a)}; };
  std::vector<Vec2d> c{{2, 4}, {30, 4}, {30, 16}, {16 + h, 16}};
  for (int k = 0; k <= 6; ++k) c.push_back(on_lobe(a0 + (M_PI - 2 * a0) * k / 6));
  c.push_back({16 - h, 16});
  c.push_back({2, 16});
  std::vector<Vec2d> round{{2, 4}, {30, 4}, {30, 16}};
  const double fa = 0.5 * M_PI - a0;  // the angle each fillet covers
  for (int k = 0; k <= 16; ++k) round.push_back(f1 + Vec2d{-2 * std::sin(fa * k / 16), -2 * std::cos(fa * k / 16)});
  for (int k = 1; k < 48; ++k) round.push_back(on_lobe(a0 + (M_PI - 2 * a0) * k / 48));
  for (int k = 16; k >= 0; --k) round.push_back(f2 + Vec2d{2 * std::sin(fa * k / 16), -2 * std::cos(fa * k / 16)});
  round.push_back({2, 16});
  const Profile truth = polygon_profile(round);
  PolygonSketchOptions straight;
  straight.arcs = false;
  std::vector<std::pair<std::string, double>> values;
  const ModelSketch ms = traced(c, values, {0, 0}, straight);
  const PolygonFace lobe_face{lobe, 5, M_PI - 2 * a0, 1};
  const PolygonFace fillet1{f1, 2, fa, -1}, fillet2{f2, 2, fa, -1};
  int made = 0;
  auto r = polygon_arcs_onto_faces(ms, {lobe_face, fillet1, fillet2}, 0.25, {}, &made);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(made, 3);
  const Sketch& k = r->sketch;
  ASSERT_EQ(k.arcs.size(), 3u);
  int fillets = 0;
  for (const SketchArc& arc : k.arcs) {
    const Vec2d ctr = k.pos(arc.center);
    const double rad = norm(k.pos(arc.start) - ctr);
    if (std::abs(rad - 2) > 0.05) continue;
    ++fillets;
    EXPECT_LT(std::min(norm(ctr - f1), norm(ctr - f2)), 0.1);
    EXPECT_NEAR(ctr.y, 18, 0.02);             // it touches the edge at y = 16
    EXPECT_NEAR(norm(ctr - lobe), 7, 0.02);   // and the lobe's circle from outside
  }
  EXPECT_EQ(fillets, 2);
  // Each fillet tangent to the lobe and to the edge: by constraint, but for the join the outline's
  // closing leaves to its sizes.
  EXPECT_GE(count(k, ConstraintKind::Tangent), 3);
  // The two fillets are on faces of one radius: one dimension drives both.
  EXPECT_EQ(count(k, ConstraintKind::EqualRadius), 1);
  EXPECT_EQ(count(k, ConstraintKind::Radius), 2);
  EXPECT_GT(iou_with(k, truth), iou_with(polygon_arcs_onto_faces(ms, {lobe_face}, 0.25, {})->sketch, truth));
  expect_exactly_constrained(k);
  // Off, only the lobe is an arc.
  PolygonSketchOptions no_chamfers;
  no_chamfers.chamfer_arcs = false;
  auto lobe_only = polygon_arcs_onto_faces(ms, {lobe_face, fillet1, fillet2}, 0.25, no_chamfers, &made);
  ASSERT_TRUE(lobe_only) << lobe_only.error().message;
  EXPECT_EQ(made, 1);
  // A fillet face whose circle the lobe's does not touch (1 further from it) makes nothing there.
  auto apart = polygon_arcs_onto_faces(ms, {lobe_face, {f1 + Vec2d{0.7, 0.7}, 2, fa, -1}}, 0.25, {}, &made);
  ASSERT_TRUE(apart) << apart.error().message;
  EXPECT_EQ(made, 1);
}

TEST(PolygonSketch, AnOutlineOfArcsOnlyStartsAtItsSharpestCorner) {
  // A lens: the common part of two discs of radius 10 whose centres are 12 apart; no straight edge.
  std::vector<Vec2d> c;
  const double half = std::acos(0.6);  // the tips: angle from each centre to them
  for (int k = 0; k < 48; ++k) {       // the arc of the disc about (10, 16), from the lower tip up
    const double a = -half + 2 * half * k / 48.0;
    c.push_back({10 + 10 * std::cos(a), 16 + 10 * std::sin(a)});
  }
  for (int k = 0; k < 48; ++k) {  // the arc of the disc about (22, 16), from the upper tip down
    const double a = M_PI - half + 2 * half * k / 48.0;
    c.push_back({22 + 10 * std::cos(a), 16 + 10 * std::sin(a)});
  }
  const Profile truth = polygon_profile(c);
  auto s = polygon_sketch(rasterize_sdf(truth, frame()), frame(), {}, nullptr);
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->arcs.size(), 2u);
  EXPECT_EQ(s->loops[0].curves.size(), 2u);
  for (const SketchArc& a : s->arcs) EXPECT_NEAR(norm(s->pos(a.start) - s->pos(a.center)), 10.0, 0.3);
  EXPECT_GT(iou_with(*s, truth), 0.98);
  expect_exactly_constrained(*s);
}

TEST(PolygonSketch, ArcsEndWhereTheyMeetTheirEdgesTangentially) {
  // A cam: the hull of a disc of radius 8 about (10, 16) and one of radius 4 about (24, 16), two arcs
  // joined by two tangent edges. The simplification's corners fall a few points off the tangent joins;
  // fitted on their own points the arcs keep their radii.
  const Vec2d c1{10, 16}, c2{24, 16};
  const double r1 = 8, r2 = 4, d = 14, beta = std::acos((r1 - r2) / d);  // tangent points at +-beta
  std::vector<Vec2d> c;
  for (int k = 0; k <= 64; ++k) {  // the big arc, from beta round the left to -beta
    const double a = beta + (2 * M_PI - 2 * beta) * k / 64.0;
    c.push_back(c1 + Vec2d{r1 * std::cos(a), r1 * std::sin(a)});
  }
  for (int k = 0; k <= 32; ++k) {  // the small arc, from -beta round the right to beta
    const double a = -beta + 2 * beta * k / 32.0;
    c.push_back(c2 + Vec2d{r2 * std::cos(a), r2 * std::sin(a)});
  }
  const Profile truth = polygon_profile(c);
  auto s = polygon_sketch(rasterize_sdf(truth, frame()), frame(), {}, nullptr);
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->arcs.size(), 2u);
  EXPECT_EQ(s->loops[0].curves.size(), 4u);
  std::vector<double> radii;
  for (const SketchArc& a : s->arcs) radii.push_back(norm(s->pos(a.start) - s->pos(a.center)));
  std::sort(radii.begin(), radii.end());
  EXPECT_NEAR(radii[0], r2, 0.2);
  EXPECT_NEAR(radii[1], r1, 0.2);
  EXPECT_GT(iou_with(*s, truth), 0.985);
}

// The signed distance of the region `sdf` < 0 opened by a disc of radius r (the paper's rounding: every
// convex corner becomes an arc of radius r), at the pixel centres of frame(): the distance to the
// nearest pixel at least r inside, less r.
Grid2f opened_sdf(const Grid2f& sdf, double r) {
  const double px = frame().scale;
  const int w = int(std::ceil(r / px)) + 2;
  Grid2f out(sdf.nu(), sdf.nv(), float(r));
  for (int i = 0; i < sdf.nu(); ++i)
    for (int j = 0; j < sdf.nv(); ++j) {
      double best = 1e300;
      for (int a = std::max(0, i - w); a <= std::min(sdf.nu() - 1, i + w); ++a)
        for (int b = std::max(0, j - w); b <= std::min(sdf.nv() - 1, j + w); ++b)
          if (sdf(a, b) <= -r) best = std::min(best, std::hypot(a - i, b - j) * px);
      out(i, j) = float(std::min(best, 2 * r + w * px) - r);
    }
  return out;
}

TEST(PolygonSketch, WithArcsARoundedOutlineNeverCrossesItself) {
  // Staircase outlines (unions of rectangles) with a bore cut from them, opened by 1.6 voxels: arcs at
  // every convex corner, strips between the bore and an edge a few voxels wide. An arc whose circle
  // cuts into an edge beside it, or the corners of a strip thinner than the simplification's
  // tolerance, make a loop that crosses itself, which no face can be built on: the outline keeps
  // straight edges, or when those cross too, there is no polygon sketch.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(3, 29), size(3, 14);
  int with_arcs = 0;
  for (int shape = 0; shape < 400; ++shape) {
    std::vector<Box2d> boxes;
    const int nb = 1 + shape % 3;
    for (int k = 0; k < nb; ++k) {
      Box2d b;
      const Vec2d lo{pos(rng), pos(rng)};
      b.add(lo);
      b.add({std::min(30.0, lo.x + size(rng)), std::min(30.0, lo.y + size(rng))});
      boxes.push_back(b);
    }
    // The union as an occupancy: each box's rectangle loop rasterized and or-ed into one SDF sign,
    // then a bore cut from it (a disc of radius 5 to 12 about a random point).
    Grid2f sdf;
    for (const Box2d& b : boxes) {
      const Grid2f one = rasterize_sdf(polygon_profile({b.lo, {b.hi.x, b.lo.y}, b.hi, {b.lo.x, b.hi.y}}), frame());
      if (sdf.empty()) sdf = one;
      else
        for (int i = 0; i < sdf.nu(); ++i)
          for (int j = 0; j < sdf.nv(); ++j) sdf(i, j) = std::min(sdf(i, j), one(i, j));
    }
    const Vec2d bc{pos(rng), pos(rng)};
    const double br = 5 + 7 * std::uniform_real_distribution<double>(0, 1)(rng);
    for (int i = 0; i < sdf.nu(); ++i)
      for (int j = 0; j < sdf.nv(); ++j) {
        const Vec2d q{(i + 0.5) * frame().scale, (j + 0.5) * frame().scale};
        sdf(i, j) = std::max(sdf(i, j), float(br - norm(q - bc)));
      }
    PolygonSketchOptions opt;
    opt.arcs = true;
    auto s = polygon_sketch(opened_sdf(sdf, 1.6), frame(), opt, nullptr);
    if (!s) continue;  // nothing inside after the opening, too few corners, or an outline that crosses itself
    with_arcs += !s->arcs.empty();
    auto prof = sketch_profile(*s);
    ASSERT_TRUE(prof) << "shape " << shape;
    EXPECT_FALSE(loop_self_intersects(prof->loops[0], 1e-6)) << "shape " << shape << ": " << s->arcs.size() << " arcs";
  }
  EXPECT_GE(with_arcs, 20);  // most outlines keep their arcs
}

TEST(PolygonSketch, NothingInsideIsAnError) {
  Grid2f empty(128, 128, 1.0f);
  auto s = polygon_sketch(empty, frame(), {}, nullptr);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("polygon sketch"), std::string::npos);
}

TEST(PolygonSketch, RefitMovesThePolygonWithoutChangingItsShape) {
  const std::vector<Vec2d> corners{{4.0, 4.0}, {20.0, 4.0}, {20.0, 9.0}, {9.0, 14.0}, {4.0, 14.0}};
  std::vector<std::pair<std::string, double>> values;
  const ModelSketch ms = traced(corners, values);
  ASSERT_FALSE(ms.sketch.loops.empty());
  // The score wants the same shape 1.5 units to the right.
  std::vector<Vec2d> moved;
  for (const Vec2d& c : corners) moved.push_back(c + Vec2d{1.5, 0});
  const Grid2u8 target = rasterize_mask(polygon_profile(moved), frame());
  PlacedProfileScore score = [&](const Profile& p, Vec2d t, double sc) {
    return mask_iou(rasterize_mask(transform_profile(p, t, sc), frame()), target);
  };
  FitOptions fo;
  fo.max_evaluations = 200;
  auto r = refit_sketch(ms, score, fo);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_GT(r->iou, 0.95);
  EXPECT_NEAR(r->sketch.translation.x, 1.5, 0.3);
  ASSERT_EQ(r->sketch.parameters.size(), values.size());
  for (size_t i = 0; i < values.size(); ++i) EXPECT_DOUBLE_EQ(r->sketch.parameters[i].second, values[i].second);
}

TEST(PolygonSketch, EdgesMoveOntoTheirLinesAndTheDimensionsFollow) {
  // A trapezoid: horizontal bottom and top, slanted sides. The bottom edge goes 0.2 down, the top 0.1
  // up; the slanted sides' corners slide along them, and the sketch stays exactly constrained.
  const std::vector<Vec2d> corners{{4.0, 5.2}, {28.0, 5.2}, {22.0, 20.9}, {10.0, 20.9}};
  std::vector<std::pair<std::string, double>> values;
  const ModelSketch ms = traced(corners, values, {1.0, 2.0});  // placed coordinates: translation + sketch
  ASSERT_FALSE(ms.sketch.loops.empty());
  const Sketch* s = &ms.sketch;
  // The outline's horizontal edges, by their v.
  std::vector<PolygonEdgeMove> moves;
  for (size_t i = 0; i < s->loops[0].curves.size(); ++i) {
    const SketchLine& l = s->line(LineId(s->loops[0].curves[i].index));
    const Vec2d a = s->pos(l.a), b = s->pos(l.b);
    if (std::abs(a.y - b.y) > 1e-9) continue;
    moves.push_back({i, 1, (a.y < 10 ? 5.0 : 21.0) + 2.0});
  }
  ASSERT_EQ(moves.size(), 2u);
  int moved = 0;
  auto r = move_polygon_edges(ms, moves, &moved);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(moved, 2);
  const Sketch& k = r->sketch;
  for (const PolygonEdgeMove& mv : moves) {
    const SketchLine& l = k.line(LineId(k.loops[0].curves[mv.curve].index));
    EXPECT_NEAR(k.pos(l.a).y + 2.0, mv.target, 1e-6);
    EXPECT_NEAR(k.pos(l.b).y + 2.0, mv.target, 1e-6);
  }
  // The sides kept their directions: the bottom corners lie on the original slanted lines.
  const Vec2d bl = corners[0] + (corners[3] - corners[0]) * ((5.0 - 5.2) / (20.9 - 5.2));
  EXPECT_LT(nearest_corner(k, bl), 0.1);
  EXPECT_EQ(r->parameters.size(), values.size());
  Sketch again = k;
  auto rep = solve_sketch(again);
  ASSERT_TRUE(rep);
  EXPECT_TRUE(rep->solved());
  EXPECT_EQ(rep->dof, 0);
  // Not a polygon: an error.
  ModelSketch other = ms;
  other.sketch.family = "rectangle";
  EXPECT_FALSE(move_polygon_edges(other, moves));
}

TEST(PolygonSketch, AnEdgeMovedAcrossAnotherIsRefused) {
  // A U: a slot 4 wide (x 14..18) down to y = 10. Its right wall moved to x = 12 would cross the left
  // wall: no face can be built on that outline, so the move is refused; to x = 17 it is made.
  const std::vector<Vec2d> corners{{4, 4}, {28, 4}, {28, 28}, {18, 28}, {18, 10}, {14, 10}, {14, 28}, {4, 28}};
  std::vector<std::pair<std::string, double>> values;
  const ModelSketch ms = traced(corners, values);
  ASSERT_FALSE(ms.sketch.loops.empty());
  const Sketch& s = ms.sketch;
  size_t wall = s.loops[0].curves.size();
  for (size_t i = 0; i < s.loops[0].curves.size(); ++i) {
    const SketchLine& l = s.line(LineId(s.loops[0].curves[i].index));
    const Vec2d a = s.pos(l.a), b = s.pos(l.b);
    if (std::abs(a.x - b.x) < 1e-9 && std::abs(a.x - 18) < 0.3) wall = i;
  }
  ASSERT_LT(wall, s.loops[0].curves.size());
  auto across = move_polygon_edges(ms, {{wall, 0, 12.0}});
  ASSERT_FALSE(across);
  EXPECT_NE(across.error().message.find("cross itself"), std::string::npos) << across.error().message;
  int moved = 0;
  auto within = move_polygon_edges(ms, {{wall, 0, 17.0}}, &moved);
  ASSERT_TRUE(within) << within.error().message;
  EXPECT_EQ(moved, 1);
}

}  // namespace
}  // namespace prismcad
