// .npy reading and writing: round trips, files written as NumPy writes them, and every bad-input class.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/common/atomic_file.h"
#include "core/voxel/distance_transform.h"
#include "core/voxel/npy_io.h"
#include "test_util.h"

using namespace prismcad;
using prismcad::test::names_file_and_problem;
using prismcad::test::ScratchDir;
using prismcad::test::voxel_data;

namespace {

float sample_value(int i, int j, int k) { return float(i * 100.0 + j * 10.0 + k - 300.5); }
bool sample_inside(int i, int j, int k) { return (i + 2 * j + 3 * k) % 5 == 0; }

Grid3f random_sdf(int nx, int ny, int nz, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-5.f, 5.f);
  Grid3f g(nx, ny, nz);
  for (auto& v : g.values()) v = u(rng);
  g[0] = -1.f;
  g[1] = 1.f;
  return g;
}

}  // namespace

TEST(NpyIo, Float32RoundTripWithSidecar) {
  ScratchDir dir;
  Grid3f g = random_sdf(5, 6, 7, 1);
  g.set_origin({1.25, -3.5, 7.0});
  g.set_spacing({0.5, 0.75, 2.0});
  NpyWriteOptions wo;
  wo.write_sidecar = true;
  ASSERT_TRUE(write_npy(dir.file("part.npy"), g, wo));
  EXPECT_TRUE(std::filesystem::exists(dir.file("part.json")));
  auto r = read_npy_grid3(dir.file("part.npy"));
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(r->had_sidecar);
  EXPECT_FALSE(r->from_occupancy);
  EXPECT_EQ(r->descr, "<f4");
  EXPECT_EQ(r->sdf.dims(), g.dims());
  EXPECT_EQ(r->sdf.values(), g.values());
  EXPECT_EQ(r->sdf.origin(), g.origin());
  EXPECT_EQ(r->sdf.spacing(), g.spacing());
}

TEST(NpyIo, WithoutSidecarTheFrameIsVoxelUnits) {
  ScratchDir dir;
  Grid3f g = random_sdf(3, 4, 5, 2);
  g.set_origin({9, 9, 9});
  ASSERT_TRUE(write_npy(dir.file("bare.npy"), g));
  EXPECT_FALSE(std::filesystem::exists(dir.file("bare.json")));
  auto r = read_npy_grid3(dir.file("bare.npy"));
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_FALSE(r->had_sidecar);
  EXPECT_EQ(r->sdf.origin(), Vec3d(0, 0, 0));
  EXPECT_EQ(r->sdf.spacing(), Vec3d(1, 1, 1));
  EXPECT_EQ(r->sdf.values(), g.values());
}

TEST(NpyIo, Uint8OccupancyRoundTripBecomesSignedDistance) {
  ScratchDir dir;
  Grid3u8 occ(8, 9, 10);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 9; ++j)
      for (int k = 0; k < 10; ++k) occ(i, j, k) = (i > 2 && i < 6 && j > 1 && k < 7) ? 1 : 0;
  occ.set_spacing(0.5);
  occ.set_origin({-1, -2, -3});
  NpyWriteOptions wo;
  wo.write_sidecar = true;
  ASSERT_TRUE(write_npy(dir.file("occ.npy"), occ, wo));
  auto r = read_npy_grid3(dir.file("occ.npy"));
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(r->from_occupancy);
  EXPECT_EQ(r->descr, "|u1");
  Grid3f expect = signed_distance_from_occupancy(occ);
  EXPECT_EQ(r->sdf.values(), expect.values());
  EXPECT_EQ(r->sdf.spacing(), Vec3d(0.5, 0.5, 0.5));
  for (size_t i = 0; i < occ.size(); ++i) EXPECT_EQ(r->sdf[i] < 0, occ[i] != 0);
}

TEST(NpyIo, Grid2RoundTripWithSidecar) {
  ScratchDir dir;
  Grid2f img(12, 7);
  for (size_t i = 0; i < img.size(); ++i) img[i] = float(i) * 0.25f - 3.f;
  img.set_origin({-2.5, 4.0});
  img.set_spacing(0.125);
  NpyWriteOptions wo;
  wo.write_sidecar = true;
  ASSERT_TRUE(write_npy(dir.file("profile.npy"), img, wo));
  auto r = read_npy_grid2(dir.file("profile.npy"));
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->dims(), img.dims());
  EXPECT_EQ(r->values(), img.values());
  EXPECT_EQ(r->origin(), img.origin());
  EXPECT_EQ(r->spacing(), 0.125);
}

TEST(NpyIo, ReadsNumPyLayouts) {
  // Files written byte for byte as NumPy writes them (tests/data/voxel/make_bad_files.py).
  for (const char* name : {"sample_c_f4.npy", "sample_fortran_f8.npy", "sample_bigendian_f4.npy",
                           "sample_v2_f4.npy", "sample_v3_f8.npy"}) {
    auto r = read_npy_grid3(voxel_data(name));
    ASSERT_TRUE(r) << name << ": " << r.error().message;
    ASSERT_EQ(r->sdf.dims(), (std::array<int, 3>{5, 6, 7})) << name;
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 6; ++j)
        for (int k = 0; k < 7; ++k) ASSERT_EQ(r->sdf(i, j, k), sample_value(i, j, k)) << name << " at " << i << j << k;
  }
  for (const char* name : {"sample_c_u1.npy", "sample_fortran_b1.npy"}) {
    auto r = read_npy_grid3(voxel_data(name));
    ASSERT_TRUE(r) << name << ": " << r.error().message;
    EXPECT_TRUE(r->from_occupancy);
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 6; ++j)
        for (int k = 0; k < 7; ++k) ASSERT_EQ(r->sdf(i, j, k) < 0, sample_inside(i, j, k)) << name;
  }
}

TEST(NpyIo, SidecarGivesOriginAndAnisotropicSpacing) {
  auto r = read_npy_grid3(voxel_data("sample_sidecar.npy"));
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(r->had_sidecar);
  EXPECT_EQ(r->sdf.origin(), Vec3d(1.5, -2.0, 0.25));
  EXPECT_EQ(r->sdf.spacing(), Vec3d(0.5, 0.25, 2.0));
  EXPECT_EQ(r->sdf(1, 2, 3), sample_value(1, 2, 3));
  NpyReadOptions no;
  no.read_sidecar = false;
  auto bare = read_npy_grid3(voxel_data("sample_sidecar.npy"), no);
  ASSERT_TRUE(bare);
  EXPECT_EQ(bare->sdf.spacing(), Vec3d(1, 1, 1));
}

TEST(NpyIo, Reads2DImage) {
  auto r = read_npy_grid2(voxel_data("sample_image_2d.npy"));
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->nu(), 3);
  ASSERT_EQ(r->nv(), 4);
  EXPECT_EQ((*r)(2, 1), 9.f);
  auto r3 = read_npy_grid3(voxel_data("sample_image_2d.npy"));
  ASSERT_FALSE(r3);
  EXPECT_TRUE(names_file_and_problem(r3.error().message, "sample_image_2d.npy", "not a 3D array"));
  auto r2 = read_npy_grid2(voxel_data("sample_c_f4.npy"));
  ASSERT_FALSE(r2);
  EXPECT_TRUE(names_file_and_problem(r2.error().message, "sample_c_f4.npy", "not a 2D array"));
}

struct BadFile {
  const char* name;
  ErrorKind kind;
  const char* problem;
};

TEST(NpyIo, EveryBadFileGivesAClearError) {
  const BadFile cases[] = {
      {"bad_magic.npy", ErrorKind::Format, "wrong magic"},
      {"bad_truncated_header.npy", ErrorKind::Format, "truncated header"},
      {"bad_truncated_data.npy", ErrorKind::Format, "truncated data"},
      {"bad_size_mismatch.npy", ErrorKind::Format, "header/size mismatch"},
      {"bad_dtype.npy", ErrorKind::Unsupported, "unsupported dtype '<i4'"},
      {"bad_not_3d.npy", ErrorKind::Unsupported, "not a 3D array: shape (16, 16)"},
      {"bad_4d.npy", ErrorKind::Unsupported, "not a 3D array"},
      {"bad_absurd_dims.npy", ErrorKind::Unsupported, "grid too large: shape (100000, 100000, 100000)"},
      {"bad_empty_dims.npy", ErrorKind::InvalidValue, "empty grid"},
      {"bad_header_syntax.npy", ErrorKind::Format, "malformed .npy header"},
      {"bad_version.npy", ErrorKind::Unsupported, "unsupported .npy format version 7"},
      {"bad_nan.npy", ErrorKind::InvalidValue, "value NaN at voxel (1, 2, 3)"},
      {"bad_inf.npy", ErrorKind::InvalidValue, "value +Inf at voxel (0, 0, 1)"},
      {"bad_nothing_inside.npy", ErrorKind::InvalidValue, "nothing inside"},
      {"bad_all_inside.npy", ErrorKind::InvalidValue, "entirely inside"},
      {"bad_nothing_inside_u1.npy", ErrorKind::InvalidValue, "nothing inside"},
      {"bad_all_inside_b1.npy", ErrorKind::InvalidValue, "entirely inside"},
      {"bad_sidecar.npy", ErrorKind::InvalidValue, "'voxel_size' must be a positive number"},
      {"bad_empty.npy", ErrorKind::Format, "wrong magic"},
  };
  for (const BadFile& c : cases) {
    auto r = read_npy_grid3(voxel_data(c.name));
    ASSERT_FALSE(r) << c.name << " was accepted";
    EXPECT_EQ(r.error().kind, c.kind) << c.name << ": " << r.error().message;
    EXPECT_TRUE(names_file_and_problem(r.error().message, c.name, c.problem));
  }
  // The sidecar error names the sidecar too.
  auto r = read_npy_grid3(voxel_data("bad_sidecar.npy"));
  ASSERT_FALSE(r);
  EXPECT_TRUE(names_file_and_problem(r.error().message, "bad_sidecar.json", "sidecar of"));
}

TEST(NpyIo, MaxVoxelsIsAnOption) {
  NpyReadOptions o;
  o.max_voxels = 100;
  auto r = read_npy_grid3(voxel_data("sample_c_f4.npy"), o);  // 210 voxels
  ASSERT_FALSE(r);
  EXPECT_TRUE(names_file_and_problem(r.error().message, "sample_c_f4.npy", "over the limit of 100"));
}

TEST(NpyIo, NothingIsWrittenWhenAWriteFails) {
  ScratchDir dir;
  Grid3f g = random_sdf(3, 3, 3, 3);
  // Missing directory.
  const std::string missing = dir.file("no_such_dir/part.npy");
  Status st = write_npy(missing, g);
  ASSERT_FALSE(st);
  EXPECT_TRUE(names_file_and_problem(st.error().message, "part.npy", "does not exist"));
  EXPECT_EQ(dir.count(), 0u);
  // Parent is a regular file.
  ASSERT_TRUE(write_file_atomic(dir.file("plain"), std::string("x")));
  EXPECT_FALSE(write_npy(dir.file("plain/part.npy"), g));
  EXPECT_EQ(dir.count(), 1u);
  // The sidecar cannot be written (a directory has its name): the .npy is not left either.
  std::filesystem::create_directory(dir.file("part.json"));
  NpyWriteOptions wo;
  wo.write_sidecar = true;
  EXPECT_FALSE(write_npy(dir.file("part.npy"), g, wo));
  EXPECT_FALSE(std::filesystem::exists(dir.file("part.npy")));
  EXPECT_EQ(dir.count(), 2u);  // "plain" and the directory "part.json": no temporaries
}

TEST(NpyIo, NeverCrashesOnMutatedOrTruncatedBytes) {
  ScratchDir dir;
  Expected<std::string> good = read_file_bytes(voxel_data("sample_c_f4.npy"));
  ASSERT_TRUE(good);
  const std::string path = dir.file("fuzz.npy");
  for (size_t len = 0; len < good->size(); len += 7) {
    ASSERT_TRUE(write_file_atomic(path, good->substr(0, len)));
    auto r = read_npy_grid3(path);
    EXPECT_FALSE(r) << "truncated at " << len;
  }
  std::mt19937 rng(5);
  int accepted = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::string b = *good;
    const int flips = 1 + int(rng() % 4);
    for (int f = 0; f < flips; ++f) b[rng() % std::min<size_t>(b.size(), 140)] = char(rng() & 0xff);
    ASSERT_TRUE(write_file_atomic(path, b));
    auto r = read_npy_grid3(path);
    auto r2 = read_npy_grid2(path);
    accepted += r ? 1 : 0;
    (void)r2;
  }
  SUCCEED() << accepted << " mutated headers still parsed";
}

TEST(NpyIo, SidecarPath) {
  EXPECT_EQ(npy_sidecar_path("a/part.npy"), "a/part.json");
  EXPECT_EQ(npy_sidecar_path("a/part.NPY"), "a/part.json");
  EXPECT_EQ(npy_sidecar_path("a/part"), "a/part.json");
}

TEST(NpyIo, HardLimitHoldsWhateverTheOption) {
  NpyReadOptions o;
  o.max_voxels = ~uint64_t(0);
  auto r = read_npy_grid3(voxel_data("bad_absurd_dims.npy"), o);
  ASSERT_FALSE(r);
  EXPECT_TRUE(names_file_and_problem(r.error().message, "bad_absurd_dims.npy", "grid too large"));
}
