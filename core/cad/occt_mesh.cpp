#include "core/cad/occt_mesh.h"

#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepBndLib.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <Poly_Triangulation.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace prismcad {

namespace {

/// The faces of `shape` BRepMesh left without triangles, and the smallest of their bounding-box diagonals.
int untriangulated_faces(const TopoDS_Shape& shape, double& smallest) {
  int n = 0;
  smallest = std::numeric_limits<double>::infinity();
  for (TopExp_Explorer e(shape, TopAbs_FACE); e.More(); e.Next()) {
    const TopoDS_Face& face = TopoDS::Face(e.Current());
    TopLoc_Location loc;
    const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, loc);
    if (!tri.IsNull() && tri->NbTriangles() > 0) continue;
    ++n;
    Bnd_Box box;
    BRepBndLib::Add(face, box, /*useTriangulation=*/false);
    if (!box.IsVoid()) smallest = std::min(smallest, std::sqrt(box.SquareExtent()));
  }
  return n;
}

}  // namespace

Expected<ShapeMesh> mesh_shape(const TopoDS_Shape& shape, double linear_deflection, double angular_deflection,
                               bool parallel, double weld_tolerance) {
  BRepMesh_IncrementalMesh mesher(shape, linear_deflection, /*isRelative=*/false, angular_deflection, parallel);
  if (!mesher.IsDone()) return Error(ErrorKind::Geometry, "triangulation (BRepMesh) failed");
  // A face much smaller than the deflection (a sliver between an edge and a nearly coincident arc) can
  // be left without triangles: its curved edge is discretized by its end points alone. The whole shape
  // is meshed again at a deflection of that face's size, so shared edges stay shared and a closed solid
  // still gives a closed mesh; no finer than a thousandth of the requested deflection.
  double deflection = linear_deflection, smallest = 0;
  for (int retry = 0; retry < 3 && untriangulated_faces(shape, smallest) > 0 && std::isfinite(smallest); ++retry) {
    const double finer = std::max(linear_deflection * 1e-3, std::min(deflection, smallest) / 20);
    if (!(finer < deflection)) break;
    deflection = finer;
    BRepTools::Clean(shape);
    BRepMesh_IncrementalMesh again(shape, deflection, /*isRelative=*/false, angular_deflection, parallel);
    if (!again.IsDone()) return Error(ErrorKind::Geometry, "triangulation (BRepMesh) failed");
  }
  ShapeMesh out;
  for (TopExp_Explorer e(shape, TopAbs_FACE); e.More(); e.Next()) {
    const TopoDS_Face& face = TopoDS::Face(e.Current());
    ++out.faces;
    TopLoc_Location loc;
    const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, loc);
    if (tri.IsNull() || tri->NbTriangles() == 0) {
      ++out.untriangulated;
      continue;
    }
    const gp_Trsf trsf = loc.Transformation();
    const int base = int(out.mesh.vertices.size());
    for (int i = 1; i <= tri->NbNodes(); ++i) {
      const gp_Pnt p = tri->Node(i).Transformed(trsf);
      out.mesh.vertices.push_back({p.X(), p.Y(), p.Z()});
    }
    const bool reversed = face.Orientation() == TopAbs_REVERSED;
    for (int i = 1; i <= tri->NbTriangles(); ++i) {
      int a, b, c;
      tri->Triangle(i).Get(a, b, c);
      if (reversed) std::swap(b, c);
      out.mesh.triangles.push_back({base + a - 1, base + b - 1, base + c - 1});
    }
  }
  if (out.mesh.triangles.empty()) return Error(ErrorKind::Geometry, "triangulation produced no triangles");
  weld_vertices(out.mesh, weld_tolerance);
  return out;
}

}  // namespace prismcad
