// The recipe table and its derivation into extrusions, envelope arrays and plane references.
#include "core/recipe/recipe.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <sstream>

namespace prismcad {
namespace {

// THE table of the 18 recipes (paper appendix A.1 names a-e; the rest are ours). Extrusions: axis letter then op: '+' new, 'u' join, '-' cut,
// 'n' intersect. Shared planes: "<S|E><i>=<S|E><j>" with j < i (the later extrusion reuses the earlier
// extrusion's plane). Shares are the paper's DeepCAD frequencies.
struct Row {
  char id;
  const char* extrusions;
  const char* shared;
  const char* meaning;
  double share;
};
constexpr Row kRows[] = {
    {'A', "z+", "", "single extrusion", 0.567},
    {'B', "z+ zu", "S1=E0", "boss on the top face", 0.052},
    {'C', "z+ z-", "E1=E0", "cut down from the top face", 0.045},
    {'D', "z+ zu", "S1=S0", "two joined, common start plane", 0.029},
    {'E', "z+ x-", "", "orthogonal cut", 0.026},
    {'F', "z+ xu", "", "orthogonal join", 0.021},
    {'G', "z+ zu zu", "S1=E0, S2=E1", "three-tier stack", 0.015},
    {'H', "z+ zu z-", "S1=E0, E2=E1", "boss, cut down from its top", 0.012},
    {'I', "z+ z- z-", "E1=E0, E2=E0", "stepped pocket from the top face", 0.009},
    {'J', "z+ x- y-", "", "cuts along both other axes", 0.008},
    {'K', "z+ zu zu", "S1=E0, E2=S0", "bosses on top and bottom", 0.004},
    {'L', "z+ xn", "", "intersection of two orthogonal extrusions", 0.004},
    {'M', "z+ zu x-", "S1=E0", "boss on top, then orthogonal cut", 0.003},
    {'N', "z+ xu yu", "", "three orthogonal joins", 0.003},
    {'O', "z+ xu z-", "E2=E0", "orthogonal join, then cut from the top", 0.002},
    {'P', "z+ z- x-", "E1=E0", "pocket from the top, then orthogonal cut", 0.001},
    {'Q', "z+ zu z-", "S1=S0, E2=E0", "common-base join, then cut from the top of the base", 0.0004},
    {'R', "z+ z- zu", "E1=E0, S2=E0", "pocket and boss on the same top face", 0.0003},
};

// Builds a Recipe from its row. The table is constant and checked by tests/recipe; a malformed row is a
// programming error, reported by leaving the recipe without extrusions (the tests catch it).
Recipe build(int index, const Row& row) {
  Recipe r;
  r.index = index;
  r.id = row.id;
  r.extrusions_text = row.extrusions;
  r.shared_text = row.shared;
  r.meaning = row.meaning;
  r.deepcad_share = row.share;

  std::istringstream ext(row.extrusions);
  std::string tok;
  while (ext >> tok) {
    if (tok.size() != 2) return Recipe{};
    ExtrusionSpec e;
    auto ax = parse_axis(std::string(1, tok[0]));
    if (!ax) return Recipe{};
    e.axis = *ax;
    switch (tok[1]) {
      case '+': e.op = BoolOp::New; break;
      case 'u': e.op = BoolOp::Join; break;
      case '-': e.op = BoolOp::Cut; break;
      case 'n': e.op = BoolOp::Intersect; break;
      default: return Recipe{};
    }
    r.extrusions.push_back(e);
  }
  const int n = int(r.extrusions.size());
  // shared[i][side] = (j, side_j) when plane (i, side) is plane (j, side_j) of an earlier extrusion.
  std::vector<std::array<std::pair<int, int>, 2>> shared(n, {std::make_pair(-1, 0), std::make_pair(-1, 0)});
  std::string s = row.shared;
  for (char& c : s)
    if (c == ',') c = ' ';
  std::istringstream sh(s);
  while (sh >> tok) {
    char a, b;
    int i, j;
    if (std::sscanf(tok.c_str(), "%c%d=%c%d", &a, &i, &b, &j) != 4) return Recipe{};
    if ((a != 'S' && a != 'E') || (b != 'S' && b != 'E') || i <= j || j < 0 || i >= n) return Recipe{};
    if (r.extrusions[i].axis != r.extrusions[j].axis) return Recipe{};  // shared planes need parallel extrusions
    shared[i][a == 'S' ? 0 : 1] = {j, b == 'S' ? 0 : 1};
  }
  // Assign arrays in extrusion order; a shared plane resolves (transitively) to the earlier array.
  std::vector<std::array<PlaneRef, 2>> refs(n);
  for (int i = 0; i < n; ++i) {
    for (int side = 0; side < 2; ++side) {
      auto [j, side_j] = shared[i][side];
      if (j < 0) {
        refs[i][side] = PlaneRef{int(r.arrays.size()), 1.0f};
        r.arrays.push_back(EnvelopeArraySpec{i, side == 0 ? PlaneSide::Start : PlaneSide::End});
      } else {
        PlaneRef other = refs[j][side_j];
        // Same side: the same array; opposite sides: negated (S = -E).
        float sign = (side == side_j) ? 1.0f : -1.0f;
        refs[i][side] = PlaneRef{other.array, other.sign * sign};
      }
    }
    r.extrusions[i].start = refs[i][0];
    r.extrusions[i].end = refs[i][1];
  }
  return r;
}

}  // namespace

const std::vector<Recipe>& all_recipes() {
  // Constant data, built once from kRows (thread-safe static initialisation).
  static const std::vector<Recipe> table = [] {
    std::vector<Recipe> t;
    int i = 0;
    for (const Row& row : kRows) t.push_back(build(i++, row));
    return t;
  }();
  return table;
}

int recipe_count() { return int(all_recipes().size()); }

const Recipe& recipe_at(int index) { return all_recipes().at(size_t(index)); }

Expected<int> recipe_index(const std::string& id) {
  if (id.size() == 1) {
    char c = char(std::toupper(static_cast<unsigned char>(id[0])));
    for (const Recipe& r : all_recipes())
      if (r.id == c) return r.index;
  }
  return Error(ErrorKind::InvalidValue, "unknown recipe id '" + id + "' (expected A..R)");
}

int max_extrusions() {
  int m = 0;
  for (const Recipe& r : all_recipes()) m = std::max(m, r.num_extrusions());
  return m;
}

const char* axis_name(Axis a) {
  switch (a) {
    case Axis::X: return "x";
    case Axis::Y: return "y";
    case Axis::Z: return "z";
  }
  return "?";
}

const char* op_name(BoolOp op) {
  switch (op) {
    case BoolOp::New: return "new";
    case BoolOp::Join: return "join";
    case BoolOp::Cut: return "cut";
    case BoolOp::Intersect: return "intersect";
  }
  return "?";
}

Expected<Axis> parse_axis(const std::string& s) {
  if (s == "x" || s == "X") return Axis::X;
  if (s == "y" || s == "Y") return Axis::Y;
  if (s == "z" || s == "Z") return Axis::Z;
  return Error(ErrorKind::InvalidValue, "unknown axis '" + s + "' (expected x, y or z)");
}

Expected<BoolOp> parse_op(const std::string& s) {
  if (s == "new") return BoolOp::New;
  if (s == "join") return BoolOp::Join;
  if (s == "cut") return BoolOp::Cut;
  if (s == "intersect") return BoolOp::Intersect;
  return Error(ErrorKind::InvalidValue, "unknown Boolean operation '" + s + "' (expected new, join, cut, intersect)");
}

std::pair<Axis, Axis> profile_axes(Axis axis) {
  int a = int(axis);
  return {Axis((a + 1) % 3), Axis((a + 2) % 3)};
}

}  // namespace prismcad
