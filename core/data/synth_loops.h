#pragma once
// Profile loops for the synthetic data: the outer loops of the template variations (variations asset,
// core/sketch/variations_io.h), grouped by the templates' "family" and drawn with the paper's DeepCAD
// loop shares (appendix A.2: circle 41.53 %, rectangle 25.97 %, crescent 1.50, hexagon 0.95, rounded
// rectangle 0.86, U 0.78, L 0.77, slot 0.75, tapered slot 0.67, V 0.67, I 0.34, D 0.25 %), every other
// family getting a floor share so that each template appears. Families of the table that the asset does
// not have are dropped (their share is renormalised away); `describe()` lists what is used.
//
// Loop poses: a loop is rotated by a multiple of 90°, optionally mirrored (then reversed, so it stays
// counter-clockwise), and scaled uniformly into a box. All loops are in the coordinates of the profile
// plane they are used in (voxel units of the recipe frame, see synth_model.h).

#include <memory>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/data/synth_rng.h"
#include "core/sketch/geometry.h"
#include "core/sketch/variations_io.h"

namespace prismcad {

/// One row of the paper's loop-share table, with the template family it maps to.
struct FamilyShare {
  std::string family;  ///< the templates' "family" field
  double share = 0;    ///< fraction of DeepCAD profile loops
};
/// The paper's table (appendix A.2) in family names of the template library.
const std::vector<FamilyShare>& deepcad_loop_shares();
/// Families typical of holes (circles, slots, rectangles), with their relative weights.
const std::vector<FamilyShare>& hole_family_shares();

struct LoopLibraryOptions {
  double family_floor = 0.005;  ///< share of every family present in the asset but not in the table
  double min_share = 0.005;     ///< floor applied to table families too (paper: D 0.25 % -> 0.5 %)
};

/// Loops of the variations (outer loop and the template's own holes), by family, with sampling weights.
class LoopLibrary {
 public:
  /// From a variation set (the asset, or one built in a test). Error when it has no usable loop.
  static Expected<std::shared_ptr<const LoopLibrary>> from_variations(const VariationSet& set,
                                                                      const LoopLibraryOptions& opt = {});
  /// Loads `assets_dir`/templates/variations.json; when that file does not exist yet, falls back to the
  /// template defaults of `assets_dir`/templates/library.json (one variation per template, no solver).
  static Expected<std::shared_ptr<const LoopLibrary>> load(const std::string& assets_dir,
                                                           const LoopLibraryOptions& opt = {});

  int family_count() const { return int(families_.size()); }
  const std::string& family_name(int f) const { return families_[f].name; }
  /// Normalised sampling weight of family f (sums to 1).
  double family_weight(int f) const { return weights_[f]; }
  /// Index of a family by name, or -1.
  int find_family(const std::string& name) const;
  /// A family drawn with the weights.
  int sample_family(SynthRng& rng) const { return rng.pick(weights_); }
  /// A family drawn from `shares` (names absent from the library are skipped); -1 when none is present.
  int sample_family_from(const std::vector<FamilyShare>& shares, SynthRng& rng) const;
  /// A variation of family f: a template of the family uniformly, then one of its variations
  /// uniformly. Returns its loops (template units): [0] the outer loop, then the template's own holes
  /// (a plate with holes, an annulus), all stored CCW; sets *template_name.
  const std::vector<Loop2>& sample_variation(int family, SynthRng& rng, std::string* template_name) const;
  /// The outer loop of sample_variation.
  const Loop2& sample_loop(int family, SynthRng& rng, std::string* template_name) const {
    return sample_variation(family, rng, template_name).front();
  }
  /// Number of loops (variations) in the library.
  size_t size() const { return loops_.size(); }
  /// "N loops, F families; circle 41.5% (1 template, 1 variation), ..."
  std::string describe() const;
  /// Where the loops came from ("variations.json" or "library.json defaults").
  const std::string& source() const { return source_; }

 private:
  struct Family {
    std::string name;
    std::vector<std::vector<int>> templates;  ///< per template, indices into loops_
    std::vector<std::string> template_names;
  };
  std::vector<std::vector<Loop2>> loops_;  ///< per variation: outer loop, holes (all CCW)
  std::vector<Family> families_;
  std::vector<double> weights_;
  std::string source_;
};

// ---- loop geometry ----

/// Rotation by quarter_turns * 90° about the origin, then (if `mirror`) reflection x -> -x followed by
/// reversal so that the loop keeps its orientation.
Loop2 pose_loop(const Loop2& loop, int quarter_turns, bool mirror);
/// Swaps the two coordinates (a reflection) and reverses the loop, keeping its orientation.
Loop2 swap_loop_axes(const Loop2& loop);
/// Reverses the traversal (CCW <-> CW).
Loop2 reverse_loop(const Loop2& loop);
/// Uniform scale and translation placing the loop's bounding box centred in `box`, as large as fits.
Loop2 fit_loop(const Loop2& loop, const Box2d& box);
/// Bounding box of a loop.
Box2d loop_bounds(const Loop2& loop);
/// Minimum distance between two loops (0 when they cross), on loops flattened to 1e-3 chords.
double loop_distance(const Loop2& a, const Loop2& b);
/// Even-odd inside test against one loop.
bool point_in_loop(const Loop2& loop, Vec2d q);

}  // namespace prismcad
