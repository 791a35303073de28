#include "core/voxel/occupancy.h"

#include <algorithm>
#include <string>

namespace prismcad {

Grid3u8 occupancy_from_sdf(const Grid3f& sdf) {
  Grid3u8 occ = Grid3u8::like(sdf);
  for (size_t i = 0; i < sdf.size(); ++i) occ[i] = sdf[i] < 0 ? 1 : 0;
  return occ;
}

double inside_fraction(const Grid3f& sdf) {
  if (sdf.empty()) return 0.0;
  size_t n = 0;
  for (float v : sdf.values()) n += v < 0;
  return double(n) / double(sdf.size());
}

double inside_fraction(const Grid3u8& occ) {
  if (occ.empty()) return 0.0;
  size_t n = 0;
  for (uint8_t v : occ.values()) n += v != 0;
  return double(n) / double(occ.size());
}

namespace {
template <typename T, typename Inside>
VoxelBox bounds_of(const Grid3<T>& g, Inside inside) {
  VoxelBox b;
  b.lo = {g.nx(), g.ny(), g.nz()};
  b.hi = {0, 0, 0};
  for (int i = 0; i < g.nx(); ++i)
    for (int j = 0; j < g.ny(); ++j)
      for (int k = 0; k < g.nz(); ++k) {
        if (!inside(g(i, j, k))) continue;
        b.empty = false;
        const int idx[3] = {i, j, k};
        for (int a = 0; a < 3; ++a) {
          b.lo[a] = std::min(b.lo[a], idx[a]);
          b.hi[a] = std::max(b.hi[a], idx[a] + 1);
        }
      }
  if (b.empty) b.lo = b.hi = {0, 0, 0};
  return b;
}
}  // namespace

VoxelBox inside_voxel_bounds(const Grid3u8& occ) {
  return bounds_of(occ, [](uint8_t v) { return v != 0; });
}

VoxelBox inside_voxel_bounds(const Grid3f& sdf) {
  return bounds_of(sdf, [](float v) { return v < 0; });
}

Expected<double> voxel_iou(const Grid3u8& a, const Grid3u8& b) {
  if (a.dims() != b.dims()) {
    auto d = [](const Grid3u8& g) {
      return std::to_string(g.nx()) + " x " + std::to_string(g.ny()) + " x " + std::to_string(g.nz());
    };
    return Error(ErrorKind::InvalidValue, "voxel IoU: grids of different dims (" + d(a) + " and " + d(b) + ")");
  }
  size_t inter = 0, uni = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const bool x = a[i] != 0, y = b[i] != 0;
    inter += x && y;
    uni += x || y;
  }
  return uni == 0 ? 1.0 : double(inter) / double(uni);
}

}  // namespace prismcad
