// Circles through points: see circle_fit.h.
#include "core/common/circle_fit.h"

#include <algorithm>
#include <cmath>

#include "core/common/linear_solve.h"

namespace prismcad {

FittedCircle circle_through(Vec2d a, Vec2d b, Vec2d c) {
  const double d = 2.0 * (a.x * (b.y - c.y) + b.x * (c.y - a.y) + c.x * (a.y - b.y));
  FittedCircle out;
  if (!(std::abs(d) > 1e-14)) return out;
  const double a2 = dot(a, a), b2 = dot(b, b), c2 = dot(c, c);
  out.centre = {(a2 * (b.y - c.y) + b2 * (c.y - a.y) + c2 * (a.y - b.y)) / d, (a2 * (c.x - b.x) + b2 * (a.x - c.x) + c2 * (b.x - a.x)) / d};
  out.radius = norm(a - out.centre);
  out.ok = std::isfinite(out.radius);
  return out;
}

FittedCircle fit_circle(const std::vector<Vec2d>& pts, FittedCircle start, int steps) {
  if (pts.size() < 3) return start;
  Vec2d m{0, 0};
  for (const Vec2d& p : pts) m = m + p;
  m = m / double(pts.size());
  std::vector<double> A(9, 0.0), rhs(3, 0.0), sol;
  for (const Vec2d& p0 : pts) {
    const Vec2d p = p0 - m;
    const double row[3] = {p.x, p.y, 1.0}, r = -(p.x * p.x + p.y * p.y);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) A[size_t(3 * i + j)] += row[i] * row[j];
      rhs[size_t(i)] += row[i] * r;
    }
  }
  if (!solve_linear(A, rhs, sol)) return start;
  const double D = sol[0], E = sol[1], F = sol[2];
  FittedCircle c;
  c.centre = m + Vec2d{-0.5 * D, -0.5 * E};
  const double r2 = 0.25 * (D * D + E * E) - F;
  if (!(r2 > 0)) return start;
  c.radius = std::sqrt(r2);
  c.ok = true;
  for (int it = 0; it < steps; ++it) {
    std::vector<double> J(9, 0.0), g(3, 0.0), step;
    for (const Vec2d& p : pts) {
      const Vec2d d = p - c.centre;
      const double len = norm(d);
      if (!(len > 0)) continue;
      const double row[3] = {-d.x / len, -d.y / len, -1.0}, res = len - c.radius;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) J[size_t(3 * i + j)] += row[i] * row[j];
        g[size_t(i)] -= row[i] * res;
      }
    }
    if (!solve_linear(J, g, step)) return c;
    c.centre = c.centre + Vec2d{step[0], step[1]};
    c.radius += step[2];
  }
  c.ok = std::isfinite(c.radius) && c.radius > 0;
  return c.ok ? c : start;
}

double max_circle_residual(const std::vector<Vec2d>& pts, const FittedCircle& c) {
  double worst = 0;
  for (const Vec2d& p : pts) worst = std::max(worst, std::abs(norm(p - c.centre) - c.radius));
  return worst;
}

}  // namespace prismcad
