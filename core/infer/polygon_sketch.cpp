#include "core/infer/polygon_sketch.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>

#include "core/sketch/intersect.h"
#include "core/sketch/solver.h"

namespace prismcad {

namespace {

constexpr double kPi = 3.14159265358979323846;

double polygon_area(const std::vector<Vec2d>& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec2d& q = p[i];
    const Vec2d& r = p[(i + 1) % p.size()];
    a += q.x * r.y - r.x * q.y;
  }
  return 0.5 * a;
}

double segment_distance(Vec2d q, Vec2d a, Vec2d b) {
  const Vec2d d = b - a;
  const double len2 = d.x * d.x + d.y * d.y;
  double t = len2 > 0 ? ((q.x - a.x) * d.x + (q.y - a.y) * d.y) / len2 : 0.0;
  t = std::max(0.0, std::min(1.0, t));
  return norm(q - (a + d * t));
}

/// Douglas-Peucker of the open chain p[i0..i1] (indices mod n): the kept indices, i1 excluded.
void simplify_chain(const std::vector<Vec2d>& p, size_t i0, size_t i1, double tol, std::vector<size_t>& out) {
  const size_t n = p.size();
  const size_t len = (i1 + n - i0) % n;
  out.push_back(i0);
  if (len < 2) return;
  double worst = -1;
  size_t at = i0;
  for (size_t s = 1; s < len; ++s) {
    const size_t k = (i0 + s) % n;
    const double d = segment_distance(p[k], p[i0], p[i1]);
    if (d > worst) {
      worst = d;
      at = k;
    }
  }
  if (worst <= tol) return;
  out.pop_back();
  simplify_chain(p, i0, at, tol, out);
  simplify_chain(p, at, i1, tol, out);
}

/// The corners (indices into p, in order) of a closed polyline after Douglas-Peucker at `tol`, split
/// at its two farthest points.
std::vector<size_t> simplify_closed(const std::vector<Vec2d>& p, double tol) {
  const size_t n = p.size();
  size_t a = 0, b = 0;
  double far = -1;
  for (size_t k = 0; k < n; ++k)
    if (norm(p[k] - p[0]) > far) far = norm(p[k] - p[0]), a = k;
  far = -1;
  for (size_t k = 0; k < n; ++k)
    if (norm(p[k] - p[a]) > far) far = norm(p[k] - p[a]), b = k;
  std::vector<size_t> idx;
  simplify_chain(p, a, b, tol, idx);
  simplify_chain(p, b, a, tol, idx);
  return idx;
}

/// A straight edge: a point on it and its unit direction.
struct EdgeLine {
  Vec2d at, dir;
  double length = 0;  ///< of the chord between its corners
};

/// The mean of the points p[(i0 + s) % n] for s in [s0, s1), and their scatter about it (sums of the
/// squared and crossed deviations): what a least-squares line through them needs.
struct Scatter {
  Vec2d mean{0, 0};
  double sxx = 0, sxy = 0, syy = 0;
  size_t count = 0;
};
Scatter scatter_of(const std::vector<Vec2d>& p, size_t i0, size_t s0, size_t s1) {
  const size_t n = p.size();
  Scatter sc;
  for (size_t s = s0; s < s1; ++s, ++sc.count) sc.mean = sc.mean + p[(i0 + s) % n];
  if (sc.count == 0) return sc;
  sc.mean = sc.mean / double(sc.count);
  for (size_t s = s0; s < s1; ++s) {
    const Vec2d d = p[(i0 + s) % n] - sc.mean;
    sc.sxx += d.x * d.x, sc.sxy += d.x * d.y, sc.syy += d.y * d.y;
  }
  return sc;
}

/// The least-squares line through the outline's points strictly between corners i0 and i1 (their
/// middle 70 %, so that the rounding a traced corner has stays out), the chord when there are too few.
EdgeLine fit_edge(const std::vector<Vec2d>& p, size_t i0, size_t i1) {
  const size_t n = p.size();
  const size_t len = (i1 + n - i0) % n;
  EdgeLine e;
  e.length = norm(p[i1] - p[i0]);
  e.at = (p[i0] + p[i1]) * 0.5;
  e.dir = e.length > 0 ? (p[i1] - p[i0]) / e.length : Vec2d{1, 0};
  const size_t trim = len * 15 / 100;
  if (len < 5) return e;
  const Scatter sc = scatter_of(p, i0, 1 + trim, len > trim ? len - trim : 0);
  if (sc.count < 3) return e;
  const double theta = 0.5 * std::atan2(2 * sc.sxy, sc.sxx - sc.syy);
  Vec2d dir{std::cos(theta), std::sin(theta)};
  if (dir.x * e.dir.x + dir.y * e.dir.y < 0) dir = dir * -1.0;
  e.at = sc.mean;
  e.dir = dir;
  return e;
}

/// Where two edge lines meet; false when they are nearly parallel.
bool meet(const EdgeLine& a, const EdgeLine& b, Vec2d* q) {
  const double den = a.dir.x * b.dir.y - a.dir.y * b.dir.x;
  if (std::abs(den) < 0.15) return false;
  const Vec2d d = b.at - a.at;
  const double t = (d.x * b.dir.y - d.y * b.dir.x) / den;
  *q = a.at + a.dir * t;
  return true;
}

/// The polygon's corners from Douglas-Peucker corners `idx` of outline `p`: each edge a least-squares
/// line, each corner where its two edges meet (within `reach` of the traced corner, else the traced
/// corner). An edge shorter than `chamfer` between two that meet is the rounding of a traced corner
/// (marching squares cuts every sharp corner a little): it is dropped and its neighbours meet.
std::vector<Vec2d> fitted_corners(const std::vector<Vec2d>& p, std::vector<size_t> idx, double chamfer, double reach,
                                  std::vector<size_t>* kept = nullptr) {
  for (bool changed = true; changed && idx.size() > 3;) {
    changed = false;
    const size_t m = idx.size();
    std::vector<EdgeLine> e(m);
    for (size_t i = 0; i < m; ++i) e[i] = fit_edge(p, idx[i], idx[(i + 1) % m]);
    for (size_t i = 0; i < m; ++i) {
      const EdgeLine& prev = e[(i + m - 1) % m];
      const EdgeLine& next = e[(i + 1) % m];
      Vec2d q;
      if (e[i].length < chamfer && prev.length > e[i].length && next.length > e[i].length && meet(prev, next, &q)) {
        idx.erase(idx.begin() + long((i + 1) % m));
        changed = true;
        break;
      }
    }
  }
  const size_t m = idx.size();
  std::vector<EdgeLine> e(m);
  for (size_t i = 0; i < m; ++i) e[i] = fit_edge(p, idx[i], idx[(i + 1) % m]);
  std::vector<Vec2d> c(m);
  for (size_t i = 0; i < m; ++i) {
    Vec2d q;
    c[i] = meet(e[(i + m - 1) % m], e[i], &q) && norm(q - p[idx[i]]) <= reach ? q : p[idx[i]];
  }
  if (kept) *kept = idx;
  return c;
}

/// The signed angle (degrees, counter-clockwise positive) by which direction d1 turns from d0.
double turn_degrees(Vec2d d0, Vec2d d1) {
  return std::atan2(d0.x * d1.y - d0.y * d1.x, d0.x * d1.x + d0.y * d1.y) * 180.0 / kPi;
}

/// Corners closer than `min_edge` merged (at their midpoint), and corners whose two edges turn by less
/// than `straight` degrees dropped; `at` (each corner's index into the outline) follows.
void tidy_corners(std::vector<Vec2d>& c, std::vector<size_t>& at, double min_edge, double straight) {
  for (bool changed = true; changed && c.size() > 3;) {
    changed = false;
    for (size_t i = 0; i < c.size() && c.size() > 3; ++i) {
      const size_t j = (i + 1) % c.size();
      if (norm(c[j] - c[i]) < min_edge) {
        c[i] = (c[i] + c[j]) * 0.5;
        c.erase(c.begin() + long(j));
        at.erase(at.begin() + long(j));
        changed = true;
        break;
      }
      const Vec2d& prev = c[(i + c.size() - 1) % c.size()];
      if (std::abs(turn_degrees(c[i] - prev, c[j] - c[i])) < straight) {
        c.erase(c.begin() + long(i));
        at.erase(at.begin() + long(i));
        changed = true;
        break;
      }
    }
  }
}

/// 0 free, 1 horizontal, 2 vertical: the edge's direction within `deg` of an axis.
int axis_of(Vec2d d, double deg) {
  const double a = std::atan2(std::abs(d.y), std::abs(d.x)) * 180.0 / kPi;  // 0..90
  if (a <= deg) return 1;
  if (a >= 90.0 - deg) return 2;
  return 0;
}

double angle_between(Vec2d a, Vec2d b) {
  const double c = (a.x * b.x + a.y * b.y) / (norm(a) * norm(b));
  return std::acos(std::max(-1.0, std::min(1.0, c))) * 180.0 / kPi;
}

struct Circle {
  Vec2d c;
  double r = 0;
};

/// Least-squares circle (Kasa) through the outline's points from i0 to i1 (indices mod n, inclusive);
/// `worst` the largest distance of a point from it. False when the points are (nearly) collinear.
bool fit_circle(const std::vector<Vec2d>& p, size_t i0, size_t i1, Circle* out, double* worst) {
  const size_t n = p.size();
  const size_t len = (i1 + n - i0) % n + 1;
  Vec2d m{0, 0};
  for (size_t s = 0; s < len; ++s) m = m + p[(i0 + s) % n];
  m = m / double(len);
  // Minimise sum (x² + y² + D x + E y + F)² about the centroid: 3 x 3 normal equations.
  double a[3][4] = {{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}};
  for (size_t s = 0; s < len; ++s) {
    const Vec2d q = p[(i0 + s) % n] - m;
    const double row[3] = {q.x, q.y, 1.0}, rhs = -(q.x * q.x + q.y * q.y);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) a[r][c] += row[r] * row[c];
      a[r][3] += row[r] * rhs;
    }
  }
  for (int col = 0; col < 3; ++col) {  // Gauss-Jordan with partial pivoting
    int piv = col;
    for (int r = col + 1; r < 3; ++r)
      if (std::abs(a[r][col]) > std::abs(a[piv][col])) piv = r;
    if (std::abs(a[piv][col]) < 1e-12) return false;
    for (int c = 0; c < 4; ++c) std::swap(a[col][c], a[piv][c]);
    for (int r = 0; r < 3; ++r) {
      if (r == col) continue;
      const double f = a[r][col] / a[col][col];
      for (int c = col; c < 4; ++c) a[r][c] -= f * a[col][c];
    }
  }
  const double D = a[0][3] / a[0][0], E = a[1][3] / a[1][1], F = a[2][3] / a[2][2];
  const double r2 = 0.25 * (D * D + E * E) - F;
  if (!(r2 > 0)) return false;
  out->c = m + Vec2d{-0.5 * D, -0.5 * E};
  out->r = std::sqrt(r2);
  double w = 0;
  for (size_t s = 0; s < len; ++s) w = std::max(w, std::abs(norm(p[(i0 + s) % n] - out->c) - out->r));
  *worst = w;
  return true;
}

/// How badly one side fits the outline's points from i0 to i1 (indices mod n, inclusive): the sum of
/// their squared distances from the least-squares circle through them (`arc`) or line; infinite when
/// there are too few points or no circle fits.
double side_residual(const std::vector<Vec2d>& p, size_t i0, size_t i1, bool arc) {
  const size_t n = p.size();
  const size_t len = (i1 + n - i0) % n + 1;
  if (len < 3) return std::numeric_limits<double>::infinity();
  if (arc) {
    Circle cc;
    double worst = 0;
    if (!fit_circle(p, i0, i1, &cc, &worst)) return std::numeric_limits<double>::infinity();
    double sum = 0;
    for (size_t s = 0; s < len; ++s) {
      const double d = norm(p[(i0 + s) % n] - cc.c) - cc.r;
      sum += d * d;
    }
    return sum;
  }
  const Scatter sc = scatter_of(p, i0, 0, len);
  const double h = 0.5 * (sc.sxx - sc.syy);
  return std::max(0.0, 0.5 * (sc.sxx + sc.syy) - std::sqrt(h * h + sc.sxy * sc.sxy));  // the smaller eigenvalue
}

/// One side of the outline from its corner to the next: a straight edge or an arc about `c` (turning
/// left, counter-clockwise, when `left`).
struct Side {
  bool arc = false;
  Vec2d c;
  bool left = true;
};

/// Runs of three or more sides of the traced polygon (corners c, outline indices at) that lie on one
/// circle within `tol` and turn one way by less than 50 degrees at each corner become arcs: the
/// corners inside a run are dropped. The sides of the result in `sides`.
void find_arcs(const std::vector<Vec2d>& outline, std::vector<Vec2d>& c, std::vector<size_t>& at, double tol, double min_r,
               double max_r, std::vector<Side>& sides) {
  const size_t m = c.size();
  sides.assign(m, Side{});
  if (m < 5) return;
  std::vector<double> turn(m);
  for (size_t k = 0; k < m; ++k) turn[k] = turn_degrees(c[k] - c[(k + m - 1) % m], c[(k + 1) % m] - c[k]);
  // Start at the sharpest corner, so that no run wraps around it; a loop without one is no case for arcs.
  size_t k0 = 0;
  for (size_t k = 1; k < m; ++k)
    if (std::abs(turn[k]) > std::abs(turn[k0])) k0 = k;
  if (std::abs(turn[k0]) < 50) {
    // A smooth outline (a cam: arcs joined tangentially by edges): start on its flattest part instead.
    for (size_t k = 0; k < m; ++k)
      if (std::abs(turn[k]) < std::abs(turn[k0])) k0 = k;
  }
  std::vector<size_t> order(m);
  for (size_t k = 0; k < m; ++k) order[k] = (k0 + k) % m;
  std::vector<char> inside(m, 0);
  struct Run {
    size_t first;  // corner index
    Circle circle;
    bool left;
  };
  std::vector<Run> runs;
  for (size_t j = 0; j + 3 <= m;) {
    size_t best = 0;
    Circle bc;
    for (size_t e = j + 3; e <= m; ++e) {
      bool ok = true;
      const double sign = turn[order[(j + 1) % m]] > 0 ? 1 : -1;
      for (size_t k = j + 1; k < e && ok; ++k) {
        const double t = turn[order[k % m]];
        ok = t * sign > 0.5 && std::abs(t) < 50;
      }
      if (!ok) break;
      Circle cc;
      double worst = 0;
      if (!fit_circle(outline, at[order[j]], at[order[e % m]], &cc, &worst) || worst > std::max(tol, 0.02 * cc.r) || cc.r < min_r ||
          cc.r > max_r)
        break;
      best = e;
      bc = cc;
    }
    if (best) {
      for (size_t k = j + 1; k < best; ++k) inside[order[k % m]] = 1;
      runs.push_back({order[j], bc, turn[order[(j + 1) % m]] > 0});
      j = best;
    } else {
      ++j;
    }
  }
  if (runs.empty()) return;
  std::vector<Vec2d> c2;
  std::vector<size_t> at2;
  std::vector<size_t> new_index(m, 0);
  for (size_t k = 0; k < m; ++k) {
    if (inside[k]) continue;
    new_index[k] = c2.size();
    c2.push_back(c[k]);
    at2.push_back(at[k]);
  }
  sides.assign(c2.size(), Side{});
  std::vector<Circle> circle(c2.size());
  for (const Run& run : runs) circle[new_index[run.first]] = run.circle;
  for (const Run& run : runs) {
    sides[new_index[run.first]].arc = true;
    sides[new_index[run.first]].left = run.left;
  }
  // The runs end at corners of the simplification, which on a tangent join of an arc and an edge (or of
  // two arcs) lie a few points off the join: the first run takes in part of the next and both circles
  // come out wrong, or one arc is split in two where its run stopped at such a point. Each end of an
  // arc moves along the outline to where the two sides beside it fit their points best (least
  // squares); an arc a line fits about as well becomes an edge and the joins move again; two arcs in a
  // row that then lie on one circle become one (and the joins move twice more); the arcs are fitted
  // again on their new points.
  const size_t n = outline.size();
  auto refine_joins = [&] {
    const size_t m2 = c2.size();
    for (size_t i = 0; i < m2; ++i) {
      const size_t before = (i + m2 - 1) % m2, after = (i + 1) % m2;
      if (!sides[before].arc && !sides[i].arc) continue;
      const size_t a0 = at2[before], a1 = at2[i], a2 = at2[after];
      const long l1 = long((a1 + n - a0) % n), l2 = long((a2 + n - a1) % n);
      if (l1 < 4 || l2 < 4) continue;
      size_t best = a1;
      double best_cost = side_residual(outline, a0, a1, sides[before].arc) + side_residual(outline, a1, a2, sides[i].arc);
      for (long off = -(l1 - 3); off <= l2 - 3; ++off) {
        if (off == 0) continue;
        const size_t t = size_t((long(a1) + off + long(n)) % long(n));
        const double cost = side_residual(outline, a0, t, sides[before].arc) + side_residual(outline, t, a2, sides[i].arc);
        if (cost < best_cost) best_cost = cost, best = t;
      }
      if (best == a1) continue;
      at2[i] = best;
      c2[i] = outline[best];
    }
  };
  auto merge_arcs = [&] {
    bool merged = false;
    for (size_t i = 0; c2.size() > 2 && i < c2.size();) {
      const size_t m2 = c2.size(), before = (i + m2 - 1) % m2;
      Circle cc;
      double worst = 0;
      if (sides[before].arc && sides[i].arc && sides[before].left == sides[i].left &&
          fit_circle(outline, at2[before], at2[(i + 1) % m2], &cc, &worst) && worst <= std::max(tol, 0.02 * cc.r) &&
          cc.r >= min_r && cc.r <= max_r) {
        circle[before] = cc;
        c2.erase(c2.begin() + long(i));
        at2.erase(at2.begin() + long(i));
        sides.erase(sides.begin() + long(i));
        circle.erase(circle.begin() + long(i));
        merged = true;
        continue;
      }
      ++i;
    }
    return merged;
  };
  // An arc whose points a straight line fits about as well (a long edge between two tangent joins,
  // taken in by a run of a large radius) is an edge.
  auto demote_flat_arcs = [&] {
    const size_t m2 = c2.size();
    for (size_t i = 0; i < m2; ++i) {
      if (!sides[i].arc) continue;
      const size_t i0 = at2[i], i1 = at2[(i + 1) % m2];
      const double len = double((i1 + n - i0) % n + 1);
      const double rc = std::sqrt(side_residual(outline, i0, i1, true) / len);
      const double rl = std::sqrt(side_residual(outline, i0, i1, false) / len);
      if (rl <= std::max(0.5 * tol, 1.5 * rc)) sides[i].arc = false;
    }
  };
  if (c2.size() >= 2) {
    refine_joins();
    demote_flat_arcs();
    refine_joins();
    if (merge_arcs()) refine_joins();
    refine_joins();
    const size_t m2 = c2.size();
    for (size_t i = 0; i < m2; ++i) {
      if (!sides[i].arc) continue;
      Circle cc;
      double worst = 0;
      if (fit_circle(outline, at2[i], at2[(i + 1) % m2], &cc, &worst) && cc.r >= min_r && cc.r <= max_r) circle[i] = cc;
    }
    // Where two arcs meet at a corner (not tangentially), the corner is where their circles cross
    // nearest the traced point (the tracing rounds a sharp corner off).
    for (size_t i = 0; i < m2; ++i) {
      const size_t before = (i + m2 - 1) % m2;
      if (!sides[before].arc || !sides[i].arc) continue;
      const Circle &ca = circle[before], &cb = circle[i];
      const Vec2d d = cb.c - ca.c;
      const double dd = norm(d);
      if (!(dd > 0) || dd > ca.r + cb.r || dd < std::abs(ca.r - cb.r)) continue;
      const double x = (dd * dd + ca.r * ca.r - cb.r * cb.r) / (2 * dd), y = std::sqrt(std::max(0.0, ca.r * ca.r - x * x));
      const Vec2d u = d / dd, v{-u.y, u.x};
      const Vec2d q0 = ca.c + u * x + v * y, q1 = ca.c + u * x - v * y;
      const Vec2d q = norm(q0 - c2[i]) < norm(q1 - c2[i]) ? q0 : q1;
      if (norm(q - c2[i]) <= 4 * tol) c2[i] = q;
    }
  }
  // An arc's ends where its circle meets the straight edges beside it (the traced corners lie on the
  // chords the simplification left): the foot of the perpendicular from the centre where the edge
  // touches the circle (within tol), else the crossing nearest the traced corner.
  const size_t m2 = c2.size();
  for (size_t i = 0; i < m2; ++i) {
    const size_t before = (i + m2 - 1) % m2;
    const bool arc_in = sides[before].arc, arc_out = sides[i].arc;
    if (arc_in == arc_out) continue;  // two edges (their corner stays) or two arcs
    const size_t line_side = arc_in ? i : before;
    const Circle& cc = circle[arc_in ? before : i];
    const EdgeLine e = fit_edge(outline, at2[line_side], at2[(line_side + 1) % m2]);
    const Vec2d foot = e.at + e.dir * dot(cc.c - e.at, e.dir);
    const double dist = norm(cc.c - foot);
    if (std::abs(dist - cc.r) <= tol) {
      c2[i] = foot;
    } else if (dist < cc.r) {
      const double h = std::sqrt(cc.r * cc.r - dist * dist);
      const Vec2d q0 = foot + e.dir * h, q1 = foot - e.dir * h;
      c2[i] = norm(q0 - c2[i]) < norm(q1 - c2[i]) ? q0 : q1;
    }
  }
  for (size_t a = 0; a < m2; ++a) {
    if (!sides[a].arc) continue;
    Side& sd = sides[a];
    // The centre on the perpendicular bisector of the arc's ends nearest the fitted one, so that both
    // ends lie on the arc exactly.
    const Vec2d s0 = c2[a], s1 = c2[(a + 1) % m2], mid = (s0 + s1) * 0.5, d = s1 - s0;
    const double len = norm(d);
    const Vec2d nrm = len > 0 ? Vec2d{-d.y / len, d.x / len} : Vec2d{0, 0};
    sd.c = mid + nrm * dot(circle[a].c - mid, nrm);
  }
  c = std::move(c2);
  at = std::move(at2);
}

}  // namespace

std::vector<Vec2d> outline_polyline(const Grid2f& sdf, const RasterFrame& frame) {
  const int nu = sdf.nu(), nv = sdf.nv();
  // Samples at pixel centres, padded by one pixel of outside so that every contour closes.
  auto at = [&](int i, int j) -> double {
    if (i < 0 || j < 0 || i >= nu || j >= nv) return 1.0;
    return double(sdf(i, j));
  };
  // Marching squares over the cells between sample (i, j) and (i + 1, j + 1), i, j from -1. An edge
  // crossing is keyed by its lower sample and direction; each cell links the crossings on its sides.
  auto key = [&](int i, int j, int dir) { return (long(i + 1) * long(nv + 2) + long(j + 1)) * 2 + dir; };
  std::map<long, Vec2d> where;
  std::map<long, std::vector<long>> links;
  auto crossing = [&](int i, int j, int dir) {
    const long k = key(i, j, dir);
    if (!where.count(k)) {
      const double a = at(i, j), b = dir == 0 ? at(i + 1, j) : at(i, j + 1);
      const double t = a / (a - b);
      const Vec2d p{i + 0.5 + (dir == 0 ? t : 0.0), j + 0.5 + (dir == 1 ? t : 0.0)};
      where[k] = frame.to_sketch(p);
    }
    return k;
  };
  auto link = [&](long a, long b) {
    links[a].push_back(b);
    links[b].push_back(a);
  };
  for (int i = -1; i < nu; ++i)
    for (int j = -1; j < nv; ++j) {
      const double v00 = at(i, j), v10 = at(i + 1, j), v11 = at(i + 1, j + 1), v01 = at(i, j + 1);
      const bool in00 = v00 < 0, in10 = v10 < 0, in11 = v11 < 0, in01 = v01 < 0;
      std::vector<long> e;  // crossings on the sides: bottom, right, top, left
      if (in00 != in10) e.push_back(crossing(i, j, 0));
      if (in10 != in11) e.push_back(crossing(i + 1, j, 1));
      if (in01 != in11) e.push_back(crossing(i, j + 1, 0));
      if (in00 != in01) e.push_back(crossing(i, j, 1));
      if (e.size() == 2) {
        link(e[0], e[1]);
      } else if (e.size() == 4) {  // a saddle: the centre's sign decides which corners connect
        const bool centre_in = (v00 + v10 + v11 + v01) < 0;
        if (centre_in == in00) {
          link(e[0], e[1]);
          link(e[2], e[3]);
        } else {
          link(e[0], e[3]);
          link(e[1], e[2]);
        }
      }
    }
  // Walk the loops; keep the one of largest area.
  std::map<long, bool> used;
  std::vector<Vec2d> best;
  double best_area = 0;
  for (const auto& [start, nb] : links) {
    if (used[start]) continue;
    std::vector<Vec2d> loop;
    long prev = -1, cur = start;
    while (true) {
      used[cur] = true;
      loop.push_back(where[cur]);
      const std::vector<long>& n = links[cur];
      long next = -1;
      for (long c : n)
        if (c != prev && !used[c]) {
          next = c;
          break;
        }
      if (next < 0) break;
      prev = cur;
      cur = next;
    }
    const double area = std::abs(polygon_area(loop));
    if (loop.size() >= 3 && area > best_area) {
      best_area = area;
      best = std::move(loop);
    }
  }
  if (polygon_area(best) < 0) std::reverse(best.begin(), best.end());
  return best;
}

namespace {

/// The sketch of corners `c` and sides `sides` (side i from corner i to i + 1), closed, counter-
/// clockwise (header). Arcs are dimensioned by a radius `radiusN` and a chord `chordN`, and start
/// tangent to the side before them where they are within 6 degrees of it (else at an angle `angleN`
/// between the last straight edge and the line to their centre); a straight edge after an arc that is
/// tangent to it gets the Tangent constraint instead of a direction.
Expected<Sketch> build_outline_sketch(std::vector<Vec2d> c, std::vector<Side> sides, const PolygonSketchOptions& opt) {
  const size_t n = c.size();
  std::vector<int> axis(n, 0);
  for (size_t i = 0; i < n; ++i)
    if (!sides[i].arc) axis[i] = axis_of(c[(i + 1) % n] - c[i], opt.axis_degrees);
  // Start at a straight edge, horizontal or vertical when there is one, so that it orients the whole;
  // preferably one after a straight edge, so that the closing side is straight and every arc gets its
  // start's constraint (a tangent) and its size.
  size_t first = n;
  for (int pass = 0; pass < 4 && first == n; ++pass)
    for (size_t i = 0; i < n && first == n; ++i) {
      const bool after_edge = !sides[(i + n - 1) % n].arc;
      if (!sides[i].arc && (pass >= 2 || after_edge) && (pass % 2 == 1 || axis[i])) first = i;
    }
  if (first == n) {
    // Arcs only (a lobe, a shield): start at the arc after the sharpest corner, so that the tangents
    // chain from it; a horizontal construction line at its start orients the whole.
    double sharpest = -1;
    for (size_t i = 0; i < n; ++i) {
      const size_t h = (i + n - 1) % n;
      const Vec2d rin = c[i] - sides[h].c, rout = c[i] - sides[i].c;
      const Vec2d tin = sides[h].left ? Vec2d{-rin.y, rin.x} : Vec2d{rin.y, -rin.x};
      const Vec2d tout = sides[i].left ? Vec2d{-rout.y, rout.x} : Vec2d{rout.y, -rout.x};
      const double ni = norm(tin), no = norm(tout);
      if (!(ni > 0) || !(no > 0)) continue;
      const double turn = std::acos(std::clamp(dot(tin, tout) / (ni * no), -1.0, 1.0));
      if (turn > sharpest) {
        sharpest = turn;
        first = i;
      }
    }
    if (first == n) return Error(ErrorKind::InvalidValue, "polygon sketch: the outline has no corner to start from");
  }
  std::rotate(c.begin(), c.begin() + long(first), c.end());
  std::rotate(axis.begin(), axis.begin() + long(first), axis.end());
  std::rotate(sides.begin(), sides.begin() + long(first), sides.end());
  // Snapped edges made exactly horizontal or vertical before the solve (the solver's start); an arc
  // whose end moved keeps its centre on its ends' bisector.
  for (size_t i = 0; i + 1 < n; ++i) {
    if (axis[i] == 1) c[i + 1].y = c[i].y;
    if (axis[i] == 2) c[i + 1].x = c[i].x;
  }
  for (size_t i = 0; i < n; ++i) {
    if (!sides[i].arc) continue;
    const Vec2d s0 = c[i], s1 = c[(i + 1) % n], mid = (s0 + s1) * 0.5, d = s1 - s0;
    const double len = norm(d);
    if (!(len > 0)) return Error(ErrorKind::InvalidValue, "polygon sketch: an arc of zero chord");
    const Vec2d nrm{-d.y / len, d.x / len};
    sides[i].c = mid + nrm * dot(sides[i].c - mid, nrm);
  }
  const auto tangent_dir = [&](size_t i, bool at_start) {  // unit direction of travel of arc i at an end
    const Vec2d q = at_start ? c[i] : c[(i + 1) % n];
    const Vec2d r = q - sides[i].c;
    const double len = norm(r);
    const Vec2d t{-r.y / len, r.x / len};  // counter-clockwise
    return sides[i].left ? t : t * -1.0;
  };
  const auto dir = [&](size_t i) {
    const Vec2d d = c[(i + 1) % n] - c[i];
    return d / norm(d);
  };
  const double tangent_sin = std::sin(6.0 * kPi / 180.0);
  // Whether side i meets side i + 1 tangentially (at corner i + 1).
  std::vector<char> tangent_next(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    if (!sides[i].arc && !sides[j].arc) continue;
    const Vec2d a = sides[i].arc ? tangent_dir(i, false) : dir(i);
    const Vec2d b = sides[j].arc ? tangent_dir(j, true) : dir(j);
    tangent_next[i] = std::abs(a.x * b.y - a.y * b.x) < tangent_sin && dot(a, b) > 0;
  }

  Sketch s;
  s.name = s.family = polygon_template_name();
  s.description = "free-form outline: the loop's corners and arcs, edges horizontal or vertical where they are";
  s.free_dof = 2;
  std::vector<PointId> p;
  for (size_t i = 0; i < n; ++i) p.push_back(s.add_point(c[i], "p" + std::to_string(i + 1)));
  s.anchor = p[0];
  std::vector<EntityRef> curve(n);
  for (size_t i = 0; i < n; ++i) {
    const PointId b = p[(i + 1) % n];
    if (sides[i].arc) {
      const PointId ctr = s.add_point(sides[i].c, "centre" + std::to_string(i + 1));
      curve[i] = sides[i].left ? EntityRef(s.add_arc(ctr, p[i], b, "arc" + std::to_string(i + 1)))
                               : EntityRef(s.add_arc(ctr, b, p[i], "arc" + std::to_string(i + 1)));
    } else {
      curve[i] = EntityRef(s.add_line(p[i], b, "edge" + std::to_string(i + 1)));
    }
  }
  SketchLoop loop;
  for (const EntityRef& r : curve) loop.curves.push_back(r);
  s.loops.push_back(loop);
  auto dimension = [&](const std::string& name, DimensionUnit unit, double value, double lo, double hi) {
    Dimension d;
    d.name = name;
    d.unit = unit;
    d.value = value;
    d.min = lo;
    d.max = hi;
    s.dimensions.push_back(d);
  };
  auto angle_dim = [&](const std::string& name, LineId a, LineId b, Vec2d da, Vec2d db) {
    const double v = angle_between(da, db);
    dimension(name, DimensionUnit::Angle, v, std::min(v, 0.5), std::max(v, 179.5));
    s.constraints.push_back({ConstraintKind::Angle, {a, b}, name, 0});
  };
  // A closing edge that an arc before it touches tangentially is held by that tangent (its direction
  // would meet the arc where the two only touch: a singular solve); otherwise by its own direction.
  const bool close_tangent = !sides[n - 1].arc && sides[n - 2].arc && tangent_next[n - 2];
  const bool close_axis = axis[n - 1] != 0 || close_tangent;
  std::vector<std::pair<double, ArcId>> radii;  // each dimensioned arc's radius
  LineId last_line;  // the last straight edge (or construction line) before side i: angles refer to it
  Vec2d last_dir{1, 0};
  for (size_t i = 0; i < n; ++i) {
    const std::string k = std::to_string(i + 1);
    const bool closing = i + 1 == n;
    const bool drop_size = close_axis && i + 2 == n;  // the closing edge's direction fixes this side's size
    const bool tangent_in = i > 0 && tangent_next[i - 1];
    if (!sides[i].arc) {
      const LineId l(curve[i].index);
      const Vec2d d = c[(i + 1) % n] - c[i];
      const double len = norm(d);
      if (closing) {
        if (close_tangent)
          s.constraints.push_back({ConstraintKind::Tangent, {l, curve[i - 1]}, "", 0});
        else if (close_axis)
          s.constraints.push_back({axis[i] == 1 ? ConstraintKind::Horizontal : ConstraintKind::Vertical, {l}, "", 0});
        break;
      }
      if (!drop_size) {
        dimension("side" + k, DimensionUnit::Length, len, len / 16, len * 16);
        s.constraints.push_back({ConstraintKind::Distance, {l}, "side" + k, 0});
      }
      if (axis[i] == 1) {
        s.constraints.push_back({ConstraintKind::Horizontal, {l}, "", 0});
      } else if (axis[i] == 2) {
        s.constraints.push_back({ConstraintKind::Vertical, {l}, "", 0});
      } else if (tangent_in) {
        s.constraints.push_back({ConstraintKind::Tangent, {l, curve[i - 1]}, "", 0});  // the line first
      } else if (!last_line.valid()) {  // the first edge, slanted: its angle to a horizontal line
        const PointId r = s.add_point(c[0] + Vec2d{len, 0}, "reference");
        const LineId ref = s.add_line(p[0], r, "horizontal");
        s.lines.back().construction = true;
        s.constraints.push_back({ConstraintKind::Horizontal, {ref}, "", 0});
        s.constraints.push_back({ConstraintKind::Distance, {ref}, "", len});
        angle_dim("angle" + k, ref, l, Vec2d{1, 0}, d);
      } else {
        angle_dim("angle" + k, last_line, l, last_dir, d);
      }
      last_line = l;
      last_dir = d;
    } else {
      const ArcId a(curve[i].index);
      const double r = norm(c[i] - sides[i].c);
      // An arc as large as one before it (within opt.equal_arc_radius) is made equal to it: one
      // dimension drives the equal arcs.
      auto same = std::find_if(radii.begin(), radii.end(), [&](const std::pair<double, ArcId>& g) {
        return std::abs(g.first - r) <= opt.equal_arc_radius * std::max(g.first, r);
      });
      if (opt.equal_arc_radius > 0 && same != radii.end()) {
        s.constraints.push_back({ConstraintKind::EqualRadius, {a, same->second}, "", 0});
      } else {
        dimension("radius" + k, DimensionUnit::Length, r, r / 16, r * 16);
        s.constraints.push_back({ConstraintKind::Radius, {a}, "radius" + k, 0});
        radii.emplace_back(r, a);
      }
      if (closing) break;
      if (tangent_in) {
        s.constraints.push_back({ConstraintKind::Tangent, {curve[i - 1], a}, "", 0});
      } else {
        // The direction of its centre from its start, as an angle to the last straight edge (the first
        // side of an outline of arcs only: to a horizontal construction line at its start).
        if (!last_line.valid()) {
          const double len = std::max(r, 1e-3);
          const PointId rp = s.add_point(c[i] + Vec2d{len, 0}, "reference");
          last_line = s.add_line(p[i], rp, "horizontal");
          s.lines.back().construction = true;
          s.constraints.push_back({ConstraintKind::Horizontal, {last_line}, "", 0});
          s.constraints.push_back({ConstraintKind::Distance, {last_line}, "", len});
          last_dir = Vec2d{1, 0};
        }
        const LineId to_centre = s.add_line(p[i], s.arc(a).center, "to_centre" + k);
        s.lines.back().construction = true;
        angle_dim("angle" + k, last_line, to_centre, last_dir, sides[i].c - c[i]);
      }
      if (!drop_size) {
        const double chord = norm(c[(i + 1) % n] - c[i]);
        dimension("chord" + k, DimensionUnit::Length, chord, chord / 16, chord * 16);
        s.constraints.push_back({ConstraintKind::Distance, {p[i], p[(i + 1) % n]}, "chord" + k, 0});
      }
    }
  }
  if (Status st = s.validate(); !st) return st.error();
  auto solved = solve_sketch(s);
  if (!solved) return solved.error().context("polygon sketch");
  if (!solved->solved()) return Error(ErrorKind::Solver, "polygon sketch: the outline does not solve");
  return s;
}

}  // namespace

Expected<Sketch> polygon_sketch(const Grid2f& sdf, const RasterFrame& frame, const PolygonSketchOptions& opt,
                                std::vector<std::pair<std::string, double>>* values) {
  const std::vector<Vec2d> outline = outline_polyline(sdf, frame);
  if (outline.size() < 3) return Error(ErrorKind::InvalidValue, "polygon sketch: the loop has no outline");
  const double px = std::abs(frame.scale);
  std::vector<Vec2d> c;
  std::vector<size_t> at;
  std::vector<Side> sides;
  Box2d box;
  for (const Vec2d& q : outline) box.add(q);
  for (double tol = opt.tolerance_px;; tol *= 1.25) {
    c = fitted_corners(outline, simplify_closed(outline, tol * px), 2.5 * px, 3.0 * px, &at);
    tidy_corners(c, at, opt.min_edge_px * px, 2.0);
    if (opt.arcs) find_arcs(outline, c, at, opt.arc_tolerance_px * px, 2.0 * px, 4.0 * norm(box.size()), sides);
    else sides.assign(c.size(), Side{});
    if (int(c.size()) <= std::max(3, opt.max_vertices) || tol > 64) break;
  }
  const bool two_arcs = c.size() == 2 && sides.size() == 2 && sides[0].arc && sides[1].arc;  // a lens
  if (c.size() < 3 && !two_arcs)
    return Error(ErrorKind::InvalidValue, "polygon sketch: the outline simplifies to fewer than 3 corners");
  if (polygon_area(c) < 0) return Error(ErrorKind::InvalidValue, "polygon sketch: the outline runs clockwise");
  auto s = build_outline_sketch(c, sides, opt);
  bool has_arc = false;
  for (const Side& sd : sides) has_arc = has_arc || sd.arc;
  // An outline that crosses or touches itself makes no face: arcs whose circles cut into an edge
  // beside them, or corners of a strip thinner than the simplification's tolerance.
  auto crosses = [&](const Sketch& k) {
    auto prof = sketch_profile(k);
    return !prof || prof->loops.empty() || loop_self_intersects(prof->loops[0], 1e-3 * px);
  };
  if (s && has_arc && crosses(*s)) s = Error(ErrorKind::Geometry, "polygon sketch: the outline with arcs crosses itself");
  if (!s && has_arc) s = build_outline_sketch(c, std::vector<Side>(c.size()), opt);  // straight edges only
  if (s && crosses(*s)) return Error(ErrorKind::Geometry, "polygon sketch: the outline crosses itself");
  if (!s) return s.error();
  if (values) {
    values->clear();
    for (const Dimension& d : s->dimensions) values->emplace_back(d.name, d.value);
  }
  return s;
}

namespace {

/// An error naming `what` unless `s` is a polygon sketch with an outline.
Status require_polygon(const ModelSketch& s, const std::string& what) {
  if (s.sketch.family != polygon_family() || s.sketch.loops.empty())
    return Error(ErrorKind::InvalidValue, what + ": sketch '" + s.template_name + "' is not a polygon");
  return {};
}

/// `out`'s profile and parameters taken from its (solved) sketch. Error when the outline does not
/// evaluate, or crosses or touches itself.
Status take_profile(ModelSketch& out, const std::string& what) {
  auto prof = sketch_profile(out.sketch);
  if (!prof) return prof.error().context(what);
  // Corners slid along their edges can carry one edge across another (a spike between two teeth).
  if (prof->loops.empty() || loop_self_intersects(prof->loops[0], 1e-4 / out.scale))
    return Error(ErrorKind::Geometry, what + ": the outline would cross itself");
  out.profile = std::move(*prof);
  out.parameters.clear();
  for (const Dimension& d : out.sketch.dimensions) out.parameters.emplace_back(d.name, d.value);
  return {};
}

/// Every dimension of a polygon sketch measured again from its points (a side's length, an angle
/// between two lines, an arc's radius, a chord between two corners), the sketch solved, and its
/// profile and parameters taken from the solve. Error when a dimension would vanish, the sketch no
/// longer solves, or its outline crosses or touches itself.
Status remeasure_and_solve(ModelSketch& out, const std::string& what) {
  Sketch& k = out.sketch;
  for (const Constraint& c : k.constraints) {
    if (c.dimension.empty()) continue;
    const DimensionId id = k.find_dimension(c.dimension);
    if (!id.valid()) continue;
    Dimension& d = k.dimensions[size_t(id.v)];
    double v = d.value;
    if (c.kind == ConstraintKind::Distance && c.refs.size() == 1 && c.refs[0].kind == EntityKind::Line) {
      const SketchLine& l = k.line(LineId(c.refs[0].index));
      v = norm(k.pos(l.b) - k.pos(l.a));
    } else if (c.kind == ConstraintKind::Distance && c.refs.size() == 2 && c.refs[0].kind == EntityKind::Point &&
               c.refs[1].kind == EntityKind::Point) {
      v = norm(k.pos(PointId(c.refs[1].index)) - k.pos(PointId(c.refs[0].index)));
    } else if (c.kind == ConstraintKind::Radius && c.refs.size() == 1 && c.refs[0].kind == EntityKind::Arc) {
      const SketchArc& a = k.arc(ArcId(c.refs[0].index));
      v = norm(k.pos(a.start) - k.pos(a.center));
    } else if (c.kind == ConstraintKind::Angle && c.refs.size() == 2) {
      const SketchLine& l0 = k.line(LineId(c.refs[0].index));
      const SketchLine& l1 = k.line(LineId(c.refs[1].index));
      v = angle_between(k.pos(l0.b) - k.pos(l0.a), k.pos(l1.b) - k.pos(l1.a));
    } else {
      continue;
    }
    if (!(v > 0)) return Error(ErrorKind::InvalidValue, what + ": dimension '" + d.name + "' would vanish");
    d.value = v;
    d.min = std::min(d.min, v);
    d.max = std::max(d.max, v);
  }
  auto solved = solve_sketch(k);
  if (!solved) return solved.error().context(what);
  if (!solved->solved()) return Error(ErrorKind::Solver, what + ": the sketch no longer solves");
  return take_profile(out, what);
}

}  // namespace

Expected<ModelSketch> move_polygon_edges(const ModelSketch& s, const std::vector<PolygonEdgeMove>& moves, int* moved) {
  if (moved) *moved = 0;
  if (Status st = require_polygon(s, "move polygon edges"); !st) return st.error();
  ModelSketch out = s;
  Sketch& k = out.sketch;
  const std::vector<EntityRef>& outline = k.loops[0].curves;
  const size_t n = outline.size();
  auto is_line = [&](size_t i) { return outline[i % n].kind == EntityKind::Line; };
  auto edge = [&](size_t i) -> const SketchLine& { return k.line(LineId(outline[i % n].index)); };
  int count = 0;
  for (const PolygonEdgeMove& mv : moves) {
    if (mv.curve >= n || !(out.scale > 0)) continue;
    // A straight edge between two straight edges (a corner shared with an arc stays on its arc).
    if (!is_line(mv.curve) || !is_line(mv.curve + n - 1) || !is_line(mv.curve + 1)) continue;
    const SketchLine& e = edge(mv.curve);
    if (k.loops.size() > 1 && (e.a == k.anchor || e.b == k.anchor)) continue;
    const Vec2d ed = k.pos(e.b) - k.pos(e.a);
    if (std::abs(mv.coord == 0 ? ed.x : ed.y) > 1e-9 * std::max(1.0, norm(ed))) continue;  // not along the line's direction
    const double t = (mv.target - (mv.coord == 0 ? out.translation.x : out.translation.y)) / out.scale;
    // Each corner slides along its other edge onto the line coord = t.
    auto slide = [&](PointId corner, PointId other) {
      const Vec2d a = k.pos(other), b = k.pos(corner), d = b - a;
      const double dc = mv.coord == 0 ? d.x : d.y;
      if (std::abs(dc) < 1e-12 * std::max(1.0, norm(d))) return false;  // that edge lies along the line
      const double u = ((mv.coord == 0 ? t - a.x : t - a.y)) / dc;
      k.pos(corner) = a + d * u;
      return true;
    };
    const SketchLine& prev = edge(mv.curve + n - 1);
    const SketchLine& next = edge(mv.curve + 1);
    const Vec2d keep_a = k.pos(e.a), keep_b = k.pos(e.b);
    if (!slide(e.a, prev.a) || !slide(e.b, next.b)) {
      k.pos(e.a) = keep_a;
      k.pos(e.b) = keep_b;
      continue;
    }
    ++count;
  }
  if (Status st = remeasure_and_solve(out, "move polygon edges"); !st) return st.error();
  if (moved) *moved = count;
  return out;
}

Vec2d circle_touching_lines(Vec2d a, Vec2d d, int side_a, Vec2d b, Vec2d e, int side_b, double r) {
  const Vec2d p1 = a + Vec2d{-d.y, d.x} * (side_a * r), p2 = b + Vec2d{-e.y, e.x} * (side_b * r);
  return p1 + d * (cross(p2 - p1, e) / cross(d, e));
}

namespace {

/// Where the line through `a` along the unit direction `d` meets the circle (c, r): two points, or
/// none where the line passes it by (or only touches it, unless `touching`).
std::vector<Vec2d> line_circle_points(Vec2d a, Vec2d d, Vec2d c, double r, bool touching) {
  const Vec2d foot = a + d * dot(c - a, d);
  const double h = norm(foot - c);
  if (touching ? h > r : !(h < r)) return {};
  const double t = std::sqrt(r * r - h * h);
  return {foot + d * t, foot - d * t};
}

/// Where the circles (c1, r1) and (c2, r2) meet: two points, or none where they do not (or only
/// touch, unless `touching`), or share a centre.
std::vector<Vec2d> circle_circle_points(Vec2d c1, double r1, Vec2d c2, double r2, bool touching) {
  const Vec2d d = c2 - c1;
  const double dd = norm(d);
  if (!(dd > 0)) return {};
  const bool meet = touching ? !(dd > r1 + r2 || dd < std::abs(r1 - r2)) : dd < r1 + r2 && dd > std::abs(r1 - r2);
  if (!meet) return {};
  const double x = (dd * dd + r1 * r1 - r2 * r2) / (2 * dd), y = std::sqrt(std::max(0.0, r1 * r1 - x * x));
  const Vec2d u = d / dd, v{-u.y, u.x};
  return {c1 + u * x + v * y, c1 + u * x - v * y};
}

}  // namespace

std::optional<Vec2d> circle_touching(const SideCarrier& a, const SideCarrier& b, double r, Vec2d near) {
  auto side = [&](const SideCarrier& l) { return cross(l.d, near - l.a) >= 0 ? 1 : -1; };
  if (!a.circle && !b.circle) {
    if (std::abs(cross(a.d, b.d)) <= 1e-6) return std::nullopt;
    return circle_touching_lines(a.a, a.d, side(a), b.a, b.d, side(b), r);
  }
  // A circle's locus of centres: the circle r further out, or r further in, the nearer to `near`.
  auto locus = [&](const SideCarrier& k) {
    const double dn = norm(near - k.c), out = k.r + r, in = std::abs(k.r - r);
    return std::abs(dn - out) <= std::abs(dn - in) ? out : in;
  };
  std::vector<Vec2d> pts;
  if (a.circle != b.circle) {
    const SideCarrier& l = a.circle ? b : a;
    const SideCarrier& c = a.circle ? a : b;
    const Vec2d on = l.a + Vec2d{-l.d.y, l.d.x} * (side(l) * r);  // the line moved r towards `near`
    pts = line_circle_points(on, l.d, c.c, locus(c), true);
  } else {
    pts = circle_circle_points(a.c, locus(a), b.c, locus(b), true);
  }
  if (pts.empty()) return std::nullopt;
  return *std::min_element(pts.begin(), pts.end(), [&](Vec2d x, Vec2d y) { return norm(x - near) < norm(y - near); });
}

Expected<ModelSketch> move_polygon_arcs(const ModelSketch& s, const std::vector<PolygonArcMove>& moves, double tolerance, int* moved) {
  if (moved) *moved = 0;
  if (Status st = require_polygon(s, "move polygon arcs"); !st) return st.error();
  if (!(s.scale > 0)) return Error(ErrorKind::InvalidValue, "move polygon arcs: the sketch has no scale");
  ModelSketch out = s;
  Sketch& k = out.sketch;
  const std::vector<EntityRef>& outline = k.loops[0].curves;
  const size_t n = outline.size();
  auto is_line = [&](size_t i) { return outline[i % n].kind == EntityKind::Line; };
  auto edge = [&](size_t i) -> const SketchLine& { return k.line(LineId(outline[i % n].index)); };
  auto perp = [](Vec2d d) { return Vec2d{-d.y, d.x}; };
  int count = 0;
  for (const PolygonArcMove& mv : moves) {
    if (mv.curve >= n || outline[mv.curve].kind != EntityKind::Arc || !(mv.radius > 0)) continue;
    // An arc between two straight edges, the corners it shares with them.
    if (n < 4 || !is_line(mv.curve + n - 1) || !is_line(mv.curve + 1)) continue;
    const SketchLine& prev = edge(mv.curve + n - 1);
    const SketchLine& next = edge(mv.curve + 1);
    const SketchArc& arc = k.arc(ArcId(outline[mv.curve].index));
    if (k.loops.size() > 1 && (prev.b == k.anchor || next.a == k.anchor)) continue;  // holes are dimensioned from it
    const Vec2d a0 = k.pos(prev.a), a1 = k.pos(prev.b), b0 = k.pos(next.a), b1 = k.pos(next.b);
    const double l1 = norm(a1 - a0), l2 = norm(b1 - b0);
    if (!(l1 > 0) || !(l2 > 0)) continue;
    const Vec2d d1 = (a1 - a0) / l1, d2 = (b1 - b0) / l2;
    const Vec2d centre = (mv.centre - out.translation) / out.scale;
    const double r = mv.radius / out.scale;
    const double tol = std::max(tolerance, 0.1 * mv.radius) / out.scale;  // sketch units
    // The side of each edge the arc's centre is on; the circle must touch both edges (it is their
    // fillet), within the tolerance, for the arc to be that face.
    const Vec2d o = k.pos(arc.center);
    const int s1 = cross(d1, o - a0) >= 0 ? 1 : -1, s2 = cross(d2, o - b0) >= 0 ? 1 : -1;
    const Vec2d n1 = perp(d1) * double(s1), n2 = perp(d2) * double(s2);
    const double e1 = dot(centre - a0, n1), e2 = dot(centre - b0, n2);  // distances to the edges' lines
    if (std::abs(e1 - r) > tol || std::abs(e2 - r) > tol) continue;
    Vec2d c;
    double rr = r;
    if (std::abs(cross(d1, d2)) > 0.05) {
      c = circle_touching_lines(a0, d1, s1, b0, d2, s2, r);  // tangent to both lines
    } else {
      // Parallel edges (a slot's or a strap's round end): the circle between them, its centre on their
      // mid-line at the face's place along it.
      if (dot(d1, d2) > 0) continue;
      const double gap = dot(b0 - a0, n1);
      if (!(gap > 0) || std::abs(gap - 2 * r) > 2 * tol) continue;
      rr = gap / 2;
      c = centre + n1 * (rr - e1);
    }
    if (norm(c - centre) > tol) continue;
    const Vec2d f1 = c - n1 * rr, f2 = c - n2 * rr;  // the tangent points
    // The edges keep their direction and a length.
    if (dot(f1 - a0, d1) < 0.1 * l1 || dot(b1 - f2, d2) < 0.1 * l2) continue;
    // The arc keeps its sense: a fillet of under half a turn stays one (and one over, over).
    auto sweep = [&](Vec2d ctr) {
      const Vec2d u = k.pos(arc.start) - ctr, w = k.pos(arc.end) - ctr;
      double a = std::atan2(cross(u, w), dot(u, w));
      return a < 0 ? a + 2 * kPi : a;
    };
    const double before = sweep(o);
    const Vec2d keep_a = k.pos(prev.b), keep_b = k.pos(next.a);
    k.pos(prev.b) = f1;
    k.pos(next.a) = f2;
    if ((sweep(c) < kPi) != (before < kPi)) {
      k.pos(prev.b) = keep_a;
      k.pos(next.a) = keep_b;
      continue;
    }
    k.pos(arc.center) = c;
    ++count;
  }
  if (count == 0)
    return Error(ErrorKind::InvalidValue, "move polygon arcs: no arc of the outline meets its circle tangent to the edges beside it");
  if (Status st = remeasure_and_solve(out, "move polygon arcs"); !st) return st.error();
  if (moved) *moved = count;
  return out;
}

namespace {

/// `outline` (a polygon sketch of one loop) with the holes of `old` (a polygon sketch whose holes were
/// merged into it, their entities named "holeN_...", compose_sketch.h) carried over: their entities,
/// constraints and dimensions, the ties to the outline's anchor moved to `outline`'s anchor (the
/// corner of a horizontal-then-vertical tie moved with it, its offsets measured again by the caller).
/// Error when a hole is tied to the outline otherwise than through its anchor, or is tied to the
/// anchor directly (Coincident, Horizontal or Vertical) and the anchor moved.
Expected<Sketch> carry_holes(const Sketch& old, Sketch outline) {
  auto is_hole_name = [](const std::string& name) {
    if (name.rfind("hole", 0) != 0) return false;
    size_t i = 4;
    while (i < name.size() && std::isdigit(static_cast<unsigned char>(name[i]))) ++i;
    return i > 4 && i < name.size() && name[i] == '_';
  };
  const PointId old_anchor = old.anchor.valid() ? old.anchor : PointId(0);
  const PointId new_anchor = outline.anchor.valid() ? outline.anchor : PointId(0);
  const bool anchor_moved = norm(old.pos(old_anchor) - outline.pos(new_anchor)) > 1e-9;
  std::vector<int> pmap(old.points.size(), -1), lmap(old.lines.size(), -1), amap(old.arcs.size(), -1), cmap(old.circles.size(), -1);
  for (size_t i = 0; i < old.points.size(); ++i)
    if (is_hole_name(old.points[i].name)) pmap[i] = outline.add_point(old.points[i].p, old.points[i].name).v;
  pmap[size_t(old_anchor.v)] = new_anchor.v;
  for (size_t i = 0; i < old.lines.size(); ++i) {
    const SketchLine& l = old.lines[i];
    if (pmap[size_t(l.a.v)] < 0 || pmap[size_t(l.b.v)] < 0) continue;
    if (!is_hole_name(l.name.empty() ? old.points[size_t(l.a.v)].name : l.name)) continue;
    SketchLine c = l;
    c.a = PointId(pmap[size_t(l.a.v)]);
    c.b = PointId(pmap[size_t(l.b.v)]);
    lmap[i] = int(outline.lines.size());
    outline.lines.push_back(c);
  }
  for (size_t i = 0; i < old.arcs.size(); ++i) {
    const SketchArc& a = old.arcs[i];
    if (pmap[size_t(a.center.v)] < 0 || pmap[size_t(a.start.v)] < 0 || pmap[size_t(a.end.v)] < 0) continue;
    if (!is_hole_name(old.points[size_t(a.center.v)].name)) continue;
    SketchArc c = a;
    c.center = PointId(pmap[size_t(a.center.v)]);
    c.start = PointId(pmap[size_t(a.start.v)]);
    c.end = PointId(pmap[size_t(a.end.v)]);
    amap[i] = int(outline.arcs.size());
    outline.arcs.push_back(c);
  }
  for (size_t i = 0; i < old.circles.size(); ++i) {
    const SketchCircle& c0 = old.circles[i];
    if (pmap[size_t(c0.center.v)] < 0 || !is_hole_name(old.points[size_t(c0.center.v)].name)) continue;
    SketchCircle c = c0;
    c.center = PointId(pmap[size_t(c0.center.v)]);
    cmap[i] = int(outline.circles.size());
    outline.circles.push_back(c);
  }
  auto mapped = [&](const EntityRef& e, EntityRef* out) {
    const std::vector<int>& m = e.kind == EntityKind::Point  ? pmap
                                : e.kind == EntityKind::Line ? lmap
                                : e.kind == EntityKind::Arc  ? amap
                                                             : cmap;
    if (e.index < 0 || size_t(e.index) >= m.size() || m[size_t(e.index)] < 0) return false;
    *out = EntityRef(e.kind, m[size_t(e.index)]);
    return true;
  };
  auto on_hole = [&](const EntityRef& e) {
    EntityRef r;
    return mapped(e, &r) && !(e.kind == EntityKind::Point && e.index == old_anchor.v);
  };
  for (const Constraint& c : old.constraints) {
    bool any_hole = false, all = true;
    Constraint n = c;
    for (size_t k = 0; k < c.refs.size(); ++k) {
      any_hole = any_hole || on_hole(c.refs[k]);
      all = all && mapped(c.refs[k], &n.refs[k]);
    }
    if (!any_hole) continue;  // the outline's own: rebuilt already
    if (!all) return Error(ErrorKind::InvalidValue, "a hole is tied to the outline's edges");
    const bool at_anchor = std::any_of(c.refs.begin(), c.refs.end(),
                                       [&](const EntityRef& e) { return e.kind == EntityKind::Point && e.index == old_anchor.v; });
    if (at_anchor && anchor_moved) {
      // Only the tie to a corner point may follow the anchor: Horizontal from the anchor to the corner.
      const EntityRef other = c.refs[0].index == old_anchor.v ? n.refs[1] : n.refs[0];
      if (c.kind == ConstraintKind::Horizontal && c.refs.size() == 2 && other.kind == EntityKind::Point &&
          outline.points[size_t(other.index)].name.size() > 7 &&
          outline.points[size_t(other.index)].name.compare(outline.points[size_t(other.index)].name.size() - 7, 7, "_corner") == 0) {
        outline.pos(PointId(other.index)).y = outline.pos(new_anchor).y;
      } else if (!(c.kind == ConstraintKind::Distance && c.refs.size() == 2)) {
        return Error(ErrorKind::InvalidValue, "a hole is tied to the outline's anchor directly, and the anchor moved");
      }
    }
    outline.constraints.push_back(n);
    if (!c.dimension.empty()) {
      const DimensionId d = old.find_dimension(c.dimension);
      if (d.valid() && !outline.find_dimension(c.dimension).valid()) outline.dimensions.push_back(old.dimensions[size_t(d.v)]);
    }
  }
  for (size_t l = 1; l < old.loops.size(); ++l) {
    SketchLoop loop;
    for (const EntityRef& e : old.loops[l].curves) {
      EntityRef r;
      if (!mapped(e, &r)) return Error(ErrorKind::InvalidValue, "a hole's curve is not the hole's");
      loop.curves.push_back(r);
    }
    outline.loops.push_back(loop);
  }
  outline.free_dof = old.free_dof;
  return outline;
}

}  // namespace

Expected<ModelSketch> polygon_arcs_onto_faces(const ModelSketch& s, const std::vector<PolygonFace>& faces, double tolerance,
                                              const PolygonSketchOptions& opt, int* made) {
  if (made) *made = 0;
  if (Status st = require_polygon(s, "polygon arcs onto faces"); !st) return st.error();
  if (s.profile.loops.empty()) return Error(ErrorKind::InvalidValue, "polygon arcs onto faces: the sketch has no profile");
  if (!(s.scale > 0)) return Error(ErrorKind::InvalidValue, "polygon arcs onto faces: the sketch has no scale");
  const Loop2& loop = s.profile.loops[0];
  const size_t n = loop.size();
  if (n < 3) return Error(ErrorKind::InvalidValue, "polygon arcs onto faces: the outline has fewer than 3 sides");
  // The outline as corners and sides (sketch coordinates), and each side's carrier: its line, or its
  // circle.
  using Carrier = SideCarrier;
  std::vector<Vec2d> q(n);
  std::vector<Side> sides(n);
  std::vector<Carrier> carrier(n);
  for (size_t i = 0; i < n; ++i) {
    const Curve2& cv = loop[i];
    q[i] = cv.start();
    if (cv.kind == CurveKind::Line) {
      const double len = norm(cv.b - cv.a);
      if (!(len > 0)) return Error(ErrorKind::InvalidValue, "polygon arcs onto faces: a side of zero length");
      carrier[i] = {false, cv.a, (cv.b - cv.a) / len, {}, 0};
    } else if (cv.kind == CurveKind::Arc) {
      sides[i] = Side{true, cv.center, cv.sweep > 0};
      carrier[i] = {true, {}, {}, cv.center, cv.radius};
    } else {
      return Error(ErrorKind::InvalidValue, "polygon arcs onto faces: the outline is a circle");
    }
  }
  // Runs of three or more corners on a face's circle, the sides between them bending round its centre
  // the face's way: one arc of that circle.
  std::vector<char> taken(n, 0);  // side i is replaced
  std::vector<char> is_new(n, 0);  // side i is a run's arc
  struct Run {
    size_t i, j;  // first and last corner
    Vec2d c;
    double r;
    bool left;
  };
  std::vector<Run> runs;
  std::vector<int> run_of(n, -1);  // the run that replaced side i
  // The runs of every face first, then the chamfers: a chamfer's neighbour may be an arc a run made.
  for (int pass = 0; pass < (opt.chamfer_arcs ? 2 : 1); ++pass) {
    for (const PolygonFace& f : faces) {
      const Vec2d c = (f.centre - s.translation) / s.scale;
      const double r = f.radius / s.scale;
      const double tol = std::max(2 * tolerance, 0.01 * f.radius) / s.scale;
      auto on = [&](size_t i) { return std::abs(norm(q[i % n] - c) - r) <= tol; };
      auto side_ok = [&](size_t i) {
        i %= n;
        if (taken[i]) return false;
        if (sides[i].arc) return norm(sides[i].c - c) <= tol && std::abs(carrier[i].r - r) <= tol && sides[i].left == (f.bend > 0);
        return cross(q[(i + 1) % n] - q[i], c - q[i]) * f.bend > 0;
      };
      // Start after a corner off the circle, so a run is not cut in two by the loop's start.
      size_t start = n;
      for (size_t i = 0; i < n && start == n; ++i)
        if (!on(i) || !side_ok(i + n - 1)) start = i;
      if (start == n) continue;  // the whole outline is the circle
      for (size_t k = 0; k < n;) {
        const size_t i = (start + k) % n;
        if (!on(i)) {
          ++k;
          continue;
        }
        size_t len = 0;  // sides in the run
        while (k + len + 1 <= n && side_ok(i + len) && on(i + len + 1)) ++len;
        // One straight side alone is a round corner the tracing cut as a chamfer only between two sides
        // that touch the circle (its fillet's edges): straight sides tangent to it, or arcs (the input's,
        // or a run's) whose circles touch it from outside or inside. The flat of a D between two
        // stretches of the circle is no arc.
        auto touching = [&](size_t side) -> std::optional<Carrier> {
          side %= n;
          Carrier on_side = carrier[side];
          if (taken[side]) {
            if (run_of[side] < 0) return std::nullopt;
            const Run& ru = runs[size_t(run_of[side])];
            on_side = Carrier{true, {}, {}, ru.c, ru.r};
          }
          if (!on_side.circle)
            return std::abs(std::abs(cross(on_side.d, c - on_side.a)) - r) <= tol ? std::optional<Carrier>(on_side) : std::nullopt;
          const double dc = norm(on_side.c - c);
          if (dc <= tol && std::abs(on_side.r - r) <= tol) return std::nullopt;  // the face's own circle
          const bool touches = std::abs(dc - (on_side.r + r)) <= tol || std::abs(dc - std::abs(on_side.r - r)) <= tol;
          return touches ? std::optional<Carrier>(on_side) : std::nullopt;
        };
        std::optional<Carrier> before, after;
        if (pass == 1 && len == 1 && n >= 4 && !sides[i].arc) {
          before = touching(i + n - 1);
          if (before) after = touching(i + 1);
        }
        const bool chamfer = before && after;
        if ((pass == 0 && len >= 2) || chamfer) {
          const size_t j = (i + len) % n;
          // The arc's turn, the face's way round, within what the face covers.
          const Vec2d u = q[i] - c, w = q[j] - c;
          double sweep = std::atan2(cross(u, w), dot(u, w)) * (f.bend > 0 ? 1.0 : -1.0);
          if (sweep < 0) sweep += 2 * kPi;
          // A chamfer's arc is the fillet of the two sides at the face's radius: its centre where it
          // touches both their lines or circles, so they stay where they are (the face's own centre
          // between parallel lines).
          Vec2d centre = c;
          if (chamfer) {
            if (auto t = circle_touching(*before, *after, r, c)) centre = *t;
          }
          if (sweep <= f.turn * 1.05 + 0.05 && norm(centre - c) <= tol) {
            for (size_t t = 0; t < len; ++t) {
              taken[(i + t) % n] = 1;
              run_of[(i + t) % n] = int(runs.size());
            }
            runs.push_back({i, j, centre, r, f.bend > 0});
          }
        }
        k += std::max<size_t>(len, 1);
      }
    }
  }
  if (runs.empty()) return Error(ErrorKind::InvalidValue, "polygon arcs onto faces: no run of corners lies on a face's circle");
  // The new outline: a run's first side becomes its arc and the corners inside it go; every other side
  // stays. The corners where a new arc meets the side beside it are placed by `meet` below.
  for (const Run& run : runs) {
    sides[run.i] = Side{true, run.c, run.left};
    carrier[run.i] = {true, {}, {}, run.c, run.r};
    is_new[run.i] = 1;
  }
  std::vector<Vec2d> corners;
  std::vector<Side> new_sides;
  std::vector<size_t> old_index;  // of each kept corner
  for (size_t i = 0; i < n; ++i) {
    bool inside = false;  // a corner strictly inside a run
    for (const Run& run : runs) {
      const size_t len = (run.j + n - run.i) % n;
      const size_t k = (i + n - run.i) % n;
      inside = inside || (k > 0 && k < len);
    }
    if (inside) continue;
    corners.push_back(q[i]);
    new_sides.push_back(sides[i]);
    old_index.push_back(i);
  }
  const size_t m = corners.size();
  // Side k of the new outline runs from corner k to k + 1; its carrier is that of old side old_index[k].
  // Where two carriers cross (or touch), nearest `near`: a crossing within `reach` of it; else, where
  // the two touch (a line tangent to a circle, two circles tangent) and `near` lies on both within
  // `reach`, the touching point, however far along the smooth join the tracing put its corner (up to
  // half the smaller radius).
  auto distance_to = [&](const Carrier& k, Vec2d p) {
    return k.circle ? std::abs(norm(p - k.c) - k.r) : std::abs(cross(k.d, p - k.a));
  };
  auto meet = [&](const Carrier& a, const Carrier& b, Vec2d near, double reach, Vec2d* out) {
    std::vector<Vec2d> crossings, touch;
    auto line_circle = [&](const Carrier& l, const Carrier& c) {
      const Vec2d foot = l.a + l.d * dot(c.c - l.a, l.d);
      const double h = norm(foot - c.c);
      if (std::abs(h - c.r) <= reach) touch.push_back(c.c + (foot - c.c) * (c.r / std::max(h, 1e-12)));
      crossings = line_circle_points(l.a, l.d, c.c, c.r, false);
    };
    if (!a.circle && !b.circle) {
      const double den = cross(a.d, b.d);
      if (std::abs(den) < 1e-9) return false;
      crossings.push_back(a.a + a.d * (cross(b.a - a.a, b.d) / den));
    } else if (a.circle != b.circle) {
      line_circle(a.circle ? b : a, a.circle ? a : b);
    } else {
      const Vec2d d = b.c - a.c;
      const double dd = norm(d);
      if (!(dd > 0)) return false;
      if (std::abs(dd - (a.r + b.r)) <= reach) touch.push_back(a.c + d / dd * a.r);                      // outside
      if (std::abs(dd - std::abs(a.r - b.r)) <= reach) touch.push_back(a.c + d / dd * (a.r > b.r ? a.r : -a.r));  // inside
      crossings = circle_circle_points(a.c, a.r, b.c, b.r, false);
    }
    auto nearest = [&](const std::vector<Vec2d>& pts, double within) {
      bool found = false;
      double best = within;
      for (const Vec2d& p : pts)
        if (norm(p - near) <= best) {
          best = norm(p - near);
          *out = p;
          found = true;
        }
      return found;
    };
    if (nearest(crossings, reach)) return true;
    if (distance_to(a, near) > reach || distance_to(b, near) > reach) return false;
    double smaller = 1e300;
    for (const Carrier* k : {&a, &b})
      if (k->circle) smaller = std::min(smaller, k->r);
    return nearest(touch, std::max(reach, 0.5 * smaller));
  };
  const double reach = std::max(4 * tolerance, 1.0) / s.scale;
  for (size_t k = 0; k < m; ++k) {
    const size_t before = old_index[(k + m - 1) % m], after = old_index[k];
    if (!is_new[before] && !is_new[after]) continue;  // two sides that stay: their corner stays
    // The side before corner k is the old side that ends there: for a run's arc, the run's first side.
    Vec2d p;
    if (!meet(carrier[before], carrier[after], corners[k], reach, &p))
      return Error(ErrorKind::Geometry, "polygon arcs onto faces: an arc does not meet the side beside it near its corner");
    corners[k] = p;
  }
  // Arcs on faces of one radius (the input's cylinders, their radii from the tessellation to about
  // 1e-5) share one dimension.
  PolygonSketchOptions equal = opt;
  equal.equal_arc_radius = std::max(opt.equal_arc_radius, 1e-4);
  auto built = build_outline_sketch(corners, new_sides, equal);
  if (!built) return built.error().context("polygon arcs onto faces");
  ModelSketch out = s;
  if (s.sketch.loops.size() > 1) {
    // The holes come along, tied to the new outline's anchor, their offsets measured again.
    auto with_holes = carry_holes(s.sketch, std::move(*built));
    if (!with_holes) return with_holes.error().context("polygon arcs onto faces");
    out.sketch = std::move(*with_holes);
    if (Status st = remeasure_and_solve(out, "polygon arcs onto faces"); !st) return st.error();
  } else {
    out.sketch = std::move(*built);
    if (Status st = take_profile(out, "polygon arcs onto faces"); !st) return st.error();
  }
  if (made) *made = int(runs.size());
  return out;
}

}  // namespace prismcad
