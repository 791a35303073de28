// Triangulation of built solids (core/cad/cad_export.h tessellate): a valid solid always gives a
// surface. A face far smaller than the linear deflection, here a sliver between a straight edge and an
// elliptic arc that bulges a few hundred-thousandths of the part out of it (such faces come from cuts
// whose outline nearly touches another's), is left without triangles by BRepMesh at the part's
// deflection: the arc is discretized by its end points alone. The shape is meshed again at a
// deflection of that face's size, and the mesh stays closed with the solid's volume.
#include <gtest/gtest.h>

#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <GC_MakeArcOfEllipse.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS_Shape.hxx>
#include <gp_Ax2.hxx>
#include <gp_Dir.hxx>
#include <gp_Elips.hxx>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>

#include <cmath>

#include "core/cad/cad_export.h"
#include "core/cad/cad_solid.h"
#include "core/cad/occt_shape.h"
#include "core/mesh/tri_mesh.h"

namespace prismcad {
namespace {

/// A 150 × 20 × 10 box with a sliver prism on its x = 150 side, through the box's height. The sliver's
/// section is bounded by a chord 0.15 long on that side and the arc of an ellipse (semi-axes 40 and 20)
/// around the end of its minor axis, 3.5e-5 out of the chord. Its faces stay faces of their own; its
/// ends are about 4e-6 in area.
TopoDS_Shape box_with_sliver() {
  const double a = 40, b = 20, half_angle = 0.001875;
  const gp_Elips ellipse(gp_Ax2(gp_Pnt(150 - b * std::cos(half_angle), 5.075, 0), gp_Dir(0, 0, 1), gp_Dir(0, 1, 0)),
                         a, b);
  Handle(Geom_TrimmedCurve) arc = GC_MakeArcOfEllipse(ellipse, M_PI / 2 - half_angle, M_PI / 2 + half_angle, true).Value();
  BRepBuilderAPI_MakeWire wire(BRepBuilderAPI_MakeEdge(arc->EndPoint(), arc->StartPoint()).Edge(),
                               BRepBuilderAPI_MakeEdge(arc).Edge());
  const TopoDS_Shape sliver =
      BRepPrimAPI_MakePrism(BRepBuilderAPI_MakeFace(wire.Wire()).Face(), gp_Vec(0, 0, 10)).Shape();
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(150, 20, 10)).Shape();
  return BRepAlgoAPI_Fuse(box, sliver).Shape();
}

TEST(Tessellate, AFaceBelowTheDeflectionIsMeshedAtItsOwnSizeAndTheMeshStaysClosed) {
  const CadSolid solid = make_cad_solid(box_with_sliver());
  ASSERT_TRUE(solid.validity().valid) << solid.validity().failed_check;
  int faces = 0;
  for (TopExp_Explorer e(cad_shape(solid), TopAbs_FACE); e.More(); e.Next()) ++faces;
  ASSERT_GT(faces, 6) << "the sliver's faces are faces of their own";
  Expected<TriMesh> mesh = tessellate(solid);  // the default deflection: 0.15 here, over 4,000 times the bulge
  ASSERT_TRUE(mesh) << mesh.error().message;
  const EdgeReport er = edge_report(*mesh);
  EXPECT_TRUE(er.closed()) << er.summary();
  EXPECT_NEAR(signed_volume(*mesh), solid.volume(), 1e-6 * solid.volume());
}

}  // namespace
}  // namespace prismcad
