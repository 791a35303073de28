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
// Entities that fail to load (OCCT leaves their fields null: an unset enumeration, a reference to an
// entity of an illegal type) are sorted by what uses them. One the translator may reach (the product
// structure, the shape representations, their relationships and assembly placements, and everything
// these refer to: items, topology, geometry, units) makes the file an error, as does a failure of
// the file as a whole (an unresolved reference). The others (styling, presentation, layers, property
// definitions: entities that refer to the geometry but that the geometry does not refer to) are
// skipped: listed in StepModel::skipped and summed up in one warning. A PCURVE whose
// DEFINITIONAL_REPRESENTATION does not start with a curve (it loads without a fail; the translator
// would dereference it as one) is an error too, and so, before OCCT reads the text, are references to
// undefined entities, ORIENTED_EDGE cycles and numbers beyond OCCT's infinity (2e100).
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

/// An entity of the file that failed to load and that no solid uses (styling, presentation, layers,
/// properties): skipped, the solid loads without it. See read_step.
struct StepSkippedEntity {
  std::string label;   ///< "#1684"
  std::string type;    ///< the STEP keyword, "SURFACE_STYLE_RENDERING_WITH_PROPERTIES"
  std::string reason;  ///< OCCT's message, "Parameter #1 (surface_style_rendering.rendering_method) is not enumeration"
};

struct StepModel {
  TriMesh mesh;              ///< triangles of every face of every solid, welded, facing outward (mm)
  double volume = 0;         ///< exact volume of the solids from the B-rep (GProp), mm³
  double area = 0;           ///< exact surface area of the solids (GProp), mm²
  Box3d bounds;              ///< tight bounding box of the solids (BRepBndLib::AddOptimal), mm
  int solid_count = 0;
  int face_count = 0;
  EdgeReport edges;          ///< topology of the welded mesh (closed for a valid solid)
  std::vector<StepSkippedEntity> skipped;  ///< entities that failed to load and that no solid uses
  std::vector<std::string> warnings;  ///< e.g. faces without triangulation, an open mesh, the skipped entities
  ReferenceSolid solid;      ///< the solids themselves (a compound, mm), for exact scoring (solid_metrics.h)
};

/// Reads `path` and triangulates its solids. Errors name the file: missing or unreadable file, not
/// a STEP file, no transferable roots, no solid, a failed triangulation, an OCCT exception.
Expected<StepModel> read_step(const std::string& path, const StepReadOptions& opts = {});

}  // namespace prismcad
