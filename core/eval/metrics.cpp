// Occupancy of a mesh, surface sampling and Chamfer distance: see metrics.h.
#include "core/eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/mesh/triangle_bvh.h"
#include "core/voxel/occupancy.h"

namespace prismcad {

Expected<Grid3u8> mesh_occupancy(const TriMesh& mesh, const VoxelFrame& frame, int threads) {
  VoxelizeOptions vo;
  vo.threads = std::max(1, threads);
  auto v = voxelize(mesh, frame, vo);
  if (!v) return v.error().context("occupancy of the mesh");
  return occupancy_from_sdf(v->sdf);
}

std::vector<Vec3d> sample_surface(const TriMesh& mesh, int n, uint64_t seed) {
  std::vector<double> cumulative;
  cumulative.reserve(mesh.triangles.size());
  double total = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3d& a = mesh.vertices[size_t(t[0])];
    const Vec3d e1 = mesh.vertices[size_t(t[1])] - a, e2 = mesh.vertices[size_t(t[2])] - a;
    total += 0.5 * norm(cross(e1, e2));
    cumulative.push_back(total);
  }
  std::vector<Vec3d> out;
  if (n <= 0 || !(total > 0)) return out;
  out.reserve(size_t(n));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    const double pick = u01(rng) * total;
    size_t k = size_t(std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin());
    k = std::min(k, cumulative.size() - 1);
    const auto& t = mesh.triangles[k];
    double s = u01(rng), r = u01(rng);
    if (s + r > 1) {  // fold the square onto the triangle: uniform by area
      s = 1 - s;
      r = 1 - r;
    }
    const Vec3d& a = mesh.vertices[size_t(t[0])];
    out.push_back(a + (mesh.vertices[size_t(t[1])] - a) * s + (mesh.vertices[size_t(t[2])] - a) * r);
  }
  return out;
}

namespace {

// Mean distance of `points` to the surface held by `bvh`; each query starts from the previous
// answer's triangle as a hint (consecutive samples are often on the same face).
double mean_distance(const std::vector<Vec3d>& points, const TriangleBvh& bvh) {
  double sum = 0;
  int hint = -1;
  for (const Vec3d& p : points) {
    const TriangleBvh::Closest c = bvh.closest(p, std::numeric_limits<double>::infinity(), hint);
    hint = c.triangle;
    sum += std::sqrt(c.distance2);
  }
  return points.empty() ? 0.0 : sum / double(points.size());
}

}  // namespace

Expected<ChamferResult> chamfer_distance(const TriMesh& a, const TriMesh& b, const ChamferOptions& opt) {
  if (a.empty()) return Error(ErrorKind::InvalidValue, "chamfer distance: the result surface has no triangles");
  if (b.empty()) return Error(ErrorKind::InvalidValue, "chamfer distance: the target surface has no triangles");
  const std::vector<Vec3d> pa = sample_surface(a, opt.samples, opt.seed);
  const std::vector<Vec3d> pb = sample_surface(b, opt.samples, opt.seed + 1);
  if (pa.empty()) return Error(ErrorKind::InvalidValue, "chamfer distance: the result surface has no area");
  if (pb.empty()) return Error(ErrorKind::InvalidValue, "chamfer distance: the target surface has no area");
  const Box3d box = mesh_bounds(b);
  ChamferResult r;
  r.diagonal = norm(box.size());
  if (!(r.diagonal > 0)) return Error(ErrorKind::InvalidValue, "chamfer distance: the target has a zero bounding box");
  const TriangleBvh bvh_a(a), bvh_b(b);
  r.a_to_b = mean_distance(pa, bvh_b);
  r.b_to_a = mean_distance(pb, bvh_a);
  r.chamfer = 0.5 * (r.a_to_b + r.b_to_a) / r.diagonal;
  return r;
}

double mean_squared_nearest(const std::vector<Vec3d>& a, const std::vector<Vec3d>& b) {
  if (a.empty()) return 0.0;
  if (b.empty()) return std::numeric_limits<double>::infinity();
  // Brute force over structure-of-arrays copies: 8,192 x 8,192 pairs take a fraction of a second, and
  // an exhaustive search has no approximation to get wrong.
  std::vector<double> bx(b.size()), by(b.size()), bz(b.size());
  for (size_t j = 0; j < b.size(); ++j) {
    bx[j] = b[j].x;
    by[j] = b[j].y;
    bz[j] = b[j].z;
  }
  double sum = 0;
  const size_t nb = b.size();
  for (const Vec3d& p : a) {
    double best = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < nb; ++j) {
      const double dx = bx[j] - p.x, dy = by[j] - p.y, dz = bz[j] - p.z;
      const double d2 = dx * dx + dy * dy + dz * dz;
      best = d2 < best ? d2 : best;
    }
    sum += best;
  }
  return sum / double(a.size());
}

Expected<PointChamferResult> point_chamfer_distance(const TriMesh& a, const TriMesh& gt, const PointChamferOptions& opt) {
  if (a.empty()) return Error(ErrorKind::InvalidValue, "CD: the result surface has no triangles");
  if (gt.empty()) return Error(ErrorKind::InvalidValue, "CD: the ground-truth surface has no triangles");
  PointChamferResult r;
  const Box3d box = mesh_bounds(gt);
  const Vec3d size = box.size();
  r.extent = std::max({size.x, size.y, size.z});
  if (!(r.extent > 0) || !std::isfinite(r.extent)) return Error(ErrorKind::InvalidValue, "CD: the ground truth has zero size");
  r.center = (box.lo + box.hi) * 0.5;
  std::vector<Vec3d> pa = sample_surface(a, opt.samples, opt.seed);
  std::vector<Vec3d> pb = sample_surface(gt, opt.samples, opt.seed + 1);
  if (pa.empty()) return Error(ErrorKind::InvalidValue, "CD: the result surface has no area");
  if (pb.empty()) return Error(ErrorKind::InvalidValue, "CD: the ground-truth surface has no area");
  const double inv = 1.0 / r.extent;
  for (Vec3d& p : pa) p = (p - r.center) * inv;
  for (Vec3d& p : pb) p = (p - r.center) * inv;
  r.a_to_b = mean_squared_nearest(pa, pb);
  r.b_to_a = mean_squared_nearest(pb, pa);
  r.cd = r.a_to_b + r.b_to_a;
  return r;
}

}  // namespace prismcad
