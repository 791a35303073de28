#pragma once
// FreeCAD export: a Python script that rebuilds a ParametricModel in FreeCAD (0.20) as an editable
// part: one Sketcher sketch per profile component of each extrusion (components may overlap: each is
// extruded on its own and the prisms fused, as their regions are united) carrying the
// template constraints (Coincident, Horizontal, Vertical, Parallel, Perpendicular, Tangent, Equal,
// Symmetric, PointOnObject, DistanceX/DistanceY/Distance, Radius/Diameter, Angle), each driving
// dimension a named constraint ("width", "hole_diameter"; further constraints driven by the same
// dimension follow it by an expression), and the anchor point fixed by DistanceX/DistanceY, so the
// sketch is fully constrained and a user edits a dimension by name. Features:
//  * PartDesign (Body, Pad for new/join, Pocket for cut) when the recipe has no intersection, every
//    extrusion has one component and the built result is one solid (a Body holds one solid);
//  * Part (Part::Extrusion of each sketch, Part::MultiFuse of an extrusion's components,
//    Part::Fuse / Cut / Common) otherwise, or when asked.
// The script describes the solid that was built (ModelSketch::profile): a repair the sketch carries
// (core/model/model_repair.h) is in the sketch's dimensions already; where the profile has a loop the
// sketch does not describe (profile_loop_sources), the sketch's loop is construction geometry and the
// profile's loop is carried as built (each curve held by a Block constraint), with a comment.
// Circles that coincide exactly across extrusions along one axis (a bore made concentric with a
// boss, a through hole's two circles: core/model/design_intent.h) are bound at the end of the script
// ("# Design intent across extrusions"): the later sketch's anchor_x / anchor_y follow the earlier
// circle's centre by expressions (the earlier sketch's anchor constraints when that centre is its
// anchor, else reference constraints "centre_<circle>_x" / "_y" added to it, setDriving False), and
// for two cutting circles of one size the later diameter follows the earlier one.
// Everything is in world units: the sketch placement carries the orientation and the offset, and
// lengths are sketch units x placement scale x transform scale (angles unchanged).
// Fillets, when given, follow as one Part::Fillet on the result, its radius a variable at the top
// of the block and its edges found by the points given (an edge of the rebuilt solid through one).
// Run headless: `freecadcmd script.py`; it prints "prismcad: volume V valid True" and, when the
// environment variable PRISMCAD_FCSTD names a file, saves the document there.
// Plain C++ (no OCCT): the script is text.

#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/common/vec.h"
#include "core/model/parametric_model.h"

namespace prismcad {

struct FreeCadExportOptions {
  bool prefer_part_design = true;  ///< PartDesign Pad/Pocket when the recipe allows; false: Part features
  std::string document_name = "prismcad";  ///< FreeCAD document name
  /// Solids of the built result (CadValidity::solids): a PartDesign body holds one, so with more the
  /// script uses Part features.
  int solids = 1;
  /// Fillets (core/cad/fillets.h, `--fillets`): a Part::Fillet of this radius (world units) on the
  /// edges of the result that pass through these points (world units), found when the script runs.
  double fillet_radius = 0;
  std::vector<Vec3d> fillet_points;
};

/// The script text. Error (InvalidValue) when the model does not validate or a sketch uses an
/// entity the script cannot express.
Expected<std::string> freecad_script(const ParametricModel& m, const FreeCadExportOptions& opt = {});

/// freecad_script() written atomically to `path`.
Status write_freecad_script(const std::string& path, const ParametricModel& m, const FreeCadExportOptions& opt = {});

}  // namespace prismcad
