#include "core/document/deviation_target.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/document/model.h"
#include "core/voxel/distance_transform.h"
#include "core/voxel/normalize.h"

namespace prismcad {

const char* deviation_source_name(DeviationSource s) {
  switch (s) {
    case DeviationSource::Grid64: return "64³ grid";
    case DeviationSource::FineSdf: return "fine SDF";
    case DeviationSource::Mesh: return "exact to the mesh";
  }
  return "?";
}

double DeviationTarget::distance(const Vec3d& p) const {
  if (source != DeviationSource::Mesh || bvh.empty()) return sample_extrapolated(sdf, p);
  const TriangleBvh::Closest c = bvh.closest(p, std::numeric_limits<double>::infinity());
  const double d = std::sqrt(c.distance2);
  // Near the surface the fine SDF's sign is only right to within a cell: the winding number decides.
  const bool inside = d < sign_band ? bvh.winding_number(p) > 0.5 : sample_extrapolated(sdf, p) < 0;
  return inside ? -d : d;
}

namespace {

/// `g` averaged over 2³ blocks (the last block of an odd side is partial) until no side exceeds
/// `max_side`: each value sits at its block's centre, so the grid convention holds.
Grid3f display_grid(const Grid3f& g, int max_side = 160) {
  Grid3f cur = g;
  while (cur.nx() > max_side || cur.ny() > max_side || cur.nz() > max_side) {
    const int nx = (cur.nx() + 1) / 2, ny = (cur.ny() + 1) / 2, nz = (cur.nz() + 1) / 2;
    Grid3f next(nx, ny, nz);
    next.set_origin(cur.origin());
    next.set_spacing(cur.spacing() * 2.0);
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j)
        for (int k = 0; k < nz; ++k) {
          double s = 0;
          int c = 0;
          for (int a = 2 * i; a < std::min(2 * i + 2, cur.nx()); ++a)
            for (int b = 2 * j; b < std::min(2 * j + 2, cur.ny()); ++b)
              for (int e = 2 * k; e < std::min(2 * k + 2, cur.nz()); ++e) {
                s += cur(a, b, e);
                ++c;
              }
          next(i, j, k) = float(s / c);
        }
    cur = std::move(next);
  }
  return cur;
}

}  // namespace

Grid3f fine_signed_distance(const FineOccupancy& fine, const CanonicalTransform& t, const DeviationTargetOptions& o) {
  if (fine.empty() || !t.axis_aligned()) return {};
  const int n = fine.n;
  int m = n;
  while (m > std::max(64, o.max_resolution) && m % 2 == 0) m /= 2;
  const int f = n / m;
  // The inside's box, fine cells.
  int lo[3] = {n, n, n}, hi[3] = {-1, -1, -1};
  const int wpc = fine.words_per_column();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int w = 0; w < wpc; ++w) {
        const uint64_t bits = fine.bits[(size_t(i) * size_t(n) + size_t(j)) * size_t(wpc) + size_t(w)];
        if (!bits) continue;
        lo[0] = std::min(lo[0], i), hi[0] = std::max(hi[0], i);
        lo[1] = std::min(lo[1], j), hi[1] = std::max(hi[1], j);
        lo[2] = std::min(lo[2], w * 64 + __builtin_ctzll(bits));
        hi[2] = std::max(hi[2], w * 64 + 63 - __builtin_clzll(bits));
      }
  if (hi[0] < 0) return {};
  const double cell = 64.0 / double(m);  // canonical voxels per cell of the SDF
  const int mc = int(std::ceil(o.margin_voxels / cell));
  int c0[3], dims[3];
  for (int a = 0; a < 3; ++a) {
    c0[a] = lo[a] / f - mc;
    dims[a] = hi[a] / f - lo[a] / f + 1 + 2 * mc;
  }
  Grid3u8 inside(dims[0], dims[1], dims[2], 0);
  const int need = (f * f * f + 1) / 2;  // at least half the fine cells of a coarse one
  for (int i = 0; i < dims[0]; ++i)
    for (int j = 0; j < dims[1]; ++j)
      for (int k = 0; k < dims[2]; ++k) {
        const int ci = c0[0] + i, cj = c0[1] + j, ck = c0[2] + k;
        if (ci < 0 || cj < 0 || ck < 0 || ci >= m || cj >= m || ck >= m) continue;
        int count = 0;
        for (int a = 0; a < f; ++a)
          for (int b = 0; b < f; ++b)
            for (int e = 0; e < f; ++e) count += fine.at(ci * f + a, cj * f + b, ck * f + e) ? 1 : 0;
        if (count >= need) inside(i, j, k) = 1;
      }
  const double spacing = cell * t.scale;
  inside.set_spacing(spacing);
  inside.set_origin(t.to_world(Vec3d{c0[0] * cell, c0[1] * cell, c0[2] * cell}));
  return signed_distance_from_occupancy(inside);
}

std::shared_ptr<const DeviationTarget> grid_deviation_target(const Grid3f& sdf) {
  auto out = std::make_shared<DeviationTarget>();
  out->source = DeviationSource::Grid64;
  out->sdf = sdf;
  out->display = sdf;
  char buf[96];
  std::snprintf(buf, sizeof buf, "against the %dx%dx%d grid", sdf.nx(), sdf.ny(), sdf.nz());
  out->label = buf;
  return out;
}

std::shared_ptr<const DeviationTarget> make_deviation_target(const Model& model, const DeviationTargetOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!model.fine || model.fine->empty() || !model.canonical) return grid_deviation_target(model.sdf);
  Grid3f sdf = fine_signed_distance(*model.fine, model.canonical->transform, o);
  if (sdf.empty()) return grid_deviation_target(model.sdf);
  auto out = std::make_shared<DeviationTarget>();
  int m = model.fine->n;
  while (m > std::max(64, o.max_resolution) && m % 2 == 0) m /= 2;
  out->resolution = m;
  char buf[128];
  if (model.aligned_mesh && !model.aligned_mesh->triangles.empty()) {
    out->source = DeviationSource::Mesh;
    out->mesh = model.aligned_mesh;
    out->bvh = TriangleBvh(*out->mesh);
    out->sign_band = 2.0 * sdf.spacing().x;
    std::snprintf(buf, sizeof buf, "exact distance to the mesh (%zu triangles)", out->mesh->triangles.size());
  } else {
    out->source = DeviationSource::FineSdf;
    std::snprintf(buf, sizeof buf, "against the %d³ fine SDF", m);
  }
  out->label = buf;
  out->sdf = std::move(sdf);
  out->display = display_grid(out->sdf);
  out->build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace prismcad
