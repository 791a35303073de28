#include "core/voxel/rounding.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <vector>

#include "core/voxel/feature_transform.h"

namespace prismcad {

namespace {

/// Flat view of a grid's samples with its frame: every loop below works on flat indices and strides.
struct View {
  const float* v = nullptr;
  int n[3] = {0, 0, 0};
  ptrdiff_t st[3] = {0, 0, 0};  // flat index strides along x, y, z
  Vec3d o, h;
  View(const float* values, const Grid3f& frame) : v(values), o(frame.origin()), h(frame.spacing()) {
    for (int a = 0; a < 3; ++a) n[a] = frame.dim(a);
    st[2] = 1;
    st[1] = n[2];
    st[0] = ptrdiff_t(n[1]) * n[2];
  }
  Vec3d center(int i, int j, int k) const {
    return {o.x + (i + 0.5) * h.x, o.y + (j + 0.5) * h.y, o.z + (k + 0.5) * h.z};
  }
};

/// Trilinear interpolant of the samples (world coordinates), with its gradient; clamps to the grid.
double trilinear(const View& g, const Vec3d& p, Vec3d* grad) {
  const double u[3] = {(p.x - g.o.x) / g.h.x - 0.5, (p.y - g.o.y) / g.h.y - 0.5, (p.z - g.o.z) / g.h.z - 0.5};
  ptrdiff_t base = 0, d[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    const int n = g.n[a];
    if (n == 1) {
      d[a] = 0;
      t[a] = 0;
      continue;
    }
    const double c = std::clamp(u[a], 0.0, double(n - 1));
    const int i0 = std::min(int(c), n - 2);  // c >= 0: truncation is the floor
    t[a] = c - i0;
    base += i0 * g.st[a];
    d[a] = g.st[a];
  }
  const float* q = g.v + base;
  const double c000 = q[0], c100 = q[d[0]], c010 = q[d[1]], c110 = q[d[0] + d[1]];
  const double c001 = q[d[2]], c101 = q[d[0] + d[2]], c011 = q[d[1] + d[2]], c111 = q[d[0] + d[1] + d[2]];
  const double x = t[0], y = t[1], z = t[2];
  const double c00 = c000 + (c100 - c000) * x, c10 = c010 + (c110 - c010) * x;
  const double c01 = c001 + (c101 - c001) * x, c11 = c011 + (c111 - c011) * x;
  const double c0 = c00 + (c10 - c00) * y, c1 = c01 + (c11 - c01) * y;
  if (grad) {
    const double dx0 = (c100 - c000) * (1 - y) + (c110 - c010) * y, dx1 = (c101 - c001) * (1 - y) + (c111 - c011) * y;
    grad->x = (dx0 * (1 - z) + dx1 * z) / g.h.x;
    grad->y = ((c10 - c00) * (1 - z) + (c11 - c01) * z) / g.h.y;
    grad->z = (c1 - c0) / g.h.z;
  }
  return c0 + (c1 - c0) * z;
}

/// Newton projection of `x` onto the zero set of the trilinear interpolant. Returns false when it does
/// not converge within `reach` of `x`.
bool project_to_surface(const View& g, const Vec3d& x, double hmin, double reach, Vec3d& p) {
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

/// The per-voxel scratch memory of one call, carved from one block. Fewer, larger allocations keep
/// the allocator from handing the pages back to the system between calls: the page faults of
/// fresh memory cost about as much as the work itself on 64³.
struct Scratch {
  std::unique_ptr<uint64_t[]> block;  // not zeroed: every buffer is written before it is read
  float* mag;         // normalised_magnitude
  uint8_t* iface_a;   // interface_mask: work buffer
  uint8_t* iface;     // interface_mask: result
  uint8_t* queued;    // propagate: work list membership
  int32_t* slot;      // seed number per voxel, or -1
  float* seed_d2;     // squared distance to the nearest seed
  int32_t* near;      // the nearest seed (flat index, then seed number)
  int32_t* best;      // nearest candidate
  double* cost;       // its squared distance, then the distance
  explicit Scratch(size_t n) {
    const size_t w4 = (n * 4 + 7) / 8, w1 = (n + 7) / 8;
    block.reset(new uint64_t[6 * w4 + 3 * w1 + n]);
    uint64_t* q = block.get();
    auto take = [&](size_t words) {
      uint64_t* r = q;
      q += words;
      return r;
    };
    mag = reinterpret_cast<float*>(take(w4));
    iface_a = reinterpret_cast<uint8_t*>(take(w1));
    iface = reinterpret_cast<uint8_t*>(take(w1));
    queued = reinterpret_cast<uint8_t*>(take(w1));
    slot = reinterpret_cast<int32_t*>(take(w4));
    seed_d2 = reinterpret_cast<float*>(take(w4));
    near = reinterpret_cast<int32_t*>(take(w4));
    best = reinterpret_cast<int32_t*>(take(w4));
    cost = reinterpret_cast<double*>(take(n));
  }
};

/// |f| / max(1, |grad f|) per sample (central differences, one-sided at the border): the sample's
/// distance value, normalised so that a field steeper than a distance does not reject every candidate
/// in consistent_with_samples.
void normalised_magnitude(const View& g, float* out) {
  for (int i = 0; i < g.n[0]; ++i)
    for (int j = 0; j < g.n[1]; ++j) {
      const int c2[2] = {i, j};
      const ptrdiff_t row = i * g.st[0] + j * g.st[1];
      // Axes x and y are fixed along the row: their offsets and spans.
      ptrdiff_t lo[3], hi[3];
      double span[3];
      for (int a = 0; a < 2; ++a) {
        lo[a] = c2[a] > 0 ? -g.st[a] : 0;
        hi[a] = c2[a] < g.n[a] - 1 ? g.st[a] : 0;
        span[a] = double((c2[a] > 0) + (c2[a] < g.n[a] - 1)) * g.h[a];
      }
      for (int k = 0; k < g.n[2]; ++k) {
        lo[2] = k > 0 ? -1 : 0;
        hi[2] = k < g.n[2] - 1 ? 1 : 0;
        span[2] = double((k > 0) + (k < g.n[2] - 1)) * g.h[2];
        const ptrdiff_t idx = row + k;
        double g2 = 0;
        for (int a = 0; a < 3; ++a) {
          if (hi[a] == lo[a]) continue;
          const double d = (double(g.v[idx + hi[a]]) - double(g.v[idx + lo[a]])) / span[a];
          g2 += d * d;
        }
        const double f = std::fabs(double(g.v[idx]));
        out[size_t(idx)] = static_cast<float>(g2 > 1 ? f / std::sqrt(g2) : f);
      }
    }
}

/// A point claimed to lie on the surface must be no nearer to any sample than that sample's distance:
/// |y - p| >= |f(y)| for the 5 x 5 x 5 samples y around p (`mag` from normalised_magnitude), up to a
/// tolerance for interpolated values. Rejects points of the interpolated surface that cut an edge, and
/// combined crossings on curved surfaces.
bool consistent_with_samples(const View& mag, const Vec3d& p, double hmin) {
  const int c[3] = {int(std::floor((p.x - mag.o.x) / mag.h.x)), int(std::floor((p.y - mag.o.y) / mag.h.y)),
                    int(std::floor((p.z - mag.o.z) / mag.h.z))};
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(c[a] - 2, 0);
    hi[a] = std::min(c[a] + 2, mag.n[a] - 1);
  }
  const double tol0 = 0.005 * hmin;
  double dz2[5];
  for (int k = lo[2]; k <= hi[2]; ++k) {
    const double dz = mag.o.z + (k + 0.5) * mag.h.z - p.z;
    dz2[k - lo[2]] = dz * dz;
  }
  const int nk = hi[2] - lo[2] + 1;
  for (int i = lo[0]; i <= hi[0]; ++i) {
    const double dx = mag.o.x + (i + 0.5) * mag.h.x - p.x;
    for (int j = lo[1]; j <= hi[1]; ++j) {
      const double dy = mag.o.y + (j + 0.5) * mag.h.y - p.y;
      const double dxy2 = dx * dx + dy * dy;
      const float* row = mag.v + i * mag.st[0] + j * mag.st[1] + lo[2];
      for (int k = 0; k < nk; ++k) {
        const double f = row[k];
        const double d2 = dxy2 + dz2[k];
        if (!(f > tol0) || d2 >= f * f) continue;
        // Sampled (e.g. resampled) distances near an edge overestimate by up to about h² / (8 D).
        const double dist = std::sqrt(d2);
        const double tol = tol0 + 0.125 * hmin * hmin / std::max(dist, 0.5 * hmin);
        if (dist < f - tol) return false;
      }
    }
  }
  return true;
}

/// Interface voxels: 1 where a sample's sign (inside = value < 0) differs from one of its 26
/// neighbours'. A 3 x 3 x 3 OR-dilation of the phase bits (1 inside, 2 outside), one axis at a time.
void interface_mask(const View& g, uint8_t* a_buf, uint8_t* b_buf) {
  const size_t n = size_t(g.n[0]) * g.n[1] * g.n[2];
  struct Span {
    uint8_t* p;
    uint8_t* data() const { return p; }
    uint8_t& operator[](size_t i) const { return p[i]; }
  } a{a_buf}, b{b_buf};
  for (size_t i = 0; i < n; ++i) a[i] = g.v[i] < 0 ? 1 : 2;
  // Along z into b, along y into a, along x into b.
  for (size_t r = 0; r < n; r += size_t(g.n[2])) {
    const uint8_t* s = a.data() + r;
    uint8_t* d = b.data() + r;
    const int nz = g.n[2];
    for (int k = 0; k < nz; ++k) d[k] = uint8_t(s[k] | (k > 0 ? s[k - 1] : 0) | (k + 1 < nz ? s[k + 1] : 0));
  }
  for (int i = 0; i < g.n[0]; ++i)
    for (int j = 0; j < g.n[1]; ++j) {
      const size_t r = size_t(i * g.st[0] + j * g.st[1]);
      const uint8_t* s = b.data() + r;
      const uint8_t* sm = j > 0 ? s - g.st[1] : s;
      const uint8_t* sp = j + 1 < g.n[1] ? s + g.st[1] : s;
      uint8_t* d = a.data() + r;
      for (int k = 0; k < g.n[2]; ++k) d[k] = uint8_t(s[k] | sm[k] | sp[k]);
    }
  for (int i = 0; i < g.n[0]; ++i) {
    const size_t r = size_t(i * g.st[0]);
    const uint8_t* s = a.data() + r;
    const uint8_t* sm = i > 0 ? s - g.st[0] : s;
    const uint8_t* sp = i + 1 < g.n[0] ? s + g.st[0] : s;
    uint8_t* d = b.data() + r;
    for (ptrdiff_t q = 0; q < g.st[0]; ++q) d[q] = (s[q] | sm[q] | sp[q]) == 3;
  }
}

/// Candidate surface points carried by interface voxels ("seeds"), grouped per seed.
struct CandidateSet {
  Grid3u8 seed;                    // voxels that carry at least one candidate
  int32_t* slot = nullptr;         // per voxel: its seed number, or -1 (scratch memory)
  std::vector<uint32_t> first;     // candidates of seed s are p[first[s] .. first[s + 1])
  std::vector<Vec3d> p;
  std::vector<uint8_t> combined;  // per candidate: 1 for a combined crossing (an edge or corner point)
};

/// Step 2 of the method (header): the candidates of every interface voxel.
CandidateSet make_candidates(const View& g, const Grid3f& frame, Scratch& scratch) {
  const Vec3d h = g.h;
  const double hmin = std::min({h.x, h.y, h.z});
  const double reach = 2 * std::max({h.x, h.y, h.z});  // Newton may move this far
  const double inf = std::numeric_limits<double>::infinity();
  normalised_magnitude(g, scratch.mag);
  const View mag(scratch.mag, frame);
  interface_mask(g, scratch.iface_a, scratch.iface);
  const uint8_t* iface = scratch.iface;
  CandidateSet cs;
  cs.seed = Grid3u8::like(frame);
  cs.slot = scratch.slot;
  std::fill(cs.slot, cs.slot + frame.size(), int32_t(-1));
  for (int i = 0; i < g.n[0]; ++i)
    for (int j = 0; j < g.n[1]; ++j)
      for (int k = 0; k < g.n[2]; ++k) {
        const ptrdiff_t idx = i * g.st[0] + j * g.st[1] + k;
        if (!iface[size_t(idx)]) continue;
        const size_t begin = cs.p.size();
        const double s = g.v[idx];
        const bool in = s < 0;
        const Vec3d x = g.center(i, j, k);
        const int c[3] = {i, j, k};
        double nearest_cross[3] = {inf, inf, inf};
        int cross_dir[3] = {0, 0, 0};
        // Crossings on the six edges to the axis neighbours (edge_crossing).
        for (int a = 0; a < 3; ++a)
          for (int dir = -1; dir <= 1; dir += 2) {
            if (c[a] + dir < 0 || c[a] + dir >= g.n[a]) continue;
            const ptrdiff_t step = dir * g.st[a];
            const double sn = g.v[idx + step];
            if ((sn < 0) == in) continue;
            auto value = [&](int m) -> double {  // sample m steps along the edge (-2, -1, 2, 3), or NaN
              const int cm = c[a] + m * dir;
              return cm >= 0 && cm < g.n[a] ? double(g.v[idx + m * step]) : std::nan("");
            };
            bool kink = false;
            const double t = edge_crossing(value(-2), value(-1), s, sn, value(2), value(3), &kink);
            Vec3d p = x;
            p[a] += dir * t * h[a];
            cs.p.push_back(p);
            if (kink && t * h[a] < nearest_cross[a]) {
              nearest_cross[a] = t * h[a];
              cross_dir[a] = dir;
            }
          }
        // Where the surface has an edge or a corner near the sample (kinked crossings on two or three
        // axes), the point that combines the crossings of those axes is the edge or corner point of
        // axis-aligned faces. It is kept only if consistent with the samples (consistent_with_samples),
        // which rejects it where the faces are oblique.
        int axes[3], na = 0;
        for (int a = 0; a < 3; ++a)
          if (cross_dir[a] != 0) axes[na++] = a;
        for (int mask = 1; mask < (1 << na); ++mask) {
          if (__builtin_popcount(unsigned(mask)) < 2) continue;
          Vec3d p = x;
          for (int m = 0; m < na; ++m)
            if (mask & (1 << m)) p[axes[m]] += cross_dir[axes[m]] * nearest_cross[axes[m]];
          if (consistent_with_samples(mag, p, hmin)) {
            cs.p.push_back(p);
            cs.combined.resize(cs.p.size(), 0);
            cs.combined.back() = 1;
          }
        }
        Vec3d p;
        if (project_to_surface(g, x, hmin, reach, p) && consistent_with_samples(mag, p, hmin)) cs.p.push_back(p);
        if (cs.p.size() > begin) {
          cs.seed[size_t(idx)] = 1;
          cs.slot[size_t(idx)] = int32_t(cs.first.size());
          cs.first.push_back(uint32_t(begin));
        }
      }
  cs.first.push_back(uint32_t(cs.p.size()));
  cs.combined.resize(cs.p.size(), 0);
  return cs;
}

/// Neighbour offsets (di, dj, dk) with their flat offsets.
struct Offsets {
  int n = 0;
  int d[27][3];
  ptrdiff_t flat[27];
};

/// Steps 3 and 4 of the method: squared distance to the nearest candidate at every voxel (`cost`) with
/// the index of that candidate (`best`, -1: none).
///  - Start: the exact feature transform gives each voxel its nearest seed. Within `gather_band` of
///    the seeds a voxel also takes the candidates of the seeds nearest to its 26 neighbours.
///  - One round of raster sweeps: forward, each voxel takes the candidate of one of the 13 neighbours
///    already visited when nearer; backward with the other 13 (Danielsson's two-pass scheme).
///  - Then a work list relaxes to a fixed point: a voxel whose candidate changed in the backward sweep
///    or later offers it to its 26 neighbours, which take it when nearer (and offer it on in turn).
///    This replaces further rounds of full sweeps, which change few voxels.
/// Interior voxels skip the bounds checks.
void propagate(const View& g, const CandidateSet& cs, double gather_band, Scratch& scratch) {
  const int nx = g.n[0], ny = g.n[1], nz = g.n[2];
  const size_t n = size_t(nx) * ny * nz;
  const double inf = std::numeric_limits<double>::infinity();
  int32_t* best = scratch.best;
  double* cost = scratch.cost;
  const float* seed_d2 = scratch.seed_d2;
  int32_t* near = scratch.near;
  squared_distance_transform(cs.seed, scratch.seed_d2, near);
  for (size_t q = 0; q < n; ++q) near[q] = near[q] < 0 ? -1 : cs.slot[size_t(near[q])];
  const Vec3d* cp = cs.p.data();
  const uint32_t* first = cs.first.data();
  Offsets all, fwd;
  for (int di = -1; di <= 1; ++di)
    for (int dj = -1; dj <= 1; ++dj)
      for (int dk = -1; dk <= 1; ++dk) {
        const ptrdiff_t f = di * g.st[0] + dj * g.st[1] + dk;
        all.d[all.n][0] = di, all.d[all.n][1] = dj, all.d[all.n][2] = dk, all.flat[all.n++] = f;
        if (di < 0 || (di == 0 && (dj < 0 || (dj == 0 && dk < 0))))
          fwd.d[fwd.n][0] = di, fwd.d[fwd.n][1] = dj, fwd.d[fwd.n][2] = dk, fwd.flat[fwd.n++] = f;
      }
  auto inside = [&](int i, int j, int k, int di, int dj, int dk) {
    const int a = i + di, b = j + dj, c = k + dk;
    return a >= 0 && b >= 0 && c >= 0 && a < nx && b < ny && c < nz;
  };
  // Start. `stamp` marks the seeds already taken by the current voxel.
  const double hmax = std::max({g.h.x, g.h.y, g.h.z});
  const float band2 = static_cast<float>(gather_band * gather_band * hmax * hmax);
  std::vector<int32_t> stamp(cs.first.size(), -1);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const bool row_inner = i > 0 && j > 0 && i < nx - 1 && j < ny - 1;
      const double xx = g.o.x + (i + 0.5) * g.h.x, yy = g.o.y + (j + 0.5) * g.h.y;
      const ptrdiff_t row = i * g.st[0] + j * g.st[1];
      for (int k = 0; k < nz; ++k) {
        const ptrdiff_t idx = row + k;
        const double zz = g.o.z + (k + 0.5) * g.h.z;
        double bc = inf;
        int32_t bi = -1;
        auto take = [&](int32_t s) {
          for (uint32_t c = first[s], e = first[s + 1]; c < e; ++c) {
            const double dx = xx - cp[c].x, dy = yy - cp[c].y, dz = zz - cp[c].z;
            const double v = dx * dx + dy * dy + dz * dz;
            if (v < bc) {
              bc = v;
              bi = int32_t(c);
            }
          }
        };
        if (seed_d2[size_t(idx)] > band2) {
          take(near[idx]);
        } else {
          const bool inner = row_inner && k > 0 && k < nz - 1;
          for (int o = 0; o < 27; ++o) {
            if (!inner && !inside(i, j, k, all.d[o][0], all.d[o][1], all.d[o][2])) continue;
            const int32_t s = near[idx + all.flat[o]];
            if (stamp[size_t(s)] == int32_t(idx)) continue;
            stamp[size_t(s)] = int32_t(idx);
            take(s);
          }
        }
        cost[size_t(idx)] = bc;
        best[size_t(idx)] = bi;
      }
    }
  // One round of sweeps; the backward one records the voxels it changes.
  std::vector<int32_t> work;
  uint8_t* queued = scratch.queued;
  std::fill(queued, queued + n, uint8_t(0));
  int32_t* bp = best;
  double* cb = cost;
  for (int dir = 1; dir >= -1; dir -= 2) {
    ptrdiff_t off[13];
    for (int o = 0; o < 13; ++o) off[o] = dir * fwd.flat[o];
    for (int ci = 0; ci < nx; ++ci)
      for (int cj = 0; cj < ny; ++cj) {
        const int i = dir > 0 ? ci : nx - 1 - ci, j = dir > 0 ? cj : ny - 1 - cj;
        const bool row_inner = i > 0 && j > 0 && i < nx - 1 && j < ny - 1;
        const ptrdiff_t row = i * g.st[0] + j * g.st[1];
        const double xx = g.o.x + (i + 0.5) * g.h.x, yy = g.o.y + (j + 0.5) * g.h.y;
        for (int ck = 0; ck < nz; ++ck) {
          const int k = dir > 0 ? ck : nz - 1 - ck;
          const ptrdiff_t idx = row + k;
          const double zz = g.o.z + (k + 0.5) * g.h.z;
          double bc = cb[idx];
          const int32_t b0 = bp[idx];
          int32_t bi = b0;
          auto offer = [&](int32_t c) {
            if (c == bi) return;
            const double dx = xx - cp[c].x, dy = yy - cp[c].y, dz = zz - cp[c].z;
            const double v = dx * dx + dy * dy + dz * dz;
            if (v < bc) {
              bc = v;
              bi = c;
            }
          };
          if (row_inner && k > 0 && k < nz - 1) {
            const int32_t* q = bp + idx;
            for (int o = 0; o < 13; ++o) offer(q[off[o]]);
          } else {
            for (int o = 0; o < 13; ++o)
              if (inside(i, j, k, dir * fwd.d[o][0], dir * fwd.d[o][1], dir * fwd.d[o][2])) offer(bp[idx + off[o]]);
          }
          if (bi != b0) {
            cb[idx] = bc;
            bp[idx] = bi;
            if (dir < 0) {
              work.push_back(int32_t(idx));
              queued[size_t(idx)] = 1;
            }
          }
        }
      }
  }
  // Work list to the fixed point. A voxel changed by the backward sweep was seen there by its
  // neighbours of lower index: it offers its candidate to the 13 others (queued = 1); a voxel changed
  // here offers it to all 26 (queued = 2).
  for (size_t w = 0; w < work.size(); ++w) {
    const int32_t y = work[w];
    const int o_begin = queued[size_t(y)] == 1 ? 14 : 0;
    queued[size_t(y)] = 0;
    const int32_t c = bp[y];
    const int i = int(y / g.st[0]), j = int((y / g.st[1]) % ny), k = int(y % nz);
    const bool inner = i > 0 && j > 0 && k > 0 && i < nx - 1 && j < ny - 1 && k < nz - 1;
    for (int o = o_begin; o < 27; ++o) {
      if (o == 13 || (!inner && !inside(i, j, k, all.d[o][0], all.d[o][1], all.d[o][2]))) continue;
      const ptrdiff_t xi = y + all.flat[o];
      if (bp[xi] == c) continue;
      const Vec3d d = g.center(i + all.d[o][0], j + all.d[o][1], k + all.d[o][2]) - cp[c];
      const double v = dot(d, d);
      if (v < cb[xi]) {
        cb[xi] = v;
        bp[xi] = c;
        if (!queued[size_t(xi)]) work.push_back(int32_t(xi));
        queued[size_t(xi)] = 2;
      }
    }
    if (w > (size_t(1) << 20) && w * 2 > work.size()) {  // keep the list short: drop what was done
      work.erase(work.begin(), work.begin() + ptrdiff_t(w) + 1);
      w = size_t(-1);
    }
  }
}

/// Unsigned distance to the zero level set of `sdf` (see the header for the method) into
/// scratch.cost; false when the grid has no sign change.
constexpr double kRefineReach = 12.0;  // voxels: refine closest points up to this distance
constexpr double kGatherBand = 3.0;    // voxels: gather the neighbours' seeds up to this distance

bool unsigned_distance_to_interface(const Grid3f& sdf, Scratch& scratch) {
  const View g(sdf.data(), sdf);
  const Vec3d h = g.h;
  const double hmin = std::min({h.x, h.y, h.z});
  const double reach = 2 * std::max({h.x, h.y, h.z});
  const CandidateSet cs = make_candidates(g, sdf, scratch);
  if (cs.p.empty()) return false;
  propagate(g, cs, kGatherBand, scratch);
  const int32_t* best = scratch.best;
  double* dist = scratch.cost;
  // Sub-voxel refinement: slide each closest point along the surface towards the foot of the
  // perpendicular from the voxel centre (a step in the tangent plane, then Newton back onto the
  // surface), keeping it while the distance decreases. Removes the error of candidate points lying
  // about a voxel apart, which matters most a few voxels away from curved surfaces. The surface
  // normal at a candidate is computed once, when a voxel first needs it.
  std::vector<Vec3d> normal(cs.p.size());
  std::vector<uint8_t> has_normal(cs.p.size(), 0);  // 0: not yet, 1: computed, 2: zero gradient
  for (int i = 0; i < g.n[0]; ++i)
    for (int j = 0; j < g.n[1]; ++j)
      for (int k = 0; k < g.n[2]; ++k) {
        const size_t idx = size_t(i * g.st[0] + j * g.st[1] + k);
        if (best[idx] < 0) continue;
        const Vec3d x = g.center(i, j, k);
        Vec3d p = cs.p[size_t(best[idx])];
        double d = std::sqrt(dist[idx]);
        dist[idx] = d;
        if (d > kRefineReach * hmin) continue;  // far away a voxel-spaced candidate is already close
        for (int it = 0; it < 3; ++it) {
          Vec3d nrm;
          if (it == 0) {
            const size_t c = size_t(best[idx]);
            if (!has_normal[c]) {
              Vec3d gr;
              trilinear(g, p, &gr);
              const double gn = norm(gr);
              has_normal[c] = gn > 1e-12 ? 1 : 2;
              if (gn > 1e-12) normal[c] = gr / gn;
            }
            if (has_normal[c] != 1) break;
            if (cs.combined[c]) break;  // where faces meet: already the foot of the perpendicular
            nrm = normal[c];
          } else {
            Vec3d gr;
            trilinear(g, p, &gr);
            const double gn = norm(gr);
            if (!(gn > 1e-12)) break;
            nrm = gr / gn;
          }
          const Vec3d v = x - p;
          Vec3d vt = v - nrm * dot(v, nrm);
          const double len = norm(vt);
          if (len < 1e-4 * hmin) break;
          if (len > hmin) vt = vt * (hmin / len);
          Vec3d q;
          if (!project_to_surface(g, p + vt, hmin, reach, q)) break;
          const double dq = norm(x - q);
          if (!(dq < d)) break;
          d = dq;
          p = q;
        }
        dist[idx] = d;
      }
  return true;
}

}  // namespace

Grid3f redistance(const Grid3f& sdf) {
  if (sdf.empty()) return sdf;
  Scratch scratch(sdf.size());
  if (!unsigned_distance_to_interface(sdf, scratch)) return sdf;  // no sign change anywhere
  const double* d = scratch.cost;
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
