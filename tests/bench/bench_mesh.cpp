// Benchmarks of core/mesh: marching cubes 64³ (sphere), voxelize a 20k-triangle mesh to 64³, read STL.
// Run: build-*/bin/bench_mesh

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <unistd.h>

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

BENCHMARK_MAIN();
