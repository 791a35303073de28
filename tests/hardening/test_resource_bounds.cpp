// Resource bounds (issue 9): a file of a few hundred bytes whose header claims a 100000³ or 512³ grid,
// a billion triangles or vertices, or an index of 10^12 is refused before anything of that size is
// allocated. Each reader is called directly and through the input loader (core/input, what the GUI
// and the CLI open); the test replaces operator new to record the largest single allocation made
// while reading and requires it to stay under 16 MiB. VTK allocates with malloc, out of sight of that
// check, so for .vti the error must come from the reader's own check of the header against the file
// size, which runs before VTK reads the data.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <new>
#include <string>

#include "core/input/load_input.h"
#include "core/mesh/mesh_io.h"
#include "core/mesh/vti_io.h"
#include "core/voxel/binvox_io.h"
#include "core/voxel/npy_io.h"

namespace {
std::atomic<bool> g_tracking{false};
std::atomic<size_t> g_largest{0};
void note(size_t n) {
  if (!g_tracking.load(std::memory_order_relaxed)) return;
  size_t cur = g_largest.load();
  while (n > cur && !g_largest.compare_exchange_weak(cur, n)) {}
}
void* checked_malloc(size_t n) {
  note(n);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(size_t n) { return checked_malloc(n); }
void* operator new[](size_t n) { return checked_malloc(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t) noexcept { std::free(p); }

using namespace prismcad;

namespace {

const std::string kDir = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/regress_issue9/";
constexpr size_t kMaxAllocation = 16u << 20;

struct Measured {
  std::string error;  ///< empty: the read succeeded
  size_t largest = 0;
  double seconds = 0;
};

template <typename F>
Measured measure(F&& read) {
  g_largest = 0;
  const auto t0 = std::chrono::steady_clock::now();
  g_tracking = true;
  std::string err = read();
  g_tracking = false;
  Measured m{err, g_largest.load(),
             std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
  return m;
}

template <typename T>
std::string error_of(const Expected<T>& r) {
  return r ? std::string() : r.error().message;
}

void expect_refused(const std::string& file, const Measured& m, const std::string& needle) {
  ASSERT_FALSE(m.error.empty()) << file << " was accepted";
  EXPECT_NE(m.error.find(file), std::string::npos) << "the message must name the file: " << m.error;
  EXPECT_NE(m.error.find(needle), std::string::npos) << file << ": " << m.error;
  EXPECT_LT(m.largest, kMaxAllocation) << file << ": allocated " << m.largest << " bytes at once";
  EXPECT_LT(m.seconds, 5.0) << file << ": reading took " << m.seconds << " s";
}

struct Case {
  const char* file;
  const char* needle;  ///< what the format's own reader says
};

}  // namespace

TEST(ResourceBounds, VoxelHeadersClaimingHugeGridsAreRefusedBeforeAllocating) {
  const Case npy[] = {{"bound_npy_100000_cubed.npy", "grid too large"}, {"bound_npy_512_cubed_f8.npy", "truncated"}};
  for (const Case& c : npy)
    expect_refused(c.file, measure([&] { return error_of(read_npy_grid3(kDir + c.file)); }), c.needle);
  const Case binvox[] = {{"bound_binvox_100000_cubed.binvox", "grid too large"},
                         {"bound_binvox_512_cubed.binvox", "truncated data: 4 data bytes cover at most 510 of the"}};
  for (const Case& c : binvox)
    expect_refused(c.file, measure([&] { return error_of(read_binvox(kDir + c.file)); }), c.needle);
  const Case vti[] = {{"bound_vti_100000_cubed.vti", "grid too large"},
                      {"bound_vti_512_cubed_f8.vti", "the extent claims 134217728 points"},
                      {"bound_vti_extent_overflow.vti", "grid too large"}};
  for (const Case& c : vti)
    expect_refused(c.file, measure([&] { return error_of(read_vti(kDir + c.file)); }), c.needle);
}

TEST(ResourceBounds, MeshHeadersClaimingABillionElementsAreRefusedBeforeAllocating) {
  const Case mesh[] = {{"bound_stl_billion_triangles.stl", "header says 1000000000 triangles"},
                       {"bound_ply_ascii_billion_vertices.ply", "1000000000 vertices, over the limit"},
                       {"bound_ply_binary_billion_faces.ply", "1000000000 faces, over the limit"},
                       {"bound_ply_binary_50m_faces.ply", "truncated PLY: the header's element counts need"},
                       {"bound_obj_huge_index.obj", "bad face index 1000000000000"}};
  for (const Case& c : mesh)
    expect_refused(c.file, measure([&] { return error_of(read_mesh(kDir + c.file)); }), c.needle);
  // Lower limits are honoured too (options struct).
  MeshReadOptions small;
  small.max_vertices = 2;
  expect_refused("bound_ply_binary_billion_faces.ply",
                 measure([&] { return error_of(read_mesh(kDir + "bound_ply_binary_billion_faces.ply", small)); }),
                 "3 vertices, over the limit");
}

TEST(ResourceBounds, TheInputLoaderRefusesEveryBoundFileBeforeAllocating) {
  const char* files[] = {"bound_npy_100000_cubed.npy",      "bound_npy_512_cubed_f8.npy",
                         "bound_binvox_100000_cubed.binvox", "bound_binvox_512_cubed.binvox",
                         "bound_vti_100000_cubed.vti",       "bound_vti_512_cubed_f8.vti",
                         "bound_vti_extent_overflow.vti",    "bound_stl_billion_triangles.stl",
                         "bound_ply_ascii_billion_vertices.ply", "bound_ply_binary_billion_faces.ply",
                         "bound_ply_binary_50m_faces.ply",
                         "bound_obj_huge_index.obj"};
  for (const char* f : files) {
    SCOPED_TRACE(f);
    expect_refused(f, measure([&] { return error_of(load_input(kDir + f)); }), "");
  }
}
