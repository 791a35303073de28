#include "core/voxel/rounding.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/voxel/feature_transform.h"

namespace prismcad {

namespace {

/// Trilinear interpolant of the samples (world coordinates), with its gradient; clamps to the grid.
double trilinear(const Grid3f& g, const Vec3d& p, Vec3d* grad) {
  const Vec3d o = g.origin(), h = g.spacing();
  double u[3] = {(p.x - o.x) / h.x - 0.5, (p.y - o.y) / h.y - 0.5, (p.z - o.z) / h.z - 0.5};
  int i0[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    const int n = g.dim(a);
    if (n == 1) { i0[a] = 0; t[a] = 0; continue; }
    const double c = std::clamp(u[a], 0.0, double(n - 1));
    i0[a] = std::min(int(std::floor(c)), n - 2);
    t[a] = c - i0[a];
  }
  auto at = [&](int di, int dj, int dk) {
    return double(g(std::min(i0[0] + di, g.nx() - 1), std::min(i0[1] + dj, g.ny() - 1), std::min(i0[2] + dk, g.nz() - 1)));
  };
  const double c000 = at(0, 0, 0), c100 = at(1, 0, 0), c010 = at(0, 1, 0), c110 = at(1, 1, 0);
  const double c001 = at(0, 0, 1), c101 = at(1, 0, 1), c011 = at(0, 1, 1), c111 = at(1, 1, 1);
  const double x = t[0], y = t[1], z = t[2];
  const double c00 = c000 + (c100 - c000) * x, c10 = c010 + (c110 - c010) * x;
  const double c01 = c001 + (c101 - c001) * x, c11 = c011 + (c111 - c011) * x;
  const double c0 = c00 + (c10 - c00) * y, c1 = c01 + (c11 - c01) * y;
  if (grad) {
    const double dx0 = (c100 - c000) * (1 - y) + (c110 - c010) * y, dx1 = (c101 - c001) * (1 - y) + (c111 - c011) * y;
    grad->x = (dx0 * (1 - z) + dx1 * z) / h.x;
    grad->y = ((c10 - c00) * (1 - z) + (c11 - c01) * z) / h.y;
    grad->z = (c1 - c0) / h.z;
  }
  return c0 + (c1 - c0) * z;
}

/// Newton projection of `x` onto the zero set of the trilinear interpolant. Returns false when it does
/// not converge within `reach` of `x`.
bool project_to_surface(const Grid3f& g, const Vec3d& x, double hmin, double reach, Vec3d& p) {
  p = x;
  for (int it = 0; it < 12; ++it) {
    Vec3d gr;
    const double v = trilinear(g, p, &gr);
    if (std::fabs(v) < 1e-5 * hmin) return norm(p - x) < reach;
    const double g2 = dot(gr, gr);
    if (!(g2 > 1e-20)) return false;
    Vec3d step = gr * (v / g2);
    const double len = norm(step);
    if (len > 0.5 * hmin) step = step * (0.5 * hmin / len);
    p -= step;
  }
  Vec3d gr;
  return std::fabs(trilinear(g, p, &gr)) < 1e-3 * hmin && norm(p - x) < reach;
}


/// Where the values change sign on the edge from sample 0 (value f0) to sample 1 (f1), as a fraction t
/// in [0, 1]; fm2, fm1 and f2, f3 are the samples before 0 and after 1 (NaN beyond the grid's border).
/// `sharp` tells whether the edge crosses a sharp kink between two planar pieces. Linear
/// interpolation is right where the values are linear along the edge; at a kink (an edge or corner of
/// the surface, where another face's distance takes over, as after the inward offset of rounding) it is
/// not. There the values are one linear piece on each side, so the zero lies on the piece that reaches
/// it first: for a convex kink (slope increasing towards the outside) the tangent lines of both sides
/// cross zero at or after the true zero and the smaller is exact; for a concave kink the larger one.
double edge_crossing(double fm2, double fm1, double f0, double f1, double f2, double f3, bool* sharp) {
  *sharp = false;
  if (f0 >= 0) {  // orient so that the values increase from inside (sample 0) to outside
    fm2 = -fm2;
    fm1 = -fm1;
    f0 = -f0;
    f1 = -f1;
    f2 = -f2;
    f3 = -f3;
  }
  const double chord = f1 - f0;
  if (!(chord > 0)) return 0.0;
  const double tc = std::clamp(-f0 / chord, 0.0, 1.0);
  const double a = std::isnan(fm1) ? std::nan("") : f0 - fm1;  // slope of the inside piece per step
  const double b = std::isnan(f2) ? std::nan("") : f2 - f1;    // slope of the outside piece
  const double inf = std::numeric_limits<double>::infinity();
  const double t_in = (a > 0) ? -f0 / a : inf;       // NaN compares false: no line
  const double t_out = (b > 0) ? 1.0 - f1 / b : inf;
  // A kink is a change of slope by more than 30% of the steepest slope seen: far more than the
  // curvature of a smooth surface bends the values between neighbouring samples.
  const bool know_a = !std::isnan(a), know_b = !std::isnan(b);
  if (!know_a || !know_b) return tc;
  const double scale = std::max({std::fabs(a), std::fabs(b), chord});
  const double tol = 0.3 * scale;
  *sharp = std::fabs(b - a) > tol;
  (void)fm2;
  (void)f3;
  if (b > a + tol) return std::clamp(std::min(t_in, t_out), tc, 1.0);  // convex kink
  if (b < a - tol) {                                                    // concave kink
    double t = -inf;
    if (a > 0) t = std::max(t, t_in);
    if (b > 0) t = std::max(t, t_out);
    return std::clamp(t, 0.0, tc);
  }
  return tc;
}

/// |f| / max(1, |grad f|) per sample (central differences): the sample's distance value, normalised
/// so that a field steeper than a distance does not reject every candidate in consistent_with_samples.
Grid3f normalised_magnitude(const Grid3f& g) {
  Grid3f out = Grid3f::like(g);
  const Vec3d h = g.spacing();
  for (int i = 0; i < g.nx(); ++i)
    for (int j = 0; j < g.ny(); ++j)
      for (int k = 0; k < g.nz(); ++k) {
        double g2 = 0;
        for (int a = 0; a < 3; ++a) {
          int lo[3] = {i, j, k}, hi[3] = {i, j, k};
          lo[a] = std::max(lo[a] - 1, 0);
          hi[a] = std::min(hi[a] + 1, g.dim(a) - 1);
          if (hi[a] == lo[a]) continue;
          const double d = (double(g(hi[0], hi[1], hi[2])) - double(g(lo[0], lo[1], lo[2]))) / ((hi[a] - lo[a]) * h[a]);
          g2 += d * d;
        }
        const double f = std::fabs(double(g(i, j, k)));
        out(i, j, k) = static_cast<float>(g2 > 1 ? f / std::sqrt(g2) : f);
      }
  return out;
}

/// A point claimed to lie on the surface must be no nearer to any sample than that sample's distance:
/// |y - p| >= |f(y)| for the 5 x 5 x 5 samples y around p (`mag` from normalised_magnitude), up to a
/// tolerance for interpolated values. Rejects points of the interpolated surface that cut an edge, and
/// combined crossings on curved surfaces.
bool consistent_with_samples(const Grid3f& mag, const Vec3d& p, double hmin) {
  const Vec3d o = mag.origin(), h = mag.spacing();
  const int ci = int(std::floor((p.x - o.x) / h.x)), cj = int(std::floor((p.y - o.y) / h.y)),
            ck = int(std::floor((p.z - o.z) / h.z));
  const double tol0 = 0.005 * hmin;
  for (int i = std::max(ci - 2, 0); i <= std::min(ci + 2, mag.nx() - 1); ++i)
    for (int j = std::max(cj - 2, 0); j <= std::min(cj + 2, mag.ny() - 1); ++j)
      for (int k = std::max(ck - 2, 0); k <= std::min(ck + 2, mag.nz() - 1); ++k) {
        const double f = mag(i, j, k);
        if (!(f > tol0)) continue;
        // Sampled (e.g. resampled) distances near an edge overestimate by up to about h² / (8 D).
        const double dist = norm(mag.voxel_center(i, j, k) - p);
        if (dist >= f) continue;
        const double tol = tol0 + 0.125 * hmin * hmin / std::max(dist, 0.5 * hmin);
        if (dist < f - tol) return false;
      }
  return true;
}

/// Candidate surface points carried by interface voxels.
struct Candidate {
  Vec3d p;
};
struct CandidateSet {
  Grid3u8 seed;                // voxels that carry at least one candidate
  std::vector<uint32_t> first;  // CSR: candidates of voxel idx are c[first[idx] .. first[idx + 1])
  std::vector<Candidate> c;
};

/// Squared distance to the nearest candidate at every voxel (`cost`), with the index of that
/// candidate (-1: none). The exact feature transform gives each voxel the interface voxels nearest to
/// it and to its 6 face neighbours; then two rounds of raster sweeps let a voxel take a neighbour's
/// candidate when nearer (closest-point propagation, as in Danielsson's vector distance transform).
std::vector<int32_t> propagate(const Grid3f& frame, const CandidateSet& cs, std::vector<double>& cost) {
  const int nx = frame.nx(), ny = frame.ny(), nz = frame.nz();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<int32_t> best(frame.size(), -1);
  cost.assign(frame.size(), inf);
  Grid3<int32_t> nearest;
  squared_distance_transform(cs.seed, &nearest);
  auto eval = [&](const Vec3d& x, int32_t c) {
    const Vec3d d = x - cs.c[size_t(c)].p;
    return dot(d, d);
  };
  // Start: the candidates of the interface voxels nearest to the voxel and to its six face neighbours.
  int face[27][3], nf = 0;
  for (int di = -1; di <= 1; ++di)
    for (int dj = -1; dj <= 1; ++dj)
      for (int dk = -1; dk <= 1; ++dk) {
        face[nf][0] = di;
        face[nf][1] = dj;
        face[nf][2] = dk;
        ++nf;
      }
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        const size_t idx = frame.index(i, j, k);
        const Vec3d x = frame.voxel_center(i, j, k);
        int32_t seen[27];
        int nseen = 0;
        for (const auto& d : face) {
          if (!frame.in_bounds(i + d[0], j + d[1], k + d[2])) continue;
          const int32_t f = nearest(i + d[0], j + d[1], k + d[2]);
          if (f < 0 || std::find(seen, seen + nseen, f) != seen + nseen) continue;
          seen[nseen++] = f;
          for (uint32_t c = cs.first[size_t(f)]; c < cs.first[size_t(f) + 1]; ++c) {
            const double v = eval(x, int32_t(c));
            if (v < cost[idx]) {
              cost[idx] = v;
              best[idx] = int32_t(c);
            }
          }
        }
      }
  // Sweeps: forward raster order looking at the 13 neighbours already visited, then backward with
  // the other 13 (Danielsson's two-pass scheme), twice.
  int fwd[13][3], n13 = 0;
  for (int di = -1; di <= 1; ++di)
    for (int dj = -1; dj <= 1; ++dj)
      for (int dk = -1; dk <= 1; ++dk)
        if (di < 0 || (di == 0 && (dj < 0 || (dj == 0 && dk < 0)))) {
          fwd[n13][0] = di;
          fwd[n13][1] = dj;
          fwd[n13][2] = dk;
          ++n13;
        }
  for (int round = 0; round < 2; ++round)
    for (int dir = 1; dir >= -1; dir -= 2)
      for (int ci = 0; ci < nx; ++ci)
        for (int cj = 0; cj < ny; ++cj)
          for (int ck = 0; ck < nz; ++ck) {
            const int i = dir > 0 ? ci : nx - 1 - ci, j = dir > 0 ? cj : ny - 1 - cj, k = dir > 0 ? ck : nz - 1 - ck;
            const size_t idx = frame.index(i, j, k);
            const Vec3d x = frame.voxel_center(i, j, k);
            for (const auto& d : fwd) {
              const int ii = i + dir * d[0], jj = j + dir * d[1], kk = k + dir * d[2];
              if (!frame.in_bounds(ii, jj, kk)) continue;
              const int32_t c = best[frame.index(ii, jj, kk)];
              if (c < 0 || c == best[idx]) continue;
              const double v = eval(x, c);
              if (v < cost[idx]) {
                cost[idx] = v;
                best[idx] = c;
              }
            }
          }
  return best;
}

/// Unsigned distance to the zero level set of `sdf` (see the header for the method); +inf where the
/// grid has no sign change.
constexpr double kRefineReach = 12.0;  // voxels: refine closest points up to this distance

std::vector<double> unsigned_distance_to_interface(const Grid3f& sdf) {
  const int nx = sdf.nx(), ny = sdf.ny(), nz = sdf.nz();
  const Vec3d h = sdf.spacing();
  const double hmin = std::min({h.x, h.y, h.z});
  const double reach = 2 * std::max({h.x, h.y, h.z});  // Newton may move this far
  const double inf = std::numeric_limits<double>::infinity();
  const Grid3f mag = normalised_magnitude(sdf);
  CandidateSet cs;
  cs.seed = Grid3u8::like(sdf);
  cs.first.assign(sdf.size() + 1, 0);
  const int step[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        const size_t idx = sdf.index(i, j, k);
        cs.first[idx] = uint32_t(cs.c.size());
        const double s = sdf[idx];
        const bool in = s < 0;
        const Vec3d x = sdf.voxel_center(i, j, k);
        bool interface = false;
        double nearest_cross[3] = {inf, inf, inf};
        int cross_dir[3] = {0, 0, 0};
        // Crossings on the six edges to the axis neighbours (edge_crossing).
        for (int a = 0; a < 3; ++a)
          for (int dir = -1; dir <= 1; dir += 2) {
            const int ii = i + dir * step[a][0], jj = j + dir * step[a][1], kk = k + dir * step[a][2];
            if (!sdf.in_bounds(ii, jj, kk)) continue;
            const double sn = sdf(ii, jj, kk);
            if ((sn < 0) == in) continue;
            interface = true;
            auto value = [&](int m) -> double {  // sample m steps along the edge (-2, -1, 2, 3), or NaN
              const int i3 = i + m * dir * step[a][0], j3 = j + m * dir * step[a][1], k3 = k + m * dir * step[a][2];
              return sdf.in_bounds(i3, j3, k3) ? double(sdf(i3, j3, k3)) : std::nan("");
            };
            bool kink = false;
            const double t = edge_crossing(value(-2), value(-1), s, sn, value(2), value(3), &kink);
            Vec3d p = x;
            p[a] += dir * t * h[a];
            cs.c.push_back({p});
            if (kink && t * h[a] < nearest_cross[a]) {
              nearest_cross[a] = t * h[a];
              cross_dir[a] = dir;
            }
          }
        // Where the surface has an edge or a corner near the sample (kinked crossings on two or three
        // axes), the point that combines the crossings of those axes is the edge or corner point of
        // axis-aligned faces. It is kept only if consistent with the samples (consistent_with_samples),
        // which rejects it where the faces are oblique.
        {
          int axes[3], na = 0;
          for (int a = 0; a < 3; ++a)
            if (cross_dir[a] != 0) axes[na++] = a;
          for (int mask = 1; mask < (1 << na); ++mask) {
            if (__builtin_popcount(unsigned(mask)) < 2) continue;
            Vec3d p = x;
            for (int m = 0; m < na; ++m)
              if (mask & (1 << m)) p[axes[m]] += cross_dir[axes[m]] * nearest_cross[axes[m]];
            if (consistent_with_samples(mag, p, hmin)) cs.c.push_back({p});
          }
        }
        if (!interface) {  // a sign change towards a diagonal neighbour also makes an interface voxel
          for (int di = -1; di <= 1 && !interface; ++di)
            for (int dj = -1; dj <= 1 && !interface; ++dj)
              for (int dk = -1; dk <= 1 && !interface; ++dk)
                if (sdf.in_bounds(i + di, j + dj, k + dk) && (sdf(i + di, j + dj, k + dk) < 0) != in) interface = true;
        }
        if (!interface) continue;
        Vec3d p;
        if (project_to_surface(sdf, x, hmin, reach, p) && consistent_with_samples(mag, p, hmin)) cs.c.push_back({p});
        if (cs.c.size() > cs.first[idx]) cs.seed[idx] = 1;
      }
  cs.first[sdf.size()] = uint32_t(cs.c.size());
  std::vector<double> dist;
  if (cs.c.empty()) {
    dist.assign(sdf.size(), std::numeric_limits<double>::infinity());
    return dist;
  }
  const std::vector<int32_t> best = propagate(sdf, cs, dist);
  // Sub-voxel refinement: slide each closest point along the surface towards the foot of the
  // perpendicular from the voxel centre (a step in the tangent plane, then Newton back onto the
  // surface), keeping it while the distance decreases. Removes the error of candidate points lying
  // about a voxel apart, which matters most a few voxels away from curved surfaces.
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        const size_t idx = sdf.index(i, j, k);
        if (best[idx] < 0) continue;
        const Vec3d x = sdf.voxel_center(i, j, k);
        Vec3d p = cs.c[size_t(best[idx])].p;
        double d = std::sqrt(dist[idx]);
        dist[idx] = d;
        if (d > kRefineReach * hmin) continue;  // far away a voxel-spaced candidate is already close
        for (int it = 0; it < 3; ++it) {
          Vec3d gr;
          trilinear(sdf, p, &gr);
          const double gn = norm(gr);
          if (!(gn > 1e-12)) break;
          const Vec3d n = gr / gn;
          const Vec3d v = x - p;
          Vec3d vt = v - n * dot(v, n);
          const double len = norm(vt);
          if (len < 1e-4 * hmin) break;
          if (len > hmin) vt = vt * (hmin / len);
          Vec3d q;
          if (!project_to_surface(sdf, p + vt, hmin, reach, q)) break;
          const double dq = norm(x - q);
          if (!(dq < d)) break;
          d = dq;
          p = q;
        }
        dist[idx] = d;
      }
  return dist;
}

}  // namespace

Grid3f redistance(const Grid3f& sdf) {
  if (sdf.empty()) return sdf;
  const std::vector<double> d = unsigned_distance_to_interface(sdf);
  if (!(d[0] < std::numeric_limits<double>::infinity())) return sdf;  // no sign change anywhere
  Grid3f out = Grid3f::like(sdf);
  for (size_t i = 0; i < sdf.size(); ++i) out[i] = static_cast<float>(sdf[i] < 0 ? -d[i] : d[i]);
  return out;
}

Grid3f round_sdf(const Grid3f& sdf, double radius_voxels) {
  if (!(radius_voxels > 0) || sdf.empty()) return sdf;
  const Vec3d h = sdf.spacing();
  const double r = radius_voxels * std::min({h.x, h.y, h.z});
  Grid3f shrunk = sdf;
  bool any_inside = false;
  for (float& v : shrunk.values()) {
    v = static_cast<float>(v + r);
    any_inside |= v < 0;
  }
  if (!any_inside) return shrunk;  // the part is thinner than 2 r everywhere: the opening removes it
  Grid3f out = redistance(shrunk);
  for (float& v : out.values()) v = static_cast<float>(v - r);
  return out;
}

double sdf_volume(const Grid3f& sdf) {
  const Vec3d h = sdf.spacing();
  const double vox = h.x * h.y * h.z;
  const double hm = std::cbrt(vox);
  double sum = 0;
  for (float v : sdf.values()) sum += std::clamp(0.5 - double(v) / hm, 0.0, 1.0);
  return sum * vox;
}

}  // namespace prismcad
