#pragma once
// Choosing between a loop's fitted template candidates by the input's surface (a stage the paper does
// not have). The 2D fits (fit_sketch.h) rank candidates by pixel IoU on the loop's query mask; a hole
// of a few voxels covers ~50 profile pixels, where a circle, an octagon and a D shape fitted to it
// differ by a pixel or two, so the IoU cannot tell them apart and the winner is noise.
//
// Here each candidate is scored by how far its boundary lies from the input's zero level set at
// sub-voxel precision:
//  * the field: the input SDF (recipe frame, voxel units, negative inside) averaged over the voxel
//    slices of the extrusion's span (the middle of it: `trim` of the span is left out at each end, so
//    that rounded caps do not pull the level set in), one value per profile column (u, v), at the
//    column's centre (i + 0.5, j + 0.5). Along a wall the extrusion makes, the input's zero crossing
//    is the same in every slice, so the mean keeps it;
//  * the boundary: points every `spacing` voxels along the placed profile's curves, the field read
//    bilinearly at each; the residual is clamped at `clamp` voxels (a part of the boundary the input
//    does not show, e.g. where another extrusion covers it, then costs every candidate alike);
//  * each candidate is first re-fitted (Nelder-Mead over its dimensions and placement, libslvs solves:
//    fit_sketch.h refit_sketch) to minimise the RMS of those residuals, so every family is compared
//    at its best, not at the pose the pixel fit left it in;
//  * cost = RMS + per_dimension * (driving dimensions) + per_edge * (curves beyond the first): the
//    simpler, more regular template (a circle: one dimension, one curve) is beaten only by a boundary
//    that is closer by more than what its extra freedom buys. The weights were measured on synthetic
//    parts whose true loops are known (see the README's reconstruction section).

#include <vector>

#include "core/common/expected.h"
#include "core/model/parametric_model.h"
#include "core/recipe/recipe.h"
#include "core/voxel/fine_occupancy.h"
#include "core/voxel/grid.h"

namespace prismcad {

struct LoopChoiceOptions {
  bool enabled = true;          ///< false: candidates stay in their pixel-IoU order
  double iou_window = 0.1;      ///< candidates within this fitted IoU of the best loop's are compared
  int max_candidates = 6;       ///< ... at most this many templates (the best-scored of each template)
  double trim = 0.25;           ///< share of the span left out at each end when averaging slices
  double spacing = 0.25;        ///< voxels between boundary samples
  int max_samples = 600;        ///< at most this many samples per boundary (spacing grows beyond)
  double clamp = 1.5;           ///< residuals clamped at this many voxels
  double per_dimension = 0.02;  ///< cost of a driving dimension, voxels of RMS
  double per_edge = 0.01;       ///< cost of a curve beyond the first, voxels of RMS
  int refit_evaluations = 120;  ///< Nelder-Mead evaluations of the boundary refit (0: no refit)
  double refit_step = 0.05;     ///< its relative initial step (fit_sketch.h)
  double place_rms = 0.15;      ///< the winner is placed by its boundary refit when that comes this
                                ///< close (RMS, voxels); else it keeps its pixel fit
  /// A free-form outline with arcs competes only when its boundary (refitted) lies within this of the
  /// surface's RMS of the straight outline's (voxels): it has far fewer dimensions, so the cost per
  /// dimension would prefer it also where its arcs cut across a bend they do not follow.
  double polygon_arcs_rms = 0.15;
};

/// The field of an extrusion along `axis` (recipe frame) between planes start < end: per profile
/// column (u, v) (ModelVoxelizer's columns: along z (u, v) = (x, y), along x (y, z), along y (z, x)),
/// the mean of `recipe_sdf` over the voxels whose centres lie in the middle of the span (see the
/// header; at least the one slice nearest the span's centre). 64² (or the grid's size), row-major by
/// u as Grid2's index. Error (InvalidValue) for a grid that is not cubic or an empty span.
Expected<Grid2f> extrusion_field(const Grid3f& recipe_sdf, Axis axis, double start, double end,
                                 const LoopChoiceOptions& opt = {});

/// The field of an extrusion from a fine input (core/voxel/fine_occupancy.h) in the recipe frame
/// (fine_refine.h fine_to_recipe_frame): per fine column (u, v) (the column layout above, n²), inside
/// when more than half of its cells whose centres lie in the middle of the span (the trim above; at
/// least the one cell nearest the span's centre) are inside; the field is the 2D signed distance of that
/// mask (voxel units, negative inside, the level set half way between inside and outside column
/// centres), with the grid's spacing 64 / n so that sample_field reads it in voxel units. Error
/// (InvalidValue) for an empty fine input or an empty span.
Expected<Grid2f> fine_extrusion_field(const FineOccupancy& recipe_fine, Axis axis, double start, double end,
                                      const LoopChoiceOptions& opt = {});

/// The field read bilinearly at (u, v) in voxel units (column (i, j) holds the value at origin +
/// (i + 0.5, j + 0.5) * spacing, the grid's own; 64² fields have origin 0, spacing 1; clamped to the
/// grid's edge).
double sample_field(const Grid2f& field, Vec2d uv);

/// RMS over the boundary samples of a placed profile (voxel units) of the field, each residual
/// clamped at opt.clamp. 0 samples (an empty profile): opt.clamp.
double boundary_rms(const Profile& placed, const Grid2f& field, const LoopChoiceOptions& opt = {});

/// RMS over the boundary samples of `from` (placed, voxel units) of their distance to the boundary of
/// `to`, each clamped at opt.clamp: how far `to` strays from `from` where `from` goes (a notch in
/// `from` that `to` cuts across costs what the notch is deep). 0 samples: opt.clamp.
double boundary_gap_rms(const Profile& from, const Profile& to, const LoopChoiceOptions& opt = {});

/// The template's complexity as the cost counts it: driving dimensions and curves of its loops.
struct SketchComplexity {
  int dimensions = 0;
  int curves = 0;
};
SketchComplexity sketch_complexity(const ModelSketch& s);

struct BoundaryScore {
  double rms = 0;     ///< after the refit
  double cost = 0;    ///< rms + the complexity terms
  bool refitted = false;  ///< the refit lowered the RMS (the sketch was replaced)
};

/// Refits `sketch` in place to the field (when opt.refit_evaluations > 0 and that lowers the RMS; its
/// constraints kept) and scores it.
BoundaryScore score_boundary(ModelSketch& sketch, const Grid2f& field, const LoopChoiceOptions& opt = {});

/// Index of the lowest cost (the first on ties), -1 for none.
int choose_boundary(const std::vector<BoundaryScore>& scores);

}  // namespace prismcad
