// Sharp corners rounded onto the input's round faces (core/infer/corner_fillets.h): a rectangle's corners
// take the fillets of the faces that touch both of its edges, with one radius dimension, its width and
// height still its own and the sketch exactly constrained as before; a rectangular hole's corners take
// concave faces; faces that do not touch both edges, bend the other way or go all the way round are no
// fillets; and fine_refine rounds a plate's corners from its exact cylinders.
#include <gtest/gtest.h>

#include <cmath>

#include "core/infer/compose_sketch.h"
#include "core/infer/corner_fillets.h"
#include "core/infer/fine_refine.h"
#include "core/sketch/geometry.h"
#include "core/sketch/solver.h"
#include "tests/infer/fine_cells.h"
#include "tests/model/model_fixtures.h"

using namespace prismcad;
namespace fx = prismcad::fixtures;

namespace {

// A rectangle 20 x 12 (sketch units) at scale 0.5 with its lower-left corner at (10, 10): the placed box
// [10, 20] x [10, 16].
ModelSketch plate() { return fx::at_corner(fx::sketch("rectangle", {{"width", 20}, {"height", 12}}, {0, 0}, 0.5), 10, 10); }

// The four quarter cylinders of radius r (placed) in the corners of the box [lo, hi], bending `bend`.
std::vector<PolygonFace> corner_faces(Vec2d lo, Vec2d hi, double r, int bend) {
  const double in = bend > 0 ? r : -r;  // convex: centres inside the box; concave: outside
  std::vector<PolygonFace> f;
  for (Vec2d c : {Vec2d{lo.x + in, lo.y + in}, Vec2d{hi.x - in, lo.y + in}, Vec2d{hi.x - in, hi.y - in}, Vec2d{lo.x + in, hi.y - in}})
    f.push_back({c, r, 0.5 * M_PI, bend});
  return f;
}

int dof(const Sketch& s) {
  Sketch copy = s;
  auto r = solve_sketch(copy);
  EXPECT_TRUE(r && r->solved());
  return r ? r->dof : -1;
}

int count(const Sketch& s, ConstraintKind k) {
  int n = 0;
  for (const Constraint& c : s.constraints) n += c.kind == k;
  return n;
}

double dimension(const ModelSketch& s, const std::string& name) {
  for (const auto& [n, v] : s.parameters)
    if (n == name) return v;
  ADD_FAILURE() << "no dimension " << name;
  return 0;
}

}  // namespace

TEST(CornerFillets, ARectanglesCornersTakeTheFilletsOfTheFacesThatTouchBothEdges) {
  const ModelSketch s = plate();
  const double r = 1.0;
  const std::vector<PolygonFace> faces = corner_faces({10, 10}, {20, 16}, r, 1);
  const std::vector<CornerFillet> f = corner_fillets_of(s, faces, 0.25);
  ASSERT_EQ(f.size(), 4u);
  for (const CornerFillet& c : f) EXPECT_DOUBLE_EQ(c.radius, r);
  int made = 0;
  auto out = fillet_corners(s, f, 0.02, &made);
  ASSERT_TRUE(out) << out.error().message;
  EXPECT_EQ(made, 4);
  EXPECT_EQ(out->template_name, "rectangle");
  EXPECT_EQ(dof(out->sketch), dof(s.sketch));
  // One radius dimension drives the four corners; width and height are still the rectangle's.
  EXPECT_NEAR(dimension(*out, "fillet_radius"), r / 0.5, 1e-9);
  EXPECT_NEAR(dimension(*out, "width"), 20, 1e-9);
  EXPECT_NEAR(dimension(*out, "height"), 12, 1e-9);
  EXPECT_EQ(count(out->sketch, ConstraintKind::EqualRadius), 3);
  EXPECT_EQ(count(out->sketch, ConstraintKind::Tangent), 8);
  // The placed outline: four arcs on the faces' circles, the box unchanged.
  const Profile p = out->placed_profile();
  ASSERT_EQ(p.loops.size(), 1u);
  ASSERT_EQ(p.loops[0].size(), 8u);
  int arcs = 0;
  for (const Curve2& c : p.loops[0]) {
    if (c.kind != CurveKind::Arc) continue;
    ++arcs;
    EXPECT_NEAR(c.radius, r, 1e-6);
    double best = 1e9;
    for (const PolygonFace& face : faces) best = std::min(best, norm(face.centre - c.center));
    EXPECT_NEAR(best, 0.0, 1e-6);
  }
  EXPECT_EQ(arcs, 4);
  const Box2d b = profile_bounds(p);
  EXPECT_NEAR(b.lo.x, 10, 1e-6);
  EXPECT_NEAR(b.hi.x, 20, 1e-6);
  EXPECT_NEAR(b.hi.y, 16, 1e-6);
  // A designer's edit: the width still moves the right edge, the corners stay round.
  Sketch edited = out->sketch;
  ASSERT_TRUE(edited.set_dimension("width", 24));
  ASSERT_TRUE(edited.set_dimension("fillet_radius", 3));
  auto solved = solve_sketch(edited);
  ASSERT_TRUE(solved && solved->solved());
  auto prof = sketch_profile(edited);
  ASSERT_TRUE(prof);
  EXPECT_NEAR(profile_bounds(*prof).size().x, 24, 1e-6);
  for (const Curve2& c : prof->loops[0])
    if (c.kind == CurveKind::Arc) EXPECT_NEAR(c.radius, 3, 1e-6);
}

TEST(CornerFillets, FacesThatDoNotRoundTheCornerAreNoFillets) {
  const ModelSketch s = plate();
  // Half a voxel off both edges (the tolerance is a quarter, a tenth of the radius).
  std::vector<PolygonFace> off = corner_faces({10, 10}, {20, 16}, 1.0, 1);
  for (PolygonFace& f : off) f.centre = f.centre + Vec2d{0.5, 0.5};
  EXPECT_TRUE(corner_fillets_of(s, off, 0.25).empty());
  // Within the tolerance (0.2 off both edges) they are the corners' fillets, at their radius.
  std::vector<PolygonFace> near = corner_faces({10, 10}, {20, 16}, 1.0, 1);
  near[0].centre = near[0].centre + Vec2d{0.2, 0.2};
  const std::vector<CornerFillet> f = corner_fillets_of(s, near, 0.25);
  ASSERT_EQ(f.size(), 4u);
  for (const CornerFillet& c : f) EXPECT_DOUBLE_EQ(c.radius, 1.0);
  // Bending the other way (a concave face at a convex corner).
  EXPECT_TRUE(corner_fillets_of(s, corner_faces({10, 10}, {20, 16}, 1.0, -1), 0.25).empty());
  // A whole cylinder in the corner, touching both edges: a boss, not a fillet.
  std::vector<PolygonFace> boss = corner_faces({10, 10}, {20, 16}, 1.0, 1);
  for (PolygonFace& f : boss) f.turn = 2 * M_PI;
  EXPECT_TRUE(corner_fillets_of(s, boss, 0.25).empty());
  // Fillets too large for the sides (radius 4 on sides 6 long): each side holds one, so of the four
  // corners two are rounded (the lower left and the upper right, taken from the last corner back).
  std::vector<CornerFillet> big{{0, 0, 4.0}, {0, 1, 4.0}, {0, 2, 4.0}, {0, 3, 4.0}};
  int made = -1;
  auto r = fillet_corners(s, big, 0.02, &made);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(made, 2);
  EXPECT_EQ(dof(r->sketch), dof(s.sketch));
  EXPECT_EQ(r->profile.loops[0].size(), 6u);
  // Nothing to round is an error, not an unchanged copy.
  EXPECT_FALSE(fillet_corners(s, {}, 0.02, &made));
  EXPECT_EQ(made, 0);
}

TEST(CornerFillets, AHolesCornersTakeConcaveFacesAndItsOffsetsStay) {
  // A rectangular hole 8 x 4 (placed) merged into the plate: its corners are concave for the plate's
  // region, so the faces that round them bend the other way, their centres inside the hole.
  const ModelSketch outer = fx::at_corner(fx::sketch("rectangle", {{"width", 40}, {"height", 24}}, {0, 0}, 0.5), 10, 10);
  const ModelSketch hole = fx::at_corner(fx::sketch("rectangle", {{"width", 16}, {"height", 8}}, {0, 0}, 0.5), 16, 14);
  auto merged = merge_hole_sketch(outer, hole, "hole1_");
  ASSERT_TRUE(merged) << merged.error().message;
  const std::vector<PolygonFace> faces = corner_faces({16, 14}, {24, 18}, 0.75, 1);
  std::vector<PolygonFace> concave = faces;
  for (PolygonFace& f : concave) f.bend = -1;
  // Convex faces there round nothing (the hole's corners are not convex); concave ones round its four.
  EXPECT_TRUE(corner_fillets_of(*merged, faces, 0.25).empty());
  const std::vector<CornerFillet> f = corner_fillets_of(*merged, concave, 0.25);
  ASSERT_EQ(f.size(), 4u);
  for (const CornerFillet& c : f) EXPECT_EQ(c.loop, 1u);
  int made = 0;
  auto out = fillet_corners(*merged, f, 0.02, &made);
  ASSERT_TRUE(out) << out.error().message;
  EXPECT_EQ(made, 4);
  EXPECT_EQ(dof(out->sketch), dof(merged->sketch));
  EXPECT_NEAR(dimension(*out, "hole1_width"), 16, 1e-9);
  EXPECT_NEAR(dimension(*out, "fillet_radius"), 0.75 / 0.5, 1e-9);
  const Profile p = out->placed_profile();
  ASSERT_EQ(p.loops.size(), 2u);
  EXPECT_EQ(p.loops[0].size(), 4u);  // the outline keeps its sharp corners
  ASSERT_EQ(p.loops[1].size(), 8u);
  const Box2d hb = profile_bounds(Profile{{p.loops[1]}});
  EXPECT_NEAR(hb.lo.x, 16, 1e-6);
  EXPECT_NEAR(hb.hi.y, 18, 1e-6);
  // The plate's area less the rounded hole's: 20 * 12 - (8 * 4 - (4 - pi) * 0.75²).
  EXPECT_NEAR(profile_area(p), 240 - (32 - (4 - M_PI) * 0.5625), 1e-6);
}

TEST(CornerFillets, CornersBetweenAnArcAndAnEdgeTakeFilletsTangentToBoth) {
  // A half disc of diameter 20 (sketch units, scale 0.5): its two sharp corners lie between the flat
  // and the arc. Faces of radius 0.75 (placed) inside both corners, touching the flat and the arc's
  // circle from inside, are their fillets: each tangent to the flat and to the arc, the arc's centre
  // and radius as they were, the corner a construction point on the arc's circle.
  const ModelSketch s = fx::at_corner(fx::sketch("half_disc", {{"diameter", 20}}, {0, 0}, 0.5), 10, 10);
  const Profile p0 = s.placed_profile();
  ASSERT_EQ(p0.loops.size(), 1u);
  Vec2d o, a, b;
  double big = 0;
  for (const Curve2& c : p0.loops[0]) {
    if (c.kind == CurveKind::Arc) o = c.center, big = c.radius;
    if (c.kind == CurveKind::Line) a = c.a, b = c.b;
  }
  ASSERT_NEAR(big, 5.0, 1e-6);
  const Vec2d t = (b - a) / norm(b - a);
  // The flat's normal towards the disc: the side of the line the region lies on.
  const Box2d box = profile_bounds(p0);
  const Vec2d mid = (box.lo + box.hi) * 0.5;
  Vec2d in{-t.y, t.x};
  if (dot(in, mid - a) < 0) in = in * -1.0;
  const double r = 0.75, along = std::sqrt((big - r) * (big - r) - r * r);
  std::vector<PolygonFace> faces;
  for (double sgn : {-1.0, 1.0}) {
    const Vec2d c = o + in * r + t * (sgn * along);
    const Vec2d u = (c - o) / norm(c - o);
    faces.push_back({c, r, std::acos(std::clamp(dot(in * -1.0, u), -1.0, 1.0)), 1});
  }
  const std::vector<CornerFillet> f = corner_fillets_of(s, faces, 0.25);
  ASSERT_EQ(f.size(), 2u);
  int made = 0;
  auto out = fillet_corners(s, f, 0.02, &made);
  ASSERT_TRUE(out) << out.error().message;
  EXPECT_EQ(made, 2);
  EXPECT_EQ(dof(out->sketch), dof(s.sketch));
  EXPECT_EQ(count(out->sketch, ConstraintKind::Tangent), 4);
  EXPECT_EQ(count(out->sketch, ConstraintKind::PointOnCircle), 2);
  EXPECT_EQ(count(out->sketch, ConstraintKind::EqualRadius), 1);
  EXPECT_NEAR(dimension(*out, "fillet_radius"), r / 0.5, 1e-9);
  EXPECT_NEAR(dimension(*out, "diameter"), 20, 1e-9);
  const Profile p = out->placed_profile();
  ASSERT_EQ(p.loops[0].size(), 4u);
  int fillets = 0;
  for (const Curve2& c : p.loops[0]) {
    if (c.kind != CurveKind::Arc) continue;
    if (std::abs(c.radius - big) < 1e-6) {
      EXPECT_LT(norm(c.center - o), 1e-6);  // the arc did not move
      continue;
    }
    ++fillets;
    EXPECT_NEAR(c.radius, r, 1e-6);
    EXPECT_NEAR(norm(c.center - o), big - r, 1e-6);                // inside the arc's circle, touching it
    EXPECT_NEAR(std::abs(cross(t, c.center - a)), r, 1e-6);        // r from the flat
    EXPECT_LT(std::min(norm(c.center - faces[0].centre), norm(c.center - faces[1].centre)), 1e-6);
  }
  EXPECT_EQ(fillets, 2);
  // A designer's edit: a larger diameter keeps both fillets round and tangent.
  Sketch edited = out->sketch;
  ASSERT_TRUE(edited.set_dimension("diameter", 24));
  auto solved = solve_sketch(edited);
  ASSERT_TRUE(solved && solved->solved());
  auto pe = sketch_profile(edited);
  ASSERT_TRUE(pe);
  double big_e = 0;
  Vec2d o_e;
  for (const Curve2& c : pe->loops[0])
    if (c.kind == CurveKind::Arc && c.radius > big_e) big_e = c.radius, o_e = c.center;
  EXPECT_NEAR(big_e, 12, 1e-6);
  for (const Curve2& c : pe->loops[0])
    if (c.kind == CurveKind::Arc && c.radius < big_e - 1e-6) {
      EXPECT_NEAR(c.radius, r / 0.5, 1e-6);
      EXPECT_NEAR(norm(c.center - o_e), big_e - r / 0.5, 1e-6);
    }
  // Faces off the arc's circle by a voxel are no fillets of these corners.
  std::vector<PolygonFace> off = faces;
  for (PolygonFace& face : off) face.centre = face.centre + in * 1.0;
  EXPECT_TRUE(corner_fillets_of(s, off, 0.25).empty());
}

TEST(CornerFillets, FineRefineRoundsAPlatesCornersFromItsExactCylinders) {
  // A plate [12, 52] x [17, 41] x [10, 20] with corners rounded by 1.5 voxels, at n = 128, its exact
  // faces and corner cylinders given as a mesh input gives them; the model is a sharp rectangle there.
  const double x0 = 12, x1 = 52, y0 = 17, y1 = 41, z0 = 10, z1 = 20, r = 1.5;
  auto inside = [&](double x, double y, double z) {
    if (x < x0 || x > x1 || y < y0 || y > y1 || z < z0 || z > z1) return false;
    const double cx = std::clamp(x, x0 + r, x1 - r), cy = std::clamp(y, y0 + r, y1 - r);
    return std::hypot(x - cx, y - cy) <= r;
  };
  FineOccupancy fine = test::fine_cells(128, inside);
  const double sx = (x1 - x0) * (z1 - z0), sy = (y1 - y0) * (z1 - z0), top = (x1 - x0) * (y1 - y0);
  fine.faces[0] = {{x0, -1, sx}, {x1, 1, sx}};
  fine.faces[1] = {{y0, -1, sy}, {y1, 1, sy}};
  fine.faces[2] = {{z0, -1, top}, {z1, 1, top}};
  for (Vec2d c : {Vec2d{x0 + r, y0 + r}, Vec2d{x1 - r, y0 + r}, Vec2d{x1 - r, y1 - r}, Vec2d{x0 + r, y1 - r}})
    fine.cylinders[2].push_back({c.x, c.y, r, 1, z0, z1, 0.5 * M_PI, 0.5 * M_PI * r * (z1 - z0)});
  ParametricModel m;
  m.recipe = 0;
  m.extrusions.push_back(fx::extrusion(Axis::Z, BoolOp::New, z0, z1,
                                       {fx::at_corner(fx::sketch("rectangle", {{"width", 40}, {"height", 24}}), x0, y0)}));
  ParametricModel sharp = m;
  auto rep = fine_refine(m, fine);
  ASSERT_TRUE(rep) << rep.error().message;
  EXPECT_EQ(rep->corner_fillets, 4);
  const ModelSketch& s = m.extrusions[0].sketches[0];
  EXPECT_NEAR(dimension(s, "fillet_radius") * s.scale, r, 1e-6);
  // Off, the corners stay sharp and the fine IoU is lower.
  FineRefineOptions off;
  off.exact_corner_fillets = false;
  auto rep0 = fine_refine(sharp, fine, off);
  ASSERT_TRUE(rep0);
  EXPECT_EQ(rep0->corner_fillets, 0);
  EXPECT_EQ(sharp.extrusions[0].sketches[0].profile.loops[0].size(), 4u);
  EXPECT_GT(rep->iou_after, rep0->iou_after);
}
