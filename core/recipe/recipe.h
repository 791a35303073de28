#pragma once
// The 18 extrusion recipes (the table in recipe.cpp, paper appendix A.1): hard-coded construction sequences
// that a decoder head of the extrusion network rebuilds a part from. A recipe is a list of extrusions,
// each along one axis of the recipe frame (extrusion 0 always along z, the second direction that appears
// is x) with a Boolean operation, plus shared planes: "S1=E0" means extrusion 1 starts where extrusion 0
// ends. A shared plane is decoded ONCE, as one envelope array, and used by both extrusions with a sign
// (paper A.3: S1 = -E0). The rows live in one table in recipe.cpp; everything else is derived from it.
//
// Envelope arrays (length N = 64, one value per slice along the extrusion axis, index 0 at the low end,
// slice k covering [k, k+1] in voxel units):
//   start array S: positive below the start plane (k + 0.5 < start), negative above it;
//   end array   E: negative below the end plane, positive above it;
//   envelope = max(S, E) is negative exactly inside [start, end].
// Since -E is a valid start array for the same plane, S1 = -E0, while E1 = E0 and S1 = S0 use sign +1.
//
// This header is plain C++ (no torch): the network (core/net), the synthetic data (core/data), the
// inference (core/infer) and CAD building (core/cad) all read the same table.

#include <string>
#include <vector>

#include "core/common/expected.h"

namespace prismcad {

/// An axis of the recipe frame (also the grid axis: axis 0 is x).
enum class Axis : int { X = 0, Y = 1, Z = 2 };

/// Boolean operation of an extrusion with the body built so far. Values are written to files: never reuse.
enum class BoolOp : int {
  New = 0,        ///< '+': the first extrusion, a new body
  Join = 1,       ///< 'u' (∪): union, min of the logits
  Cut = 2,        ///< '-': subtraction, max with the negated extrusion
  Intersect = 3,  ///< 'n' (∩): intersection, max of the logits
};

/// Which end of an extrusion a plane is.
enum class PlaneSide : int { Start = 0, End = 1 };

/// A start or end of an extrusion: envelope array `array` of the recipe, times `sign` (+1 or -1).
struct PlaneRef {
  int array = -1;
  float sign = 1.0f;
};

struct ExtrusionSpec {
  Axis axis = Axis::Z;
  BoolOp op = BoolOp::New;
  PlaneRef start;  ///< start array of this extrusion = start.sign * arrays[start.array]
  PlaneRef end;    ///< end array of this extrusion = end.sign * arrays[end.array]
};

/// One independently decoded envelope array: decoded from extrusion `extrusion`'s embedding, channel
/// `side` of the envelope decoder (0 = start decoder channel, 1 = end decoder channel).
struct EnvelopeArraySpec {
  int extrusion = 0;
  PlaneSide side = PlaneSide::Start;
};

struct Recipe {
  int index = 0;           ///< row in the table, 0..17 (the decoder head number)
  char id = 'A';           ///< 'A'..'R'
  std::string extrusions_text;  ///< as in the recipe table, ASCII: "z+ zu" (u = join, - = cut, n = intersect)
  std::string shared_text;      ///< e.g. "S1=E0, S2=E1"; empty when none
  std::string meaning;
  double deepcad_share = 0;     ///< fraction of DeepCAD models (paper), e.g. 0.567 for A
  std::vector<ExtrusionSpec> extrusions;
  std::vector<EnvelopeArraySpec> arrays;

  int num_extrusions() const { return int(extrusions.size()); }
  /// Number of envelope arrays the network decodes for this recipe (2n minus the shared planes).
  int num_arrays() const { return int(arrays.size()); }
};

/// Number of recipes (18).
int recipe_count();
/// The whole table, index order A..R.
const std::vector<Recipe>& all_recipes();
/// Recipe by index 0..17 (precondition: in range).
const Recipe& recipe_at(int index);
/// Recipe by id 'A'..'R' (case-insensitive) or by the string "A".."R"; error names the id.
Expected<int> recipe_index(const std::string& id);

/// Largest number of extrusions in any recipe (3).
int max_extrusions();

/// Letter names used in files and logs.
const char* axis_name(Axis a);        ///< "x", "y", "z"
const char* op_name(BoolOp op);       ///< "new", "join", "cut", "intersect"
Expected<Axis> parse_axis(const std::string& s);
Expected<BoolOp> parse_op(const std::string& s);

/// Grid axes onto which the profile image axes map for an extrusion along `axis` (cyclic, right
/// handed): along z the image axis 0 (u) is grid x and image axis 1 (v) is grid y; along x, u = y and
/// v = z; along y, u = z and v = x. Returns {axis of u, axis of v}.
std::pair<Axis, Axis> profile_axes(Axis axis);

}  // namespace prismcad
