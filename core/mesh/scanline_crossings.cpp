// Watertight scanline crossings shared by the voxelizers: see scanline_crossings.h.
#include "core/mesh/scanline_crossings.h"

#include <algorithm>
#include <cmath>

namespace prismcad::detail {
namespace {

struct P2 { double u, v; };

/// Sign of the 2D edge function of directed edge p0 -> p1 at q, perturbed symbolically to
/// q + (eps, eps²) when exactly zero; `val` gets the (unperturbed) value. Exactly antisymmetric in
/// (p0, p1): the endpoints are put in canonical order before evaluating.
inline int edge_sign(const P2& p0, const P2& p1, const P2& q, double& val) {
  const bool swap = p0.u > p1.u || (p0.u == p1.u && p0.v > p1.v);
  const P2& s = swap ? p1 : p0;
  const P2& e = swap ? p0 : p1;
  const double du = e.u - s.u, dv = e.v - s.v;
  double x = du * (q.v - s.v) - dv * (q.u - s.u);
  int sg;
  if (x > 0) sg = 1;
  else if (x < 0) sg = -1;
  else if (dv != 0) sg = dv < 0 ? 1 : -1;  // d/dq.u of the edge function is -dv
  else sg = du > 0 ? 1 : (du < 0 ? -1 : 0);
  if (swap) { sg = -sg; x = -x; }
  val = x;
  return sg;
}

}  // namespace

/// Crossings of the scanlines along `axis` with the mesh: per column (iu, iv), the coordinates
/// along `axis` where the line through the voxel centres crosses a triangle.
void scanline_crossings(const TriMesh& m, const VoxelFrame& f, int axis, std::vector<std::vector<double>>& cols) {
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const int nu = f.dims[u], nv = f.dims[v];
  cols.assign(size_t(nu) * nv, {});
  const double ou = f.origin[u], ov = f.origin[v], su = f.spacing[u], sv = f.spacing[v];
  for (const auto& t : m.triangles) {
    const Vec3d& A = m.vertices[t[0]];
    const Vec3d& B = m.vertices[t[1]];
    const Vec3d& C = m.vertices[t[2]];
    const P2 a{A[u], A[v]}, b{B[u], B[v]}, c{C[u], C[v]};
    const double umin = std::min({a.u, b.u, c.u}), umax = std::max({a.u, b.u, c.u});
    const double vmin = std::min({a.v, b.v, c.v}), vmax = std::max({a.v, b.v, c.v});
    // Column centres u_i = ou + (i + 0.5) su within [umin, umax] (inclusive: the perturbation decides).
    int i0 = std::max(0, int(std::ceil((umin - ou) / su - 0.5)));
    int i1 = std::min(nu - 1, int(std::floor((umax - ou) / su - 0.5)));
    int j0 = std::max(0, int(std::ceil((vmin - ov) / sv - 0.5)));
    int j1 = std::min(nv - 1, int(std::floor((vmax - ov) / sv - 0.5)));
    // Widen by one column against rounding in the range computation (a column centre exactly on the
    // box edge may still contain the perturbed ray); the exact test decides.
    i0 = std::max(0, i0 - 1); j0 = std::max(0, j0 - 1);
    i1 = std::min(nu - 1, i1 + 1); j1 = std::min(nv - 1, j1 + 1);
    if (i0 > i1 || j0 > j1) continue;
    for (int i = i0; i <= i1; ++i) {
      const double qu = ou + (i + 0.5) * su;
      if (qu < umin - su || qu > umax + su) continue;
      for (int j = j0; j <= j1; ++j) {
        const P2 q{qu, ov + (j + 0.5) * sv};
        double w0, w1, w2;
        const int s0 = edge_sign(b, c, q, w0);
        if (s0 == 0) continue;
        const int s1 = edge_sign(c, a, q, w1);
        if (s1 != s0) continue;
        const int s2 = edge_sign(a, b, q, w2);
        if (s2 != s0) continue;
        const double sum = w0 + w1 + w2;
        if (sum == 0) continue;  // degenerate in projection (parallel to the ray)
        double x = (w0 * A[axis] + w1 * B[axis] + w2 * C[axis]) / sum;
        x = std::clamp(x, std::min({A[axis], B[axis], C[axis]}), std::max({A[axis], B[axis], C[axis]}));
        cols[size_t(i) * nv + j].push_back(x);
      }
    }
  }
}

}  // namespace prismcad::detail
