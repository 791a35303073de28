#pragma once
// Refinement of a reconstructed model against the input itself (a stage the paper does not have).
//
// The paper fits each sketch to its decoded profile image and takes the planes from the decoded
// envelope arrays. Both come out of a 128-number embedding and are blurred: a sketch fitted perfectly
// to a blurred profile still misses the part by a voxel or two along every edge, and a plane decoded
// one slice off costs a whole layer. Here the assembled ParametricModel is adjusted to the input
// occupancy (sdf < 0):
//  * every plane (the planes the recipe shares move together) is searched over each voxel boundary
//    within `plane_range` of its value; the IoU changes only where a plane crosses a voxel centre, so
//    the integer positions are all the distinct choices;
//  * every sketch is re-fitted with Nelder-Mead (fit_sketch.h refit_sketch: its dimensions and
//    placement, with a libslvs solve at each evaluation, so it keeps its constraints and stays
//    editable) against the IoU of the WHOLE model with the input, the other sketches and planes held;
//  * the two alternate for `rounds` rounds, or until a round improves the IoU by less than `min_gain`.
// A change is kept only when it raises the IoU. Fitting the whole model at once is what aligns a cut's
// profile with the boss it cuts and a boss with the plate it stands on: each edge goes where the input
// has its edge, so edges that coincide in the part coincide in the model.
//
// The objective is the IoU of the model's exact voxelization (point samples at voxel centres, in the
// recipe frame) with the input, computed on bit-packed voxel columns (ModelVoxelizer): one evaluation
// after a sketch change is a 64² scan conversion and 4,096 word operations per extrusion.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/infer/fine_refine.h"
#include "core/model/parametric_model.h"
#include "core/voxel/grid.h"

namespace prismcad {

/// Exact voxelization of a model (voxel (i, j, k) of the recipe frame is inside when the recipe's
/// Booleans of "the profile contains the voxel centre in (u, v) and start <= centre <= end along the
/// axis" say so: the point-sampled voxelization of voxelize_recipe) compared with an input occupancy.
/// Voxels are packed along recipe-frame z: bit k of word 64 i + j is voxel (i, j, k). 64³ grids only.
/// The optimal profile of an extrusion along x or y works on the same voxels packed along its axis,
/// so that each profile column is one word there as it is along z.
class ModelVoxelizer {
 public:
  /// For model `m` (its recipe, orientation and extrusions) against the input `canonical_sdf` (64³,
  /// canonical frame, negative inside). Error (InvalidValue) for another grid size or a model whose
  /// extrusions do not match its recipe.
  static Expected<ModelVoxelizer> create(const ParametricModel& m, const Grid3f& canonical_sdf);

  /// IoU of the model as last set with the input (1 when both are empty).
  double iou() const;
  /// Intersection and union voxel counts of the current model with the input.
  std::pair<long, long> counts() const;

  /// Replaces extrusion e's profile (one byte per (u, v) voxel column, 1 inside; 64² row-major by u).
  void set_profile(int e, const std::vector<uint8_t>& mask);
  /// Extrusion e's current profile mask (as set_profile takes it).
  const std::vector<uint8_t>& profile(int e) const { return x_[size_t(e)].mask; }
  /// Replaces extrusion e's planes.
  void set_planes(int e, double start, double end);
  /// The 64² mask of a placed profile (its voxel centres inside, even-odd rule), ORed into `mask`.
  static void add_profile(const Profile& placed, std::vector<uint8_t>& mask);
  /// The 64² mask of an extrusion's sketches (their regions united).
  static std::vector<uint8_t> extrusion_mask(const ModelExtrusion& x);
  /// The IoU-optimal profile of extrusion e given its planes and every other extrusion: a profile
  /// column (u, v) controls exactly the voxels of its segment between the planes, so the column's
  /// change of intersection and union with the input is known on its own, and the best set of columns
  /// for the ratio comes from Dinkelbach's iteration (take the columns whose intersection gain exceeds
  /// the current IoU times their union gain, until the IoU stops rising). 64² mask as set_profile's;
  /// empty (all 0) when no column helps.
  std::vector<uint8_t> optimal_profile(int e) const;
  /// Every extrusion's IoU-optimal profile in turn, from `neutral` (one 64² mask per extrusion: an
  /// intersection full, a join or a cut empty), two sweeps (one for a single extrusion); with
  /// `two_orders` also from a full base slab (what cuts it first, then the base, then the joins), the
  /// better of the two kept. The second order finds cuts across the base that the first cannot: a base
  /// that leaves out the columns a cut would carve gives that cut nothing to gain. `ops` are the
  /// extrusions' Booleans in recipe order. Returns the IoU the profiles reach.
  double set_optimal_profiles(const std::vector<std::vector<uint8_t>>& neutral, const std::vector<BoolOp>& ops, bool two_orders);
  /// The input's occupancy (sdf < 0), canonical frame.
  static Grid3u8 input_occupancy(const Grid3f& canonical_sdf);
  /// The current occupancy, recipe frame (for tests and views).
  Grid3u8 occupancy() const;

 private:
  void rebuild(int e);
  void combine() const;
  /// Extrusion e's words packed along `layout` (extrusion_words in the .cpp; layout z is `words`),
  /// made when first asked for after a change.
  const std::vector<uint64_t>& layout_words(int e, int layout) const;
  struct Extrusion {
    int axis = 2;
    int op = 0;
    double start = 0, end = 0;
    std::vector<uint8_t> mask;
    std::vector<uint64_t> words;
    mutable std::array<std::vector<uint64_t>, 2> along_xy;  ///< packed along x and along y
    mutable std::array<bool, 2> along_xy_ok{false, false};
  };
  std::vector<Extrusion> x_;
  std::vector<uint64_t> input_;
  std::array<std::vector<uint64_t>, 2> input_xy_;  ///< the input packed along x and along y
  mutable std::vector<uint64_t> model_;
  mutable bool dirty_ = true;
};

/// The IoU-optimal set of profile columns (n², row-major by u) when column c, switched on, changes
/// the model's intersection with the input by di[c] and its union by du[c], from `inter` and `uni`
/// with every column off: Dinkelbach's iteration for the ratio (take the columns with di - lambda du
/// > 0, lambda the IoU), then the simplest of the equally good masks (simplify_free_columns, the
/// columns with di = du = 0 free). ModelVoxelizer's and FineModelVoxelizer's optimal_profile. Defined
/// for long and int32_t gains.
template <class Gain>
std::vector<uint8_t> optimal_columns(const std::vector<Gain>& di, const std::vector<Gain>& du, long inter, long uni, int n);

/// The simplest of the equally good profiles: in an n² mask (row-major by u), a hole (an enclosed
/// 8-connected outside component) whose columns are all `free` (columns whose value changes nothing:
/// the model is the same with them on or off, e.g. a cut's columns where nothing is left to cut) is
/// filled, then an inside component (4-connected) whose columns are all free is cleared. The IoU
/// stays the same; the loops the profile asks for do not grow (a cut over a through hole of the base
/// would otherwise take that hole as a loop of its own).
void simplify_free_columns(std::vector<uint8_t>& mask, int n, const std::vector<uint8_t>& free);

/// The extent of an occupancy along each of its axes in voxel boundaries: voxels lo[a] .. hi[a] - 1
/// hold all of it along axis a (lo = hi = 0 when it is empty).
struct OccupancyExtent {
  std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};
  bool empty() const { return hi[0] <= lo[0]; }
};
OccupancyExtent occupancy_extent(const Grid3u8& occupancy);

struct RefineOptions {
  int rounds = 3;                ///< plane search + sketch refits, at most this many times
  double min_gain = 1e-3;        ///< stop when a round raises the IoU by less than this
  int plane_range = 64;          ///< voxel boundaries searched on each side of each plane (64: the whole
                                 ///< grid, each plane goes to its best position given the rest)
  int sketch_evaluations = 120;  ///< Nelder-Mead evaluations per sketch per round
  int max_sketch_evaluations = 720;  ///< sketch evaluations in all (parts with many loops stop there)
  double initial_step = 0.06;    ///< relative simplex step (fit_sketch.h); the start is close already
  bool planes = true;            ///< search the planes
  bool sketches = true;          ///< refit the sketches
};

struct RefineReport {
  double iou_before = 0;         ///< model vs input before
  double iou_after = 0;          ///< and after
  int evaluations = 0;           ///< objective evaluations in all
  int rounds = 0;                ///< rounds run
  double ms = 0;                 ///< wall time
  std::vector<std::string> changes;  ///< one line per kept change, e.g. "extrusion 1 end 40.5 -> 42"
  FineRefineReport fine;         ///< the fine refinement after it (fine_refine.h; n == 0: none ran)
};

/// Refines `m` in place as the header says. The model's recipe, orientation, template names and
/// constraints are kept; only dimension values, placements and plane values change. Error
/// (InvalidValue) as ModelVoxelizer::create.
Expected<RefineReport> refine_model(ParametricModel& m, const Grid3f& canonical_sdf, const RefineOptions& opt = {});

/// How closely a recipe in an orientation can reproduce an occupancy when its profiles may be any
/// voxel masks: the recipe's expressive reach, independent of the sketch templates.
///  * Start: with `planes` given (per extrusion (start, end), recipe frame), those; else the part's
///    layer boundaries along each axis (its extent's ends and the `layers` slices where its section
///    changes most) are tried in every assignment to the recipe's planes (fewer layers when that
///    makes more than `max_combinations`, then each extrusion's two planes over all layers in turn),
///    each with the IoU-optimal profiles (ModelVoxelizer::optimal_profile) in two orders.
///  * Then coordinate descent for at most `max_rounds` rounds: each extrusion's optimal profile, and
///    a whole-grid plane search in which every profile is re-optimised at each candidate, until a
///    round gains less than 1e-9.
/// Used by `prismcad eval-heads` to decide whether a selected recipe is equivalent to the true one
/// (it expresses the true part). Checked there on the true recipe: it reaches IoU 0.99 on 96% of the
/// test parts; the rest are local optima (most on recipe N, three orthogonal joins).
struct MaskFit {
  double iou = 0;                                   ///< model vs occupancy after the fit
  std::vector<std::pair<double, double>> planes;    ///< per extrusion (start, end), recipe frame
  std::vector<std::vector<uint8_t>> profiles;       ///< per extrusion, 64² masks (set_profile's layout)
  int rounds = 0;
};
struct MaskFitOptions {
  int layers = 6;              ///< layer boundaries per axis tried as planes (besides the extent's ends)
  int max_combinations = 1024; ///< plane assignments tried jointly (fewer layers when there are more)
  int max_rounds = 8;          ///< coordinate descent rounds after the start
};
/// Error (InvalidValue) for a recipe index out of range, a grid that is not 64³, or `planes` of the
/// wrong length.
Expected<MaskFit> fit_recipe_masks(int recipe, const Orientation& orientation, const Grid3f& canonical_sdf,
                                   const std::vector<std::pair<double, double>>& planes = {}, const MaskFitOptions& opt = {});

}  // namespace prismcad
