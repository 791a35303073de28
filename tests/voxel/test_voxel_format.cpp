// Format detection from content and read_voxel_grid dispatch.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/common/atomic_file.h"
#include "core/voxel/npy_io.h"
#include "core/voxel/voxel_format.h"
#include "test_util.h"

using namespace prismcad;
using prismcad::test::names_file_and_problem;
using prismcad::test::ScratchDir;
using prismcad::test::voxel_data;

TEST(VoxelFormat, DetectsFromContent) {
  EXPECT_EQ(detect_voxel_format(std::string("\x93NUMPY\x01\x00", 8)), VoxelFormat::Npy);
  EXPECT_EQ(detect_voxel_format("#binvox 1\n"), VoxelFormat::Binvox);
  EXPECT_EQ(detect_voxel_format("<?xml version=\"1.0\"?>\n<VTKFile"), VoxelFormat::Vti);
  EXPECT_EQ(detect_voxel_format("\xEF\xBB\xBF  \n<VTKFile type=\"ImageData\">"), VoxelFormat::Vti);
  EXPECT_EQ(detect_voxel_format("solid cube\n"), VoxelFormat::Unknown);
  EXPECT_EQ(detect_voxel_format(""), VoxelFormat::Unknown);
}

TEST(VoxelFormat, ContentWinsOverTheExtension) {
  ScratchDir dir;
  // A binvox file named .npy, and an npy file named .dat.
  Expected<std::string> bv = read_file_bytes(voxel_data("sample.binvox"));
  Expected<std::string> np = read_file_bytes(voxel_data("sample_c_f4.npy"));
  ASSERT_TRUE(bv && np);
  ASSERT_TRUE(write_file_atomic(dir.file("really_binvox.npy"), *bv));
  ASSERT_TRUE(write_file_atomic(dir.file("really_npy.dat"), *np));
  auto a = read_voxel_grid(dir.file("really_binvox.npy"));
  ASSERT_TRUE(a) << a.error().message;
  EXPECT_EQ(a->format, VoxelFormat::Binvox);
  EXPECT_TRUE(a->from_occupancy);
  EXPECT_EQ(a->sdf.spacing(), Vec3d(0.5, 0.5, 0.5));
  auto b = read_voxel_grid(dir.file("really_npy.dat"));
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_EQ(b->format, VoxelFormat::Npy);
  EXPECT_FALSE(b->from_occupancy);
  auto c = read_voxel_grid(voxel_data("sample_c_u1.npy"));
  ASSERT_TRUE(c);
  EXPECT_TRUE(c->from_occupancy);
}

TEST(VoxelFormat, VtiIsLeftToTheInputLoader) {
  ScratchDir dir;
  ASSERT_TRUE(write_file_atomic(dir.file("g.vti"), std::string("<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\"/>\n")));
  auto f = detect_voxel_format_of_file(dir.file("g.vti"));
  ASSERT_TRUE(f);
  EXPECT_EQ(*f, VoxelFormat::Vti);
  auto r = read_voxel_grid(dir.file("g.vti"));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, ErrorKind::Unsupported);
  EXPECT_TRUE(names_file_and_problem(r.error().message, "g.vti", "read by the input loader"));
}

TEST(VoxelFormat, UnknownAndMissingFilesAreNamed) {
  auto u = read_voxel_grid(voxel_data("bad_unknown.vox"));
  ASSERT_FALSE(u);
  EXPECT_EQ(u.error().kind, ErrorKind::Format);
  EXPECT_TRUE(names_file_and_problem(u.error().message, "bad_unknown.vox", "unknown voxel format"));
  auto m = read_voxel_grid(voxel_data("bad_magic.npy"));
  ASSERT_FALSE(m);
  EXPECT_TRUE(names_file_and_problem(m.error().message, "bad_magic.npy", "named .npy but not a NumPy file"));
  auto e = read_voxel_grid(voxel_data("bad_empty.npy"));
  ASSERT_FALSE(e);
  EXPECT_TRUE(names_file_and_problem(e.error().message, "bad_empty.npy", "empty"));
  auto n = read_voxel_grid(voxel_data("no_such_file.npy"));
  ASSERT_FALSE(n);
  EXPECT_EQ(n.error().kind, ErrorKind::Io);
  EXPECT_TRUE(names_file_and_problem(n.error().message, "no_such_file.npy", "cannot open"));
  auto d = read_voxel_grid(voxel_data(""));
  ASSERT_FALSE(d);
  EXPECT_TRUE(names_file_and_problem(d.error().message, "voxel", "directory"));
}

TEST(VoxelFormat, ErrorsFromTheReadersPassThrough) {
  auto r = read_voxel_grid(voxel_data("bad_nan.npy"));
  ASSERT_FALSE(r);
  EXPECT_TRUE(names_file_and_problem(r.error().message, "bad_nan.npy", "NaN"));
  VoxelReadOptions o;
  o.validate = false;
  auto ok = read_voxel_grid(voxel_data("bad_nothing_inside.npy"), o);
  EXPECT_TRUE(ok);
}
