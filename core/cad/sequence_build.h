#pragma once
// Building an imported construction sequence (core/data/cad_sequence.h: DeepCAD or Fusion 360 Gallery
// JSON) into an OpenCASCADE solid, and from the solid to the network's grids.
//
// Build, per extrude feature in order: each profile's loops become wires in 3D (lines, three-point
// arcs, circles; the sketch frame maps local (u, v) to world), a planar face in the sketch plane with
// the holes as inner wires, moved to the start of the feature's span along the sketch normal and
// extruded over the span's length (BRepPrimAPI_MakePrism; symmetric and two-sided extents are one
// prism over [lo, hi]). The profiles of one feature are fused into one tool, which is combined with the
// body so far: new body and join fuse, cut subtracts, intersect keeps the common part (a cut or
// intersect with no body yet is an error). Coplanar faces are then merged (UnifySameDomain), the
// result is checked with BRepCheck_Analyzer, and its volume, area and tight bounding box measured.
// Every OCCT status is checked and Standard_Failure caught; errors name the file, the feature and
// the stage: "F.json: extrude 'Extrude 2' (id): cut: BRepAlgoAPI_Cut failed".
// Units: millimetres by default (the source's unit times CadSequence::mm_per_unit), so a solid from
// a DeepCAD file (metres) and one from a Fusion file (cm) both come out in mm, as read_step's do.
//
// Grids: the tessellated solid is voxelized into the canonical frame (core/mesh/voxelize.h: res³ in
// voxel units, the part centred, its longest side spanning res - 2 * margin voxels): the input SDF,
// rounded by `round_radius_voxels` with round_sdf (core/voxel/rounding.h) when > 0, and the target
// occupancy (unrounded SDF < 0) in the same frame.

#include <memory>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/common/vec.h"
#include "core/data/cad_sequence.h"
#include "core/mesh/tri_mesh.h"
#include "core/mesh/voxelize.h"
#include "core/voxel/canonical_transform.h"
#include "core/voxel/grid.h"

namespace prismcad {

struct SequenceBuildOptions {
  bool scale_to_mm = true;           ///< build in millimetres; false: in the source's length unit
  bool unify_same_domain = true;     ///< merge coplanar faces and collinear edges after the Booleans
  bool tessellate = true;            ///< fill SequenceSolid::mesh
  double relative_deflection = 0.0005;  ///< tessellation chord error / bounding box diagonal
  double angular_deflection = 0.25;     ///< tessellation angular deflection, radians
  double relative_weld_tolerance = 1e-7;  ///< welding of face meshes, fraction of the diagonal
};

/// The built solid. `shape` holds the OCCT shape (opaque outside core/cad/sequence_build.cpp).
struct SequenceSolid {
  struct Shape;
  std::shared_ptr<const Shape> shape;
  std::string unit = "mm";           ///< "mm", or the source's unit when not scaled
  double scale = 1.0;                ///< output units per source unit (mm_per_unit, or 1)
  bool valid = false;                ///< BRepCheck_Analyzer on the final shape
  std::string failed_check;          ///< empty when valid
  double volume = 0;                 ///< GProp volume, output units³
  double area = 0;                   ///< GProp surface area, output units²
  Box3d bounds;                      ///< tight bounding box, output units
  int solid_count = 0, face_count = 0;
  int features_built = 0;            ///< extrude features applied
  TriMesh mesh;                      ///< outward-facing, welded triangles (output units)
  EdgeReport edges;                  ///< topology of `mesh` (closed for a valid solid)
  std::vector<std::string> warnings; ///< the sequence's warnings, then the build's
};

/// Builds `seq` (see above). Errors (ErrorKind::Geometry unless noted) name the source, the feature
/// and the stage; an invalid but built solid is not an error (valid = false, failed_check says why).
Expected<SequenceSolid> build_sequence(const CadSequence& seq, const SequenceBuildOptions& options = {});

/// Writes the solid as STEP (AP214, millimetres whatever the build unit) through write_file_atomic.
Status write_sequence_step(const SequenceSolid& solid, const std::string& path);

struct ImportGridOptions {
  int resolution = 64;             ///< voxels per axis of the canonical grid
  double margin = 2.0;             ///< empty voxels around the part per side
  double round_radius_voxels = 0;  ///< rounding of the input SDF (paper's augmentation); 0: none
  VoxelizeOptions voxelize;        ///< voxelization options (threads, exact band, progress)
};

struct ImportGrids {
  Grid3f input_sdf;              ///< canonical frame (origin 0, spacing 1), voxel units, rounded if asked
  Grid3u8 target;                ///< unrounded occupancy (SDF < 0), same frame, 1 inside
  CanonicalTransform transform;  ///< canonical -> solid's units (mm by default)
  double solid_volume_voxels = 0;  ///< the B-rep volume in canonical voxel units³
  double target_inside_voxels = 0; ///< voxels inside the target
  std::vector<std::string> warnings;
};

/// Voxelizes a built solid's mesh into the canonical frame. Errors: no mesh (build with tessellate),
/// voxelization errors, a part that rounding removes entirely (the input has no inside voxel).
Expected<ImportGrids> voxelize_sequence_solid(const SequenceSolid& solid, const ImportGridOptions& options = {});

}  // namespace prismcad
