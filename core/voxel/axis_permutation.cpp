#include "core/voxel/axis_permutation.h"

namespace prismcad {

bool AxisPermutation::valid() const {
  bool seen[3] = {false, false, false};
  for (int a : perm) {
    if (a < 0 || a > 2 || seen[a]) return false;
    seen[a] = true;
  }
  return true;
}

bool AxisPermutation::is_identity() const { return *this == AxisPermutation{}; }

int AxisPermutation::determinant() const {
  // Parity of the permutation: count inversions.
  int inv = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b) inv += perm[a] > perm[b];
  int d = inv % 2 ? -1 : 1;
  for (bool f : flip) d = f ? -d : d;
  return d;
}

AxisPermutation AxisPermutation::inverse() const {
  AxisPermutation r;
  for (int a = 0; a < 3; ++a) {
    r.perm[perm[a]] = a;
    r.flip[perm[a]] = flip[a];
  }
  return r;
}

AxisPermutation AxisPermutation::after(const AxisPermutation& first) const {
  // out[a] = this(mid)[a] = mid[perm[a]] (flipped by flip[a]); mid[b] = in[first.perm[b]] (first.flip[b]).
  AxisPermutation r;
  for (int a = 0; a < 3; ++a) {
    r.perm[a] = first.perm[perm[a]];
    r.flip[a] = flip[a] != first.flip[perm[a]];
  }
  return r;
}

Vec3d AxisPermutation::map_point(const Vec3d& p, const Box3d& b) const {
  Vec3d q;
  for (int a = 0; a < 3; ++a) {
    const int s = perm[a];
    q[a] = flip[a] ? b.lo[s] + b.hi[s] - p[s] : p[s];
  }
  return q;
}

Vec3d AxisPermutation::map_vector(const Vec3d& v) const {
  Vec3d q;
  for (int a = 0; a < 3; ++a) q[a] = flip[a] ? -v[perm[a]] : v[perm[a]];
  return q;
}

Box3d AxisPermutation::map_bounds(const Box3d& b) const {
  Box3d r;
  for (int a = 0; a < 3; ++a) {
    r.lo[a] = b.lo[perm[a]];
    r.hi[a] = b.hi[perm[a]];
  }
  return r;
}

std::vector<AxisPermutation> all_axis_permutations() {
  std::vector<AxisPermutation> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms) {
    AxisPermutation a;
    a.perm = {p[0], p[1], p[2]};
    out.push_back(a);
  }
  return out;
}

}  // namespace prismcad
