#pragma once
// Geometric repair and cross-loop consistency of a ParametricModel, before (or after a failed) CAD
// build. These act on the model's numbers only; core/cad/build_repair.h drives them from build
// failures.
//
// The paper's first failure mode is loops that touch or intersect (a fitted hole grazing the outer
// loop): such a face is not a valid B-rep face. repair_sketch_loops() drops degenerate loops and shrinks
// each touching hole about its centre in steps, within a budget, and drops a hole that cannot be
// cleared. Its main stated limitation is the lack of consistency between loops fitted independently:
// snap_planes() makes nearly coincident extrusion planes equal, snap_concentric_circles() makes nearly
// concentric circles concentric. Each returns a report of every change with its size (voxel units), so
// its effect can be measured.
//
// The solid is built from `ModelSketch::profile`; the FreeCAD script, the JSON's sketch and the
// editors work from `ModelSketch::sketch`. Repairs keep the two one: a change of placement (moving a
// whole sketch) changes neither; a dropped loop becomes construction geometry of the sketch
// (drop_loop); a change inside one loop (a shrunk or moved hole) is solved for in the sketch's own
// dimensions (express_loop_in_sketch), and the action names the dimensions it changed. Only when the
// template's constraints cannot carry it (the loop shares a value with another loop) does the profile
// alone change; the action says so, and the FreeCAD export then carries that loop's geometry as built
// (see core/cad/freecad_export.h).

#include <string>
#include <vector>

#include "core/model/parametric_model.h"

namespace prismcad {

/// Largest distance between corresponding points of two loops (each curve's start and its points at
/// t = 1/4, 1/2, 3/4), or infinity when they differ in curve count or kinds. Units of the loops.
double loop_point_distance(const Loop2& a, const Loop2& b);

/// For each loop of `s.profile` (the geometry that is built), the index of the loop of `s.sketch`
/// (evaluated by sketch_profile) that it equals within `rel_tol` of the profile's size, or -1 when
/// none does: a repair changed that loop of the profile in a way the constrained sketch does not
/// carry. Every entry is -1 when the sketch does not evaluate.
std::vector<int> profile_loop_sources(const ModelSketch& s, double rel_tol = 1e-7);

/// True when the constrained sketch describes the profile exactly: as many loops, and loop i of the
/// profile is loop i of the sketch (profile_loop_sources).
bool sketch_describes_profile(const ModelSketch& s, double rel_tol = 1e-7);

/// True when two loops come within `tol` of each other (touch or cross). Same units as the loops.
bool loops_near(const Loop2& a, const Loop2& b, double tol);

/// The first contact problem of a profile, or an empty string: a loop crossing or touching itself,
/// two loops within `tol`, a hole outside the outer loop. This is what makes a face invalid.
std::string profile_contact(const Profile& p, double tol);

/// One change made by a repair or consistency helper.
struct RepairAction {
  std::string what;       ///< e.g. "extrusions[0].sketches[0].loop 1: hole shrunk to 0.94 (touched loop 0)"
  double magnitude = 0;   ///< size of the change, voxel units (distance moved, or radius change)
};

struct RepairReport {
  std::vector<RepairAction> actions;
  int tries = 0;          ///< shrink steps taken
  bool clean = true;      ///< false when a problem remains (budget exhausted)
  std::string remaining;  ///< what is still wrong when !clean
  /// One line per action ("no change" when empty).
  std::string describe() const;
};

struct LoopRepairOptions {
  double clearance = 0.05;       ///< voxel units: loops closer than this count as touching
  double min_loop_area = 0.25;   ///< voxel²: a loop with less enclosed area is degenerate and dropped
  double shrink_step = 0.05;     ///< each try scales a touching hole by (1 - shrink_step) about its centre
  int max_tries = 20;            ///< shrink steps per hole; beyond this the hole is dropped
  bool drop_uncleared_holes = true;  ///< drop a hole still touching after max_tries (else report, clean=false)
};

/// True when `after` has a contact problem (profile_contact) that `before` does not: a change of a
/// sketch (a loop moved onto a cylinder, a hole merged in) that makes two loops touch; `tol` the loop
/// repair's clearance unless given.
bool comes_to_touch(const Profile& before, const Profile& after, double tol = LoopRepairOptions().clearance);

/// Changes loop `l` of `s` to `target` through the sketch: the length values (driving dimensions and
/// fixed lengths) that move loop l and no other loop are solved for (starting from their values times
/// `scale_guess`), so that the solved loop equals `target` within 1e-7 of the profile's size. On success
/// `s.sketch`, `s.parameters` and `s.profile` (the sketch's solved loops) change and the text lists the
/// changed values ("hole1_diameter 10 -> 9.5"); a dimension's range is widened to hold its new value.
/// Error (Geometry, `s` unchanged) when the sketch does not describe the profile's other loops, no
/// value moves that loop alone, or the solved loop cannot reach `target`. repair_sketch_loops() tries
/// the holes it could not shrink in the sketch one by one together at the end (one dimension may
/// drive several holes).
Expected<std::string> express_loop_in_sketch(ModelSketch& s, size_t l, const Loop2& target, double scale_guess = 1.0);

/// Drops hole loop `l` (> 0) of `s.profile`; when the sketch described the profile, its loop `l` goes
/// too and its curves become construction geometry (true), else only the profile changes (false).
bool drop_loop(ModelSketch& s, size_t l);

/// Repairs the loops of one sketch (`where` prefixes the action texts). Holes are tested against the
/// outer loop and against each other, and must lie inside the outer loop (else they are dropped).
/// The outer loop itself is never changed; a degenerate outer loop is reported (clean = false).
RepairReport repair_sketch_loops(ModelSketch& s, const std::string& where, const LoopRepairOptions& opt = {});

/// Every sketch of every extrusion.
RepairReport repair_model_loops(ParametricModel& m, const LoopRepairOptions& opt = {});

struct SnapOptions {
  double plane_tolerance = 0.5;    ///< voxel units: planes along one axis closer than this are made equal
  double center_tolerance = 0.75;  ///< voxel units: circle centres closer than this are made equal
  double equal_tolerance = 0.03;   ///< hole circles of one sketch whose diameters differ by at most
                                   ///< this fraction of the larger are made equal (equal_circle_holes)
  double face_min_length = 0.5;    ///< voxel units: shorter straight edges make no side face (snap_planes_to_faces)
  /// snap_planes_to_faces: a cut's plane that meets the material's outermost face along its axis goes
  /// this far beyond it (voxel units), so the Boolean does not leave a skin of rounding error there
  /// (0: onto the face).
  double cut_through = 0;
};

/// Planes the recipe shares take the value of their first use (always, any distance: the recipe says
/// they are one plane); other planes along the same axis within plane_tolerance of an earlier plane
/// take its value. A snap that would make an extrusion empty (start >= end) is skipped.
RepairReport snap_planes(ParametricModel& m, const SnapOptions& opt = {});

/// The extent along each recipe axis (voxel units) of the material that new and joined extrusions add;
/// cuts and intersections add none. Empty (lo > hi) until something is added.
struct MaterialExtent {
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  void add_planes(const ModelExtrusion& e);                          ///< its start and end along its axis
  void add_profile(const ModelExtrusion& e, const Profile& placed);  ///< one of its sketches' placed profile
};

/// Planes that end an extrusion next to a side face of an earlier extrusion along another axis take
/// the face's value when within plane_tolerance: the side faces are the straight edges of a profile
/// that run along one of its axes (at least face_min_length long). A cut that the fitting left a
/// hundredth of a voxel short of a plate's face would leave a skin over every hole and outline it
/// cuts; a boss short of a face, a gap. A cut's plane that meets the outermost face of the material
/// along its axis goes cut_through beyond it. Planes the recipe shares with another extrusion are left
/// (the report says so), and so is a snap that would make an extrusion empty.
RepairReport snap_planes_to_faces(ParametricModel& m, const SnapOptions& opt = {});

/// Sketches of a cut extrusion narrower than `min_width` (voxel units) on average (twice their area over
/// the outer loop's length) are dropped: slits that no grid the input was read at can show. A fit to a
/// speck of the profile image that the refinement shrank to a sliver cuts no volume but leaves two faces
/// through the part. Circles are kept (a small hole is a feature whatever its size), and so is an
/// extrusion's last sketch.
RepairReport drop_sliver_cuts(ParametricModel& m, double min_width);

/// Circles (full-circle loops) of extrusions along the same axis whose centres, in the profile plane,
/// are within center_tolerance of an earlier circle's centre are moved onto it: an outer circle by
/// moving its sketch's placement, a hole by moving that loop.
RepairReport snap_concentric_circles(ParametricModel& m, const SnapOptions& opt = {});

/// Hole circles of one sketch of nearly equal size (diameters within equal_tolerance of the larger,
/// each driven by a dimension of its own) are made equal in the constrained sketch: the first hole's
/// diameter (or radius) dimension takes the group's mean and drives them all, each other's Diameter /
/// Radius constraint becomes EqualRadius with the first and its dimension goes; the sketch is re-solved
/// and its profile follows (placement unchanged). Sketches whose constrained sketch does not describe
/// their profile (sketch_describes_profile) are left alone, and so is a sketch whose re-solve fails.
RepairReport equal_circle_holes(ParametricModel& m, const SnapOptions& opt = {});

}  // namespace prismcad
