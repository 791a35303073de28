// .binvox reading and writing: axis order, translate/scale, round trips and every bad-input class.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "core/common/atomic_file.h"
#include "core/voxel/binvox_io.h"
#include "test_util.h"

using namespace prismcad;
using prismcad::test::names_file_and_problem;
using prismcad::test::ScratchDir;
using prismcad::test::voxel_data;

namespace {
bool sample_inside(int i, int j, int k) { return (i + 2 * j + 3 * k) % 5 == 0; }
}  // namespace

TEST(BinvoxIo, ReadsAxisOrderAndFrameOfAFileWrittenByTheSpec) {
  // sample.binvox: dim 5 6 7, translate 1.5 -2 0.25, scale 3.5 -> spacing 3.5 / 7 = 0.5.
  auto occ = read_binvox_occupancy(voxel_data("sample.binvox"));
  ASSERT_TRUE(occ) << occ.error().message;
  ASSERT_EQ(occ->dims(), (std::array<int, 3>{5, 6, 7}));
  EXPECT_EQ(occ->origin(), Vec3d(1.5, -2.0, 0.25));
  EXPECT_EQ(occ->spacing(), Vec3d(0.5, 0.5, 0.5));
  for (int x = 0; x < 5; ++x)
    for (int y = 0; y < 6; ++y)
      for (int z = 0; z < 7; ++z) ASSERT_EQ((*occ)(x, y, z) != 0, sample_inside(x, y, z)) << x << y << z;
  auto sdf = read_binvox(voxel_data("sample.binvox"));
  ASSERT_TRUE(sdf);
  for (size_t i = 0; i < occ->size(); ++i) EXPECT_EQ((*sdf)[i] < 0, (*occ)[i] != 0);
}

TEST(BinvoxIo, RoundTripKeepsTranslateAndScale) {
  ScratchDir dir;
  std::mt19937 rng(3);
  Grid3u8 occ(9, 4, 13);
  for (auto& v : occ.values()) v = rng() % 3 == 0;
  occ.set_origin({-0.125, 10.0, 3.75});
  occ.set_spacing(0.0625);
  ASSERT_TRUE(write_binvox(dir.file("m.binvox"), occ));
  auto r = read_binvox_occupancy(dir.file("m.binvox"));
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->values(), occ.values());
  EXPECT_EQ(r->origin(), occ.origin());
  EXPECT_DOUBLE_EQ(r->spacing().x, 0.0625);
  // Long runs (> 255) are split.
  Grid3u8 big(20, 20, 20, 0);
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 20; ++j)
      for (int k = 0; k < 20; ++k) big(i, j, k) = 1;
  ASSERT_TRUE(write_binvox(dir.file("big.binvox"), big));
  auto rb = read_binvox_occupancy(dir.file("big.binvox"));
  ASSERT_TRUE(rb) << rb.error().message;
  EXPECT_EQ(rb->values(), big.values());
}

TEST(BinvoxIo, WritesTheInsideOfASignedDistanceGrid) {
  ScratchDir dir;
  Grid3f sdf(6, 6, 6);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k) sdf(i, j, k) = float(norm(sdf.voxel_center(i, j, k) - Vec3d(3, 3, 3)) - 2.2);
  ASSERT_TRUE(write_binvox(dir.file("s.binvox"), sdf));
  auto r = read_binvox_occupancy(dir.file("s.binvox"));
  ASSERT_TRUE(r);
  for (size_t i = 0; i < sdf.size(); ++i) EXPECT_EQ((*r)[i] != 0, sdf[i] < 0);
}

TEST(BinvoxIo, AnisotropicSpacingIsRefusedAndNothingIsWritten) {
  ScratchDir dir;
  Grid3u8 occ(4, 4, 4, 1);
  occ.set_spacing({1, 2, 1});
  Status st = write_binvox(dir.file("a.binvox"), occ);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.error().kind, ErrorKind::Unsupported);
  EXPECT_TRUE(names_file_and_problem(st.error().message, "a.binvox", "isotropic"));
  EXPECT_EQ(dir.count(), 0u);
  Status st2 = write_binvox(dir.file("missing/a.binvox"), Grid3u8(2, 2, 2, 1));
  ASSERT_FALSE(st2);
  EXPECT_EQ(dir.count(), 0u);
}

TEST(BinvoxIo, EveryBadFileGivesAClearError) {
  struct Case {
    const char* name;
    ErrorKind kind;
    const char* problem;
  };
  const Case cases[] = {
      {"bad_magic.binvox", ErrorKind::Format, "wrong magic"},
      {"bad_truncated_header.binvox", ErrorKind::Format, "truncated header"},
      {"bad_truncated_data.binvox", ErrorKind::Format, "truncated data: the run-length data covers 32 of the 64"},
      {"bad_odd_data.binvox", ErrorKind::Format, "header/size mismatch"},
      {"bad_size_mismatch.binvox", ErrorKind::Format, "header/size mismatch"},
      {"bad_absurd_dims.binvox", ErrorKind::Unsupported, "grid too large"},
      {"bad_version.binvox", ErrorKind::Unsupported, "unsupported .binvox version 2"},
      {"bad_dim_syntax.binvox", ErrorKind::Format, "expected \"dim D0 D1 D2\""},
      {"bad_no_dim.binvox", ErrorKind::Format, "no \"dim\" line"},
      {"bad_keyword.binvox", ErrorKind::Format, "unknown keyword \"colour\""},
      {"bad_nothing_inside.binvox", ErrorKind::InvalidValue, "nothing inside"},
      {"bad_all_inside.binvox", ErrorKind::InvalidValue, "entirely inside"},
  };
  for (const Case& c : cases) {
    auto r = read_binvox(voxel_data(c.name));
    ASSERT_FALSE(r) << c.name << " was accepted";
    EXPECT_EQ(r.error().kind, c.kind) << c.name << ": " << r.error().message;
    EXPECT_TRUE(names_file_and_problem(r.error().message, c.name, c.problem));
  }
}

TEST(BinvoxIo, NeverCrashesOnMutatedOrTruncatedBytes) {
  ScratchDir dir;
  Expected<std::string> good = read_file_bytes(voxel_data("sample.binvox"));
  ASSERT_TRUE(good);
  const std::string path = dir.file("fuzz.binvox");
  for (size_t len = 0; len + 1 < good->size(); ++len) {
    ASSERT_TRUE(write_file_atomic(path, good->substr(0, len)));
    EXPECT_FALSE(read_binvox(path)) << "truncated at " << len;
  }
  std::mt19937 rng(9);
  for (int trial = 0; trial < 400; ++trial) {
    std::string b = *good;
    for (int f = 0; f < 3; ++f) b[rng() % b.size()] = char(rng() & 0xff);
    ASSERT_TRUE(write_file_atomic(path, b));
    (void)read_binvox(path);
  }
}
