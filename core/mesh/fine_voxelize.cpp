// Mesh -> fine occupancy by watertight scanline parity: see fine_voxelize.h.
#include "core/mesh/fine_voxelize.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/mesh/axis_cylinders.h"
#include "core/mesh/scanline_crossings.h"
#include "core/mesh/triangle_bvh.h"

namespace prismcad {
namespace {

/// Crossings below `x` in a sorted column.
inline size_t below(const std::vector<double>& xs, double x) {
  return size_t(std::lower_bound(xs.begin(), xs.end(), x) - xs.begin());
}

}  // namespace

std::array<std::vector<AxisFace>, 3> axis_faces(const TriMesh& mesh, double max_tilt_deg, double merge) {
  std::array<std::vector<AxisFace>, 3> out;
  struct Tri {
    double at, area;
    int sign;
  };
  std::array<std::vector<Tri>, 3> tris;
  double volume6 = 0;  // six times the signed volume: negative for an inside-out mesh
  const double cos_tilt = std::cos(max_tilt_deg * 3.14159265358979323846 / 180.0);
  for (const auto& t : mesh.triangles) {
    const Vec3d& a = mesh.vertices[size_t(t[0])];
    const Vec3d& b = mesh.vertices[size_t(t[1])];
    const Vec3d& c = mesh.vertices[size_t(t[2])];
    volume6 += dot(a, cross(b, c));
    const Vec3d nrm = cross(b - a, c - a);
    const double len = norm(nrm);
    if (!(len > 1e-14)) continue;
    const Vec3d u = nrm / len;
    const double comp[3] = {u.x, u.y, u.z};
    for (int ax = 0; ax < 3; ++ax) {
      if (std::abs(comp[ax]) < cos_tilt) continue;
      const double pa[3] = {a.x, a.y, a.z}, pb[3] = {b.x, b.y, b.z}, pc[3] = {c.x, c.y, c.z};
      tris[size_t(ax)].push_back({(pa[ax] + pb[ax] + pc[ax]) / 3.0, 0.5 * len * std::abs(comp[ax]), comp[ax] > 0 ? 1 : -1});
    }
  }
  const int turn = volume6 < 0 ? -1 : 1;
  for (int ax = 0; ax < 3; ++ax) {
    auto& ts = tris[size_t(ax)];
    for (int sign : {1, -1}) {
      std::vector<Tri> side;
      for (const Tri& t : ts)
        if (t.sign * turn == sign) side.push_back(t);
      std::sort(side.begin(), side.end(), [](const Tri& p, const Tri& q) { return p.at < q.at; });
      for (size_t i = 0; i < side.size();) {
        double area = 0, moment = 0, last = side[i].at;
        size_t j = i;
        for (; j < side.size() && side[j].at - last <= merge; ++j) {
          area += side[j].area;
          moment += side[j].area * side[j].at;
          last = side[j].at;
        }
        if (area > 0) out[size_t(ax)].push_back({moment / area, sign, area});
        i = j;
      }
    }
    std::sort(out[size_t(ax)].begin(), out[size_t(ax)].end(), [](const AxisFace& p, const AxisFace& q) { return p.at < q.at; });
  }
  return out;
}

Expected<FineVoxelizeResult> fine_occupancy_from_mesh(const TriMesh& input, const CanonicalTransform& to_world, int n,
                                                      const FineVoxelizeOptions& opt) {
  if (n < 64 || n > 1024 || n % 64 != 0)
    return Error(ErrorKind::InvalidValue, "fine input: resolution " + std::to_string(n) + " is not a multiple of 64 in [64, 1024]");
  if (input.triangles.empty()) return Error(ErrorKind::InvalidValue, "fine input: the mesh has no triangles");
  if (!(to_world.scale > 0) || !std::isfinite(to_world.scale))
    return Error(ErrorKind::InvalidValue, "fine input: the canonical transform's scale is not positive");
  const int nvtx = int(input.vertices.size());
  for (size_t t = 0; t < input.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c)
      if (input.triangles[t][size_t(c)] < 0 || input.triangles[t][size_t(c)] >= nvtx)
        return Error(ErrorKind::InvalidValue, "fine input: triangle " + std::to_string(t) + " has an index out of range");
  FineVoxelizeResult res;
  // The mesh in canonical voxels, without repeated triangles (a pair would cancel in the parity).
  TriMesh mesh = input;
  const std::vector<size_t> repeats = duplicate_triangles(input);
  res.duplicate_triangles = repeats.size();
  if (!repeats.empty()) remove_triangles(mesh, repeats);
  for (Vec3d& v : mesh.vertices) {
    v = to_world.to_canonical(v);
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      return Error(ErrorKind::InvalidValue, "fine input: the mesh has a NaN or infinite coordinate");
  }
  const double h = 64.0 / double(n);
  VoxelFrame frame;
  frame.dims = {n, n, n};
  frame.origin = {0, 0, 0};
  frame.spacing = {h, h, h};
  res.fine = FineOccupancy(n);
  FineOccupancy& f = res.fine;
  const int wpc = f.words_per_column();

  // A segment inside along `axis` that holds no cell centre: the cell of its midpoint (thin_walls).
  // (a, b): the column's two other cell indices in the scanline layout of scanline_crossings.
  auto short_segment = [&](int a, int b, int axis, double x0, double x1) {
    const double mid = 0.5 * (x0 + x1);
    if (!(mid >= 0 && mid < 64.0)) return;
    const int m = std::min(n - 1, int(mid / h));
    int c[3];
    c[axis] = m;
    c[(axis + 1) % 3] = a;
    c[(axis + 2) % 3] = b;
    if (!f.at(c[0], c[1], c[2])) {
      f.set(c[0], c[1], c[2]);
      ++res.thin_wall_cells;
    }
  };
  std::vector<std::vector<double>> cz;
  detail::scanline_crossings(mesh, frame, 2, cz);  // column i * n + j: the layout of the bits
  std::vector<size_t> odd;
  for (size_t col = 0; col < cz.size(); ++col) {
    std::vector<double>& xs = cz[col];
    if (xs.empty()) continue;
    if (xs.size() % 2 == 1) {
      odd.push_back(col);
      continue;
    }
    std::sort(xs.begin(), xs.end());
    uint64_t* w = f.bits.data() + col * size_t(wpc);
    for (size_t p = 0; p + 1 < xs.size(); p += 2) {
      // Inside: the cells whose centre c satisfies xs[p] < c <= xs[p + 1] (voxelize.cpp's rule).
      const int k0 = std::max(0, int(std::floor(xs[p] / h - 0.5)) + 1);
      const int k1 = std::min(n - 1, int(std::floor(xs[p + 1] / h - 0.5)));
      if (k0 > k1 && opt.thin_walls) short_segment(int(col / size_t(n)), int(col % size_t(n)), 2, xs[p], xs[p + 1]);
      for (int k = k0; k <= k1;) {
        const int word = k / 64, b0 = k % 64;
        const int b1 = std::min(63, b0 + (k1 - k));
        const uint64_t mask = (b1 == 63 ? ~uint64_t(0) : ((uint64_t(1) << (b1 + 1)) - 1)) & ~((uint64_t(1) << b0) - 1);
        w[word] |= mask;
        k += b1 - b0 + 1;
      }
    }
  }
  res.odd_columns = odd.size();
  std::vector<std::vector<double>> cx, cy;
  if (!odd.empty() || opt.thin_walls) {
    detail::scanline_crossings(mesh, frame, 0, cx);  // column j * n + k
    detail::scanline_crossings(mesh, frame, 1, cy);  // column k * n + i
    for (auto& xs : cx) std::sort(xs.begin(), xs.end());
    for (auto& xs : cy) std::sort(xs.begin(), xs.end());
  }
  if (opt.thin_walls)
    for (int axis : {0, 1})
      for (size_t col = 0; col < (axis == 0 ? cx : cy).size(); ++col) {
        const std::vector<double>& xs = (axis == 0 ? cx : cy)[col];
        if (xs.size() % 2 == 1) continue;
        for (size_t p = 0; p + 1 < xs.size(); p += 2)
          if (std::floor(xs[p] / h - 0.5) == std::floor(xs[p + 1] / h - 0.5))  // no centre in (x0, x1]
            short_segment(int(col / size_t(n)), int(col % size_t(n)), axis, xs[p], xs[p + 1]);
      }
  if (!odd.empty()) {
    // Cracks: the cells of odd z columns by the x and y scanlines through them, then winding number.
    std::unique_ptr<TriangleBvh> bvh;
    for (size_t col : odd) {
      const int i = int(col / size_t(n)), j = int(col % size_t(n));
      for (int k = 0; k < n; ++k) {
        int vin = 0, vout = 0;
        const std::vector<double>& xs = cx[size_t(j) * size_t(n) + size_t(k)];
        if (xs.size() % 2 == 0) (below(xs, (i + 0.5) * h) % 2 == 1 ? vin : vout)++;
        const std::vector<double>& ys = cy[size_t(k) * size_t(n) + size_t(i)];
        if (ys.size() % 2 == 0) (below(ys, (j + 0.5) * h) % 2 == 1 ? vin : vout)++;
        bool inside;
        if (vin + vout == 2 && vin != vout) {
          inside = vin > vout;
        } else if (opt.winding_fallback) {
          if (!bvh) {
            TriangleBvhOptions bo;
            bo.winding_beta = opt.winding_beta;
            bvh = std::make_unique<TriangleBvh>(mesh, bo);
          }
          inside = bvh->winding_number(Vec3d{(i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h}) > 0.5;
          ++res.winding_cells;
        } else {
          inside = vin > vout;
        }
        if (inside) f.set(i, j, k);
      }
    }
    res.warnings.push_back("fine input: " + std::to_string(odd.size()) +
                           " columns crossed the surface an odd number of times (cracks): decided by the x and y scanlines" +
                           (res.winding_cells ? " and, for " + std::to_string(res.winding_cells) + " cells, by winding number"
                                              : std::string()));
  }
  if (res.duplicate_triangles > 0)
    res.warnings.push_back("fine input: " + std::to_string(res.duplicate_triangles) + " repeated triangles ignored");
  if (f.count() == 0) res.warnings.push_back("fine input: no cell is inside the mesh");
  if (opt.faces) {
    f.faces = axis_faces(mesh);
    f.cylinders = axis_cylinders(mesh);
  }
  return res;
}

}  // namespace prismcad
