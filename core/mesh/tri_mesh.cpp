#include "core/mesh/tri_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <unordered_map>

namespace prismcad {

Box3d mesh_bounds(const TriMesh& mesh, bool used_only) {
  Box3d b;
  if (!used_only) {
    for (const Vec3d& v : mesh.vertices) b.add(v);
    return b;
  }
  const int n = static_cast<int>(mesh.vertices.size());
  for (const auto& t : mesh.triangles)
    for (int c = 0; c < 3; ++c)
      if (t[c] >= 0 && t[c] < n) b.add(mesh.vertices[t[c]]);
  return b;
}

double surface_area(const TriMesh& mesh) {
  double a = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3d& p = mesh.vertices[t[0]];
    a += 0.5 * norm(cross(mesh.vertices[t[1]] - p, mesh.vertices[t[2]] - p));
  }
  return a;
}

double signed_volume(const TriMesh& mesh) {
  // Relative to the bounds centre to limit cancellation for meshes far from the origin.
  const Vec3d c = mesh.triangles.empty() ? Vec3d{} : mesh_bounds(mesh).center();
  double v = 0;
  for (const auto& t : mesh.triangles) {
    Vec3d a = mesh.vertices[t[0]] - c, b = mesh.vertices[t[1]] - c, d = mesh.vertices[t[2]] - c;
    v += dot(a, cross(b, d));
  }
  return v / 6.0;
}

std::string EdgeReport::summary() const {
  return std::to_string(edges) + " edges, " + std::to_string(boundary_edges) + " boundary, " +
         std::to_string(non_manifold_edges) + " non-manifold, " + std::to_string(misoriented_edges) +
         " inconsistently oriented, " + std::to_string(degenerate_triangles) + " degenerate triangles";
}

EdgeReport edge_report(const TriMesh& mesh) {
  EdgeReport r;
  // Key: (min, max) vertex pair. Value: count of uses in each direction.
  struct Uses { int forward = 0, backward = 0; };
  std::unordered_map<uint64_t, Uses> edges;
  edges.reserve(mesh.triangles.size() * 2);
  for (const auto& t : mesh.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) { ++r.degenerate_triangles; continue; }
    for (int c = 0; c < 3; ++c) {
      uint32_t a = static_cast<uint32_t>(t[c]), b = static_cast<uint32_t>(t[(c + 1) % 3]);
      bool fwd = a < b;
      uint64_t key = fwd ? (uint64_t(a) << 32 | b) : (uint64_t(b) << 32 | a);
      Uses& u = edges[key];
      (fwd ? u.forward : u.backward)++;
    }
  }
  r.edges = edges.size();
  for (const auto& kv : edges) {
    int n = kv.second.forward + kv.second.backward;
    if (n == 1) ++r.boundary_edges;
    else if (n > 2) {
      ++r.non_manifold_edges;
      if (n % 2 == 1) ++r.odd_non_manifold_edges;
    }
    else if (kv.second.forward != 1) ++r.misoriented_edges;
  }
  return r;
}

namespace {
struct CellKey {
  int64_t x, y, z;
  bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellHash {
  size_t operator()(const CellKey& k) const {
    uint64_t h = uint64_t(k.x) * 0x9E3779B97F4A7C15ull;
    h ^= uint64_t(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= uint64_t(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<size_t>(h);
  }
};
inline double canon_zero(double v) { return v == 0.0 ? 0.0 : v; }  // -0 and +0 weld together
}  // namespace

size_t weld_vertices(TriMesh& mesh, double tolerance) {
  const size_t n = mesh.vertices.size();
  std::vector<int> remap(n, -1);
  std::vector<Vec3d> kept;
  kept.reserve(n);
  std::vector<char> used(n, 0);
  for (const auto& t : mesh.triangles)
    for (int c = 0; c < 3; ++c)
      if (t[c] >= 0 && size_t(t[c]) < n) used[t[c]] = 1;

  if (tolerance <= 0) {
    std::unordered_map<CellKey, int, CellHash> exact;
    exact.reserve(n);
    for (size_t i = 0; i < n; ++i) {
      if (!used[i]) continue;
      const Vec3d& v = mesh.vertices[i];
      CellKey key;
      double xs[3] = {canon_zero(v.x), canon_zero(v.y), canon_zero(v.z)};
      static_assert(sizeof(double) == sizeof(int64_t), "double size");
      std::memcpy(&key.x, &xs[0], 8);
      std::memcpy(&key.y, &xs[1], 8);
      std::memcpy(&key.z, &xs[2], 8);
      auto it = exact.find(key);
      if (it != exact.end()) { remap[i] = it->second; continue; }
      remap[i] = static_cast<int>(kept.size());
      exact.emplace(key, remap[i]);
      kept.push_back(v);
    }
  } else {
    // Grid hashing with cell = tolerance: a match lies in the 27 neighbouring cells. First come wins,
    // so chains of near points do not drift.
    std::unordered_map<CellKey, std::vector<int>, CellHash> cells;
    cells.reserve(n);
    const double inv = 1.0 / tolerance, tol2 = tolerance * tolerance;
    for (size_t i = 0; i < n; ++i) {
      if (!used[i]) continue;
      const Vec3d& v = mesh.vertices[i];
      CellKey c{int64_t(std::floor(v.x * inv)), int64_t(std::floor(v.y * inv)), int64_t(std::floor(v.z * inv))};
      int found = -1;
      for (int dx = -1; dx <= 1 && found < 0; ++dx)
        for (int dy = -1; dy <= 1 && found < 0; ++dy)
          for (int dz = -1; dz <= 1 && found < 0; ++dz) {
            auto it = cells.find({c.x + dx, c.y + dy, c.z + dz});
            if (it == cells.end()) continue;
            for (int k : it->second) {
              Vec3d d = kept[k] - v;
              if (dot(d, d) <= tol2) { found = k; break; }
            }
          }
      if (found >= 0) { remap[i] = found; continue; }
      remap[i] = static_cast<int>(kept.size());
      cells[c].push_back(remap[i]);
      kept.push_back(v);
    }
  }

  std::vector<std::array<int, 3>> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    std::array<int, 3> r{remap[t[0]], remap[t[1]], remap[t[2]]};
    if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2]) continue;
    tris.push_back(r);
  }
  size_t removed = n - kept.size();
  mesh.vertices = std::move(kept);
  mesh.triangles = std::move(tris);
  return removed;
}

std::vector<size_t> duplicate_triangles(const TriMesh& m) {
  const size_t n = m.triangles.size();
  auto less_pt = [](const Vec3d& a, const Vec3d& b) {
    return a.x != b.x ? a.x < b.x : a.y != b.y ? a.y < b.y : a.z < b.z;
  };
  // Each triangle's corners rotated to start at its smallest position (orientation kept), hashed;
  // triangles are sorted by hash and compared exactly only within a run of equal hashes.
  auto corners = [&](size_t t, Vec3d out[3]) {
    const Vec3d p[3] = {m.vertices[size_t(m.triangles[t][0])], m.vertices[size_t(m.triangles[t][1])],
                        m.vertices[size_t(m.triangles[t][2])]};
    int s = 0;
    if (less_pt(p[1], p[s])) s = 1;
    if (less_pt(p[2], p[s])) s = 2;
    for (int c = 0; c < 3; ++c) out[c] = p[(s + c) % 3];
  };
  std::vector<std::pair<uint64_t, size_t>> keyed(n);
  for (size_t t = 0; t < n; ++t) {
    Vec3d q[3];
    corners(t, q);
    uint64_t h = 0x9E3779B97F4A7C15ull;
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < 3; ++a) {
        double v = q[c][a] == 0.0 ? 0.0 : q[c][a];  // -0 and +0 alike
        uint64_t bits;
        std::memcpy(&bits, &v, 8);
        h = (h ^ bits) * 0x100000001B3ull;
        h ^= h >> 29;
      }
    keyed[t] = {h, t};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<size_t> repeats;
  for (size_t i = 0; i < n;) {
    size_t j = i + 1;
    while (j < n && keyed[j].first == keyed[i].first) ++j;
    // Within the run (in index order), a triangle repeats an earlier one with equal corners.
    for (size_t b = i + 1; b < j; ++b) {
      Vec3d qb[3];
      corners(keyed[b].second, qb);
      for (size_t a = i; a < b; ++a) {
        Vec3d qa[3];
        corners(keyed[a].second, qa);
        bool same = true;
        for (int c = 0; c < 3 && same; ++c) same = !less_pt(qa[c], qb[c]) && !less_pt(qb[c], qa[c]);
        if (same) {
          repeats.push_back(keyed[b].second);
          break;
        }
      }
    }
    i = j;
  }
  std::sort(repeats.begin(), repeats.end());
  return repeats;
}

void remove_triangles(TriMesh& mesh, const std::vector<size_t>& sorted_indices) {
  size_t w = 0, k = 0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (k < sorted_indices.size() && sorted_indices[k] == t) { ++k; continue; }
    mesh.triangles[w++] = mesh.triangles[t];
  }
  mesh.triangles.resize(w);
}

void flip_orientation(TriMesh& mesh) {
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
}

void append_mesh(TriMesh& a, const TriMesh& b) {
  const int off = static_cast<int>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  a.triangles.reserve(a.triangles.size() + b.triangles.size());
  for (const auto& t : b.triangles) a.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
}

TriMesh split_creases(const TriMesh& mesh, double crease_degrees, std::vector<int>* source) {
  const double cos_limit = std::cos(crease_degrees * M_PI / 180.0);
  std::vector<Vec3d> tri_normal(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& f = mesh.triangles[t];
    const Vec3d& a = mesh.vertices[size_t(f[0])];
    tri_normal[t] = normalized(cross(mesh.vertices[size_t(f[1])] - a, mesh.vertices[size_t(f[2])] - a));
  }
  // Per original vertex, its copies: the normal of the first triangle that made each copy.
  struct Copy {
    Vec3d normal;
    int index;
  };
  std::vector<std::vector<Copy>> copies(mesh.vertices.size());
  TriMesh out;
  out.triangles.resize(mesh.triangles.size());
  if (source) source->clear();
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.triangles[t][size_t(c)];
      int index = -1;
      for (const Copy& k : copies[size_t(v)])
        if (dot(k.normal, tri_normal[t]) >= cos_limit) {
          index = k.index;
          break;
        }
      if (index < 0) {
        index = int(out.vertices.size());
        out.vertices.push_back(mesh.vertices[size_t(v)]);
        if (source) source->push_back(v);
        copies[size_t(v)].push_back({tri_normal[t], index});
      }
      out.triangles[t][size_t(c)] = index;
    }
  }
  return out;
}

}  // namespace prismcad
