#pragma once
// Head selection (paper section 4.3): the canonical input is decoded by every head (recipe) of the
// extrusion network in each orientation, and the (head, orientation) pairs are ranked by BCE(φ, input
// occupancy), lowest first. The best pair drives the rest of the pipeline; any other can be chosen
// instead (the GUI's head gallery, `prismcad reconstruct --head --orientation`).
//
// Orientation sets (core/recipe/orientation.h): the paper's 3 (identity, 90° about x, 90° about y),
// the 6 axis permutations (which input axis is recipe z, which is recipe x), or all 12 (also the sign
// of recipe z, since recipes are not symmetric in z: B puts its boss on the top face). Indices written
// to files are always indices into all_orientations(), whatever set was evaluated.

#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/net/extrusion_net.h"
#include "core/voxel/grid.h"

namespace prismcad {

/// Values are written to files: never reuse one.
enum class OrientationSet : int { Paper3 = 3, Permutations6 = 6, All12 = 12 };

/// The orientations of a set, as entries of all_orientations().
std::vector<Orientation> orientation_set(OrientationSet set);
/// "3", "6" or "12" (also "paper", "permutations", "all"); error names the text.
Expected<OrientationSet> parse_orientation_set(const std::string& s);

/// What orders the pairs. Values are written to files: never reuse one.
enum class RankCriterion : int {
  Bce = 0,  ///< BCE(φ, input occupancy), lowest first (the paper)
  /// IoU of φ < 0 with the input's occupancy less kExtrusionPenalty per extrusion beyond the first,
  /// highest first (BCE breaks ties): an extrusion more must earn its IoU.
  Iou = 1,
  /// Reconstruction only (core/infer/pair_search.h): the pairs are ordered by the description length
  /// of their synthesis from the input, the network's BCE breaking ties. rank_heads orders by BCE.
  Synthesis = 2,
};
/// What RankCriterion::Iou charges for each extrusion of a recipe beyond the first.
constexpr double kExtrusionPenalty = 0.01;
/// The RankCriterion::Iou score of a pair (higher is better).
double iou_rank_score(const HeadResult& r);
/// "bce", "iou" or "synthesis"; error names the text.
Expected<RankCriterion> parse_rank_criterion(const std::string& s);

struct HeadSelectionOptions {
  OrientationSet orientations = OrientationSet::Permutations6;  ///< which orientations to try
  RankCriterion rank = RankCriterion::Bce;                       ///< what orders the pairs
  bool keep_phi = true;       ///< keep every pair's φ (the head gallery and --mesh need it)
  bool keep_profiles = true;  ///< keep every pair's profile images
};

/// One ranked (head, orientation) pair.
struct RankedHead {
  HeadResult result;          ///< φ, profiles, envelopes, BCE, IoU (recipe frame)
  int orientation_index = 0;  ///< index into all_orientations()
  /// RankCriterion::Synthesis (core/infer/pair_search.h): the description length of the pair's
  /// synthesis from the input, bits (-1: not scored).
  double synthesis_bits = -1;
  /// A pair the synthesis added: its envelopes are the synthesis's planes, it has no φ or profile
  /// images, and its BCE is the network's for the same pair when that was evaluated (else -1).
  bool synthesized = false;
};

struct HeadRanking {
  std::vector<RankedHead> pairs;  ///< best first by the options' criterion; ties keep head then orientation order
  double seconds = 0;             ///< wall time of the network evaluation
};

/// Ranks every (head, orientation) pair for a canonical 64³ SDF (voxel units, negative inside).
Expected<HeadRanking> rank_heads(const ExtrusionNet& net, const Grid3f& canonical_sdf,
                                 const HeadSelectionOptions& options = {});

/// φ of a ranked pair mapped from the recipe frame back to the canonical input frame.
Grid3f phi_in_input_frame(const RankedHead& pair);

}  // namespace prismcad
