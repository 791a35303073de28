#pragma once
// Export of a built CadSolid: STEP (AP214, OpenCASCADE's STEPControl_Writer) and a triangulation
// (BRepMesh) as a TriMesh or an STL file (core/mesh writer). Every file is written atomically
// (temporary name beside the target, then rename), so no partial file survives a failure.
//
// Units: the solid's world units are written as millimetres (STEP "write.step.unit" MM), which is
// what core/cad/step_read.h reads back, so a round trip keeps the numbers.
// OCCT's STEP settings are process-wide (Interface_Static); writes are serialised by one lock.

#include <string>

#include "core/cad/cad_solid.h"
#include "core/common/expected.h"
#include "core/mesh/tri_mesh.h"

namespace prismcad {

struct StepWriteOptions {
  std::string schema = "AP214IS";  ///< "write.step.schema": AP214IS (AP214), AP203, AP242DIS
  std::string product_name = "prismcad part";  ///< name of the STEP product
  bool quiet = true;  ///< silence OCCT's transfer statistics on stdout while writing
};

/// Writes the solid to `path` as STEP. Error names the file and the failing step (transfer, write).
Status write_step(const CadSolid& solid, const std::string& path, const StepWriteOptions& opt = {});

struct TessellateOptions {
  double relative_deflection = 0.001;  ///< linear deflection, fraction of the bounding box diagonal
  double angular_deflection = 0.35;    ///< radians
  double relative_weld_tolerance = 1e-6;  ///< weld distance, fraction of the diagonal
};

/// Triangulates the solid (on a copy: the solid is not modified), triangles facing out, vertices welded
/// so that a valid solid gives a closed mesh. World units.
Expected<TriMesh> tessellate(const CadSolid& solid, const TessellateOptions& opt = {});

/// tessellate() then write_mesh() (binary STL for .stl; the extension picks OBJ / PLY likewise).
Status write_stl(const CadSolid& solid, const std::string& path, const TessellateOptions& opt = {});

}  // namespace prismcad
