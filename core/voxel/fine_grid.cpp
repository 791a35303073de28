// Fine input from grids, and thin parts' 64³ grid: see fine_grid.h.
#include "core/voxel/fine_grid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/voxel/distance_transform.h"
#include "core/voxel/normalize.h"
#include "core/voxel/sdf_cylinders.h"

namespace prismcad {
namespace {

Status check_n(int n) {
  if (n < 64 || n > 1024 || n % 64 != 0)
    return Error(ErrorKind::InvalidValue, "fine input: resolution " + std::to_string(n) + " is not a multiple of 64 in [64, 1024]");
  return {};
}

/// Per fine index along one axis: the two sample indices, the weight of the second and how far beyond
/// the sample centres the point lies (world units).
struct AxisTap {
  int i0 = 0, i1 = 0;
  float t = 0;
  double beyond = 0;
};

std::vector<AxisTap> axis_taps(int n, double offset, double scale, double origin, double spacing, int samples) {
  std::vector<AxisTap> taps(static_cast<size_t>(n));
  const double h = 64.0 / double(n);
  for (int i = 0; i < n; ++i) {
    const double w = offset + scale * (i + 0.5) * h;
    const double p = (w - origin) / spacing - 0.5;
    AxisTap& a = taps[size_t(i)];
    if (p <= 0) {
      a.beyond = -p * spacing;
    } else if (p >= samples - 1) {
      a.i0 = a.i1 = samples - 1;
      a.beyond = (p - (samples - 1)) * spacing;
    } else {
      a.i0 = int(std::floor(p));
      a.i1 = std::min(a.i0 + 1, samples - 1);
      a.t = float(p - a.i0);
    }
  }
  return taps;
}

}  // namespace

Expected<FineOccupancy> fine_from_grid(const Grid3f& g, const CanonicalTransform& to_grid, int n) {
  if (auto st = check_n(n); !st) return st.error();
  if (g.size() == 0) return Error(ErrorKind::InvalidValue, "fine input: the grid is empty");
  FineOccupancy f(n);
  const double h = 64.0 / double(n);
  if (!to_grid.axis_aligned()) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          if (sample_extrapolated(g, to_grid.to_world(Vec3d{(i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h})) < 0) f.set(i, j, k);
    return f;
  }
  std::array<std::vector<AxisTap>, 3> taps;
  for (int a = 0; a < 3; ++a) taps[size_t(a)] = axis_taps(n, to_grid.offset[a], to_grid.scale, g.origin()[a], g.spacing()[a], g.dim(a));
  const float* v = g.data();
  const size_t sy = size_t(g.nz()), sx = size_t(g.ny()) * size_t(g.nz());
  for (int i = 0; i < n; ++i) {
    const AxisTap& ax = taps[0][size_t(i)];
    for (int j = 0; j < n; ++j) {
      const AxisTap& ay = taps[1][size_t(j)];
      const size_t r00 = ax.i0 * sx + ay.i0 * sy, r01 = ax.i0 * sx + ay.i1 * sy;
      const size_t r10 = ax.i1 * sx + ay.i0 * sy, r11 = ax.i1 * sx + ay.i1 * sy;
      const double bxy = ax.beyond * ax.beyond + ay.beyond * ay.beyond;
      uint64_t* w = f.bits.data() + f.word(i, j, 0);
      for (int k = 0; k < n; ++k) {
        const AxisTap& az = taps[2][size_t(k)];
        auto lerp_z = [&](size_t r) { return v[r + size_t(az.i0)] + az.t * (v[r + size_t(az.i1)] - v[r + size_t(az.i0)]); };
        const float c00 = lerp_z(r00), c01 = lerp_z(r01), c10 = lerp_z(r10), c11 = lerp_z(r11);
        const float c0 = c00 + ay.t * (c01 - c00), c1 = c10 + ay.t * (c11 - c10);
        double val = c0 + ax.t * (c1 - c0);
        const double b2 = bxy + az.beyond * az.beyond;
        if (b2 > 0) val += std::sqrt(b2);
        if (val < 0) w[k / 64] |= uint64_t(1) << (k % 64);
      }
    }
  }
  return f;
}

Expected<FineOccupancy> fine_from_sdf(const Grid3f& canonical_sdf, int n) {
  Grid3f g = canonical_sdf;
  g.set_origin({0, 0, 0});
  g.set_spacing(1.0);
  auto f = fine_from_grid(g, CanonicalTransform{}, n);
  if (f) {
    f->cylinders = sdf_cylinders(g);
    f->cylinders_measured = true;
  }
  return f;
}

Grid3u8 downsample_fine(const FineOccupancy& f, double min_share) {
  Grid3u8 occ(64, 64, 64, 0);
  if (f.empty()) return occ;
  const int r = f.n / 64;
  std::vector<int> count(size_t(64) * 64 * 64, 0);
  for (int i = 0; i < f.n; ++i)
    for (int j = 0; j < f.n; ++j) {
      const size_t base = (size_t(i / r) * 64 + size_t(j / r)) * 64;
      const uint64_t* w = f.bits.data() + f.word(i, j, 0);
      for (int wi = 0; wi < f.words_per_column(); ++wi) {
        uint64_t bits = w[wi];
        while (bits) {
          const int b = __builtin_ctzll(bits);
          bits &= bits - 1;
          ++count[base + size_t((wi * 64 + b) / r)];
        }
      }
    }
  const int cells = r * r * r;
  for (size_t at = 0; at < count.size(); ++at) {
    const double share = double(count[at]) / double(cells);
    occ.data()[at] = uint8_t(min_share >= 1.0 ? share >= 1.0 : share > min_share);
  }
  return occ;
}

const char* thin_grid_name(ThinGrid g) {
  switch (g) {
    case ThinGrid::Downsample: return "downsample";
    case ThinGrid::Offset: return "offset";
    case ThinGrid::Union: return "union";
  }
  return "?";
}

Expected<ThinGrid> parse_thin_grid(const std::string& text) {
  if (text == "downsample") return ThinGrid::Downsample;
  if (text == "offset") return ThinGrid::Offset;
  if (text == "union") return ThinGrid::Union;
  return Error(ErrorKind::InvalidValue, "thin grid '" + text + "': expected downsample, offset or union");
}

namespace {

/// ThinGrid::Union (see fine_grid.h).
Grid3f union_grid(const Grid3f& sdf, const FineOccupancy& f) {
  const bool has_sdf = sdf.nx() == 64 && sdf.ny() == 64 && sdf.nz() == 64;
  const Grid3u8 any = downsample_fine(f, 0.0);
  const Grid3u8 half = downsample_fine(f, 0.5 - 1e-9);  // share >= 0.5
  Grid3u8 keep(64, 64, 64, 0);
  for (size_t at = 0; at < keep.size(); ++at) keep.data()[at] = uint8_t(half.data()[at] || (has_sdf && sdf.data()[at] < 0));
  Grid3u8 occ = keep;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        if (!any(i, j, k) || keep(i, j, k)) continue;
        bool near = false;
        for (int a = -1; a <= 1 && !near; ++a)
          for (int b = -1; b <= 1 && !near; ++b)
            for (int c = -1; c <= 1 && !near; ++c)
              near = keep.in_bounds(i + a, j + b, k + c) && keep(i + a, j + b, k + c);
        if (!near) occ(i, j, k) = 1;
      }
  Grid3f g = signed_distance_from_occupancy(occ);
  if (has_sdf)
    for (size_t at = 0; at < g.size(); ++at) g.data()[at] = std::min(g.data()[at], sdf.data()[at]);
  g.set_origin({0, 0, 0});
  g.set_spacing(1.0);
  return g;
}

}  // namespace

ThinAssessment assess_thin(const Grid3f& sdf, const FineOccupancy& f, const ThinPartOptions& o) {
  ThinAssessment a;
  for (size_t at = 0; at < sdf.size(); ++at) a.inside_voxels += sdf.data()[at] < 0;
  if (f.empty()) return a;
  const double c = f.cell();
  a.fine_volume = double(f.count()) * c * c * c;
  if (a.fine_volume <= 0) return a;
  int lo[3] = {f.n, f.n, f.n}, hi[3] = {-1, -1, -1};
  for (int i = 0; i < f.n; ++i)
    for (int j = 0; j < f.n; ++j)
      for (int wi = 0; wi < f.words_per_column(); ++wi) {
        const uint64_t w = f.bits[f.word(i, j, wi * 64)];
        if (!w) continue;
        lo[0] = std::min(lo[0], i), hi[0] = std::max(hi[0], i);
        lo[1] = std::min(lo[1], j), hi[1] = std::max(hi[1], j);
        lo[2] = std::min(lo[2], wi * 64 + __builtin_ctzll(w));
        hi[2] = std::max(hi[2], wi * 64 + 63 - __builtin_clzll(w));
      }
  a.thinnest_extent = std::min({hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1}) * c;
  char buf[160];
  if (a.inside_voxels == 0) {
    a.reason = "nothing is inside at 64³";
  } else if (a.thinnest_extent < o.min_extent_voxels) {
    std::snprintf(buf, sizeof buf, "its thinnest side spans %.2f voxels at 64³", a.thinnest_extent);
    a.reason = buf;
  } else if (double(a.inside_voxels) < o.min_volume_share * a.fine_volume) {
    std::snprintf(buf, sizeof buf, "the 64³ grid holds %.0f%% of its volume", 100.0 * double(a.inside_voxels) / a.fine_volume);
    a.reason = buf;
  }
  a.thin = !a.reason.empty();
  return a;
}

Expected<Grid3f> thin_part_grid(const Grid3f& sdf, const FineOccupancy& f, const ThinPartOptions& o) {
  if (f.empty() || f.count() == 0) return Error(ErrorKind::InvalidValue, "thin part: the fine input has nothing inside");
  if (o.grid == ThinGrid::Offset && sdf.nx() == 64 && sdf.ny() == 64 && sdf.nz() == 64) {
    Grid3f g = sdf;
    bool any = false;
    for (float& v : g.values()) {
      v -= float(o.offset_voxels);
      any = any || v < 0;
    }
    if (any) {
      g.set_origin({0, 0, 0});
      g.set_spacing(1.0);
      return g;
    }
  }
  if (o.grid == ThinGrid::Union) return union_grid(sdf, f);
  Grid3u8 occ = downsample_fine(f, o.min_cell_share);
  bool any = false;
  for (size_t at = 0; at < occ.size() && !any; ++at) any = occ.data()[at] != 0;
  if (!any) occ = downsample_fine(f, 0.0);  // a share too high for every voxel: any cell
  Grid3f g = signed_distance_from_occupancy(occ);
  g.set_origin({0, 0, 0});
  g.set_spacing(1.0);
  return g;
}

}  // namespace prismcad
