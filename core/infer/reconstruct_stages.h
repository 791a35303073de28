#pragma once
// The stages of Reconstructor::run (core/infer/reconstruct.h), internal to pc_infer. Data flows one way:
//
//   pair search      pair_search.cpp      which (recipe, orientation) pairs are tried, in which order
//         |                               (an override, the ranking, the single extrusions per axis)
//   profile fitting  profile_fitting.cpp  per pair: loops of the decoded profiles and of the input's
//         |                               optimal profiles, retrieved and fitted (fit_pair, fit_single,
//         |                               input_profile_loops, fit_image_loops, fit_one)
//   intent           intent.cpp           the design-intent choices: a loop's candidate by the input's
//         |                               surface (choose_by_boundary), cross-loop consistency (snap
//         |                               planes, concentric circles, equal_circle_holes)
//   assembly         assembly.cpp         the model of a pair's chosen candidates (assemble), refined
//         |                               against the input, given its intent and its hole features
//         |                               (hole_features.h) (prepare_model)
//   repair           repair.cpp           the build with build_repair.h's repairs and candidate swaps
//                                         (build_with_swaps), rebuild_with_candidate
//
// reconstruct.cpp holds Reconstructor::load and run(), which calls the stages in that order. Profile
// fitting of the input's profiles assembles the pair's current model (assembly.cpp's assemble) to know
// the other extrusions: the one place a later stage's code is called earlier.

#include <chrono>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/infer/reconstruct.h"
#include "core/infer/retrieval.h"
#include "core/net/profile_autoencoder.h"
#include "core/sketch/template_library.h"

namespace prismcad {

struct Reconstructor::Impl {
  ExtrusionNet net;
  ProfileAutoencoder ae;
  RetrievalIndex index;
  TemplateLibrary lib;
  /// Per index entry: its template (turned) and the variation's dimension values.
  std::vector<const Sketch*> entry_template;
  std::vector<std::vector<std::pair<std::string, double>>> entry_values;
  std::map<std::pair<std::string, int>, Sketch> turned;  ///< (template, quarter turns) -> turned template
  std::map<std::string, int> default_entry;  ///< template -> entry of its variation 0, not turned

  Impl(ExtrusionNet n, ProfileAutoencoder a) : net(std::move(n)), ae(std::move(a)) {}
};

namespace reconstruct_stages {

using Clock = std::chrono::steady_clock;
inline double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

/// "pair F/o1": how repairs name a (head, orientation) pair.
std::string pair_tag(const RankedHead& pair);

// ---- pair search (pair_search.cpp) ----

/// The order in which pairs of res.ranking are tried: the override of opt.head / opt.orientation
/// first (decoding that pair when its orientation was not evaluated: it is appended to the ranking),
/// else every pair in rank order.
Expected<std::vector<int>> pair_order(const Reconstructor::Impl& im, const Grid3f& canonical_sdf, const ReconstructOptions& opt,
                                      HeadRanking& ranking);
/// The best-ranked recipe A pair whose recipe z is input axis `axis`, or -1.
int best_single_extrusion_pair(const HeadRanking& ranking, int axis);

/// A pair the synthesis chose: its index in the ranking (appended, RankedHead::synthesized) and the
/// planes and profiles it was scored with.
struct SynthesizedPair {
  int pair = 0;
  MaskFit fit;
  long errors = 0;
  int extrusions = 0, loops = 0;
  int z_axis = 2;  ///< the input axis of its recipe z
  int recipe = 0;
};
/// RankCriterion::Synthesis: every pair scored (synthesize_pairs, the network's BCE as the tie-break);
/// each of the ranking's pairs gets its class's synthesis_bits, and the opt.synthesis_pairs best
/// classes are appended to the ranking as synthesized pairs (envelopes from their planes), best first;
/// a class that scores exactly as one taken (errors, extrusions, loops) is the same explanation and
/// is skipped, unless one of the two is a single extrusion (recipe A) along another input axis; so is
/// one that scores so as a pair of `taken` (those fitted already).
Expected<std::vector<SynthesizedPair>> synthesis_pairs(const Grid3f& canonical_sdf, const ReconstructOptions& opt,
                                                       HeadRanking& ranking, const std::vector<SynthesizedPair>& taken = {});

// ---- profile fitting (profile_fitting.cpp) ----

struct PairAttempt {
  std::vector<LoopResult> loops;
  std::string failure;  ///< why the pair gave no candidates (empty when it did)
};

bool better(const LoopCandidate& a, const LoopCandidate& b);
/// Search and fits of one loop whose embedding is `emb`; with `sdf` (the loop's query SDF, the mask's
/// frame) a loop no template fits well also gets a polygon candidate (ReconstructOptions::polygon_below,
/// polygon_below_hole when `hole`, which the result carries as LoopResult::hole). `surface`: the loop
/// choice will judge the candidates by the input's surface (an outline with arcs then competes within
/// its IoU window, LoopCandidate::needs_surface).
LoopResult fit_one(const Reconstructor::Impl& im, const Grid2u8& mask, const RasterFrame& frame, const std::vector<float>& emb,
                   const ReconstructOptions& opt, Reconstructor::LoopTimings& t, const Grid2f* sdf = nullptr,
                   bool hole = false, bool surface = false);
/// Loops, retrieval and fits of one pair's decoded profile images.
Expected<PairAttempt> fit_pair(const Reconstructor::Impl& im, const RankedHead& pair, const ReconstructOptions& opt,
                               ReconstructTimings& t, const Progress* progress);
/// Loops of one profile image, embedded, retrieved and fitted (fit_one), tagged with extrusion e; with
/// `field` (the input's, loop_choice.h) each loop's candidates are chosen by it (choose_by_boundary).
Expected<std::vector<LoopResult>> fit_image_loops(const Reconstructor::Impl& im, const Grid2f& image, const ProfileLoopOptions& lo,
                                                  int e, const ReconstructOptions& opt, ReconstructTimings& t,
                                                  const Grid2f* field = nullptr);
/// Loop extraction from an optimal profile (64², one pixel per voxel column, -1 inside).
ProfileLoopOptions input_loop_options(const ReconstructOptions& opt);
/// The input-profile stage (ReconstructOptions::input_profiles): extrusion by extrusion, the loops of
/// the IoU-optimal profile given the input replace the decoded ones when the model gets closer to the
/// input. The planes are first searched against the input (refine_model, planes only) so that the
/// optimal profiles are taken between planes where the part is.
/// `fine` (the fine input, when run() has one and opt.fine_profiles): the optimal profiles are taken at
/// its resolution (fine_profile_image) and the loops chosen by its field.
Status input_profile_loops(const Reconstructor::Impl& im, const RankedHead& pair, std::vector<LoopResult>& loops,
                           const Grid3f& input, const CanonicalTransform& tr, const ReconstructOptions& opt,
                           ReconstructTimings& t, std::vector<std::string>& notes, const FineOccupancy* fine = nullptr);
/// A single extrusion straight from the input for `pair` (a recipe A pair): its planes span the part
/// along the pair's recipe z, its profile is the optimal one between them (for one extrusion, the
/// majority of each column), fitted like a decoded profile. Empty when the profile gives no outer loop.
Expected<std::vector<LoopResult>> fit_single(const Reconstructor::Impl& im, const RankedHead& pair, const Grid3f& canonical_sdf,
                                             const CanonicalTransform& tr, const ReconstructOptions& opt, ReconstructTimings& t,
                                             const FineOccupancy* fine = nullptr);

/// The loops of a synthesized pair: each extrusion's synthesis profile split into loops and fitted
/// (fit_image_loops, chosen by the input's surface between its planes). Empty when the base has no
/// outer loop.
Expected<std::vector<LoopResult>> fit_synthesized(const Reconstructor::Impl& im, const RankedHead& pair, const MaskFit& fit,
                                                  const Grid3f& canonical_sdf, const ReconstructOptions& opt, ReconstructTimings& t,
                                                  const FineOccupancy* fine = nullptr);

/// Fine profiles (ReconstructOptions::fine_profiles): an n² profile image of a fine input (-1 inside,
/// +1 outside), the loop options that read it (one pixel per fine column, 64 / n voxels; specks as
/// ReconstructOptions::fine_min_area) and the loop choice's field from the fine input.
struct FineProfileImage {
  Grid2f image;
  ProfileLoopOptions loops;
  Grid2f field;  ///< loop_choice.h fine_extrusion_field; empty when the span gives none
};
/// The image of an n² mask (mask[u * n + v], FineModelVoxelizer's layout) and extrusion x's field
/// between its planes from `recipe_fine` (the fine input in the recipe frame).
FineProfileImage fine_profile_image(const std::vector<uint8_t>& mask, const FineOccupancy& recipe_fine, const ModelExtrusion& x,
                                    const ReconstructOptions& opt);

// ---- intent (intent.cpp) ----

/// The loop choice of loop_choice.h: the candidates within the IoU window of the best (the best-scored
/// of each template, at most max_candidates) are refitted to `field` and scored; the lowest cost moves
/// to the front (the others keep their order).
void choose_by_boundary(LoopResult& lr, const Grid2f& field, const LoopChoiceOptions& opt);
/// Cross-loop consistency of an assembled (and refined) model, as ReconstructOptions::snap says:
/// planes snapped, nearly concentric circles made concentric, hole circles of nearly one size equal.
/// One note per action ("consistency: ...").
void apply_design_intent(ParametricModel& m, const ReconstructOptions& opt, std::vector<std::string>& notes);
/// The design-intent relations of core/model/design_intent.h applied to `m`, each guarded by the
/// model's IoU with `input` (when given); returns "rule: what" per relation applied, notes what it did.
std::vector<std::string> relations_for(ParametricModel& m, const Grid3f* input, const DesignIntentOptions& o,
                                       std::vector<std::string>& notes);

// ---- assembly (assembly.cpp) ----

/// The recipe's decoded arrays (recipe.arrays order) from per-extrusion start / end arrays.
std::vector<std::vector<float>> decoded_arrays(const Recipe& recipe, const std::vector<std::vector<float>>& starts,
                                               const std::vector<std::vector<float>>& ends);
/// The recipe made of the extrusions `keep` of `recipe` (same axes and Booleans, in order), or -1.
int reduced_recipe_of(const Recipe& recipe, const std::vector<int>& keep);
/// Extrusions of the pair's recipe with at least one outer loop.
std::vector<int> kept_extrusions(const Recipe& recipe, const std::vector<LoopResult>& loops);
/// The model of a pair's loops' chosen candidates: planes from the envelope arrays, holes merged.
Expected<ParametricModel> assemble(const RankedHead& pair, const std::vector<LoopResult>& loops, const CanonicalTransform& tr,
                                   std::vector<std::string>* notes);

/// A pair's model ready to build: assembled from the loops' chosen candidates, refined against the
/// input and given its intent (as the options say), with the unrefined model kept as the fallback.
struct PreparedModel {
  ParametricModel model;
  ParametricModel unrefined;
  /// `model` before its hole features (ReconstructOptions::hole_features), when it has any: built
  /// when the model with them gives no valid solid.
  ParametricModel without_holes;
  RefineReport refine;
  bool refined = false;
  double iou = -1;                 ///< model_input_iou of `model`
  std::vector<std::string> notes;  ///< what assembly, refinement and snapping did
  std::vector<std::string> relations;  ///< design-intent relations applied to `model`
};
/// `fine`: the fine input, when run() was given one: the model is then also refined against it
/// (fine_refine.h) after the 64³ refinement.
Expected<PreparedModel> prepare_model(const RankedHead& pair, const std::vector<LoopResult>& loops, const CanonicalTransform& tr,
                                      const Grid3f* input, const ReconstructOptions& opt, ReconstructTimings& t,
                                      const FineOccupancy* fine = nullptr);
/// The options of the quick preparation that ranks pairs: the planes are searched but the sketches
/// not refitted (the input's profiles already put them close); the pair built gets the full refinement.
ReconstructOptions quick_options(const ReconstructOptions& opt);

// ---- repair (repair.cpp) ----

/// The loop whose swap to its next candidate loses the least fitted IoU, or -1 when none is left.
int next_swap(const std::vector<LoopResult>& loops);
/// Builds the model of `res` (its loops' chosen candidates, prepared by prepare_model), with the
/// repairs of build_repair.h, then (up to `swaps` times) the next candidate of a loop. Fills model,
/// solid, valid, refine, repairs.
Status build_with_swaps(ReconstructResult& res, const ReconstructOptions& opt, int swaps);

}  // namespace reconstruct_stages
}  // namespace prismcad
