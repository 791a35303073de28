// Marching cubes through vtkFlyingEdges3D. See marching_cubes.h.

#include "core/mesh/marching_cubes.h"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <cmath>
#include <string>

namespace prismcad {

Expected<TriMesh> marching_cubes(const Grid3f& grid, const MarchingCubesOptions& opts) {
  const int nx = grid.nx(), ny = grid.ny(), nz = grid.nz();
  if (grid.empty()) return Error(ErrorKind::InvalidValue, "marching cubes: the grid is empty");
  if (nx < 2 || ny < 2 || nz < 2)
    return Error(ErrorKind::InvalidValue, "marching cubes: grid " + std::to_string(nx) + "x" + std::to_string(ny) +
                                              "x" + std::to_string(nz) + " needs at least 2 samples per axis");
  if (!std::isfinite(opts.iso)) return Error(ErrorKind::InvalidValue, "marching cubes: iso value is not finite");

  // Grid3 is C order with axis 0 = x (k fastest); vtkImageData is x fastest: transpose while copying.
  vtkNew<vtkImageData> image;
  image->SetDimensions(nx, ny, nz);
  const Vec3d& sp = grid.spacing();
  const Vec3d& o = grid.origin();
  image->SetSpacing(sp.x, sp.y, sp.z);
  image->SetOrigin(o.x + 0.5 * sp.x, o.y + 0.5 * sp.y, o.z + 0.5 * sp.z);  // VTK origin = first sample
  vtkNew<vtkFloatArray> scalars;
  scalars->SetName("sdf");
  scalars->SetNumberOfComponents(1);
  scalars->SetNumberOfTuples(vtkIdType(grid.size()));
  float* dst = scalars->GetPointer(0);
  const float* src = grid.data();
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const float* row = src + grid.index(i, j, 0);
      for (int k = 0; k < nz; ++k) {
        const float v = row[k];
        if (!std::isfinite(v))
          return Error(ErrorKind::InvalidValue, "marching cubes: non-finite value at voxel (" + std::to_string(i) +
                                                    ", " + std::to_string(j) + ", " + std::to_string(k) + ")");
        dst[(size_t(k) * ny + j) * nx + i] = v;
      }
    }
  image->GetPointData()->SetScalars(scalars);

  vtkNew<vtkFlyingEdges3D> fe;
  fe->SetInputData(image);
  fe->SetNumberOfContours(1);
  fe->SetValue(0, opts.iso);
  fe->ComputeNormalsOff();
  fe->ComputeGradientsOff();
  fe->ComputeScalarsOff();
  fe->InterpolateAttributesOff();
  fe->Update();
  vtkPolyData* out = fe->GetOutput();

  TriMesh mesh;
  vtkPoints* pts = out->GetPoints();
  if (!pts || out->GetNumberOfPolys() == 0) return mesh;
  const vtkIdType np = pts->GetNumberOfPoints();
  mesh.vertices.resize(size_t(np));
  for (vtkIdType p = 0; p < np; ++p) {
    double x[3];
    pts->GetPoint(p, x);
    mesh.vertices[size_t(p)] = Vec3d(x[0], x[1], x[2]);
  }
  vtkCellArray* polys = out->GetPolys();
  mesh.triangles.reserve(size_t(polys->GetNumberOfCells()));
  auto it = vtk::TakeSmartPointer(polys->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell()) {
    vtkIdType n;
    const vtkIdType* ids;
    it->GetCurrentCell(n, ids);
    if (n != 3) continue;  // flying edges emits triangles only
    std::array<int, 3> t{int(ids[0]), int(ids[1]), int(ids[2])};
    if (opts.drop_degenerate) {
      const Vec3d& a = mesh.vertices[t[0]];
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] ||
          dot(cross(mesh.vertices[t[1]] - a, mesh.vertices[t[2]] - a), cross(mesh.vertices[t[1]] - a, mesh.vertices[t[2]] - a)) == 0.0)
        continue;
    }
    // VTK's triangles face from high values to low; swap so they face toward increasing values
    // (outward for an SDF negative inside). Checked by the sphere test's positive signed volume.
    mesh.triangles.push_back({t[0], t[2], t[1]});
  }
  return mesh;
}

}  // namespace prismcad
