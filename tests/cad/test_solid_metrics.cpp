// Exact IoU of two solids (core/cad/solid_metrics.h) against shapes with known answers: two boxes that
// overlap by a known slab, a cylinder inside a box, a shape with itself, disjoint shapes; a CadSolid
// moved by a CanonicalTransform keeps its IoU and scales its volume by scale³. A result whose faces
// lie almost on the truth's (a reconstruction of a turned plate) gives the same IoU however often it
// is scored, and the Booleans leave both solids as they were.
#include <gtest/gtest.h>

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRep_Tool.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Shape.hxx>
#include <gp_Trsf.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <gp_Ax2.hxx>
#include <gp_Dir.hxx>
#include <gp_Pnt.hxx>

#include <cmath>
#include <string>
#include <vector>

#include "core/cad/cad_solid.h"
#include "core/cad/occt_shape.h"
#include "core/cad/solid_metrics.h"
#include "core/model/model_json.h"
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

// ---- a result fitted onto a turned truth ----

/// The tolerances of every vertex, edge and face of `s`, in TopExp::MapShapes order.
std::vector<double> tolerances(const TopoDS_Shape& s) {
  std::vector<double> out;
  TopTools_IndexedMapOfShape v, e, f;
  TopExp::MapShapes(s, TopAbs_VERTEX, v);
  TopExp::MapShapes(s, TopAbs_EDGE, e);
  TopExp::MapShapes(s, TopAbs_FACE, f);
  for (int i = 1; i <= v.Extent(); ++i) out.push_back(BRep_Tool::Tolerance(TopoDS::Vertex(v(i))));
  for (int i = 1; i <= e.Extent(); ++i) out.push_back(BRep_Tool::Tolerance(TopoDS::Edge(e(i))));
  for (int i = 1; i <= f.Extent(); ++i) out.push_back(BRep_Tool::Tolerance(TopoDS::Face(f(i))));
  return out;
}

/// The plate of tests/infer/test_reconstruct_pose.cpp (60 x 40 x 8 mm, two through holes of radius 5)
/// turned as that test turns it (its seed 101: 34.0° about (0.315, 0.037, -0.948), about (25, 20, 10)).
TopoDS_Shape turned_plate() {
  TopoDS_Shape s = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(60, 40, 8)).Shape();
  for (double x : {15.0, 45.0})
    s = BRepAlgoAPI_Cut(s, BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(x, 20, -1), gp_Dir(0, 0, 1)), 5, 10).Shape()).Shape();
  const double q[3][3] = {{0.84594141100070774, 0.53239493354841749, -0.030639254007035741},
                          {-0.52845733126252048, 0.82920679703186506, -0.1820684947788879},
                          {-0.071526066500446614, 0.17021081777645999, 0.98280837365319718}};
  const double c[3] = {25, 20, 10};
  double t[3];
  for (int r = 0; r < 3; ++r) t[r] = c[r] - (q[r][0] * c[0] + q[r][1] * c[1] + q[r][2] * c[2]);
  gp_Trsf tr;
  tr.SetValues(q[0][0], q[0][1], q[0][2], t[0], q[1][0], q[1][1], q[1][2], t[1], q[2][0], q[2][1], q[2][2], t[2]);
  return BRepBuilderAPI_Transform(s, tr, /*Copy=*/true).Shape();
}

/// The exact IoU of a result whose faces lie within a hair of the truth's does not depend on what was
/// scored before: the turned plate's reconstruction from its STL (tests/data/cad_model, the model the
/// pose test's pipeline makes with the fine input) against the turned plate. Its first Booleans fail
/// (coincident faces) and the fuzzy retry scores it; OCCT's Booleans used to raise the tolerances of
/// both arguments' vertices and edges in place, so that retry, and every later score of the same
/// truth, ran on other shapes than the ones given: the first score failed, a later one succeeded.
TEST(ExactIou, NearlyCoincidentResultScoresTheSameEveryTimeAndLeavesBothSolidsAsTheyWere) {
  auto model = read_model_file(std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/cad_model/turned_plate_result.json");
  ASSERT_TRUE(model) << model.error().message;
  auto built = build_solid(*model);
  ASSERT_TRUE(built) << built.error().message;
  ASSERT_TRUE(built->validity().valid) << built->validity().failed_check;
  const TopoDS_Shape truth_shape = turned_plate();
  const TopoDS_Shape ours_shape = cad_shape(*built);
  const std::vector<double> truth_tol = tolerances(truth_shape), ours_tol = tolerances(ours_shape);
  const ReferenceSolid truth = make_reference_solid(truth_shape), ours = make_reference_solid(ours_shape);

  // Scored three times: each the same, the first included.
  std::vector<Expected<ExactIouResult>> scores;
  for (int i = 0; i < 3; ++i) scores.push_back(exact_iou(ours, truth));
  for (size_t i = 0; i < scores.size(); ++i) EXPECT_TRUE(scores[i]) << "score " << i << ": " << scores[i].error().message;
  // Both solids are as they were: no tolerance of a vertex, edge or face was raised.
  EXPECT_EQ(tolerances(truth_shape), truth_tol);
  EXPECT_EQ(tolerances(ours_shape), ours_tol);
  ASSERT_TRUE(scores[0]);
  // A plate of the truth's size and holes, faces within a hair: the IoU is high and the first attempt
  // needed the retry.
  EXPECT_GT(scores[0]->iou, 0.99);
  EXPECT_LT(scores[0]->iou, 1.0);
  EXPECT_TRUE(scores[0]->retried);
  for (size_t i = 1; i < scores.size(); ++i) {
    if (!scores[i]) continue;
    EXPECT_EQ(scores[i]->iou, scores[0]->iou) << "score " << i;
    EXPECT_EQ(scores[i]->v_common, scores[0]->v_common) << "score " << i;
    EXPECT_EQ(scores[i]->v_fuse, scores[0]->v_fuse) << "score " << i;
    EXPECT_EQ(scores[i]->retried, scores[0]->retried) << "score " << i;
  }
  // Fresh copies of both score the same.
  auto rebuilt = build_solid(*model);
  ASSERT_TRUE(rebuilt) << rebuilt.error().message;
  auto fresh = exact_iou(make_reference_solid(cad_shape(*rebuilt)), make_reference_solid(turned_plate()));
  ASSERT_TRUE(fresh) << fresh.error().message;
  EXPECT_EQ(fresh->iou, scores[0]->iou);
}

}  // namespace
}  // namespace prismcad
