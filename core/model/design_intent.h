#pragma once
// Design intent across loops and extrusions (issue 19, part 2): relations a designer would have drawn
// that independently fitted loops only nearly satisfy become constraints of the model.
//
// Within one sketch (the constrained ModelSketch::sketch, libslvs; the FreeCAD export writes the same
// constraints into the Sketcher sketch, so nothing else is needed for the script):
//  * symmetric: two hole circles of nearly one size that mirror each other about the outer loop's
//    vertical or horizontal centre line (the line through the midpoints of its bottom and top, or left
//    and right, edges) get a Symmetric constraint about that line (a construction line added to the
//    sketch, held by two Midpoint constraints); with an outer circle, a Midpoint constraint makes its
//    centre the midpoint of the two hole centres (symmetry about the point); with both centre lines,
//    a pair mirrored through the outer loop's centre (their crossing, a construction point held on
//    both) is symmetric about that point; a single hole centre near a centre line is put on it
//    (PointOnLine);
//  * aligned: two hole circle centres on a nearly common horizontal (vertical) line get a Horizontal
//    (Vertical) constraint between the centres;
//  * edge distance: two hole centres (or one centre to two perpendicular edges) at nearly equal
//    distances from straight edges of the outer loop get two point-to-line Distance constraints driven
//    by one new named dimension ("hole_edge_distance", "hole_edge_distance_2", ...).
// Each adds k equations, so k dimensional (or Horizontal / Vertical point-point) constraints that
// position the moved hole(s) and nothing else are taken out (their dimensions go): found by trying
// each set and keeping the first whose solve is exact with the sketch's degrees of freedom unchanged,
// the other loops where they were and the moved holes within the rule's tolerance.
//
// Across extrusions (along one axis; the profile planes of such extrusions share their (u, v) frame):
//  * concentric: a circle that removes material (a circle of a cutting extrusion, or a hole circle of
//    a new / join extrusion) whose centre is near a boss circle's centre (the outer circle of a new /
//    join extrusion's sketch) is moved onto it;
//  * through hole: two circles that remove material in different extrusions, of nearly one centre and
//    size, become one feature: the later one takes the earlier one's centre and diameter.
// The model has no cross-sketch constraint, so these make the numbers equal exactly; the FreeCAD
// export (core/cad/freecad_export.h) finds circles that coincide exactly across extrusions and binds
// the later one to the earlier one by expressions (centre, and diameter for a through hole), so an
// edit of the earlier feature moves the later one.
//
// Guard: with a `score` (the model's IoU with the input; core/infer passes refine's model_input_iou),
// a relation that lowers it by more than max_iou_drop is not applied (it is listed as rejected).
// Tolerances are in voxel units; docs/ARCHITECTURE.md gives the measurement behind each.

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "core/model/parametric_model.h"

namespace prismcad {

struct DesignIntentOptions {
  bool symmetric = true, aligned = true, edge_distance = true, concentric = true, through_holes = true;
  double symmetric_tolerance = 0.75;   ///< voxels: each centre within this of the mirror of the other
  double symmetric_size = 0.1;        ///< mirrored holes' radii differ by at most this fraction of the larger
                                      ///< (or by symmetric_tolerance, whichever is more)
  double align_tolerance = 0.75;      ///< voxels: centres' coordinates differ by at most this
  double edge_tolerance = 0.75;       ///< voxels: edge distances differ by at most this
  double concentric_tolerance = 0.75; ///< voxels: bore centre within this of the boss centre
  double through_tolerance = 0.5;     ///< voxels: centres and radii of a through hole's circles
  double max_iou_drop = 0.001;        ///< a relation may lower the score (IoU) by at most this
};

struct AppliedRelation {
  std::string rule;        ///< "symmetric", "aligned", "edge_distance", "concentric", "through_hole"
  std::string what;        ///< e.g. "extrusions[0].sketches[0]: holes 1, 2 symmetric about the vertical centre line"
  double magnitude = 0;    ///< largest distance a loop moved, voxels
  double score_change = 0; ///< change of the score (0 without a score)
  /// What it binds, for measurements: "vertical" / "horizontal" / "point" / "on_vertical" /
  /// "on_horizontal" (symmetric: a pair, or one hole on a centre line), "horizontal" /
  /// "vertical" (aligned); the features as (extrusion, sketch, loop), in the rule's order; for
  /// edge_distance the outer loop's line indices, one per feature.
  std::string detail;
  std::vector<std::array<size_t, 3>> features;
  std::vector<int> edges;
};

struct DesignIntentReport {
  std::vector<AppliedRelation> applied;
  std::vector<std::string> rejected;  ///< relations found but not applied, with the reason
  int count(const std::string& rule) const;
  /// One line per relation applied ("no relation" when none).
  std::string describe() const;
};

/// The model's score (higher is better), e.g. its IoU with the input.
using ModelScore = std::function<double(const ParametricModel&)>;

/// Applies the enabled rules in the order symmetric, aligned, edge distance, concentric, through hole.
/// Sketches whose constrained sketch does not describe their profile (sketch_describes_profile) are
/// left alone by the in-sketch rules. The model stays valid; a relation that cannot be solved exactly
/// is skipped.
DesignIntentReport apply_design_intent(ParametricModel& m, const DesignIntentOptions& opt = {}, const ModelScore& score = {});

}  // namespace prismcad
