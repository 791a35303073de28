// Exact Euclidean distance transforms: Felzenszwalb & Huttenlocher, "Distance Transforms of Sampled
// Functions", Theory of Computing 8 (2012). One pass per axis computes, for each line, the lower
// envelope of the parabolas h²(q - p)² + f(p); the passes compose to the exact squared Euclidean
// distance. The argmin of each pass is carried along to give the feature transform.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/voxel/distance_transform.h"
#include "core/voxel/feature_transform.h"

namespace prismcad {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Scratch buffers for one line of length n.
struct LineScratch {
  std::vector<double> f, d, z;
  std::vector<int> v, arg;
  std::vector<int32_t> ft_in;
  explicit LineScratch(int n) : f(n), d(n), z(n + 1), v(n), arg(n), ft_in(n) {}
};

/// 1D lower envelope: d[q] = min_p f[p] + h2 (q - p)², arg[q] = that p (or -1 when all f are infinite).
void envelope_1d(int n, double h2, LineScratch& s) {
  const double* f = s.f.data();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!(f[q] < kInf)) continue;
    if (k < 0) {
      k = 0;
      s.v[0] = q;
      s.z[0] = -kInf;
      s.z[1] = kInf;
      continue;
    }
    double sq = 0;
    while (true) {
      const int p = s.v[k];
      sq = ((f[q] + h2 * double(q) * q) - (f[p] + h2 * double(p) * p)) / (2.0 * h2 * (q - p));
      if (sq <= s.z[k] && k > 0) {
        --k;
      } else {
        break;
      }
    }
    if (sq <= s.z[k]) {  // k == 0 and the new parabola hides the old one everywhere
      s.v[0] = q;
      s.z[0] = -kInf;
      s.z[1] = kInf;
      continue;
    }
    ++k;
    s.v[k] = q;
    s.z[k] = sq;
    s.z[k + 1] = kInf;
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) {
      s.d[q] = kInf;
      s.arg[q] = -1;
    }
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (s.z[k + 1] < q) ++k;
    const int p = s.v[k];
    s.d[q] = h2 * double(q - p) * (q - p) + f[p];
    s.arg[q] = p;
  }
}

/// One pass along a line family: `count` lines of length n, line l starts at base(l), step `stride`.
/// The first pass, where every value is 0 (feature) or +infinity: the nearest feature on the line,
/// from a scan each way; ties go to the lower index, as in envelope_1d.
template <typename BaseFn>
void first_pass(float* val, int32_t* ft, int n, size_t stride, size_t count, BaseFn base, double h) {
  std::vector<int> left(n);
  const double h2 = h * h;
  for (size_t l = 0; l < count; ++l) {
    const size_t b = base(l);
    int last = -1;
    for (int q = 0; q < n; ++q) {
      if (val[b + q * stride] == 0.0f) last = q;
      left[q] = last;
    }
    if (last < 0) continue;  // no feature on the line: stays +infinity, -1
    int right = -1;
    for (int q = n - 1; q >= 0; --q) {
      const size_t idx = b + q * stride;
      if (val[idx] == 0.0f) right = q;
      const int lq = left[q];
      const int p = (lq >= 0 && (right < 0 || q - lq <= right - q)) ? lq : right;
      val[idx] = static_cast<float>(h2 * double(q - p) * (q - p));
      if (ft) ft[idx] = int32_t(b + p * stride);
    }
  }
}

template <typename BaseFn>
void pass(float* val, int32_t* ft, int n, size_t stride, size_t count, BaseFn base, double h, bool first) {
  if (first) {
    first_pass(val, ft, n, stride, count, base, h);
    return;
  }
  LineScratch s(n);
  const double h2 = h * h;
  for (size_t l = 0; l < count; ++l) {
    const size_t b = base(l);
    for (int q = 0; q < n; ++q) {
      const size_t idx = b + q * stride;
      s.f[q] = val[idx];
      if (ft) s.ft_in[q] = first ? (val[idx] == 0.0f ? int32_t(idx) : -1) : ft[idx];
    }
    envelope_1d(n, h2, s);
    for (int q = 0; q < n; ++q) {
      const size_t idx = b + q * stride;
      val[idx] = static_cast<float>(s.d[q]);
      if (ft) ft[idx] = s.arg[q] < 0 ? -1 : s.ft_in[s.arg[q]];
    }
  }
}

}  // namespace

void squared_distance_transform(const Grid3u8& feature, float* sq, int32_t* nearest) {
  const size_t n = feature.size();
  for (size_t i = 0; i < n; ++i) sq[i] = feature[i] ? 0.0f : std::numeric_limits<float>::infinity();
  if (nearest) std::fill(nearest, nearest + n, int32_t(-1));
  if (n == 0) return;
  const int nx = feature.nx(), ny = feature.ny(), nz = feature.nz();
  const Vec3d h = feature.spacing();
  // Along z (contiguous): lines indexed by (i, j).
  pass(sq, nearest, nz, 1, size_t(nx) * ny, [&](size_t l) { return l * nz; }, h.z, true);
  // Along y: lines indexed by (i, k).
  pass(sq, nearest, ny, size_t(nz), size_t(nx) * nz,
       [&](size_t l) { return (l / nz) * size_t(ny) * nz + (l % nz); }, h.y, false);
  // Along x: lines indexed by (j, k).
  pass(sq, nearest, nx, size_t(ny) * nz, size_t(ny) * nz, [&](size_t l) { return l; }, h.x, false);
}

Grid3f squared_distance_transform(const Grid3u8& feature, Grid3<int32_t>* nearest) {
  Grid3f out = Grid3f::like(feature);
  int32_t* ft = nullptr;
  if (nearest) {
    *nearest = Grid3<int32_t>::like(feature, -1);
    ft = nearest->data();
  }
  squared_distance_transform(feature, out.data(), ft);
  return out;
}

Grid2f squared_distance_transform(const Grid2u8& feature, Grid2<int32_t>* nearest) {
  Grid2f out(feature.nu(), feature.nv(), std::numeric_limits<float>::infinity());
  out.set_origin(feature.origin());
  out.set_spacing(feature.spacing());
  const size_t n = feature.size();
  for (size_t i = 0; i < n; ++i)
    if (feature[i]) out[i] = 0.0f;
  int32_t* ft = nullptr;
  if (nearest) {
    *nearest = Grid2<int32_t>(feature.nu(), feature.nv(), -1);
    nearest->set_origin(feature.origin());
    nearest->set_spacing(feature.spacing());
    ft = nearest->data();
  }
  if (n == 0) return out;
  const int nu = feature.nu(), nv = feature.nv();
  const double h = feature.spacing();
  pass(out.data(), ft, nv, 1, size_t(nu), [&](size_t l) { return l * nv; }, h, true);
  pass(out.data(), ft, nu, size_t(nv), size_t(nv), [&](size_t l) { return l; }, h, false);
  return out;
}

Grid3f distance_transform(const Grid3u8& feature) {
  Grid3f d = squared_distance_transform(feature, nullptr);
  for (float& v : d.values()) v = std::sqrt(v);
  return d;
}

Grid2f distance_transform(const Grid2u8& feature) {
  Grid2f d = squared_distance_transform(feature, nullptr);
  for (float& v : d.values()) v = std::sqrt(v);
  return d;
}

namespace {

/// Half the spacing along the axis that dominates the offset (dx, dy, dz) in voxel steps: the distance
/// from a sample centre to the face of its voxel that the offset leaves through. For isotropic spacing
/// this is the classic half-voxel correction h / 2.
double half_step(double dx, double dy, double dz, const Vec3d& h) {
  const double ax = std::fabs(dx) / h.x, ay = std::fabs(dy) / h.y, az = std::fabs(dz) / h.z;
  if (ax >= ay && ax >= az) return 0.5 * h.x;
  if (ay >= az) return 0.5 * h.y;
  return 0.5 * h.z;
}

}  // namespace

Grid3f signed_distance_from_occupancy(const Grid3u8& inside) {
  Grid3u8 outside = Grid3u8::like(inside);
  for (size_t i = 0; i < inside.size(); ++i) outside[i] = inside[i] ? 0 : 1;
  Grid3f sdf = Grid3f::like(inside);
  const float inf = std::numeric_limits<float>::infinity();
  if (inside.isotropic()) {  // the correction is h / 2 whatever the direction: no feature transform needed
    const Grid3f d_to_inside = squared_distance_transform(inside, nullptr);
    const Grid3f d_to_outside = squared_distance_transform(outside, nullptr);
    const double c = 0.5 * inside.spacing().x;
    for (size_t idx = 0; idx < inside.size(); ++idx) {
      const bool in = inside[idx] != 0;
      const float d2 = in ? d_to_outside[idx] : d_to_inside[idx];
      if (!(d2 < inf)) {
        sdf[idx] = in ? -inf : inf;
        continue;
      }
      const double d = std::sqrt(double(d2)) - c;
      sdf[idx] = static_cast<float>(in ? -d : d);
    }
    return sdf;
  }
  Grid3<int32_t> ft_in, ft_out;
  Grid3f d_to_inside = squared_distance_transform(inside, &ft_in);
  Grid3f d_to_outside = squared_distance_transform(outside, &ft_out);
  const int ny = inside.ny(), nz = inside.nz();
  const Vec3d h = inside.spacing();
  for (size_t idx = 0; idx < inside.size(); ++idx) {
    const bool in = inside[idx] != 0;
    const int32_t f = in ? ft_out[idx] : ft_in[idx];
    if (f < 0) {  // no opposite phase anywhere
      sdf[idx] = in ? -inf : inf;
      continue;
    }
    const int i = int(idx / (size_t(ny) * nz)), j = int((idx / nz) % ny), k = int(idx % nz);
    const int fi = int(f / (size_t(ny) * nz)), fj = int((f / nz) % ny), fk = int(f % nz);
    const double d = std::sqrt(double(in ? d_to_outside[idx] : d_to_inside[idx]));
    const double c = half_step(double(fi - i) * h.x, double(fj - j) * h.y, double(fk - k) * h.z, h);
    sdf[idx] = static_cast<float>(in ? -(d - c) : (d - c));
  }
  return sdf;
}

Grid2f signed_distance_from_occupancy(const Grid2u8& inside) {
  Grid2u8 outside(inside.nu(), inside.nv());
  for (size_t i = 0; i < inside.size(); ++i) outside[i] = inside[i] ? 0 : 1;
  Grid2f a = squared_distance_transform(inside, nullptr);
  Grid2f b = squared_distance_transform(outside, nullptr);
  Grid2f sdf(inside.nu(), inside.nv());
  sdf.set_origin(inside.origin());
  sdf.set_spacing(inside.spacing());
  const double c = 0.5 * inside.spacing();
  const float inf = std::numeric_limits<float>::infinity();
  for (size_t idx = 0; idx < inside.size(); ++idx) {
    if (inside[idx]) {
      sdf[idx] = b[idx] < inf ? static_cast<float>(-(std::sqrt(double(b[idx])) - c)) : -inf;
    } else {
      sdf[idx] = a[idx] < inf ? static_cast<float>(std::sqrt(double(a[idx])) - c) : inf;
    }
  }
  return sdf;
}

}  // namespace prismcad
