#include "core/voxel/normalize.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/voxel/rounding.h"

namespace prismcad {

Expected<Box3d> inside_bounds(const Grid3f& sdf) {
  if (sdf.empty()) return Error(ErrorKind::InvalidValue, "inside bounds: empty grid");
  Box3d box;
  const int n[3] = {sdf.nx(), sdf.ny(), sdf.nz()};
  const Vec3d h = sdf.spacing(), o = sdf.origin();
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        const double s = sdf(i, j, k);
        const Vec3d x = sdf.voxel_center(i, j, k);
        const int idx[3] = {i, j, k};
        const bool in = s < 0;
        for (int a = 0; a < 3; ++a) {
          if (in && idx[a] == 0) {  // the inside reaches the border: the surface is at least there
            Vec3d p = x;
            p[a] = o[a];
            box.add(p);
          }
          if (in && idx[a] == n[a] - 1) {
            Vec3d p = x;
            p[a] = o[a] + n[a] * h[a];
            box.add(p);
          }
          if (idx[a] + 1 >= n[a]) continue;
          const int ii = i + (a == 0), jj = j + (a == 1), kk = k + (a == 2);
          const double sn = sdf(ii, jj, kk);
          if ((sn < 0) == in) continue;
          const double t = std::clamp(s / (s - sn), 0.0, 1.0);
          Vec3d p = x;
          p[a] += t * h[a];
          box.add(p);
        }
      }
  if (box.empty()) return Error(ErrorKind::InvalidValue, "inside bounds: the grid has nothing inside");
  return box;
}

namespace {

/// Per-axis part of sample_extrapolated for coordinate `p` on axis `a`: lower sample index, weight,
/// squared distance beyond the box of sample centres.
struct AxisSample {
  int i0;
  double t, out2;
};

AxisSample axis_sample(const Grid3f& src, int a, double p) {
  const Vec3d o = src.origin(), h = src.spacing();
  const int n = src.dim(a);
  const double lo = o[a] + 0.5 * h[a], hi = o[a] + (n - 0.5) * h[a];
  const double c = std::clamp(p, lo, hi);
  AxisSample s;
  s.out2 = (p - c) * (p - c);
  const double u = (c - lo) / h[a];
  if (n == 1) {
    s.i0 = 0;
    s.t = 0;
  } else {
    s.i0 = std::min(int(std::floor(u)), n - 2);
    s.t = u - s.i0;
  }
  return s;
}

double sample_axes(const Grid3f& src, const AxisSample& ax, const AxisSample& ay, const AxisSample& az) {
  const int i0[3] = {ax.i0, ay.i0, az.i0};
  auto at = [&](int di, int dj, int dk) {
    return double(src(std::min(i0[0] + di, src.nx() - 1), std::min(i0[1] + dj, src.ny() - 1),
                      std::min(i0[2] + dk, src.nz() - 1)));
  };
  const double x = ax.t, y = ay.t, z = az.t;
  const double c00 = at(0, 0, 0) * (1 - x) + at(1, 0, 0) * x, c10 = at(0, 1, 0) * (1 - x) + at(1, 1, 0) * x;
  const double c01 = at(0, 0, 1) * (1 - x) + at(1, 0, 1) * x, c11 = at(0, 1, 1) * (1 - x) + at(1, 1, 1) * x;
  const double v = (c00 * (1 - y) + c10 * y) * (1 - z) + (c01 * (1 - y) + c11 * y) * z;
  double outside2 = 0;
  outside2 += ax.out2;
  outside2 += ay.out2;
  outside2 += az.out2;
  return v + std::sqrt(outside2);
}

/// Samples `src` at the world points f(i, j, k) = (fx(i), fy(j), fz(k)) of an axis-aligned target
/// grid: the per-axis work (clamping, indices, weights) is done once per coordinate.
template <typename Fx, typename Fy, typename Fz, typename Out>
void sample_separable(const Grid3f& src, const std::array<int, 3>& dims, Fx fx, Fy fy, Fz fz, Out out) {
  std::vector<AxisSample> ax(static_cast<size_t>(dims[0])), ay(static_cast<size_t>(dims[1])), az(static_cast<size_t>(dims[2]));
  for (int i = 0; i < dims[0]; ++i) ax[size_t(i)] = axis_sample(src, 0, fx(i));
  for (int j = 0; j < dims[1]; ++j) ay[size_t(j)] = axis_sample(src, 1, fy(j));
  for (int k = 0; k < dims[2]; ++k) az[size_t(k)] = axis_sample(src, 2, fz(k));
  for (int i = 0; i < dims[0]; ++i)
    for (int j = 0; j < dims[1]; ++j)
      for (int k = 0; k < dims[2]; ++k) out(i, j, k, sample_axes(src, ax[size_t(i)], ay[size_t(j)], az[size_t(k)]));
}

}  // namespace

double sample_extrapolated(const Grid3f& src, const Vec3d& p) {
  return sample_axes(src, axis_sample(src, 0, p.x), axis_sample(src, 1, p.y), axis_sample(src, 2, p.z));
}

Grid3f resample(const Grid3f& src, const std::array<int, 3>& dims, const Vec3d& origin, const Vec3d& spacing) {
  Grid3f out(dims[0], dims[1], dims[2]);
  out.set_origin(origin);
  out.set_spacing(spacing);
  if (src.empty()) return out;
  sample_separable(
      src, dims, [&](int i) { return out.voxel_center(i, 0, 0).x; }, [&](int j) { return out.voxel_center(0, j, 0).y; },
      [&](int k) { return out.voxel_center(0, 0, k).z; },
      [&](int i, int j, int k, double v) { out(i, j, k) = static_cast<float>(v); });
  return out;
}

Expected<CanonicalGrid> to_canonical(const Grid3f& sdf, const NormalizeOptions& opts) {
  if (sdf.empty()) return Error(ErrorKind::InvalidValue, "normalise: empty grid");
  const double target = opts.resolution - 2.0 * opts.margin;
  if (opts.resolution < 2 || opts.margin < 0 || !(target > 0)) {
    std::ostringstream s;
    s << "normalise: resolution " << opts.resolution << " with margin " << opts.margin << " leaves no room for the part";
    return Error(ErrorKind::InvalidValue, s.str());
  }
  Expected<Box3d> box = inside_bounds(sdf);
  if (!box) return box.error().context("normalise");
  const Vec3d size = box->size();
  const double longest = std::max({size.x, size.y, size.z});
  if (!(longest > 0)) return Error(ErrorKind::InvalidValue, "normalise: the inside has zero extent");
  CanonicalGrid out;
  out.source_bounds = *box;
  out.transform.scale = longest / target;
  const double half = opts.resolution / 2.0;
  out.transform.offset = box->center() - Vec3d(half, half, half) * out.transform.scale;
  const int n = opts.resolution;
  Grid3f g(n, n, n);
  const double inv = 1.0 / out.transform.scale;
  const CanonicalTransform& t = out.transform;
  sample_separable(
      sdf, g.dims(), [&](int i) { return t.offset.x + g.voxel_center(i, 0, 0).x * t.scale; },
      [&](int j) { return t.offset.y + g.voxel_center(0, j, 0).y * t.scale; },
      [&](int k) { return t.offset.z + g.voxel_center(0, 0, k).z * t.scale; },
      [&](int i, int j, int k, double v) { g(i, j, k) = static_cast<float>(v * inv); });
  out.sdf = opts.redistance ? redistance(g) : std::move(g);
  return out;
}

Grid3f from_canonical(const Grid3f& canonical, const CanonicalTransform& t, const std::array<int, 3>& dims,
                      const Vec3d& origin, const Vec3d& spacing) {
  Grid3f out(dims[0], dims[1], dims[2]);
  out.set_origin(origin);
  out.set_spacing(spacing);
  if (canonical.empty()) return out;
  sample_separable(
      canonical, dims, [&](int i) { return (out.voxel_center(i, 0, 0).x - t.offset.x) / t.scale; },
      [&](int j) { return (out.voxel_center(0, j, 0).y - t.offset.y) / t.scale; },
      [&](int k) { return (out.voxel_center(0, 0, k).z - t.offset.z) / t.scale; },
      [&](int i, int j, int k, double v) { out(i, j, k) = static_cast<float>(t.distance_to_world(v)); });
  return out;
}

}  // namespace prismcad
