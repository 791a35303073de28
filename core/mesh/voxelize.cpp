// Mesh -> signed distance voxelization: BVH distance, three-axis ray parity with watertight tests,
// winding number fallback. See voxelize.h.

#include "core/mesh/voxelize.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>

#include "core/mesh/scanline_crossings.h"
#include "core/mesh/triangle_bvh.h"

namespace prismcad {

Expected<VoxelFrame> frame_from_bounds(const Box3d& b, int res, bool cubic) {
  if (res < 2 || res > 1024) return Error(ErrorKind::InvalidValue, "voxelize: resolution " + std::to_string(res) + " outside [2, 1024]");
  if (b.empty()) return Error(ErrorKind::InvalidValue, "voxelize: bounds are empty (min > max)");
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(b.lo[a]) || !std::isfinite(b.hi[a])) return Error(ErrorKind::InvalidValue, "voxelize: bounds are not finite");
  const Vec3d s = b.size();
  VoxelFrame f;
  f.dims = {res, res, res};
  if (cubic) {
    const double side = std::max({s.x, s.y, s.z});
    if (!(side > 0)) return Error(ErrorKind::InvalidValue, "voxelize: bounds have zero size");
    const double h = side / res;
    f.spacing = {h, h, h};
    f.origin = b.center() - Vec3d(h, h, h) * (res * 0.5);
  } else {
    for (int a = 0; a < 3; ++a)
      if (!(s[a] > 0))
        return Error(ErrorKind::InvalidValue, std::string("voxelize: bounds have zero extent along ") + "xyz"[a] +
                                                  " (use cubic voxels or widen the box)");
    f.spacing = {s.x / res, s.y / res, s.z / res};
    f.origin = b.lo;
  }
  return f;
}

Expected<CanonicalFrame> canonical_frame(const Box3d& b, int res, double margin) {
  if (res < 2 || res > 1024) return Error(ErrorKind::InvalidValue, "canonical frame: resolution " + std::to_string(res) + " outside [2, 1024]");
  if (!(margin >= 0) || 2 * margin >= res) return Error(ErrorKind::InvalidValue, "canonical frame: margin " + std::to_string(margin) + " too large for resolution " + std::to_string(res));
  if (b.empty()) return Error(ErrorKind::InvalidValue, "canonical frame: the part's bounding box is empty");
  const Vec3d s = b.size();
  const double longest = std::max({s.x, s.y, s.z});
  if (!(longest > 0) || !std::isfinite(longest)) return Error(ErrorKind::InvalidValue, "canonical frame: the part has zero or non-finite size");
  CanonicalFrame c;
  c.transform.scale = longest / (res - 2 * margin);
  c.transform.offset = b.center() - Vec3d(1, 1, 1) * (c.transform.scale * res * 0.5);
  c.world.dims = {res, res, res};
  c.world.origin = c.transform.offset;
  c.world.spacing = {c.transform.scale, c.transform.scale, c.transform.scale};
  return c;
}

namespace {

/// Edge adjacency: for triangle t, the (up to) three triangles sharing an edge with it, by vertex
/// position (so unwelded meshes work too); -1 where none.
std::vector<std::array<int, 3>> edge_adjacency(const TriMesh& m) {
  // Canonical vertex ids by exact position (weld_vertices would drop degenerate triangles and shift
  // indices, so do the position map here).
  std::vector<int> canon(m.vertices.size());
  {
    std::vector<int> order(m.vertices.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = int(i);
    auto less = [&](int a, int b) {
      const Vec3d &p = m.vertices[a], &q = m.vertices[b];
      return p.x != q.x ? p.x < q.x : p.y != q.y ? p.y < q.y : p.z < q.z;
    };
    std::sort(order.begin(), order.end(), less);
    for (size_t i = 0; i < order.size(); ++i)
      canon[order[i]] = (i > 0 && !less(order[i - 1], order[i])) ? canon[order[i - 1]] : order[i];
  }
  struct E { uint64_t key; int tri; int slot; };
  std::vector<E> edges;
  edges.reserve(m.triangles.size() * 3);
  for (size_t t = 0; t < m.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c) {
      uint32_t a = uint32_t(canon[m.triangles[t][c]]), b = uint32_t(canon[m.triangles[t][(c + 1) % 3]]);
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      edges.push_back({uint64_t(a) << 32 | b, int(t), c});
    }
  std::sort(edges.begin(), edges.end(), [](const E& x, const E& y) { return x.key < y.key; });
  std::vector<std::array<int, 3>> adj(m.triangles.size(), {-1, -1, -1});
  for (size_t i = 0; i + 1 < edges.size();) {
    size_t j = i + 1;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    if (j - i == 2) {  // manifold edge; non-manifold ones are left out (the sweep still covers them)
      adj[edges[i].tri][edges[i].slot] = edges[i + 1].tri;
      adj[edges[i + 1].tri][edges[i + 1].slot] = edges[i].tri;
    }
    i = j;
  }
  return adj;
}

template <typename Fn>
void parallel_for(int n, int threads, Fn fn) {
  if (threads <= 1 || n < 2) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&]() {
      for (int i = next.fetch_add(1); i < n; i = next.fetch_add(1)) fn(i);
    });
  for (auto& th : pool) th.join();
}

/// Fast sweeping of nearest triangles (after Bridson's makelevelset3): eight directional sweeps in
/// which each voxel outside the exact band tries the nearest triangles of its seven already-visited
/// neighbours (exact point-triangle distance) and keeps the closest. Band voxels (nearest >= 0 before
/// the sweep) are exact and stay fixed. The eight sweeps run independently from the band (split over
/// `threads`) and are merged by taking the closest: the segment from a voxel to its nearest surface
/// point is monotone in every coordinate, so one of the eight octant sweeps follows it. The result is
/// the distance to a real triangle, so it is never below the true distance.
void sweep_nearest(const TriMesh& m, Grid3f& g, std::vector<int>& nearest, int threads) {
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const size_t n = g.size();
  std::vector<std::array<Vec3d, 3>> tri(m.triangles.size());
  for (size_t t = 0; t < tri.size(); ++t)
    for (int c = 0; c < 3; ++c) tri[t][c] = m.vertices[m.triangles[t][c]];
  const int dirs[8][3] = {{1, 1, 1}, {-1, -1, -1}, {1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {-1, 1, -1}, {1, -1, -1}, {-1, 1, 1}};
  const int workers = std::max(1, std::min(threads, 8));
  struct Local { std::vector<int> id; std::vector<float> d; };
  std::vector<Local> local(static_cast<size_t>(workers));
  const std::vector<int> band_id = nearest;
  parallel_for(workers, workers, [&](int w) {
    Local& L = local[size_t(w)];
    L.id = band_id;
    L.d.assign(g.values().begin(), g.values().end());
    for (int di = w; di < 8; di += workers) {
      const auto& d = dirs[di];
      const int i0 = d[0] > 0 ? 0 : nx - 1, i1 = d[0] > 0 ? nx : -1;
      const int j0 = d[1] > 0 ? 0 : ny - 1, j1 = d[1] > 0 ? ny : -1;
      const int k0 = d[2] > 0 ? 0 : nz - 1, k1 = d[2] > 0 ? nz : -1;
      const ptrdiff_t si = ptrdiff_t(ny) * nz * d[0], sj = ptrdiff_t(nz) * d[1], sk = d[2];
      for (int i = i0; i != i1; i += d[0]) {
        const bool oi = i != i0;
        for (int j = j0; j != j1; j += d[1]) {
          const bool oj = j != j0;
          for (int k = k0; k != k1; k += d[2]) {
            const size_t at = g.index(i, j, k);
            if (band_id[at] >= 0) continue;
            const bool ok = k != k0;
            int cand[7];
            int nc = 0;
            const int* id = L.id.data();
            if (oi) cand[nc++] = id[at - si];
            if (oj) cand[nc++] = id[at - sj];
            if (ok) cand[nc++] = id[at - sk];
            if (oi && oj) cand[nc++] = id[at - si - sj];
            if (oi && ok) cand[nc++] = id[at - si - sk];
            if (oj && ok) cand[nc++] = id[at - sj - sk];
            if (oi && oj && ok) cand[nc++] = id[at - si - sj - sk];
            int cur = id[at];
            double best2 = cur >= 0 ? double(L.d[at]) * double(L.d[at]) : std::numeric_limits<double>::infinity();
            const Vec3d q = g.voxel_center(i, j, k);
            bool changed = false;
            for (int c = 0; c < nc; ++c) {
              const int t = cand[c];
              if (t < 0 || t == cur) continue;
              bool seen = false;
              for (int e = 0; e < c; ++e) seen |= cand[e] == t;
              if (seen) continue;
              const double dd = point_triangle_distance2(q, tri[t][0], tri[t][1], tri[t][2], nullptr);
              if (dd < best2) { best2 = dd; cur = t; changed = true; }
            }
            if (changed) {
              L.id[at] = cur;
              L.d[at] = float(std::sqrt(best2));
            }
          }
        }
      }
    }
  });
  for (size_t at = 0; at < n; ++at) {
    if (band_id[at] >= 0) continue;
    for (const Local& L : local)
      if (L.id[at] >= 0 && (nearest[at] < 0 || L.d[at] < g[at])) {
        nearest[at] = L.id[at];
        g[at] = L.d[at];
      }
  }
}

}  // namespace

Expected<VoxelizeResult> voxelize(const TriMesh& input, const VoxelFrame& f, const VoxelizeOptions& opts) {
  if (input.triangles.empty()) return Error(ErrorKind::InvalidValue, "voxelize: the mesh has no triangles");
  const int nvtx = int(input.vertices.size());
  for (size_t t = 0; t < input.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c)
      if (input.triangles[t][c] < 0 || input.triangles[t][c] >= nvtx)
        return Error(ErrorKind::InvalidValue, "voxelize: triangle " + std::to_string(t) + " has an index out of range");
  for (const Vec3d& p : input.vertices)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      return Error(ErrorKind::InvalidValue, "voxelize: the mesh has a NaN or infinite coordinate");
  for (int a = 0; a < 3; ++a) {
    if (f.dims[a] < 1 || f.dims[a] > 4096) return Error(ErrorKind::InvalidValue, "voxelize: grid dims must be in [1, 4096]");
    if (!(f.spacing[a] > 0) || !std::isfinite(f.spacing[a]) || !std::isfinite(f.origin[a]))
      return Error(ErrorKind::InvalidValue, "voxelize: grid spacing must be positive and finite");
  }
  const int nx = f.dims[0], ny = f.dims[1], nz = f.dims[2];
  VoxelizeResult res;
  // A triangle written twice (same corners, same orientation) would cancel itself in the ray parity:
  // keep the first copy only.
  TriMesh deduplicated;
  const std::vector<size_t> repeats = duplicate_triangles(input);
  res.duplicate_triangles = repeats.size();
  if (!repeats.empty()) {
    deduplicated = input;
    remove_triangles(deduplicated, repeats);
  }
  const TriMesh& mesh = repeats.empty() ? input : deduplicated;
  {
    TriMesh welded = mesh;
    weld_vertices(welded, 0.0);  // also drops triangles whose corners coincide: count those
    res.edges = edge_report(welded);
    res.edges.degenerate_triangles += mesh.triangles.size() - welded.triangles.size();
  }
  res.sdf = Grid3f(nx, ny, nz);
  res.sdf.set_origin(f.origin);
  res.sdf.set_spacing(f.spacing);
  Grid3f& g = res.sdf;
  const unsigned hw = std::thread::hardware_concurrency();
  const int threads = opts.threads > 0 ? opts.threads : int(hw ? hw : 1);
  auto cancelled = [&]() { return opts.progress && opts.progress->cancelled(); };

  // 1. Unsigned distance. Within the exact band: BVH queries bounded by the band (cheap: only nearby
  // triangles are visited). Beyond it: nearest triangles transported from neighbours by fast sweeping.
  TriangleBvhOptions bo;
  bo.leaf_size = opts.bvh_leaf_size;
  bo.winding_beta = opts.winding_beta;
  const TriangleBvh bvh(mesh, bo);
  const double hmax = std::max({f.spacing.x, f.spacing.y, f.spacing.z});
  const double diag = norm(Vec3d(nx * f.spacing.x, ny * f.spacing.y, nz * f.spacing.z));
  const double band = opts.exact_band_voxels * hmax;
  const bool all_exact = !(band < diag + norm(mesh_bounds(mesh).size()));  // also true for inf / NaN
  const double inf = std::numeric_limits<double>::infinity();
  const double band2 = all_exact ? inf : band * band;
  const double hz = f.spacing.z;
  std::vector<int> nearest(g.size(), -1);
  // Voxels that may lie within the band: those within `band` of some BVH leaf box. The others need
  // no query at all.
  std::vector<uint8_t> near_mask;
  if (!all_exact) {
    near_mask.assign(g.size(), 0);
    for (const Box3d& lb : bvh.leaf_bounds()) {
      int lo[3], hi[3];
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::max(0, int(std::floor((lb.lo[a] - band - f.origin[a]) / f.spacing[a] - 0.5)));
        hi[a] = std::min(f.dims[a] - 1, int(std::ceil((lb.hi[a] + band - f.origin[a]) / f.spacing[a] - 0.5)));
      }
      if (lo[0] > hi[0] || lo[1] > hi[1] || lo[2] > hi[2]) continue;
      for (int i = lo[0]; i <= hi[0]; ++i)
        for (int j = lo[1]; j <= hi[1]; ++j) std::memset(&near_mask[g.index(i, j, lo[2])], 1, size_t(hi[2] - lo[2] + 1));
    }
  }
  std::atomic<int> done{0};
  parallel_for(nx, threads, [&](int i) {
    if (cancelled()) return;
    for (int j = 0; j < ny; ++j) {
      int hint = -1;
      double prev = inf;
      for (int k = 0; k < nz; ++k) {
        const size_t at = g.index(i, j, k);
        if (!all_exact && !near_mask[at]) {
          prev = inf;
          g[at] = std::numeric_limits<float>::infinity();
          continue;
        }
        const Vec3d q = g.voxel_center(i, j, k);
        // Lipschitz bound from the previous sample along z (slightly padded for rounding).
        const double b = prev + hz;
        const double bound2 = std::min(band2, std::isfinite(b) ? b * b * (1 + 1e-9) + 1e-300 : inf);
        TriangleBvh::Closest c = bvh.closest(q, bound2, hint);
        if (c.triangle < 0 && bound2 < band2) c = bvh.closest(q, band2, -1);
        if (c.triangle >= 0) {
          prev = std::sqrt(c.distance2);
          hint = c.triangle;
          nearest[at] = c.triangle;
          g[at] = float(prev);
        } else {
          prev = inf;
          g[at] = std::numeric_limits<float>::infinity();
        }
      }
    }
    int d = done.fetch_add(1) + 1;
    if (opts.progress && (d % 8 == 0 || d == nx)) opts.progress->report(0.7 * d / nx, "voxelize: distance");
  });
  if (cancelled()) return Error(ErrorKind::Cancelled, "voxelize: cancelled");
  if (!all_exact) {
    sweep_nearest(mesh, g, nearest, threads);
    // Local refinement: walk from each transported nearest triangle to edge-adjacent triangles while
    // that gets closer (the sweep misses a nearest triangle whose far-field region is thinner than a
    // voxel; it is then almost always adjacent to the one found).
    const std::vector<std::array<int, 3>> adj = edge_adjacency(mesh);
    parallel_for(nx, threads, [&](int i) {
      for (int j = 0; j < ny; ++j)
        for (int k = 0; k < nz; ++k) {
          const size_t at = g.index(i, j, k);
          int cur = nearest[at];
          if (cur < 0 || double(g[at]) <= band) continue;
          const Vec3d q = g.voxel_center(i, j, k);
          double best = g[at];
          for (int step = 0; step < 32; ++step) {
            int next = -1;
            for (int n : adj[cur]) {
              if (n < 0) continue;
              const auto& ix = mesh.triangles[n];
              const double d = std::sqrt(point_triangle_distance2(q, mesh.vertices[ix[0]], mesh.vertices[ix[1]], mesh.vertices[ix[2]], nullptr));
              if (d < best) { best = d; next = n; }
            }
            if (next < 0) break;
            cur = next;
          }
          nearest[at] = cur;
          g[at] = float(best);
        }
    });
    // Voxels no sweep reached (no band voxel at all: the mesh lies far outside the grid): exact queries.
    for (size_t at = 0; at < g.size(); ++at)
      if (nearest[at] < 0) {
        const int k = int(at % nz), j = int((at / nz) % ny), i = int(at / (size_t(nz) * ny));
        TriangleBvh::Closest c = bvh.closest(g.voxel_center(i, j, k), inf, at > 0 ? nearest[at - 1] : -1);
        nearest[at] = c.triangle;
        g[at] = float(std::sqrt(c.distance2));
      }
  }
  if (opts.progress) opts.progress->report(0.8, "voxelize: distance");

  // 2. Inside votes from scanlines along each axis.
  std::vector<uint8_t> vin(g.size(), 0), vout(g.size(), 0);
  std::vector<std::vector<double>> cols;
  for (int axis = 0; axis < 3; ++axis) {
    detail::scanline_crossings(mesh, f, axis, cols);
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const int nu = f.dims[u], nv = f.dims[v], na = f.dims[axis];
    for (int iu = 0; iu < nu; ++iu)
      for (int iv = 0; iv < nv; ++iv) {
        std::vector<double>& xs = cols[size_t(iu) * nv + iv];
        if (xs.size() % 2 == 1) { ++res.odd_scanlines; continue; }  // passed through a hole: abstain
        std::sort(xs.begin(), xs.end());
        size_t p = 0;
        int idx[3];
        idx[u] = iu;
        idx[v] = iv;
        for (int ia = 0; ia < na; ++ia) {
          idx[axis] = ia;
          const double x = f.origin[axis] + (ia + 0.5) * f.spacing[axis];
          while (p < xs.size() && xs[p] < x) ++p;
          const size_t at = g.index(idx[0], idx[1], idx[2]);
          if (p % 2 == 1) ++vin[at]; else ++vout[at];
        }
      }
    if (opts.progress) opts.progress->report(0.8 + 0.05 * (axis + 1), "voxelize: inside test");
    if (cancelled()) return Error(ErrorKind::Cancelled, "voxelize: cancelled");
  }

  // 3. Decide; ambiguous voxels by winding number.
  std::vector<size_t> ambiguous;
  for (size_t at = 0; at < g.size(); ++at) {
    const int a = vin[at], b = vout[at];
    if (a + b >= 2 && a != b) {
      if (a > b) g[at] = -g[at];
    } else {
      ambiguous.push_back(at);
    }
  }
  if (!ambiguous.empty()) {
    if (opts.winding_fallback) {
      parallel_for(int((ambiguous.size() + 255) / 256), threads, [&](int chunk) {
        const size_t end = std::min(ambiguous.size(), size_t(chunk + 1) * 256);
        for (size_t n = size_t(chunk) * 256; n < end; ++n) {
          const size_t at = ambiguous[n];
          const int k = int(at % nz), j = int((at / nz) % ny), i = int(at / (size_t(nz) * ny));
          if (bvh.winding_number(g.voxel_center(i, j, k)) > 0.5) g[at] = -g[at];
        }
      });
    } else {
      for (size_t at : ambiguous)
        if (vin[at] > vout[at]) g[at] = -g[at];
    }
    res.winding_voxels = opts.winding_fallback ? ambiguous.size() : 0;
  }

  for (size_t at = 0; at < g.size(); ++at) res.inside_voxels += g[at] < 0;

  // Say what is wrong with the mesh, and what that means for the inside.
  const EdgeReport& e = res.edges;
  if (e.boundary_edges > 0)
    res.warnings.push_back("mesh is not closed: " + std::to_string(e.boundary_edges) +
                           " boundary edges (holes, cracks or unwelded seams): inside/outside may be approximate");
  if (e.non_manifold_edges > 0)
    res.warnings.push_back(
        std::to_string(e.non_manifold_edges) +
        " non-manifold edges (used by more than two triangles, e.g. solids touching along an edge)" +
        (e.odd_non_manifold_edges == 0
             ? std::string(": each is used by an even number of triangles, so the inside is still well defined there")
             : ": " + std::to_string(e.odd_non_manifold_edges) +
                   " of them by an odd number of triangles (a surface ends there): inside/outside may be approximate"));
  if (e.misoriented_edges > 0)
    res.warnings.push_back(
        std::to_string(e.misoriented_edges) +
        " edges join triangles of opposite orientation (some triangles are flipped): " +
        (res.winding_voxels == 0
             ? std::string("the inside comes from ray parity, which orientation does not affect, so it is unaffected; "
                           "the mesh's signed volume is not meaningful")
             : std::string("voxels decided by winding number (below) depend on orientation and may be wrong")));
  if (res.duplicate_triangles > 0)
    res.warnings.push_back(std::to_string(res.duplicate_triangles) +
                           " triangles repeat another triangle (same corners, same orientation; e.g. a surface or body "
                           "written twice) and were ignored");
  if (e.degenerate_triangles > 0)
    res.warnings.push_back(std::to_string(e.degenerate_triangles) + " degenerate triangles (a repeated corner; they cover no area)");
  if (res.odd_scanlines > 0)
    res.warnings.push_back(std::to_string(res.odd_scanlines) + " scanlines crossed the surface an odd number of times (holes)");
  if (res.winding_voxels > 0)
    res.warnings.push_back(std::to_string(res.winding_voxels) + " voxels had no clear ray majority and were decided by winding number");
  if (res.inside_voxels == 0) res.warnings.push_back("no voxel is inside the mesh");
  if (opts.progress) opts.progress->report(1.0, "voxelize: done");
  return res;
}

Expected<VoxelizeResult> voxelize_in_bounds(const TriMesh& mesh, const Box3d& bounds, int r, bool cubic,
                                            const VoxelizeOptions& opts) {
  Expected<VoxelFrame> f = frame_from_bounds(bounds, r, cubic);
  if (!f) return f.error();
  return voxelize(mesh, *f, opts);
}

Expected<VoxelizeResult> voxelize_canonical(const TriMesh& mesh, int r, double margin, const VoxelizeOptions& opts) {
  if (mesh.triangles.empty()) return Error(ErrorKind::InvalidValue, "voxelize: the mesh has no triangles");
  Expected<CanonicalFrame> c = canonical_frame(mesh_bounds(mesh), r, margin);
  if (!c) return c.error();
  Expected<VoxelizeResult> res = voxelize(mesh, c->world, opts);
  if (!res) return res;
  // World units -> voxel units, frame -> canonical (origin 0, spacing 1).
  const float inv = float(1.0 / c->transform.scale);
  for (float& v : res->sdf.values()) v *= inv;
  res->sdf.set_origin({0, 0, 0});
  res->sdf.set_spacing(1.0);
  res->transform = c->transform;
  return res;
}

}  // namespace prismcad
