#pragma once
// Document stages of the extrusion network: the head gallery and the chosen pair's profiles.
//
// Head stage (paper section 4.3): the opened model is resampled onto the canonical 64³ grid
// (core/voxel/normalize.h), every (head, orientation) pair of the set is decoded and ranked by
// BCE(φ, input occupancy) (core/infer/head_selection.h rank_heads, φ kept) or, under
// RankCriterion::Synthesis, by the description length of its synthesis from the input (pair_search.h;
// every pair's is kept beside its BCE), and each pair's φ is mapped
// back to the input frame and turned into a marching-cubes surface for its gallery thumbnail. Frames:
// surfaces are in the model's own (world) frame and units, like Model::surface.
//
// Profile stage (paper section 4.4): for the chosen pair, per extrusion, the decoded profile image
// (128², logits, negative inside), its start and end envelope arrays (64, shared planes applied), the
// extrusion's planes (core/infer/planes.h, voxel units along the recipe axis) and the loops extracted
// from the image (core/infer/profile_loops.h).
//
// Both are pure functions of their inputs, run on the Document's worker; they report progress and
// return ErrorKind::Cancelled when cancelled (the network itself runs to its end before the check).

#include <memory>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/common/progress.h"
#include "core/infer/head_selection.h"
#include "core/infer/planes.h"
#include "core/infer/profile_loops.h"
#include "core/mesh/tri_mesh.h"
#include "core/net/extrusion_net.h"
#include "core/voxel/fine_occupancy.h"
#include "core/voxel/normalize.h"

namespace prismcad {

struct HeadStageOptions {
  OrientationSet orientations = OrientationSet::Permutations6;  ///< pairs tried: 18 heads x this set
  RankCriterion rank = RankCriterion::Synthesis;                 ///< what orders them
  bool surfaces = true;  ///< marching cubes of every pair's φ (the gallery); false: ranking only
  /// Score every pair by its synthesis from the input too (core/infer/pair_search.h, about a second):
  /// RankedHead::synthesis_bits, shown beside the BCE; rank == Synthesis orders the gallery by it.
  bool synthesis = true;
};

/// The ranked pairs of one model and their surfaces.
struct HeadGallery {
  CanonicalGrid canonical;        ///< the network's input (canonical SDF and its transform)
  std::shared_ptr<const FineOccupancy> fine;  ///< the fine input in `canonical`'s frame, or null
  HeadRanking ranking;            ///< best first; φ and profiles kept
  std::vector<TriMesh> surfaces;  ///< per ranking.pairs entry: φ < 0 in the model's frame (may be empty)
  double surface_seconds = 0;     ///< wall time of the marching cubes

  /// Index into ranking.pairs of (recipe, orientation index into all_orientations()), or -1.
  int find(int recipe, int orientation) const;
};

/// Ranks every pair for `sdf` (a Model's grid, any frame) with `net`. Errors name the stage.
/// `canonical`, when given, is `sdf`'s canonical grid already made (load_input's, which a thin part's
/// fine input may have made), used instead of resampling `sdf`; `fine` is kept in the gallery.
Expected<std::shared_ptr<const HeadGallery>> compute_head_gallery(const ExtrusionNet& net, const Grid3f& sdf,
                                                                  const HeadStageOptions& opt,
                                                                  const Progress& progress,
                                                                  const CanonicalGrid* canonical = nullptr,
                                                                  std::shared_ptr<const FineOccupancy> fine = nullptr);

/// One extrusion of the chosen pair.
struct ExtrusionProfile {
  int extrusion = 0;
  Grid2f image;                 ///< 128², logits, negative inside (origin 0.25, spacing 0.5 voxel units)
  std::vector<float> start, end;  ///< envelope arrays, 64 (sign applied: start > 0 below the plane)
  double start_plane = 0, end_plane = 0;  ///< voxel units along the extrusion axis (recipe frame)
  bool planes_ok = false;       ///< false: the arrays gave no start < end pair (planes_error says why)
  std::string planes_error;
  ProfileLoops loops;           ///< loops of `image`
  std::string loops_error;      ///< set when extraction failed
};

struct ProfileStage {
  int recipe = 0;
  int orientation = 0;          ///< index into all_orientations()
  std::vector<ExtrusionProfile> extrusions;
};

/// Profiles, planes and loops of `pair` (which must carry its profiles). Errors: no profiles kept.
Expected<std::shared_ptr<const ProfileStage>> compute_profile_stage(const RankedHead& pair,
                                                                   const ProfileLoopOptions& loops = {});

}  // namespace prismcad
