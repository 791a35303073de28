// Benchmarks of core/mesh: marching cubes 64³ (sphere), voxelize a 20k-triangle mesh to 64³, read STL,
// the fine input (fine_voxelize.h) at 256³ of a DeepCAD-like plate with holes and of the 20k CAD-like mesh.
// Run: build-*/bin/bench_mesh

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <unistd.h>

#include "core/mesh/axis_cylinders.h"
#include "core/mesh/fine_voxelize.h"
#include "core/mesh/marching_cubes.h"
#include "core/mesh/mesh_io.h"
#include "core/mesh/voxelize.h"
#include "tests/mesh/mesh_fixtures.h"

using namespace prismcad;

namespace {

Grid3f sphere_grid() {
  Grid3f g(64, 64, 64);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) g(i, j, k) = float(norm(g.voxel_center(i, j, k) - Vec3d(32, 32, 32)) - 20.0);
  return g;
}

/// A CAD-like part of about 20k triangles: a rounded plate with a cylindrical boss and a through hole,
/// as the marching-cubes surface of its SDF sampled on 72³.
TriMesh cad_like_mesh() {
  const int n = 72;
  Grid3f g(n, n, n);
  g.set_spacing(64.0 / n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        Vec3d p = g.voxel_center(i, j, k);
        auto box = [&](Vec3d c, Vec3d h, double r) {
          Vec3d q(std::abs(p.x - c.x) - h.x + r, std::abs(p.y - c.y) - h.y + r, std::abs(p.z - c.z) - h.z + r);
          Vec3d qp(std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0));
          return norm(qp) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0) - r;
        };
        double plate = box({32, 32, 20}, {26, 20, 6}, 2);
        double boss = norm(Vec3d(p.x - 32, p.y - 32, 0)) - 10;
        boss = std::max(boss, std::abs(p.z - 32) - 12);
        double hole = norm(Vec3d(p.x - 14, p.y - 20, 0)) - 4;
        g(i, j, k) = float(std::max(std::min(plate, boss), -hole));
      }
  return *marching_cubes(g);
}

void BM_MarchingCubesSphere64(benchmark::State& st) {
  Grid3f g = sphere_grid();
  size_t tris = 0;
  for (auto _ : st) {
    Expected<TriMesh> m = marching_cubes(g);
    tris = m->triangles.size();
    benchmark::DoNotOptimize(tris);
  }
  st.counters["triangles"] = double(tris);
}
BENCHMARK(BM_MarchingCubesSphere64)->Unit(benchmark::kMillisecond);

void BM_VoxelizeIcosphere20k(benchmark::State& st) {
  TriMesh s = test::make_icosphere({32, 32, 32}, 24, 5);  // 20480 triangles
  for (auto _ : st) benchmark::DoNotOptimize(voxelize(s, VoxelFrame{})->inside_voxels);
  st.counters["triangles"] = double(s.triangles.size());
}
BENCHMARK(BM_VoxelizeIcosphere20k)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_VoxelizeCadLike20k(benchmark::State& st) {
  TriMesh s = cad_like_mesh();
  for (auto _ : st) benchmark::DoNotOptimize(voxelize_canonical(s)->inside_voxels);
  st.counters["triangles"] = double(s.triangles.size());
}
BENCHMARK(BM_VoxelizeCadLike20k)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_VoxelizeCadLike20kOneThread(benchmark::State& st) {
  TriMesh s = cad_like_mesh();
  VoxelizeOptions o;
  o.threads = 1;
  for (auto _ : st) benchmark::DoNotOptimize(voxelize_canonical(s, 64, 2.0, o)->inside_voxels);
}
BENCHMARK(BM_VoxelizeCadLike20kOneThread)->Unit(benchmark::kMillisecond);

// One thread; argument = exact band in voxels (0 = exact everywhere).
void BM_VoxelizeIcosphere20kOneThread(benchmark::State& st) {
  TriMesh s = test::make_icosphere({32, 32, 32}, 24, 5);
  VoxelizeOptions o;
  o.threads = 1;
  o.exact_band_voxels = st.range(0) > 0 ? double(st.range(0)) : std::numeric_limits<double>::infinity();
  for (auto _ : st) benchmark::DoNotOptimize(voxelize(s, VoxelFrame{}, o)->inside_voxels);
}
BENCHMARK(BM_VoxelizeIcosphere20kOneThread)->Arg(2)->Arg(3)->Arg(4)->Arg(0)->Unit(benchmark::kMillisecond);

void BM_ReadBinaryStl20k(benchmark::State& st) {
  TriMesh s = test::make_icosphere({0, 0, 0}, 1, 5);
  const std::string path = (std::filesystem::temp_directory_path() / ("bench_mesh_" + std::to_string(::getpid()) + ".stl")).string();
  if (!write_mesh(path, s)) { st.SkipWithError("cannot write the STL"); return; }
  for (auto _ : st) benchmark::DoNotOptimize(read_mesh(path)->vertices.size());
  std::remove(path.c_str());
  st.counters["triangles"] = double(s.triangles.size());
}
BENCHMARK(BM_ReadBinaryStl20k)->Unit(benchmark::kMillisecond);

void BM_ReadAsciiStl20k(benchmark::State& st) {
  TriMesh s = test::make_icosphere({0, 0, 0}, 1, 5);
  const std::string path = (std::filesystem::temp_directory_path() / ("bench_mesh_ascii_" + std::to_string(::getpid()) + ".stl")).string();
  MeshWriteOptions wo;
  wo.format = MeshFormat::StlAscii;
  if (!write_mesh(path, s, wo)) { st.SkipWithError("cannot write the STL"); return; }
  for (auto _ : st) benchmark::DoNotOptimize(read_mesh(path)->vertices.size());
  std::remove(path.c_str());
}
BENCHMARK(BM_ReadAsciiStl20k)->Unit(benchmark::kMillisecond);

}  // namespace

/// A DeepCAD-like part as OCCT tessellates one: a 60 x 40 x 10 plate (canonical voxels) with four
/// through holes of 128 segments. The holes are closed cylinders inside the box's surface: the parity
/// of the two surfaces is the plate less the holes. About 2k triangles.
TriMesh plate_with_holes() {
  TriMesh m = test::make_box({2, 12, 27}, {62, 52, 37});
  const double pi = 3.14159265358979323846;
  const int seg = 128;
  for (const auto& c : {Vec3d{12, 22, 0}, Vec3d{52, 22, 0}, Vec3d{12, 42, 0}, Vec3d{52, 42, 0}}) {
    const int base = int(m.vertices.size());
    for (int s = 0; s < seg; ++s) {
      const double a = 2 * pi * s / seg;
      m.vertices.push_back({c.x + 4 * std::cos(a), c.y + 4 * std::sin(a), 27});
      m.vertices.push_back({c.x + 4 * std::cos(a), c.y + 4 * std::sin(a), 37});
    }
    m.vertices.push_back({c.x, c.y, 27});
    m.vertices.push_back({c.x, c.y, 37});
    const int bottom = base + 2 * seg, top = bottom + 1;
    for (int s = 0; s < seg; ++s) {
      const int a0 = base + 2 * s, a1 = a0 + 1, b0 = base + 2 * ((s + 1) % seg), b1 = b0 + 1;
      m.triangles.push_back({a0, b0, b1});
      m.triangles.push_back({a0, b1, a1});
      m.triangles.push_back({bottom, b0, a0});
      m.triangles.push_back({top, a1, b1});
    }
  }
  // World = canonical * 1.7 mm + an offset, as the canonical transform of a part in millimetres.
  for (Vec3d& v : m.vertices) v = v * 1.7 + Vec3d(-50, 20, 3);
  return m;
}

void BM_FineOccupancyPlate256(benchmark::State& st) {
  const TriMesh m = plate_with_holes();
  CanonicalTransform t;
  t.scale = 1.7;
  t.offset = {-50, 20, 3};
  for (auto _ : st) benchmark::DoNotOptimize(fine_occupancy_from_mesh(m, t, int(st.range(0)))->fine.bits.data());
  st.counters["triangles"] = double(m.triangles.size());
}
BENCHMARK(BM_FineOccupancyPlate256)->Arg(256)->Arg(128)->Unit(benchmark::kMillisecond);

void BM_FineOccupancyCadLike20k256(benchmark::State& st) {
  const TriMesh m = cad_like_mesh();
  for (auto _ : st) benchmark::DoNotOptimize(fine_occupancy_from_mesh(m, CanonicalTransform{}, 256)->fine.bits.data());
  st.counters["triangles"] = double(m.triangles.size());
}
BENCHMARK(BM_FineOccupancyCadLike20k256)->Unit(benchmark::kMillisecond);

/// The cylinders along the axes (axis_cylinders.h, part of fine_occupancy_from_mesh): the plate with
/// four holes in canonical voxels (0), the 20k-triangle CAD-like mesh (1).
void BM_AxisCylinders(benchmark::State& st) {
  TriMesh m = st.range(0) == 0 ? plate_with_holes() : cad_like_mesh();
  if (st.range(0) == 0)
    for (Vec3d& v : m.vertices) v = (v - Vec3d(-50, 20, 3)) / 1.7;
  size_t found = 0;
  for (auto _ : st) {
    const auto c = axis_cylinders(m);
    found = c[0].size() + c[1].size() + c[2].size();
    benchmark::DoNotOptimize(found);
  }
  st.counters["triangles"] = double(m.triangles.size());
  st.counters["cylinders"] = double(found);
}
BENCHMARK(BM_AxisCylinders)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
