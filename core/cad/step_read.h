#pragma once
// STEP input: a STEP file (AP203/AP214/AP242) read with OpenCASCADE, its solids triangulated into a
// TriMesh for voxelization and display, with the exact solid volume and bounding box from the B-rep.
//
// Units: OCCT converts the file's length unit to millimetres (its default "xstep.cascade.unit"), so
// the mesh, the bounds and the volume are in mm and mm³.
// Tessellation: BRepMesh_IncrementalMesh with a linear deflection relative to the bounding box
// diagonal and an angular deflection; faces whose orientation is TopAbs_REVERSED have their triangles
// flipped, so triangles face out of the solid. Faces are meshed separately, so coincident boundary
// nodes are welded (tolerance relative to the diagonal) to give a closed mesh.
// Only solids are taken: a file with shells or faces but no solid is an error naming the file.
// OCCT exceptions (Standard_Failure) are caught here and become errors; nothing escapes.

#include <string>
#include <vector>

#include "core/cad/solid_metrics.h"
#include "core/common/expected.h"
#include "core/common/vec.h"
#include "core/mesh/tri_mesh.h"

namespace prismcad {

struct StepReadOptions {
  double relative_deflection = 0.001;  ///< linear deflection as a fraction of the bounding box diagonal
  double angular_deflection = 0.35;    ///< angular deflection in radians (about 20 degrees)
  double relative_weld_tolerance = 1e-6;  ///< welding tolerance as a fraction of the diagonal
  bool parallel = true;                ///< let BRepMesh mesh faces in parallel
};

struct StepModel {
  TriMesh mesh;              ///< triangles of every face of every solid, welded, facing outward (mm)
  double volume = 0;         ///< exact volume of the solids from the B-rep (GProp), mm³
  double area = 0;           ///< exact surface area of the solids (GProp), mm²
  Box3d bounds;              ///< tight bounding box of the solids (BRepBndLib::AddOptimal), mm
  int solid_count = 0;
  int face_count = 0;
  EdgeReport edges;          ///< topology of the welded mesh (closed for a valid solid)
  std::vector<std::string> warnings;  ///< e.g. faces without triangulation, an open mesh
  ReferenceSolid solid;      ///< the solids themselves (a compound, mm), for exact scoring (solid_metrics.h)
};

/// Reads `path` and triangulates its solids. Errors name the file: missing or unreadable file, not
/// a STEP file, no transferable roots, no solid, a failed triangulation, an OCCT exception.
Expected<StepModel> read_step(const std::string& path, const StepReadOptions& opts = {});

}  // namespace prismcad
