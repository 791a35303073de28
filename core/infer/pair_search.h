#pragma once
// Pair search by synthesis (issue 19): every (recipe, orientation) pair is scored by how well it can
// explain the input with profiles taken from the input itself, not by how well the network's decoded
// φ matches it. For a pair, the planes are tried at the input's extent and layer boundaries (the
// slices where its cross-section changes most) in every assignment to the recipe's envelope arrays, and
// each extrusion's profile is the IoU-optimal voxel mask given the planes and the other extrusions
// (refine_model.h ModelVoxelizer::optimal_profile; fit_recipe_masks's start, without its coordinate
// descent, for time); the pair's
// score is a description length in bits:
//
//   bits = bits_per_voxel · Σ wrong voxels min(1, |sdf| / surface_band)   (the input given the model)
//        + Σ extrusions bits_per_plane · 2 + Σ loops bits_per_loop          (the model)
//
// (a wrong voxel within half a voxel of the input's surface is partly inside: which side the 64³ grid
// puts it on is up to sampling, so it costs little; surface_weights, soft_errors)
// so an extrusion more must explain more voxels than it costs (an extrusion with a bored profile, two
// loops, costs 2 · 6 + 2 · 24 = 60 bits: 60 voxels). The network's BCE breaks ties. After the few best
// pairs' loops are fitted (sketches from the input's profiles), fitted_bits scores them again with the
// sketches' own parameters in place of the loop estimate.
//
// Symmetry: pairs that express the same set of occupancies are scored once (pair_symmetry_key): the
// profiles are free masks and planes not shared are free, so (1) an extrusion's direction along its
// axis matters only where the recipe shares planes (all recipes share planes only between z
// extrusions: the sign of recipe z), and not even there for the stacks of joins B, G and K, which
// read the same upside down, (2) recipe x and y matter only through the extrusions along them,
// (3) a base followed only by joins, or only by intersections, is the same in any order (F, L, N), and
// the cuts of a base followed only by cuts commute (J). Of the 18 × 12 = 216 pairs, 100 are distinct.

#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/infer/head_selection.h"
#include "core/infer/refine_model.h"
#include "core/model/parametric_model.h"
#include "core/recipe/orientation.h"
#include "core/voxel/grid.h"

namespace prismcad {

struct SynthesisOptions {
  double bits_per_voxel = 1.0;   ///< a voxel the model gets wrong (they lie on the surface: in or out)
  /// Half-width in voxels of the surface band where a voxel is only partly inside (input_fractions):
  /// a wrong voxel costs bits_per_voxel times how clearly it is inside or outside. 0: every wrong voxel
  /// costs bits_per_voxel (the behaviour before the band).
  double surface_band = 0.5;
  double bits_per_plane = 6.0;   ///< log2 64: a plane at voxel resolution
  double bits_per_loop = 24.0;   ///< a loop before its sketch is known: 4 values at 6 bits
  double bits_per_parameter = 6.0;  ///< a fitted sketch's dimension or placement value
  /// With a fine input: a fitted model that fills a round through hole of the input (through_holes.h)
  /// costs this much more, as two loops. Wrong voxels cannot weigh a small hole (a Ø1.5 hole through a
  /// 3-voxel plate is 5 voxels, less than its circle's 18 bits), but the input's topology is part of
  /// what the model must explain, and a through hole is a feature a designer always draws. When the
  /// best fitted model fills holes along an input axis, the single extrusion along that axis (a plate
  /// extruded through its thickness, where its holes go) is fitted too. 0: holes are not counted.
  double bits_per_missed_hole = 48.0;
  /// Fitted models whose bits differ from the best's by less than this are ties, which the network's
  /// BCE breaks (less than one parameter: below the code's resolution). 0: exact ties only.
  double tie_bits = 6.0;
  int min_loop_pixels = 8;       ///< mask components smaller than this are specks, not loops
  int layers = 2;                ///< layer boundaries per axis tried as planes, besides the extent's ends
  int max_combinations = 64;     ///< plane assignments tried per pair (fewer layers when there are more)
};

/// One pair's synthesis from the input.
struct PairSynthesis {
  int recipe = 0;
  int orientation = 0;   ///< index into all_orientations()
  int same_as = -1;      ///< index (into the returned list) of the pair it is symmetric to, or -1
  MaskFit fit;           ///< planes and profiles (recipe frame), IoU (empty for a symmetric copy)
  long errors = 0;       ///< voxels the masks get wrong (union - intersection)
  double soft = 0;       ///< the wrong voxels weighted by how clearly they are in or out (soft_errors);
                         ///< the bits' voxel term
  int loops = 0;         ///< loops of the profiles (outer and holes, specks left out)
  int extrusions = 0;    ///< extrusions with a non-empty profile
  double bits = 0;       ///< the description length (header)
  double bce = -1;       ///< the network's BCE for the pair when it was evaluated (-1: not)
};

/// Key of the class of pairs that express the same occupancies (header); equal keys, equal pairs.
std::string pair_symmetry_key(int recipe, const Orientation& o);

/// Loops of a 64² profile mask: 4-connected inside components and 8-connected enclosed outside
/// components, each of at least `min_pixels`.
int count_mask_loops(const std::vector<uint8_t>& mask, int min_pixels);

/// What a wrong voxel costs, per voxel of the input (its signed distance in voxel units): min(1,
/// |sdf| / band). A voxel whose centre lies within `band` of the input's surface is partly inside and
/// partly outside (band 0.5: the surface passes through the voxel), so calling it in or out is nearly
/// the same; a voxel clearly inside or outside costs 1. band <= 0: every voxel 1.
Grid3f surface_weights(const Grid3f& canonical_sdf, double band);
/// Σ over the voxels where `occupancy` and `input` differ of `weights` (all three in one frame, one
/// size); with weights all 1 the count of wrong voxels.
double soft_errors(const Grid3u8& occupancy, const Grid3u8& input, const Grid3f& weights);

/// The description length of a mask fit (header).
double synthesis_bits(double errors, int extrusions, int loops, const SynthesisOptions& opt);
/// The description length of a fitted model with `errors` wrong voxels: planes as above, every
/// sketch's parameters (dimensions and the placement: 2 translation values, the scale) at
/// bits_per_parameter.
double fitted_bits(const ParametricModel& m, double errors, const SynthesisOptions& opt);
/// fitted_bits of a model with its errors measured against the input (soft_errors with opt's band).
Expected<double> fitted_bits(const ParametricModel& m, const Grid3f& canonical_sdf, const SynthesisOptions& opt);

/// Every distinct (recipe, orientation) pair scored, lowest bits first (BCE, then recipe and
/// orientation order, break ties; a class of symmetric pairs by the best BCE among them); the
/// symmetric copies follow with same_as set, the scores of the pair they copy and no fit (the fit is
/// in the representative's recipe frame). `bce(recipe, orientation)` gives the network's BCE or -1 (may be empty).
Expected<std::vector<PairSynthesis>> synthesize_pairs(const Grid3f& canonical_sdf, const SynthesisOptions& opt = {},
                                                      const std::vector<std::vector<double>>& bce = {});

}  // namespace prismcad
