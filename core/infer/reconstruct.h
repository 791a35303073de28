#pragma once
// End-to-end reconstruction (paper section 4): a canonical 64³ SDF goes through the extrusion network
// (every head in every orientation, ranked by BCE; or, under RankCriterion::Synthesis, every recipe ×
// orientation synthesised from the input and ranked by description length, pair_search.h), the
// chosen pair's profile images are split into
// loops, each loop is embedded by the 2D autoencoder and matched against the template variations
// (retrieval.h), the best candidates are fitted with Nelder-Mead and libslvs (fit_sketch.h), holes are
// merged into their outer loop's sketch (compose_sketch.h), the envelope arrays give the planes
// (planes.h), and OpenCASCADE builds the solid (core/cad). When no valid solid comes out, the pipeline
// repairs within a budget: the loop repairs of build_repair.h, then the next fitted candidate of each
// loop, then the next-ranked (head, orientation) pair.
//
// Frames: the input is the canonical grid (voxel units, core/voxel/canonical_transform.h); the model
// and solid come back in world units through `transform` (identity for a bare .npy: voxel units).
// Thread safety: a Reconstructor holds the network and the index; run() is not to be called from two
// threads at once on one instance (the network is not thread-safe); separate instances may run
// concurrently.

#include <memory>
#include <string>
#include <vector>

#include "core/cad/build_repair.h"
#include "core/cad/cad_solid.h"
#include "core/common/expected.h"
#include "core/common/progress.h"
#include "core/infer/fit_sketch.h"
#include "core/infer/head_selection.h"
#include "core/infer/hole_features.h"
#include "core/infer/loop_choice.h"
#include "core/infer/polygon_sketch.h"
#include "core/infer/pair_search.h"
#include "core/infer/profile_loops.h"
#include "core/infer/refine_model.h"
#include "core/voxel/fine_occupancy.h"
#include "core/model/design_intent.h"
#include "core/model/parametric_model.h"
#include "core/voxel/canonical_transform.h"
#include "core/voxel/grid.h"

namespace prismcad {

/// Loop extraction for reconstruction: as ProfileLoopOptions, with specks under 12 profile pixels
/// (3 voxel²) dropped: decoded profiles carry a few stray pixels that are no feature of the part.
inline ProfileLoopOptions reconstruct_loop_options() {
  ProfileLoopOptions o;
  o.min_pixels = 12;
  return o;
}

/// The full fit of the retrieved candidates: as FitOptions with a smaller budget (the candidates
/// start from a retrieved variation already posed, so they converge in fewer evaluations).
inline FitOptions reconstruct_fit_options() {
  FitOptions o;
  o.max_evaluations = 200;
  o.restarts = 2;
  return o;
}

struct ReconstructOptions {
  /// Pairs ranked by the network: the paper's 3 orientations. With the profiles and the refinement
  /// taken from the input the 6 permutations give the same CAD IoU (0.899 on 150 held-out parts
  /// either way) for twice the network time.
  OrientationSet orientations = OrientationSet::Paper3;
  RankCriterion rank = RankCriterion::Synthesis;  ///< what orders the pairs (pair_search.h; Bce: the paper's)
  /// rank == Synthesis (pair_search.h): every (recipe, orientation) pair is scored by its synthesis
  /// from the input; the synthesis_pairs best get their loops fitted from the input's profiles, and
  /// are built in the order of the description length of their fitted models (fitted_bits, BCE
  /// breaking ties). When none of them gives a valid solid, the network's pairs follow as with Bce.
  SynthesisOptions synthesis;
  int synthesis_pairs = 3;
  /// With rank == Synthesis: when none of the synthesis_pairs best classes is a single extrusion
  /// (recipe A), the best-scored one is fitted besides them, so the fitted description lengths always
  /// weigh the simplest explanation too (false: only the synthesis_pairs best, as before).
  bool synthesis_single = true;
  /// With rank == Synthesis: a fitted model with fewer extrusions than the best-scored one is
  /// prepared again with its sketches refined against the input (as the model that is built is) and
  /// scored again, so that fewer sketches with more sides each are not judged by their first placement
  /// (false: every model scored as fitted, as before).
  bool synthesis_refine_simpler = true;
  /// With rank == Synthesis: when the model kept explains the input with an IoU below this (with the
  /// fine input when there is one, else with the 64³ grid), the search runs again wider (plane
  /// assignments up to synthesis_wide_combinations per pair, so that orthogonal extrusions get the
  /// layer planes too), the synthesis_pairs best classes not fitted yet are fitted and built, and the
  /// wider search's model is kept when its IoU is higher by more than synthesis_retry_margin.
  /// 0: no second search.
  double synthesis_retry_below = 0.9;
  int synthesis_wide_combinations = 256;
  double synthesis_retry_margin = 0.01;
  /// With rank == Synthesis and a fine input: a model kept that fills round through holes of the input
  /// (through_holes.h, SynthesisOptions::bits_per_missed_hole > 0) also gets the wider search, whose
  /// model is then kept too when it fills fewer of them and its IoU is at most this much lower.
  double synthesis_hole_tolerance = 0.005;
  int head = -1;          ///< >= 0: use this recipe index instead of the best-ranked head
  int orientation = -1;   ///< >= 0: with `head`, this index into all_orientations() (else the head's best)
  int retrieval_k = 10;   ///< nearest variations retrieved per loop
  int fit_candidates = 1; ///< of the candidates, this many (best pose-only score first) get the full fit
                          ///< (bench2d: a second one adds 0.004 IoU for twice the time)
  FitOptions fit = reconstruct_fit_options();  ///< the full fit
  int pose_evaluations = 60;  ///< evaluations of the pose-only pre-fit that ranks the retrieved
  /// Templates tried for every loop besides the retrieved ones (their default variation): the two
  /// families that make up two thirds of real profile loops (circles 42%, rectangles 26% in DeepCAD).
  std::vector<std::string> always_try = {"circle", "rectangle"};
  /// A loop whose mask fills its bounding box but for its corners also gets a candidate with round
  /// corners where the mask shows them, of at least round_corner_min voxels radius (a rounded
  /// rectangle, or a slot; profile_fitting.cpp add_rounded_corners): retrieval seldom offers them, and
  /// rectangular holes and plates with round corners came back with sharp ones. Reconstructor::run
  /// keeps this only where the input is a surface (a mesh or STEP, whose fine input keeps its faces): a
  /// voxel grid may be rounded (the paper's inputs are, by r voxels), which rounds every convex corner,
  /// and a profile taken from the input is what the other extrusions leave, so even its holes' corners
  /// can be that rounding.
  bool round_corners = true;
  double round_corner_min = 0.75;
  double round_corner_fill = 0.99;  ///< ... where the mask fills this share of its box away from the corners
  /// Candidates are ranked by fitted IoU minus this much per driving dimension, so that of two fits
  /// about as good the simpler sketch wins (a circle over a pentagon fitted to a circle).
  double dimension_penalty = 0.002;
  /// A loop whose best template fits its mask with an IoU below this also gets a free-form polygon
  /// candidate (polygon_sketch.h: its outline's corners, edges horizontal or vertical where they are),
  /// ranked and chosen with the others (its many dimensions cost it dimension_penalty and the loop
  /// choice's per_dimension each). 0: never. At 0.9 a plate's outline with a notch on one edge,
  /// which a rectangle covers with IoU 0.93, had no polygon, and the plate came back as a box with an
  /// orthogonal cut; at 0.95 a block with a slanted groove (a 7-sided section that a template covers
  /// at 0.95 to 0.99) came back as that template or as two extrusions.
  double polygon_below = 0.99;
  /// ... for a hole (an inner loop): holes are mostly the library's shapes (circles, slots,
  /// rectangles), and on a small hole's mask the circle's pose-only fit can be 0.89 while a polygon
  /// traces the mask at 1.0 and the loop choice's window, measured from it, leaves the circle out.
  double polygon_below_hole = 0.9;
  /// ... and whose mask spans at least this many voxels (its bounding box's longer side): a smaller
  /// loop is a few voxels a template reads better than its traced pixels (a small hole is a circle).
  double polygon_min_size = 8.0;
  /// With arcs (PolygonSketchOptions::arcs): the outline with arcs is dropped when its IoU with the
  /// loop's mask is more than this below the straight outline's. A heart-shaped section's arcs traced
  /// it at 0.899 against 0.992 and won by their fewer dimensions (exact IoU 0.991 → 0.934). Where the
  /// loop choice judges the loop by the input's surface (loop_choice), an outline with arcs within its
  /// iou_window competes too, marked needs_surface: the surface, not the mask's pixels, decides.
  double polygon_arc_max_loss = 0.005;
  PolygonSketchOptions polygon;
  /// Loops taken from the input's profile (input_profiles, single_extrusion_pairs) choose between
  /// their candidates by the distance of each boundary to the input's surface (loop_choice.h), not by
  /// pixel IoU alone: the candidates within loop_choice.iou_window of the best are refitted to the
  /// input's level set and the lowest cost wins (moved to the front).
  LoopChoiceOptions loop_choice;
  ProfileLoopOptions loops = reconstruct_loop_options();
  RepairBuildOptions repair;
  int max_pairs = 3;          ///< (head, orientation) pairs fitted, in rank order, before giving up (a
                              ///< pair whose profile decodes no loop is skipped and not counted)
  int compare_pairs = 1;      ///< fit this many pairs (in rank order) that decode loops, and build them in
                              ///< the order of their refined models' IoU with the input (model_input_iou)
  /// With input_profiles: also make a single extrusion (the best-ranked recipe A pair) along each input
  /// axis, straight from the input's profile between the part's extent, and let it compete by model
  /// IoU: most parts are one extrusion, and the network's choice of axis is then not final.
  bool single_extrusion_pairs = true;
  double single_extrusion_below = 0.97;  ///< ... only when no pair's model reaches this IoU already
  /// An extrusion whose decoded loops already give a profile this close (mask IoU) to the input's
  /// optimal one keeps them without fitting the input's.
  double input_profile_skip_iou = 0.99;
  int max_candidate_swaps = 4;///< per pair: rebuilds with a loop's next candidate swapped in
  /// Refine each assembled model against the input (refine_model.h) before building it; a refined
  /// model that gives no valid solid falls back to the unrefined one.
  bool refine = true;
  RefineOptions refine_options;
  /// A thin part (its 64³ grid made from the fine input, FineOccupancy::made_grid) has its sketches
  /// refitted to that grid too (false: its planes only, the fine refinement refits its sketches to the
  /// fine input; that grid's walls are a voxel or two thick where the part's are thinner).
  bool thin_sketches_64 = false;
  /// With a fine input (run()'s `fine`): after the refinement above, the planes and sketches of the
  /// model built are refined against it (fine_refine.h); fine_refine.enabled = false skips it (and with
  /// fine_profiles = false the results are those without a fine input). Not for the quick preparation.
  FineRefineOptions fine_refine;
  /// Profiles from the input (refine_model.h ModelVoxelizer::optimal_profile): after the loops of the
  /// decoded profile images are fitted, each extrusion's IoU-optimal profile given the input and the
  /// other extrusions is split into loops and fitted the same way; it replaces the decoded loops of
  /// that extrusion when the model then matches the input better. The network chooses the recipe and
  /// the planes; the input, not the blurred decoded image, gives the profile.
  bool input_profiles = true;
  /// With a fine input (run()'s `fine`, n³): the input's profiles (input_profiles, the single
  /// extrusions, the synthesized pairs) are taken at the fine resolution: each extrusion's IoU-optimal
  /// n² profile given the others (fine_refine.h FineModelVoxelizer::optimal_profile) is split into
  /// loops, the 128² query image of each cut from that n² mask (a 7-voxel hole is 28 pixels across at
  /// 256, not 7), and the loop choice reads the fine input's field (loop_choice.h fine_extrusion_field).
  /// false (or no fine input): the 64² optimal profiles and the 64³ field, as before (prismcad
  /// --no-fine-profiles).
  bool fine_profiles = true;
  /// Fine profiles: loops (components, holes) under this area (voxel²) are dropped as specks. The 64²
  /// profiles drop loops under 8 voxel columns (input_loop_options), which at r = 0 loses every hole
  /// under 3.2 voxels across (half the missed circles of the development set); the fine profile sees
  /// them. 0.75 keeps a hole of radius 0.5 voxel (holes about 1.2 voxels across are common in real
  /// parts: a bolt hole in a long strap); 1.5, the value before, dropped them (on the development set
  /// 0.75 finds 4 circles more, 124 of 161).
  double fine_min_area = 0.75;
  /// After the refinement: sketches of cut extrusions narrower on average than this many cells of the
  /// finest grid the input was read at (the fine input's, else the 64³ grid's) are dropped
  /// (model_repair.h drop_sliver_cuts). 0: off.
  double sliver_cut_cells = 1.0;
  /// Then the planes and the outline edges of cuts that end within this many cells of a face of the
  /// body before them (beyond it or short of it: edges only short of it) go onto it (model_repair.h
  /// snap_planes_to_faces, edge_moves.h extend_cuts_to_faces): a cut a hundredth of a voxel short of a
  /// plate's face left a skin over every hole it made, and one a tenth short of a side face a fin. 0: off.
  double faces_meet_cells = 1.0;
  /// Cross-loop consistency before building (model_repair.h): planes within repair.snap's tolerance
  /// made equal, nearly concentric circles made concentric, hole circles of one sketch of nearly one
  /// size made equal by an EqualRadius constraint (after the refinement).
  bool snap = true;
  /// Design intent (core/model/design_intent.h), after the snapping: symmetric, aligned and equally
  /// edge-distant holes become constraints of their sketch, bores concentric with bosses and through
  /// holes one feature; a relation that lowers the model's IoU with the input by more than
  /// relation_options.max_iou_drop is not applied. false: the model as before (prismcad --no-relations).
  bool relations = true;
  DesignIntentOptions relation_options;
  /// With a fine input, after the relations: the input's round holes the model fills (a side hole, a
  /// counterbore, a hole the profiles dropped) become cut extrusions of their own after the recipe's
  /// (hole_features.h). Not for the quick preparation; the pair search judges models without them.
  /// enabled = false: the model as before (prismcad --no-hole-features).
  HoleFeatureOptions hole_features;
  bool keep_phi = true;       ///< keep φ of every ranked pair (the GUI's head gallery)
};

/// One retrieved (and possibly fitted) template for a loop.
struct LoopCandidate {
  std::string template_name;
  int variation = 0;              ///< index of the variation within its template
  int quarter_turns = 0;          ///< the template turned by this many quarter turns (retrieval.h)
  double embedding_distance = 0;  ///< Euclidean distance to the loop's embedding
  bool retrieved = true;          ///< among the k nearest (false: added by always_try)
  double pose_iou = 0;            ///< IoU after the pose-only fit (the variation's own dimensions)
  bool fitted = false;            ///< got the full fit
  double fitted_iou = 0;          ///< IoU after the full fit (pose_iou when not fitted)
  double score = 0;               ///< fitted_iou - dimension_penalty * dimensions: the ranking key
  double boundary_rms = -1;       ///< loop_choice.h: RMS distance of the boundary to the input's surface,
                                  ///< voxels, after the boundary refit (-1: not compared)
  double boundary_cost = -1;      ///< and its cost (the choice's key; -1: not compared)
  /// A polygon with arcs that traces the mask worse than the straight polygon by more than
  /// ReconstructOptions::polygon_arc_max_loss: it stays only where the loop choice finds its boundary
  /// on the input's surface about as close as the straight one's (LoopChoiceOptions::polygon_arcs_rms).
  bool needs_surface = false;
  ModelSketch sketch;             ///< placed in the profile plane's (u, v), voxel units
};

/// A loop of one extrusion's profile and its candidates, best score first, except that a loop the
/// loop choice compared (loop_choice.h; boundary_cost >= 0 on the front one) has its winner first.
struct LoopResult {
  int extrusion = 0;
  int component = 0;
  bool hole = false;
  int pixels = 0;
  bool from_input = false;        ///< extracted from the input's optimal profile, not the decoded image
  std::vector<LoopCandidate> candidates;
  int chosen = 0;                 ///< index into candidates used by the model
  double seconds = 0;             ///< embedding + search + fits
};

struct ReconstructTimings {
  double network_ms = 0, search_ms = 0, loops_ms = 0, retrieval_ms = 0, fit_ms = 0, refine_ms = 0, cad_ms = 0, total_ms = 0;
  double fine_ms = 0;  ///< the fine refinement (fine_refine.h; 0 without a fine input)
};

struct ReconstructResult {
  HeadRanking ranking;            ///< every pair, best first
  int pair = 0;                   ///< index into ranking.pairs of the pair the model comes from
  std::vector<LoopResult> loops;  ///< loops of that pair, extrusion by extrusion
  ParametricModel model;          ///< the model the solid was built from (repairs applied)
  CadSolid solid;                 ///< empty when no valid solid was made
  bool valid = false;
  double model_iou = 0;           ///< model_input_iou of the model (run(); 0 when there is none)
  RefineReport refine;            ///< the refinement of the model built (iou_before == iou_after == 0: none)
  std::shared_ptr<const Grid3f> input;  ///< the canonical input run() was given (rebuilds refine against it)
  /// The fine input run() was given (core/voxel/fine_occupancy.h), or null: the fine refinement and
  /// rebuilds fit against it.
  std::shared_ptr<const FineOccupancy> fine;
  std::vector<std::string> repairs;  ///< every attempt and change, in order
  std::vector<std::string> relations;  ///< design-intent relations applied to the model built ("rule: what")
  ReconstructTimings timings;
  CanonicalTransform transform;   ///< canonical -> world, as given to run()
  /// The report as JSON text: chosen head and orientation, candidates, repairs, validity, timings.
  std::string report_json() const;
};

/// Paths of the assets a Reconstructor needs.
struct ReconstructAssets {
  std::string extrusion_weights;   ///< assets/weights/extrusion_net.pt
  std::string profile_weights;     ///< assets/weights/profile_ae.pt
  std::string retrieval_index;     ///< assets/templates/retrieval_index.bin
  std::string template_dir;        ///< assets/templates (library.json and the templates)
};

class Reconstructor {
 public:
  struct Impl;
  /// Loads the networks, the index and the template library. Errors name the file.
  static Expected<Reconstructor> load(const ReconstructAssets& assets);

  /// Reconstructs a canonical 64³ SDF. Error (Cancelled) when `progress` is cancelled; an input the
  /// network decodes to nothing, or for which no valid solid is made, is NOT an error: the result says
  /// valid = false and `repairs` says why (so a report can still be written). `fine`, when given, is
  /// the same input at a finer resolution in the same canonical frame (core/voxel/fine_occupancy.h).
  Expected<ReconstructResult> run(const Grid3f& canonical_sdf, const CanonicalTransform& transform,
                                  const ReconstructOptions& opt = {}, const Progress* progress = nullptr,
                                  std::shared_ptr<const FineOccupancy> fine = nullptr) const;

  /// Milliseconds spent on one loop, by stage.
  struct LoopTimings {
    double embed_ms = 0, search_ms = 0, fit_ms = 0;
  };
  /// Retrieval and fitting of one loop: `mask` (1 inside) and `sdf` (pixels, negative inside) are its
  /// 128² query images and `frame` maps their pixels to the placement frame (profile_loops.h). The
  /// candidates come back best score first (extrusion, component and hole are left at 0 / false).
  Expected<LoopResult> fit_loop(const Grid2u8& mask, const Grid2f& sdf, const RasterFrame& frame,
                                const ReconstructOptions& opt = {}, LoopTimings* timings = nullptr) const;
  /// Family of a template of the library ("" when unknown).
  std::string template_family(const std::string& name) const;

  explicit Reconstructor(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

 private:
  std::shared_ptr<Impl> impl_;
};

/// The recipe made of extrusions `keep` (ascending indices, the base 0 first) of recipe `recipe`, with
/// the same axes and Booleans in order, or -1 when there is none. The pipeline reads a pair whose
/// join or cut decodes no loop as this recipe (F = z+, x join with an empty join is A).
int reduced_recipe(int recipe, const std::vector<int>& keep);

/// IoU of a model's voxelization (point-sampled at voxel centres, in the recipe frame: refine_model.h's
/// ModelVoxelizer) with the input occupancy (sdf < 0). Exact for the model's geometry and cheap (no CAD
/// build); the CAD solid voxelizes to the same occupancy up to voxels its surface grazes.
Expected<double> model_input_iou(const ParametricModel& m, const Grid3f& canonical_sdf);

/// The model of pair `r.pair` with each loop's chosen candidate (r.loops[i].chosen): planes from the
/// pair's envelope arrays, holes merged into their outer loop's sketch; nothing is built.
Expected<ParametricModel> assemble_model(const ReconstructResult& r);

/// `r` with candidate `candidate` of loop `loop` swapped in, the model reassembled and the solid rebuilt
/// (build_repair.h's repairs, and the refinement against r.input when opt.refine; no network, no 2D fitting). Error (InvalidValue) for indices out of
/// range; a solid that cannot be made gives valid = false, as run().
Expected<ReconstructResult> rebuild_with_candidate(const ReconstructResult& r, int loop, int candidate,
                                                   const ReconstructOptions& opt = {});

}  // namespace prismcad
