#pragma once
// Composing constrained sketches for a profile component (paper section 4.4 fits each loop on its
// own): a template turned by quarter turns before it is fitted to a loop lying the other way, and the
// fitted sketches of a component's holes merged into its outer loop's sketch, so that one constrained
// sketch carries the whole face and stays editable as one (FreeCAD exports one Sketcher sketch).
//
// Turning: every point is turned about the origin; for an odd number of quarter turns Horizontal and
// Vertical constraints swap. Distances, radii, angles between lines, symmetry and tangency are
// unchanged, so the dimensions keep their names and values.
//
// Merging a hole sketch H (placed by t_H, s_H) into an outer sketch O (t_O, s_O): H's geometry is
// brought into O's sketch units, p -> (t_H - t_O) / s_O + (s_H / s_O) p, its length dimensions and
// fixed lengths are scaled by s_H / s_O (angles unchanged) and renamed "<prefix><name>" (prefix
// "hole1_", "hole2_", ...), its loop becomes a hole loop of O, and H's anchor is tied to O's anchor so
// the merged sketch keeps O's degrees of freedom: coincident when the two anchors (nearly) coincide;
// a horizontal or vertical offset dimension ("<prefix>dx" / "<prefix>dy") when they (nearly) share a
// coordinate; else a construction corner point with both offsets. The merged sketch is re-solved.

#include <string>

#include "core/common/expected.h"
#include "core/model/parametric_model.h"
#include "core/sketch/sketch.h"

namespace prismcad {

/// A point turned by `quarter_turns` quarter turns (counter-clockwise) about the origin, exactly.
Vec2d turn_point(Vec2d p, int quarter_turns);

/// `s` turned by `quarter_turns` quarter turns (counter-clockwise) about the sketch origin.
Sketch turn_sketch(const Sketch& s, int quarter_turns);

struct MergeOptions {
  /// Anchor offsets below this fraction of O's profile size count as zero (coincident / aligned).
  double align_tolerance = 0.01;
};

/// O with hole H merged (see the header). `prefix` names H's dimensions. Error (Solver) when the merged
/// sketch does not solve, (Geometry) when its loops do not evaluate; O is returned unchanged by neither.
Expected<ModelSketch> merge_hole_sketch(const ModelSketch& outer, const ModelSketch& hole, const std::string& prefix,
                                        const MergeOptions& opt = {});

}  // namespace prismcad
