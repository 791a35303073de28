#pragma once
// Adapter-internal: the triangulation of an OCCT shape into a TriMesh, shared by STEP reading, imported
// sequences and CAD export. BRepMesh_IncrementalMesh meshes every face; each face's triangles are
// collected with its location applied and flipped when the face is TopAbs_REVERSED, so triangles face
// out of the solid; faces are meshed separately, so coincident boundary nodes are welded. Includes OCCT
// types: for core/cad .cpp files only.

#include <TopoDS_Shape.hxx>

#include "core/common/expected.h"
#include "core/mesh/tri_mesh.h"

namespace prismcad {

struct ShapeMesh {
  TriMesh mesh;            ///< welded triangles, facing outward
  int faces = 0;           ///< faces of the shape
  int untriangulated = 0;  ///< faces BRepMesh left without triangles
};

/// Triangulates `shape` with an absolute linear deflection and an angular deflection (radians), then
/// welds vertices closer than `weld_tolerance`. Faces BRepMesh leaves without triangles (a sliver far
/// below the deflection) make it mesh the whole shape again, up to three times, at a twentieth of the
/// smallest such face's size (no finer than a thousandth of the deflection); those still left are
/// counted in `untriangulated`. Error (Geometry) when BRepMesh fails or no face got a
/// triangle. May throw Standard_Failure: callers catch it at their entry point.
Expected<ShapeMesh> mesh_shape(const TopoDS_Shape& shape, double linear_deflection, double angular_deflection,
                               bool parallel, double weld_tolerance);

}  // namespace prismcad
