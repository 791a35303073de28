#pragma once
// A small dense linear solve: the Gauss-Newton steps of the sketch repairs and refits (model_repair,
// edge_moves) and the circle fits (circle_fit.h).

#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace prismcad {

/// Solves A x = b (n x n, row-major, n = b.size()) by Gaussian elimination with partial pivoting;
/// false when A is singular.
inline bool solve_linear(std::vector<double> a, std::vector<double> b, std::vector<double>& x) {
  const size_t n = b.size();
  for (size_t c = 0; c < n; ++c) {
    size_t piv = c;
    for (size_t r = c + 1; r < n; ++r)
      if (std::fabs(a[r * n + c]) > std::fabs(a[piv * n + c])) piv = r;
    if (!(std::fabs(a[piv * n + c]) > 1e-300)) return false;
    for (size_t j = 0; j < n; ++j) std::swap(a[c * n + j], a[piv * n + j]);
    std::swap(b[c], b[piv]);
    for (size_t r = c + 1; r < n; ++r) {
      const double f = a[r * n + c] / a[c * n + c];
      for (size_t j = c; j < n; ++j) a[r * n + j] -= f * a[c * n + j];
      b[r] -= f * b[c];
    }
  }
  x.assign(n, 0.0);
  for (size_t c = n; c-- > 0;) {
    double v = b[c];
    for (size_t j = c + 1; j < n; ++j) v -= a[c * n + j] * x[j];
    x[c] = v / a[c * n + c];
  }
  return true;
}

}  // namespace prismcad
