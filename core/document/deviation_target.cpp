#include "core/document/deviation_target.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <unordered_map>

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

bool DeviationTarget::fine_inside(const Vec3d& p) const {
  if (!fine || fine->empty()) return false;
  const Vec3d c = canonical_to_world.to_canonical(p) / fine->cell();
  const double f[3] = {std::floor(c.x), std::floor(c.y), std::floor(c.z)};
  for (double v : f)
    if (!(v >= 0 && v < fine->n)) return false;
  return fine->at(int(f[0]), int(f[1]), int(f[2]));
}

double DeviationTarget::distance(const Vec3d& p) const {
  if (source != DeviationSource::Mesh || bvh.empty()) return sample_extrapolated(sdf, p);
  const TriangleBvh::Closest c = bvh.closest(p, std::numeric_limits<double>::infinity());
  const double d = std::sqrt(c.distance2);
  if (!(d > 0) || c.triangle < 0) return 0.0;
  // The sign: inside a face's region, that face's side (its outward orientation checked against the
  // fine input); far from the surface, the fine input's cell; else the generalized winding number.
  const auto& t = mesh->triangles[size_t(c.triangle)];
  const Vec3d a = mesh->vertices[size_t(t[0])], b = mesh->vertices[size_t(t[1])], e = mesh->vertices[size_t(t[2])];
  const Vec3d n = cross(b - a, e - a);
  const double n2 = dot(n, n);
  const int o = orientation.empty() ? 0 : orientation[size_t(c.triangle)];
  if (o != 0 && n2 > 0) {
    // Barycentric coordinates of the nearest point: all clearly positive = the face's interior.
    const Vec3d q = c.point;
    const double u = dot(cross(b - q, e - q), n) / n2, v = dot(cross(e - q, a - q), n) / n2, w = 1.0 - u - v;
    if (std::min({u, v, w}) > 1e-6) return dot(p - q, n) * o > 0 ? d : -d;
  }
  bool inside;
  if (d > far_band) inside = fine_inside(p);
  else inside = bvh.winding_number(p) > 0.5;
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

TriMesh subdivide_edges(const TriMesh& mesh, double max_edge, size_t max_triangles) {
  TriMesh cur = mesh;
  if (!(max_edge > 0)) return cur;
  const double l2 = max_edge * max_edge;
  for (int pass = 0; pass < 32; ++pass) {
    // Per edge (unordered vertex pair): its midpoint's index when it is split.
    std::unordered_map<uint64_t, int> mid;
    auto key = [](int a, int b) { return a < b ? (uint64_t(uint32_t(a)) << 32) | uint32_t(b) : (uint64_t(uint32_t(b)) << 32) | uint32_t(a); };
    TriMesh next;
    next.vertices = cur.vertices;
    auto split = [&](int a, int b) -> int {
      const Vec3d e = cur.vertices[size_t(a)] - cur.vertices[size_t(b)];
      if (dot(e, e) <= l2) return -1;
      auto [it, fresh] = mid.try_emplace(key(a, b), int(next.vertices.size()));
      if (fresh) next.vertices.push_back((cur.vertices[size_t(a)] + cur.vertices[size_t(b)]) * 0.5);
      return it->second;
    };
    bool any = false;
    for (const auto& t : cur.triangles) {
      const int v[3] = {t[0], t[1], t[2]};
      const int m[3] = {split(v[0], v[1]), split(v[1], v[2]), split(v[2], v[0])};  // m[i]: on edge v[i] v[i+1]
      const int n = (m[0] >= 0) + (m[1] >= 0) + (m[2] >= 0);
      any = any || n > 0;
      if (n == 0) {
        next.triangles.push_back(t);
      } else if (n == 3) {
        next.triangles.push_back({v[0], m[0], m[2]});
        next.triangles.push_back({m[0], v[1], m[1]});
        next.triangles.push_back({m[2], m[1], v[2]});
        next.triangles.push_back({m[0], m[1], m[2]});
      } else if (n == 1) {
        const int i = m[0] >= 0 ? 0 : m[1] >= 0 ? 1 : 2;  // edge v[i] v[i+1] split
        const int a = v[i], b = v[(i + 1) % 3], c = v[(i + 2) % 3];
        next.triangles.push_back({a, m[i], c});
        next.triangles.push_back({m[i], b, c});
      } else {
        const int i = m[0] < 0 ? 0 : m[1] < 0 ? 1 : 2;  // edge v[i] v[i+1] kept
        const int a = v[i], b = v[(i + 1) % 3], c = v[(i + 2) % 3];
        const int mb = m[(i + 1) % 3], mc = m[(i + 2) % 3];  // on b c and on c a
        next.triangles.push_back({mc, mb, c});
        next.triangles.push_back({a, b, mb});
        next.triangles.push_back({a, mb, mc});
      }
    }
    if (!any) break;
    if (next.triangles.size() > max_triangles) break;
    cur = std::move(next);
  }
  return cur;
}

std::shared_ptr<const DeviationTarget> grid_deviation_target(const Grid3f& sdf) {
  auto out = std::make_shared<DeviationTarget>();
  out->source = DeviationSource::Grid64;
  out->sdf = sdf;
  out->display = sdf;
  char buf[96];
  std::snprintf(buf, sizeof buf, "the %dx%dx%d grid", sdf.nx(), sdf.ny(), sdf.nz());
  out->label = buf;
  return out;
}

std::shared_ptr<const DeviationTarget> make_deviation_target(const Model& model, const DeviationTargetOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!model.fine || model.fine->empty() || !model.canonical) return grid_deviation_target(model.sdf);
  // A grid of at most 64³ has nothing finer to say: its fine input is the trilinear inside of that grid,
  // whose zero level set rounds every convex corner by about a voxel (measured on the bundled angle: a
  // CAD corner on the part's corner 0.83 from that surface, 0.55 by the grid's own values).
  const Grid3f& g = model.sdf;
  if (model.kind == InputKind::VoxelGrid && g.nx() <= 64 && g.ny() <= 64 && g.nz() <= 64) return grid_deviation_target(g);
  auto out = std::make_shared<DeviationTarget>();
  int m = model.fine->n;
  while (m > std::max(64, o.max_resolution) && m % 2 == 0) m /= 2;
  out->resolution = m;
  char buf[128];
  if (model.aligned_mesh && !model.aligned_mesh->triangles.empty()) {
    out->source = DeviationSource::Mesh;
    out->mesh = model.aligned_mesh;
    out->bvh = TriangleBvh(*out->mesh);
    out->fine = model.fine;
    out->canonical_to_world = model.canonical->transform;
    const double cell = model.fine->cell() * model.canonical->transform.scale;  // world
    out->far_band = 1.75 * cell;  // beyond a cell's diagonal the cell holding p is on p's side
    out->max_edge = 2.0 * model.canonical->transform.scale;  // two canonical voxels
    // Each triangle's outward side: the fine input's cells 1.5 cells out along its normal and in.
    const TriMesh& m = *out->mesh;
    out->orientation.assign(m.triangles.size(), 0);
    for (size_t i = 0; i < m.triangles.size(); ++i) {
      const auto& t = m.triangles[i];
      const Vec3d a = m.vertices[size_t(t[0])], b = m.vertices[size_t(t[1])], e = m.vertices[size_t(t[2])];
      const Vec3d n = cross(b - a, e - a);
      if (!(dot(n, n) > 0)) continue;
      const Vec3d c = (a + b + e) / 3.0, step = normalized(n) * (1.5 * cell);
      const bool out_side = out->fine_inside(c + step), in_side = out->fine_inside(c - step);
      if (!out_side && in_side) out->orientation[i] = 1;
      else if (out_side && !in_side) out->orientation[i] = -1;  // wound the other way
    }
    std::snprintf(buf, sizeof buf, "exact distance to the mesh (%zu triangles)", out->mesh->triangles.size());
    out->label = buf;
    out->build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }
  Grid3f sdf = fine_signed_distance(*model.fine, model.canonical->transform, o);
  if (sdf.empty()) return grid_deviation_target(model.sdf);
  out->source = DeviationSource::FineSdf;
  std::snprintf(buf, sizeof buf, "the %d³ fine SDF", m);
  out->label = buf;
  out->sdf = std::move(sdf);
  out->display = display_grid(out->sdf);
  out->build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace prismcad
