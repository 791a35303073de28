#pragma once
// Fitting a constrained template to a loop mask (paper section 4.4): Nelder-Mead (NLopt LN_NELDERMEAD)
// over the template's driving dimensions and the sketch's placement (translation and uniform scale),
// maximising the IoU between the rasterised solved sketch and the target mask. Every evaluation writes
// the dimension values into the sketch and re-solves it with libslvs (SketchSolver, warm-started from
// the previous solution), so the fitted sketch keeps its design intent; a failed solve scores 0.
//
// Frames and units:
//  * target: a binary mask (Grid2u8, 1 inside; usually a ProfileLoop's query_mask) and `target_frame`,
//    the RasterFrame that maps its pixel coordinates to the placement frame; for a ProfileLoop that is
//    loop.frame, which maps query pixels to the profile plane's (u, v) in voxel units.
//  * placement: (u, v) = translation + scale * p_sketch (ModelSketch's convention; no rotation).
//  * optimisation variables (internal): each dimension relative to its starting value (value / v0,
//    bounded by the dimension's range), translation in units of the target's bounding box size, and the
//    natural log of the scale relative to the starting scale, so one initial step (`initial_step`)
//    means the same relative change for all of them.
// IoU: the solved, placed profile is scan-converted at target pixel centres (even-odd, as
// rasterize_mask with one sample per pixel) straight into intersection and union counts against
// per-row prefix sums of the target, with no image and no clipping: sketch area outside the target
// image lowers the IoU.
// Start: the given parameter values (e.g. a retrieved variation's), else the template's own, and the
// pose that aligns the solved sketch's bounding box with the target mask's (centres equal, scale the
// geometric mean of the width and height ratios).
// The sketch's dimensions and the scale are redundant for the IoU (scaling every length and dividing
// the scale gives the same raster): the fitted placement is what is determined, so compare placed sizes
// (dimension * scale) against truth, not bare dimensions.

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/common/expected.h"
#include "core/model/parametric_model.h"
#include "core/sketch/rasterize.h"
#include "core/sketch/sketch.h"
#include "core/voxel/grid.h"

namespace prismcad {

struct FitOptions {
  int max_evaluations = 400;   ///< objective evaluations (solve + raster) in all, restarts included
  int pose_first_evaluations = 0;   ///< first a Nelder-Mead run over the pose alone (no solves), at
                                    ///< most this many evaluations; 0: skip
  int restarts = 5;            ///< Nelder-Mead restarts from the best point (until stop_iou or the budget)
  double initial_step = 0.3;   ///< initial simplex step (relative, see the header)
  double restart_step_factor = 0.8;   ///< step multiplier at each restart
  double xtol_rel = 1e-4;      ///< NLopt relative tolerance on the variables
  double ftol_abs = 1e-5;      ///< NLopt absolute tolerance on the IoU
  double stop_iou = 0.99;      ///< early stop as soon as an evaluation reaches this IoU
  bool fit_dimensions = true;  ///< false: pose only (translation and scale)
  bool fit_scale = true;       ///< false: keep the bounding-box scale and let the dimensions size the
                               ///< sketch (the scale is redundant with them; always on for pose-only)
  double chord_tolerance = 0.05;  ///< arcs flattened to within this many target pixels for the IoU
  /// refit_sketch: each length dimension may go a factor `widen` below or above its start value where
  /// that leaves its range (the sketch returned carries the wider range). A template's range is for its
  /// variations; a part may be thinner or longer.
  double widen = 1.0;
};

struct FitResult {
  ModelSketch sketch;          ///< template, parameters, solved sketch, profile, placement, fitted_iou
  double iou = 0.0;            ///< best IoU against the target mask
  double start_iou = 0.0;      ///< IoU of the starting point (bounding-box aligned)
  int evaluations = 0;         ///< objective evaluations
  int failed_solves = 0;       ///< evaluations whose solve failed (scored 0)
  double seconds = 0.0;        ///< wall time of the fit
};

/// Intersection over union of two masks of the same size (1 when both are empty).
double mask_iou(const Grid2u8& a, const Grid2u8& b);

/// Fits template `tmpl` (its constraints and dimensions; points as the solver's first guess) to
/// `target` (1 inside) seen through `target_frame`. `initial` gives starting values by dimension name
/// (missing names keep the template's value; values are clamped into range). Error (InvalidValue) for
/// an empty target or a template without loops; Error (Solver) when the starting point does not solve.
Expected<FitResult> fit_sketch(const Sketch& tmpl, const std::vector<std::pair<std::string, double>>& initial,
                               const Grid2u8& target, const RasterFrame& target_frame, const FitOptions& opt = {});

/// Scores a solved sketch's profile (sketch units) placed by (u, v) = translation + scale * p: higher is
/// better, at most 1 (an IoU). Called once per evaluation.
using PlacedProfileScore = std::function<double(const Profile& profile, Vec2d translation, double scale)>;

/// Nelder-Mead as fit_sketch, from a placed, solved sketch (its dimension values, translation and scale
/// are the start) maximising `score` instead of a 2D IoU: the refinement of core/infer/refine_model.h
/// scores the 3D model the sketch is part of. Translations move in units of the placed sketch's larger
/// side. FitResult::iou is the best score. Error (Solver) when the start does not solve. A start whose
/// length dimensions lie within a factor `room` (2) of a bound of their range is first re-scaled
/// (rescale_for_room: the lengths divided by k, the placement scale times k), so a feature may shrink
/// or grow past what the bound allowed at the old scale (a wall thinner than the template's least width).
Expected<FitResult> refit_sketch(const ModelSketch& start, const PlacedProfileScore& score, const FitOptions& opt = {});

/// The factor k of that re-scaling for dimension `values` of `sketch`: 1 when every length dimension
/// (with a positive value) lies at least `room` times inside both bounds; else the k that leaves the
/// tightest one equal room below and above (lengths / k).
double rescale_for_room(const Sketch& sketch, const std::vector<std::pair<std::string, double>>& values, double room = 2.0);

/// The same with the template's own dimension values as the start.
Expected<FitResult> fit_sketch(const Sketch& tmpl, const Grid2u8& target, const RasterFrame& target_frame,
                               const FitOptions& opt = {});

}  // namespace prismcad
