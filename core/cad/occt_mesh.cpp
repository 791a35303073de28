#include "core/cad/occt_mesh.h"

#include <BRepMesh_IncrementalMesh.hxx>
#include <BRep_Tool.hxx>
#include <Poly_Triangulation.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>

#include <utility>

namespace prismcad {

Expected<ShapeMesh> mesh_shape(const TopoDS_Shape& shape, double linear_deflection, double angular_deflection,
                               bool parallel, double weld_tolerance) {
  BRepMesh_IncrementalMesh mesher(shape, linear_deflection, /*isRelative=*/false, angular_deflection, parallel);
  if (!mesher.IsDone()) return Error(ErrorKind::Geometry, "triangulation (BRepMesh) failed");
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
