#pragma once
// Synthetic training samples for the extrusion network (paper section 2 data; the recipes of core/recipe/recipe.cpp):
// a recipe drawn with the DeepCAD shares (floored so that every head trains), a part designed for it
// (synth_model.h), normalised into the canonical frame, checked against the rejection rules, and turned
// into a core/net Sample:
//   target    64³ occupancy = voxelize_recipe of the ground-truth binary profiles and planes, i.e.
//             exactly what a perfect network assembles;
//   profiles  128² per extrusion, 1 outside / 0 inside (pixel centres at 0.5 + 0.5 p voxel units);
//   starts/ends  64 per extrusion, 1 outside / 0 inside, from the integer planes;
//   input_sdf 64³ voxel units: per extrusion the exact prism distance (exact 2D profile distance at
//             the voxel centres combined with the 1D interval distance), Booleans as min / max,
//             redistance() to a true distance, then round_sdf(r), r drawn from the rounding radii.
//
// Determinism: sample k of seed S is a pure function of (S, k) (per-sample generator seeded by
// sample_seed(S, k)); rejected attempts redraw from the same generator. Standard seeds: training 1,
// validation 1000001, test 2000001 (kTrainSeed, kValidationSeed, kTestSeed).

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/data/synth_loops.h"
#include "core/data/synth_model.h"
#include "core/net/sample.h"

namespace prismcad {

constexpr uint64_t kTrainSeed = 1;
constexpr uint64_t kValidationSeed = 1000001;
constexpr uint64_t kTestSeed = 2000001;

/// Why an attempt was rejected. Values index SynthStats::rejections and appear in reports.
enum class Rejection : int {
  None = 0,
  Design = 1,       ///< the designer could not place a feature
  Short = 2,        ///< an extrusion shorter than min_extrusion voxels
  OutOfBounds = 3,  ///< occupied voxels outside [margin, 64 - margin)³, or an empty part
  NoEffect = 4,     ///< an extrusion changes fewer than max(30 voxels, 1 % of the volume)
  Disconnected = 5, ///< the part is not one 6-connected component
  Thin = 6,         ///< features thinner than two voxels (see RejectOptions)
};
constexpr int kRejectionCount = 7;
const char* rejection_name(Rejection r);

struct RejectOptions {
  bool no_effect = true;
  int no_effect_min_voxels = 30;         ///< an extrusion must change at least this many voxels
  double no_effect_min_fraction = 0.01;  ///< ... and this fraction of the part's volume
  bool disconnected = true;
  bool thin = true;
  /// Thin features: the part is opened with a 2×2×2 cube; a lost voxel whose two neighbours are both
  /// lost along at least two axes lies on a sheet one voxel thick (a wall, a floor, a skin) and counts
  /// as thin; isolated lost voxels and lost lines (the staircase tips of curved faces and sharp
  /// corners, one or two voxels wide along the extrusion) do not.
  int thin_min_voxels = 20;              ///< thin voxels tolerated ...
  double thin_fraction = 0.002;          ///< ... or this fraction of the volume, whichever is larger
  double max_lost_fraction = 0.06;       ///< all lost voxels together must stay below this fraction
  bool short_extrusions = true;
  double min_extrusion = 2.0;            ///< voxels, along the extrusion axis
  bool bounds = true;
  int margin = 2;                        ///< the part must stay inside [margin, 64 - margin)³ voxels
};

struct SynthOptions {
  double recipe_floor = 0.02;            ///< every recipe's weight is at least this (then normalised)
  int force_recipe = -1;                 ///< >= 0: always this recipe (tests, per-head data)
  std::vector<double> rounding_radii = {0, 1.6, 3.7, 5.8, 8};  ///< voxels (paper section 2)
  double rounding = -1;                  ///< >= 0: always this radius; < 0: drawn from rounding_radii
  /// The drawn radius is lowered to the next smaller one while the rounded input keeps less than this
  /// fraction of the target's volume (an 8-voxel opening erases a 6-voxel plate); 0 disables.
  double min_rounded_volume = 0.5;
  int max_attempts = 200;                ///< designs tried per sample before giving up
  DesignOptions design;
  SynthNormalizeOptions normalize;
  RejectOptions reject;
};

/// Normalised recipe weights (DeepCAD share floored at opt.recipe_floor).
std::vector<double> recipe_weights(const SynthOptions& opt);

/// What a generated sample is, beyond the Sample itself.
struct SynthInfo {
  uint64_t seed = 0, index = 0;
  int recipe = 0;
  double rounding = 0;        ///< radius actually applied, voxels
  double rounding_drawn = 0;  ///< radius drawn before the volume check
  int attempts = 0;           ///< designs tried (1 = first accepted)
  std::array<int, kRejectionCount> rejections{};  ///< rejected attempts of this sample, by reason
  std::vector<std::vector<std::string>> families;  ///< per extrusion, the family of each loop
  std::vector<std::vector<std::string>> templates; ///< per extrusion, the template of each loop
  std::vector<std::vector<bool>> holes;            ///< per extrusion, whether each loop is a hole
  std::vector<std::pair<double, double>> planes;   ///< per extrusion (start, end)
  /// JSON for write_sample_dir's extra: seed, index, rounding, recipe, extrusions (axis, op, planes,
  /// loops with family and template).
  std::string to_json() const;
};

/// A sample with its exact model.
struct SynthResult {
  Sample sample;
  SynthModel model;
  SynthInfo info;
};

/// Binary ground-truth profile images (128², 1 outside) of the model's extrusions.
std::vector<Grid2f> model_profile_images(const SynthModel& m);
/// Per-extrusion occupancy (64³, 1 inside) from the profile images sampled at voxel centres (pixel 2o)
/// and the planes: exactly what voxelize_recipe uses for each extrusion.
std::vector<Grid3u8> extrusion_occupancies(const SynthModel& m, const std::vector<Grid2f>& images);
/// Combination of per-extrusion occupancies in recipe order; `skip` >= 0 leaves that extrusion out.
Grid3u8 combine_occupancies(int recipe, const std::vector<Grid3u8>& occ, int skip = -1);
/// Unrounded input SDF (64³, voxel units, negative inside, a true distance) from the exact geometry:
/// exact prism distances combined by the recipe, then redistance() unless the model is one prism.
Grid3f model_sdf(const SynthModel& m);
/// The first rejection rule the (normalised) model breaks, or None. `images`: model_profile_images.
Rejection check_model(const SynthModel& m, const std::vector<Grid2f>& images, const RejectOptions& opt);

/// Number of 6-connected components of an occupancy grid.
int count_components(const Grid3u8& occ);
/// Thin-feature measure of RejectOptions::thin: {voxels lost by the 2×2×2 opening, of which on sheets}.
std::pair<int, int> thin_voxels(const Grid3u8& occ);

/// Generates samples; immutable after construction, so one instance serves any number of threads.
class SynthGenerator {
 public:
  SynthGenerator(std::shared_ptr<const LoopLibrary> lib, SynthOptions opt);
  /// Sample `index` of stream `seed`. Error when max_attempts designs were all rejected.
  Expected<SynthResult> generate(uint64_t seed, uint64_t index) const;
  /// Builds the sample of an already normalised model (no rejection check), rounding radius r.
  Expected<Sample> build(const SynthModel& m, double rounding) const;
  const SynthOptions& options() const { return opt_; }
  const LoopLibrary& library() const { return *lib_; }

 private:
  std::shared_ptr<const LoopLibrary> lib_;
  SynthOptions opt_;
  std::vector<double> weights_;
};

/// Counts over generated samples (recipes, families, rejections, radii), printable.
struct SynthStats {
  int samples = 0;
  std::vector<int> recipes = std::vector<int>(18, 0);
  std::vector<std::pair<std::string, int>> families;  ///< loops per family, first-seen order
  std::array<long, kRejectionCount> rejections{};
  std::vector<std::pair<double, int>> radii;
  int loops = 0, holes = 0;
  void add(const SynthInfo& info);
  std::string report() const;
};

}  // namespace prismcad
