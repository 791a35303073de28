// Exact IoU of two solids (core/cad/solid_metrics.h) against shapes with known answers: two boxes that
// overlap by a known slab, a cylinder inside a box, a shape with itself, disjoint shapes; a CadSolid
// moved by a CanonicalTransform keeps its IoU and scales its volume by scale³.
#include <gtest/gtest.h>

#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <gp_Ax2.hxx>
#include <gp_Dir.hxx>
#include <gp_Pnt.hxx>

#include <cmath>

#include "core/cad/cad_solid.h"
#include "core/cad/occt_shape.h"
#include "core/cad/solid_metrics.h"
#include "tests/model/model_fixtures.h"

namespace prismcad {
namespace {

ReferenceSolid box(double x0, double y0, double z0, double x1, double y1, double z1) {
  return make_reference_solid(BRepPrimAPI_MakeBox(gp_Pnt(x0, y0, z0), gp_Pnt(x1, y1, z1)).Shape());
}

ReferenceSolid cylinder(double cx, double cy, double z0, double r, double h) {
  return make_reference_solid(BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(cx, cy, z0), gp_Dir(0, 0, 1)), r, h).Shape());
}

TEST(ExactIou, TwoOffsetBoxesGiveTheAnalyticIou) {
  // [0,2]x[0,3]x[0,4] and the same moved by 0.5 in x and 1 in y: common 1.5 x 2 x 4 = 12, union 24 + 24 - 12.
  const ReferenceSolid a = box(0, 0, 0, 2, 3, 4), b = box(0.5, 1, 0, 2.5, 4, 4);
  auto r = exact_iou(a, b);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_NEAR(r->v_a, 24.0, 1e-9);
  EXPECT_NEAR(r->v_common, 12.0, 1e-9);
  EXPECT_NEAR(r->v_fuse, 36.0, 1e-9);
  EXPECT_NEAR(r->iou, 12.0 / 36.0, 1e-9);
  auto swapped = exact_iou(b, a);
  ASSERT_TRUE(swapped);
  EXPECT_NEAR(swapped->iou, r->iou, 1e-12);
}

TEST(ExactIou, CylinderInABoxIsTheCylindersShareOfTheBox) {
  // r = 1.5, h = 2 inside [0,4]x[0,4]x[0,2]: IoU = pi r² h / 32.
  const ReferenceSolid c = cylinder(2, 2, 0, 1.5, 2), b = box(0, 0, 0, 4, 4, 2);
  auto r = exact_iou(c, b);
  ASSERT_TRUE(r) << r.error().message;
  const double vc = M_PI * 1.5 * 1.5 * 2;
  EXPECT_NEAR(r->v_common, vc, 1e-6 * vc);
  EXPECT_NEAR(r->v_fuse, 32.0, 1e-6 * 32);
  EXPECT_NEAR(r->iou, vc / 32.0, 1e-6);
}

TEST(ExactIou, IdenticalShapesGiveOneAndDisjointShapesZero) {
  const ReferenceSolid c = cylinder(0, 0, 0, 3, 5);
  auto same = exact_iou(c, c);
  ASSERT_TRUE(same) << same.error().message;
  EXPECT_NEAR(same->iou, 1.0, 1e-9);
  auto apart = exact_iou(box(0, 0, 0, 1, 1, 1), box(5, 5, 5, 6, 6, 6));
  ASSERT_TRUE(apart) << apart.error().message;
  EXPECT_EQ(apart->v_common, 0.0);
  EXPECT_NEAR(apart->iou, 0.0, 1e-12);
  EXPECT_NEAR(apart->v_fuse, 2.0, 1e-9);
}

TEST(ExactIou, MissingSolidIsAnErrorNotACrash) {
  auto r = exact_iou(ReferenceSolid(), box(0, 0, 0, 1, 1, 1));
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("missing"), std::string::npos) << r.error().message;
}

TEST(ExactIou, CadSolidMovedByItsTransformKeepsItsIou) {
  double volume = 0;
  auto solid = build_solid(fixtures::plate_with_hole(&volume));
  ASSERT_TRUE(solid) << solid.error().message;
  auto as_is = reference_solid(*solid);
  ASSERT_TRUE(as_is) << as_is.error().message;
  EXPECT_NEAR(as_is->volume(), solid->volume(), 1e-9 * solid->volume());
  const CanonicalTransform t{{5.0, -3.0, 2.0}, 0.37};
  auto moved = reference_solid(*solid, t);
  ASSERT_TRUE(moved) << moved.error().message;
  EXPECT_NEAR(moved->volume(), solid->volume() * 0.37 * 0.37 * 0.37, 1e-6 * moved->volume());
  // x' = offset + scale * x for the bounding box corners.
  const Box3d b0 = solid->bounds(), b1 = moved->bounds();
  EXPECT_NEAR(b1.lo.x, t.to_world(b0.lo).x, 1e-3);
  EXPECT_NEAR(b1.hi.z, t.to_world(b0.hi).z, 1e-3);
  auto self = exact_iou(*moved, *moved);
  ASSERT_TRUE(self) << self.error().message;
  EXPECT_NEAR(self->iou, 1.0, 1e-9);
  // The unmoved solid and the moved one barely overlap: a frame mismatch shows as a low IoU.
  auto mismatch = exact_iou(*as_is, *moved);
  ASSERT_TRUE(mismatch) << mismatch.error().message;
  EXPECT_LT(mismatch->iou, 0.5);
  EXPECT_FALSE(reference_solid(*solid, CanonicalTransform{{0, 0, 0}, 0.0}));
}

}  // namespace
}  // namespace prismcad
