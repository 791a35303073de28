#pragma once
// Refinement of a model against a fine input (core/voxel/fine_occupancy.h): the stage after
// refine_model.h's 64³ refinement when the input is also given at n³ (n = 128, 256, ...).
//
// At 64³ a plane can only go to a voxel boundary and a sketch edge is only seen at voxel centres, so a
// face lands up to half a voxel from the part's face (a part with voxel IoU 0.999 can have exact IoU
// 0.946). Against the fine input every fine cell boundary is a candidate: planes and edges move in
// steps of 64 / n voxels.
//  * FineModelVoxelizer: the model's exact point-sampled voxelization at fine cell centres (the rule of
//    refine_model.h's ModelVoxelizer: the recipe's Booleans of "the profile contains the cell centre in
//    (u, v) and start <= centre <= end along the axis"), bit-packed along recipe-frame z in n / 64 words
//    per column, against the fine input permuted into the recipe frame.
//  * Planes: each plane (the planes the recipe shares move together) is searched over the fine cell
//    boundaries within `plane_range` voxels of its value. The cells fix a plane only to within the
//    half cells on either side of a boundary: a plane that must move goes to the nearest value in that
//    range (nearest_consistent), so an earlier stage's sub-voxel estimate is kept where the fine input
//    allows it; with the 64³ input SDF, to the face its zero crossings give (sdf_planes).
//  * Sketches: each sketch is re-fitted with Nelder-Mead (fit_sketch.h refit_sketch: dimensions and
//    placement through libslvs, constraints kept, the sketch stays editable) against the fine IoU of the
//    WHOLE model. One evaluation does not rebuild the model: with the other extrusions and the planes
//    held, a profile column (u, v) of the extrusion controls exactly its own cells between the planes,
//    so the column's change of intersection and union is computed once per sketch (column_gains) and an
//    evaluation is a scan conversion of the solved profile summing those gains over per-row prefix sums
//    (n rows, a few crossings each).
//  * With the 64³ input SDF, each sketch refit is followed by a second one that, among the placements with
//    the same fine cells, puts the boundary on the SDF's zero level set (sdf_sketches): the cells say
//    where an edge is to within a fine cell, the exact SDF of a mesh or STEP input says where in it.
//  * The two alternate for `rounds` rounds or until a round gains less than `min_gain`; a change is
//    kept only when it raises the fine IoU (the SDF placements only move within equal fine IoU).
//  * With a mesh or STEP input, planes, straight edges and then arcs go onto the input's exact faces and
//    cylinders where they are near them.
//  * Last, circles standing on a round through hole of the fine input (through_holes.h) take the
//    hole's radius when theirs is off by more than `hole_radius_share` and the fine IoU does not drop.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/model/parametric_model.h"
#include "core/recipe/orientation.h"
#include "core/sketch/geometry.h"
#include "core/voxel/fine_occupancy.h"
#include "core/voxel/grid.h"

namespace prismcad {

/// `in` (canonical frame) in the recipe frame of `o`: recipe cell (i, j, k) is the input cell that
/// to_recipe_frame reads for it (input axis src[r], reversed where flip[r]).
FineOccupancy fine_to_recipe_frame(const FineOccupancy& in, const Orientation& o);

/// A model's voxelization at n³ compared with a fine input (see the header). Profiles are n² masks, one
/// byte per (u, v) cell column, row-major by u (mask[u * n + v]), as ModelVoxelizer's at 64².
class FineModelVoxelizer {
 public:
  /// Error (InvalidValue) for an empty fine input, n not a positive multiple of 64, a recipe out of
  /// range or extrusions that do not match the recipe.
  static Expected<FineModelVoxelizer> create(const ParametricModel& m, const FineOccupancy& fine);

  int n() const { return n_; }
  double cell() const { return 64.0 / double(n_); }
  double iou() const;
  std::pair<long, long> counts() const;  ///< intersection and union cell counts
  void set_profile(int e, const std::vector<uint8_t>& mask);
  const std::vector<uint8_t>& profile(int e) const { return x_[size_t(e)].mask; }
  void set_planes(int e, double start, double end);
  /// The n² mask of a placed profile (cell centres inside, even-odd), ORed into `mask`.
  static void add_profile(const Profile& placed, int n, std::vector<uint8_t>& mask);
  static std::vector<uint8_t> extrusion_mask(const ModelExtrusion& x, int n);

  /// Extrusion e's profile columns as the objective sees them (see the header): the model's
  /// intersection and union with e's profile empty, and per column the change of each when the column
  /// is on. IoU(mask) = (inter + sum di) / (uni + sum du) over the mask's columns.
  struct ColumnGains {
    long inter = 0, uni = 0;
    std::vector<int32_t> di, du;  ///< n², mask layout
  };
  ColumnGains column_gains(int e) const;
  /// The IoU-optimal n² profile of extrusion e given the rest (Dinkelbach, as ModelVoxelizer's).
  std::vector<uint8_t> optimal_profile(int e) const;
  /// The model's cells, recipe frame (tests and views).
  FineOccupancy occupancy() const;
  /// The input's cells, recipe frame.
  const FineOccupancy& input() const { return input_; }

 private:
  void rebuild(int e);
  void combine() const;
  struct Extrusion {
    int axis = 2, op = 0;
    double start = 0, end = 0;
    std::vector<uint8_t> mask;
    std::vector<uint64_t> words;
  };
  int n_ = 0;
  std::vector<Extrusion> x_;
  FineOccupancy input_;
  mutable std::vector<uint64_t> model_;
  mutable bool dirty_ = true;
};

struct FineRefineOptions {
  bool enabled = true;           ///< run the stage when a fine input is given (false: the 64³ result)
  int rounds = 3;                ///< plane search + sketch refits, at most this many times
  double min_gain = 1e-4;        ///< stop when a round raises the fine IoU by less than this
  double plane_range = 1.5;      ///< voxels searched on each side of each plane (fine cell boundaries)
  /// A plane that moves goes to the value nearest its current one that has the best boundary's cells
  /// (within half a fine cell of it); false: to the boundary itself (the middle of that range).
  bool nearest_consistent = true;
  /// Within that range, with the 64³ input SDF given: the plane goes to the face the SDF's zero
  /// crossings put there (the median over the voxel columns crossing it), also when it does not move
  /// otherwise. Clamped to the range, so the fine IoU is the same.
  bool sdf_planes = true;
  /// With the input SDF: after each sketch's refit, a second Nelder-Mead moves it to where its boundary
  /// lies closest to the SDF's zero level set (loop_choice.h boundary_rms over the extrusion's field)
  /// among the placements that lose no fine cell; at most this many evaluations (0: off).
  bool sdf_sketches = true;
  int sdf_sketch_evaluations = 80;
  int sketch_evaluations = 150;  ///< Nelder-Mead evaluations per sketch per round
  /// The sketches' length dimensions may leave their template's range by this factor (fit_sketch.h
  /// FitOptions::widen): a wall a fine cell thick in a part 60 voxels long is beyond a rectangle's 1:100.
  double widen_dimensions = 16.0;
  int max_sketch_evaluations = 900;  ///< sketch evaluations in all
  double step_voxels = 0.5;      ///< first simplex step, voxels of the sketch's smaller side
  /// Last of all (after the rounds and the exact faces): a circle of a sketch that stands on a round
  /// through hole of the fine input along its extrusion's axis (through_holes.h: its centre within the
  /// hole, its radius within a factor 2) and whose radius differs from the hole's (the disc of the
  /// hole's footprint area) by more than this share takes the hole's radius, kept when the fine IoU
  /// does not drop. A hole one or two voxels across covers too few cells to move the sketch refit's
  /// objective much, and came back 45 % too wide. 0: off.
  double hole_radius_share = 0.1;
  bool planes = true;            ///< search the planes
  bool sketches = true;          ///< refit the sketches
  /// With the 64³ input SDF: a change is kept only while the model's IoU with the 64³ input
  /// (refine_model.h ModelVoxelizer, voxel centres), over the centres at least `iou64_band` voxels
  /// from the input's surface (|SDF| >= band), stays within this of its value before the stage.
  /// The fine cells cannot see a feature thinner than a cell that lies between their centres: two
  /// faces of different extrusions that should coincide (a cut's edge on the base's face), each put
  /// on the SDF's zero level set on its own, can leave a sliver there that no fine cell centre is in.
  /// The 64³ voxel centres lie on the fine cell boundaries (n a multiple of 64), between those centres.
  /// Centres on the surface are left out: a face that lies on a row of them (a part whose side spans
  /// a whole number of voxels plus a half) goes to where it is, which flips that row. Negative: no guard.
  double max_iou64_drop = 0.002;
  double iou64_band = 0.5;
  /// ... or within this share of what the stage has gained in fine IoU so far: a sliver the fine cells
  /// do not see gains them nothing, while a face moved onto the part's face can gain a tenth of fine
  /// IoU and flip a few 64³ centres off the surface band.
  double iou64_drop_per_fine_gain = 0.1;
  /// With exact faces (FineOccupancy::faces: a mesh or STEP input), each plane goes last to the face
  /// within this many fine cells of it (see fine_refine.cpp; 0: off), of at least exact_face_min_area
  /// times its extrusion's profile area; an extrusion stays thicker than exact_min_thickness voxels.
  double exact_face_range = 1.0;
  double exact_face_min_area = 0.25;
  double exact_min_thickness = 1e-4;
  /// With exact faces: straight sketch edges along u or v go onto the nearest face within
  /// exact_edge_range voxels beside them too (see fine_refine.cpp), the sketch refitted with its
  /// constraints (all of its matched edges in one refit; where that is refused, each loop's on its own,
  /// so a hole whose arcs would have to move does not hold the outline's edges back). The sketch refits
  /// leave a thin side up to about a voxel off, so the range is wider than the planes' cell.
  bool exact_edges = true;
  double exact_edge_range = 1.5;  ///< voxels (as plane_range)
  /// With exact cylinders (FineOccupancy::cylinders: a mesh or STEP input), after the edges: each arc
  /// and circle of a sketch (of a polygon: each arc of its outline, exact_arc_tangent) goes onto the
  /// cylindrical face along its extrusion's axis
  /// that bends the same way, overlaps the extrusion along the axis, covers at least exact_arc_turn of
  /// the arc's angle, and whose centre lies within exact_arc_centre of the arc's radius (at least half a
  /// voxel) and its radius within exact_arc_radius of it; the nearest such face. A face that covers less
  /// is not the arc's: a template whose arc meets its sides at a tangent (a tab's semicircle) fitted to
  /// an end arc that meets them at an angle (2.89 of its 3.14 radians) would take the arc's radius and
  /// come out too wide (exact IoU 0.990 -> 0.984). The sketch's dimensions are solved for with its
  /// constraints (edge_moves.h move_sketch_arcs: all its matched arcs at once, where that is refused
  /// each loop's on its own; the lines that meet a moved arc follow it, everything else stays). The
  /// boundary refits set a round corner's radius to within a voxel or so (a corner of 1.75 voxels came
  /// back 12 % large); the face says where it is. A move that makes two loops of the sketch touch
  /// (model_repair.h profile_contact) is refused: a hole moved onto another feature's cylinder had come
  /// to touch the loop beside it. The fine IoU is no guard: moves onto the exact faces lowered it by up
  /// to 0.011 where the exact IoU rose to 1.000.
  bool exact_arcs = true;
  double exact_arc_centre = 0.3;
  double exact_arc_radius = 0.3;
  double exact_arc_turn = 0.95;
  /// A polygon sketch's outline arc goes onto its face when the face's circle touches the lines of the
  /// straight edges beside the arc within this many voxels (or a tenth of its radius): it is their
  /// fillet, and the edges' corners slide to its tangent points (polygon_sketch.h move_polygon_arcs).
  double exact_arc_tangent = 0.25;
  /// ... and before that, a polygon's outline where the tracing found no arc: runs of three
  /// or more of its corners within 2 · exact_arc_tangent (or 1 % of the radius) of such a face, bending
  /// round it its way, become one arc of the face's circle, the corners where it meets its neighbours
  /// where their lines or circles cross or touch (polygon_sketch.h polygon_arcs_onto_faces).
  bool exact_polygon_arcs = true;
  /// A polygon's outline changed by either step is kept only when the fine IoU falls by at most this.
  double polygon_arc_max_loss = 0.001;
  /// Last, a sharp corner between two curves (straight edges or arcs) of any sketch gets a fillet where
  /// such a face's circle touches both curves' lines or circles from inside the turn (within
  /// exact_arc_tangent, or a tenth of its radius), bends the corner's way and covers its turn
  /// (corner_fillets.h): a rectangle fitted to a plate whose corners are rounded by a voxel, which the
  /// fit cannot tell from the pixels, or a lobe that meets an edge at a sharp corner. Fillets
  /// within equal_fillet_tolerance of one radius share one dimension. Kept as the polygons' steps are
  /// (polygon_arc_max_loss).
  bool exact_corner_fillets = true;
  double equal_fillet_tolerance = 0.02;
};

struct FineRefineReport {
  int n = 0;                     ///< fine cells per axis
  double iou_before = 0, iou_after = 0;  ///< model vs fine input
  int evaluations = 0;
  int rounds = 0;
  double ms = 0;
  std::vector<std::string> changes;  ///< one line per kept change
  int guarded = 0;               ///< changes undone by the 64³ guard (max_iou64_drop)
  int exact_faces = 0;           ///< planes put on an exact face (exact_face_range)
  int exact_edges = 0;           ///< sketch edges put on an exact face (exact_edges)
  int exact_arcs = 0;            ///< sketch arcs and circles put on an exact cylinder, and polygon arcs made from runs of corners (exact_arcs)
  int corner_fillets = 0;        ///< sharp corners rounded onto an exact cylinder (exact_corner_fillets)
  int hole_radii = 0;            ///< circles given their through hole's radius (hole_radius_share)
  double iou64_before = -1, iou64_after = -1;  ///< model vs the 64³ input off its surface (-1: no SDF given)
};

/// A cylinder of a fine input (canonical frame) along recipe axis r of orientation o: its axis in that
/// extrusion's (u, v) (profile_axes) and its extent along r (lo, hi).
AxisCylinder recipe_cylinder(const AxisCylinder& c, const Orientation& o, Axis r);

/// Refines `m` in place against `fine` as the header says (recipe, orientation, templates and
/// constraints kept; dimension values, placements and plane values change). Error as
/// FineModelVoxelizer::create.
/// `canonical_sdf` (optional, 64³, canonical frame, negative inside): the input the fine input was
/// made with, for sdf_planes. Error (InvalidValue) also for an SDF of another size.
Expected<FineRefineReport> fine_refine(ParametricModel& m, const FineOccupancy& fine, const FineRefineOptions& opt = {},
                                       const Grid3f* canonical_sdf = nullptr);

}  // namespace prismcad
