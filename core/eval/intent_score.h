#pragma once
// The design-intent score of a reconstruction (issue 19): does the result say what the designer said?
// A round hole must come back as a circle, a bore as a cylinder, a part of three extrusions as more than
// one, equal holes as equal. Only inputs whose ground truth has curves get it: DeepCAD and Fusion 360
// JSON (their sketches and their exact solid); grids, meshes and STEP files without a sequence get no
// intent score (absent, not zero). docs/EVALUATION.md explains the figures.
//
// Everything is compared in the source's frame, in the ground-truth solid's units (mm): the ground
// truth's sketch curves scaled by the build's scale, the result's sketches mapped from the recipe frame
// (orientation, model transform) and then by the input's to_source (canonical -> source). `size` is
// the largest side of the ground-truth solid's tight bounding box.
//
// The figures, per part:
//  - circles: the ground truth's circular loops (a Circle curve, or a loop of arcs on one centre and
//    radius) of the extruded profiles, each one an axis line (centre and sketch normal) and a radius:
//    the same circle sketched twice (a DeepCAD ring and the disk inside it, a hole cut again on the
//    same axis) is one, and only circles the solid shows count: those with a cylindrical face of the
//    ground-truth B-rep on their axis line with their radius (within merge_tolerance; a disk extruded
//    back into the hole of the profile around it leaves none). A ground-truth circle is found when the result has a circular loop (a sketch
//    circle or a loop of arcs, any extrusion, any sketch) on a parallel plane (normals within
//    `parallel_degrees`), whose centre lies within `center_tolerance` · size of the truth's axis line
//    (measured in the plane: the result may sketch from the other end of the extrusion) and whose radius
//    is within `radius_tolerance` of the truth's;
//  - cylinders: the ground-truth B-rep's cylindrical faces (core/cad/solid_metrics.h solid_features),
//    faces on one axis line with one radius (halves the kernel split, within 1e-3 · size and 1e-3 of
//    the radius) merged into one; found when the result's B-rep has a cylindrical face with a parallel
//    axis, the axis lines within `center_tolerance` · size and the radius within `radius_tolerance`;
//  - extrusions: the ground truth's extrude features that were built, against the result's extrusions
//    with a non-empty profile (start < end, at least one loop): every one of them adds, cuts or trims;
//  - through holes: the genus of each B-rep (solid_features through_holes, Euler–Poincaré), so that a
//    hole is counted once whichever way it was made (an inner loop of a plate's sketch, a cut, a ring
//    profile): a blind hole or a pocket is no through hole;
//  - equal pairs: the pairs of ground-truth circles (after merging) whose radii agree within
//    `equal_tolerance` of the larger; kept when both circles are found, by two different result
//    circles (each truth circle's closest match), whose radii agree within the same tolerance (an
//    EqualRadius constraint solves to equal radii, so it passes).
// Each missed circle of a line with a result is put in one class (IntentScore::missed_*): `off`, a
// result circle on a parallel plane within max(3 · center_tolerance · size, the truth's radius) of the
// axis line with a radius within 50 % (the circle came back at the wrong size or place); else `shape`,
// a non-circular result loop on a parallel plane whose box centre lies within that distance and whose
// mean half side is within 30 % of the radius (a loop was there, another template won, or the circle
// was lost after the loop choice); else `none` (no loop for it: e.g. a blind hole or an extrusion the
// result does not have). Of those, `axis` counts the circles along whose normal the result has no
// extrusion at all (IntentGeometry::extrusion_axes): a side hole where the result extrudes along
// other axes only.
// A line without a valid solid (or whose input did not load but still has a ground truth: it vanished
// at voxelization or was rounded away) scores every ground-truth item as missed and has no result
// counts: failures are misses in every share.

#include <optional>
#include <vector>

#include "core/cad/sequence_build.h"
#include "core/cad/solid_metrics.h"
#include "core/common/expected.h"
#include "core/common/vec.h"
#include "core/data/cad_sequence.h"
#include "core/eval/eval_record.h"
#include "core/model/parametric_model.h"
#include "core/voxel/canonical_transform.h"

namespace prismcad {

struct IntentOptions {
  double parallel_degrees = 2.0;   ///< normals / axes this close are parallel
  double center_tolerance = 0.02;  ///< fraction of the part's size: centres, axis lines
  double radius_tolerance = 0.15;  ///< fraction of the ground truth's radius
  double equal_tolerance = 0.01;   ///< radii within this fraction of the larger are equal
  double merge_tolerance = 1e-3;   ///< one circle / cylinder: axis lines within this · size, radii this close
};

/// A circle in 3D: its centre, the unit normal of its plane, its radius (source units).
struct IntentCircle {
  Vec3d center{0, 0, 0}, normal{0, 0, 1};
  double radius = 0;
};

/// What a part says about its design intent, in the source's frame (see above).
struct IntentGeometry {
  std::vector<IntentCircle> circles;       ///< circular loops (merged for the ground truth)
  /// The result's other loops as circles: box centre, plane normal, mean half side (the miss classes)
  std::vector<IntentCircle> other_loops;
  std::vector<SolidCylinder> cylinders;    ///< cylindrical faces (merged for the ground truth)
  int extrusions = 0;
  std::vector<Vec3d> extrusion_axes;       ///< the result's: unit directions of its extrusions with a loop
  std::optional<int> through_holes;        ///< absent when the B-rep could not be analysed
};

/// The ground truth of a DeepCAD / Fusion sequence and its built solid (`solid.scale` converts the
/// sequence's units into the solid's). Error when the solid's B-rep cannot be analysed.
struct IntentTruth {
  IntentGeometry geometry;
  double size = 0;  ///< largest side of the solid's bounding box (solid units)
};
Expected<IntentTruth> intent_truth(const CadSequence& seq, const SequenceSolid& solid, const IntentOptions& opt = {});

/// The result's geometry: circular loops of `m` (whose recipe frame maps to `m.transform`'s world, the
/// canonical frame in evaluation), moved by `to_source`; cylinders and through holes of `solid` (already
/// in the source's frame; null: none are read).
IntentGeometry model_intent(const ParametricModel& m, const CanonicalTransform& to_source, const ReferenceSolid* solid);

/// The score of `result` against `truth` (see above); `result` null: a failure, every item missed.
IntentScore score_intent(const IntentTruth& truth, const IntentGeometry* result, const IntentOptions& opt = {});

/// The circular loops of a profile (a Circle curve, or arcs on one centre and radius that close), in
/// the profile's coordinates: {centre, radius}.
std::vector<std::pair<Vec2d, double>> circular_loops(const Profile& p);

/// True when `a` and `b` agree in the sense of the circle test above (parallel planes, centre within
/// center_tolerance · size of a's axis line, radius within radius_tolerance of a's).
bool circle_matches(const IntentCircle& truth, const IntentCircle& result, double size, const IntentOptions& opt = {});

}  // namespace prismcad
