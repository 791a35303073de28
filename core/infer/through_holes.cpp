#include "core/infer/through_holes.h"

#include <algorithm>
#include <cmath>

namespace prismcad {

std::vector<uint8_t> fine_projection(const FineOccupancy& occ, int axis) {
  const int n = occ.n, W = occ.words_per_column();
  std::vector<uint8_t> proj(size_t(n) * size_t(n), 0);
  if (n == 0) return proj;
  const uint64_t* bits = occ.bits.data();
  if (axis == 2) {
    for (size_t c = 0; c < proj.size(); ++c) {
      uint64_t any = 0;
      for (int w = 0; w < W; ++w) any |= bits[c * size_t(W) + size_t(w)];
      proj[c] = any != 0;
    }
    return proj;
  }
  // Along x (y): the words of the columns (i, j) ORed over i (over j) give the bits of (j, k) ((i, k)).
  std::vector<uint64_t> acc(size_t(n) * size_t(W), 0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const uint64_t* col = bits + (size_t(i) * size_t(n) + size_t(j)) * size_t(W);
      uint64_t* to = acc.data() + size_t(axis == 0 ? j : i) * size_t(W);
      for (int w = 0; w < W; ++w) to[w] |= col[w];
    }
  for (int a = 0; a < n; ++a)
    for (int k = 0; k < n; ++k) proj[size_t(a) * size_t(n) + size_t(k)] = (acc[size_t(a) * size_t(W) + size_t(k / 64)] >> (k % 64)) & 1u;
  return proj;
}

std::vector<ThroughHole> round_through_holes(const FineOccupancy& occ, const ThroughHoleOptions& opt) {
  std::vector<ThroughHole> holes;
  const int n = occ.n;
  if (n == 0) return holes;
  const double cell = occ.cell();
  const double min_cells = M_PI * std::pow(opt.min_radius / cell, 2);
  for (int axis = 0; axis < 3; ++axis) {
    const std::vector<uint8_t> proj = fine_projection(occ, axis);
    // 0 empty, 1 inside, 2 empty and reaching the border, 3 empty and labelled.
    std::vector<uint8_t> state(proj);
    std::vector<int> stack;
    auto flood = [&](int start, uint8_t to, std::vector<int>* out) {
      stack.assign(1, start);
      state[size_t(start)] = to;
      while (!stack.empty()) {
        const int c = stack.back();
        stack.pop_back();
        if (out) out->push_back(c);
        const int a = c / n, b = c % n;
        const int next[4][2] = {{a - 1, b}, {a + 1, b}, {a, b - 1}, {a, b + 1}};
        for (const auto& q : next) {
          if (q[0] < 0 || q[0] >= n || q[1] < 0 || q[1] >= n) continue;
          const int d = q[0] * n + q[1];
          if (state[size_t(d)] != 0) continue;
          state[size_t(d)] = to;
          stack.push_back(d);
        }
      }
    };
    for (int t = 0; t < n; ++t)
      for (int c : {t, (n - 1) * n + t, t * n, t * n + n - 1})
        if (state[size_t(c)] == 0) flood(c, 2, nullptr);
    std::vector<int> label(proj.size(), -1);
    int id = 0;
    for (int c = 0; c < n * n; ++c) {
      if (state[size_t(c)] != 0) continue;
      ThroughHole h;
      h.axis = axis;
      flood(c, 3, &h.cells);
      for (int q : h.cells) label[size_t(q)] = id;
      const int own = id++;
      const double area = double(h.cells.size());
      if (area < min_cells) continue;
      double sa = 0, sb = 0;
      for (int q : h.cells) {
        sa += q / n + 0.5;
        sb += q % n + 0.5;
      }
      const double ca = sa / area, cb = sb / area, r = std::sqrt(area / M_PI);
      // Disc cells (centres within r of the centroid), and those of the component.
      long disc = 0, both = 0;
      const int a0 = std::max(0, int(std::floor(ca - r)) - 1), a1 = std::min(n - 1, int(std::ceil(ca + r)) + 1);
      const int b0 = std::max(0, int(std::floor(cb - r)) - 1), b1 = std::min(n - 1, int(std::ceil(cb + r)) + 1);
      for (int a = a0; a <= a1; ++a)
        for (int b = b0; b <= b1; ++b) {
          const double da = a + 0.5 - ca, db = b + 0.5 - cb;
          if (da * da + db * db > r * r) continue;
          ++disc;
          both += label[size_t(a) * size_t(n) + size_t(b)] == own;
        }
      const double iou = double(both) / (area + double(disc) - double(both));
      if (iou < opt.min_roundness) continue;
      h.centre = {ca * cell, cb * cell};
      h.radius = r * cell;
      holes.push_back(std::move(h));
    }
  }
  return holes;
}

std::vector<int> filled_holes(const std::vector<ThroughHole>& holes, const FineOccupancy& model, const ThroughHoleOptions& opt) {
  std::vector<int> filled;
  std::vector<uint8_t> proj[3];
  for (size_t i = 0; i < holes.size(); ++i) {
    const ThroughHole& h = holes[i];
    if (proj[h.axis].empty()) proj[h.axis] = fine_projection(model, h.axis);
    long covered = 0;
    for (int c : h.cells) covered += proj[h.axis][size_t(c)] != 0;
    if (!h.cells.empty() && double(covered) >= opt.fill_share * double(h.cells.size())) filled.push_back(int(i));
  }
  return filled;
}

}  // namespace prismcad
