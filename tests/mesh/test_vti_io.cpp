// .vti io: round trip with origin and spacing, uint8 occupancy, bad files.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/mesh/vti_io.h"

using namespace prismcad;
namespace fs = std::filesystem;

namespace {
const std::string kData = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/mesh/";

struct TempDir {
  fs::path dir;
  TempDir() {
    dir = fs::temp_directory_path() / ("prismcad_vti_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~TempDir() { fs::remove_all(dir); }
  std::string file(const std::string& n) const { return (dir / n).string(); }
  size_t count() const { return size_t(std::distance(fs::directory_iterator(dir), fs::directory_iterator())); }
};
}  // namespace

TEST(VtiIo, RoundTripKeepsValuesOriginSpacing) {
  TempDir tmp;
  Grid3f g(7, 5, 3);
  g.set_origin({-1.5, 2.0, 10.25});
  g.set_spacing(Vec3d(0.5, 0.25, 2.0));
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 3; ++k) g(i, j, k) = float(i * 100 + j * 10 + k) - 150.0f;  // distinct per axis
  for (bool compress : {true, false}) {
    VtiWriteOptions wo;
    wo.compress = compress;
    const std::string path = tmp.file(compress ? "z.vti" : "raw.vti");
    ASSERT_TRUE(write_vti(path, g, wo));
    Expected<VtiGrid3> r = read_vti(path);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_FALSE(r->from_occupancy);
    EXPECT_EQ(r->array_name, "sdf");
    ASSERT_EQ(r->sdf.dims(), g.dims());
    EXPECT_EQ(r->sdf.values(), g.values());
    for (int a = 0; a < 3; ++a) {
      EXPECT_DOUBLE_EQ(r->sdf.origin()[a], g.origin()[a]);
      EXPECT_DOUBLE_EQ(r->sdf.spacing()[a], g.spacing()[a]);
    }
  }
  EXPECT_EQ(tmp.count(), 2u);
}

TEST(VtiIo, Uint8OccupancyBecomesSignedDistance) {
  Expected<VtiGrid3> r = read_vti(kData + "occupancy_uint8.vti");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(r->from_occupancy);
  const Grid3f& g = r->sdf;
  ASSERT_EQ(g.dims(), (std::array<int, 3>{4, 4, 4}));
  // VTK origin 10,20,30 is the first sample; ours is half a voxel lower.
  EXPECT_DOUBLE_EQ(g.origin().x, 9.75);
  EXPECT_DOUBLE_EQ(g.origin().y, 19.75);
  EXPECT_DOUBLE_EQ(g.origin().z, 29.75);
  EXPECT_DOUBLE_EQ(g.spacing().x, 0.5);
  // Inside block is voxels 1..2 on every axis (x fastest in the file): negative there only.
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) {
        bool in = i >= 1 && i <= 2 && j >= 1 && j <= 2 && k >= 1 && k <= 2;
        EXPECT_EQ(g(i, j, k) < 0, in) << i << j << k;
      }
  // Half a voxel (world units) from the surface at an inside face voxel.
  EXPECT_NEAR(g(1, 1, 1), -0.25, 1e-6);
  EXPECT_NEAR(g(0, 1, 1), 0.25, 1e-6);
}

TEST(VtiIo, BadFiles) {
  struct Case { const char* file; const char* needle; };
  const Case cases[] = {
      {"not_a_vti.vti", "not an XML file"},
      {"no_point_data.vti", "no point data"},
      {"polydata.vtp", "PolyData file, not ImageData"},
      {"does_not_exist.vti", "cannot open"},
      {"garbage.bin", "not an XML file"},
  };
  for (const Case& c : cases) {
    const std::string path = kData + c.file;
    Expected<VtiGrid3> r = read_vti(path);
    ASSERT_FALSE(r) << c.file;
    EXPECT_NE(r.error().message.find(path), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(c.needle), std::string::npos) << c.file << ": " << r.error().message;
  }
}

TEST(VtiIo, NanAndNothingInsideRejected) {
  TempDir tmp;
  Grid3f g(3, 3, 3, 1.0f);
  ASSERT_TRUE(write_vti(tmp.file("out.vti"), g));
  Expected<VtiGrid3> r = read_vti(tmp.file("out.vti"));
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("out.vti"), std::string::npos);
  VtiReadOptions lenient;
  lenient.validate = false;
  EXPECT_TRUE(read_vti(tmp.file("out.vti"), lenient));
  g(1, 1, 1) = std::nanf("");
  ASSERT_TRUE(write_vti(tmp.file("nan.vti"), g));
  r = read_vti(tmp.file("nan.vti"));
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("NaN"), std::string::npos) << r.error().message;
}

TEST(VtiIo, FailedWriteLeavesNoFile) {
  TempDir tmp;
  EXPECT_FALSE(write_vti(tmp.file("nodir/a.vti"), Grid3f(2, 2, 2)));
  EXPECT_FALSE(write_vti(tmp.file("empty.vti"), Grid3f()));
  Grid3f bad(2, 2, 2);
  bad.set_spacing(Vec3d(1, 0, 1));
  EXPECT_FALSE(write_vti(tmp.file("bad.vti"), bad));
  EXPECT_EQ(tmp.count(), 0u);
}

TEST(VtiIo, TruncatedFileIsAnError) {
  TempDir tmp;
  Grid3f g(8, 8, 8, 1.0f);
  g(3, 3, 3) = -1.0f;
  for (bool compress : {true, false}) {
    VtiWriteOptions wo;
    wo.compress = compress;
    ASSERT_TRUE(write_vti(tmp.file("full.vti"), g, wo));
    std::ifstream in(tmp.file("full.vti"), std::ios::binary);
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (size_t cut : {all.size() / 3, all.size() - 40}) {
      const std::string path = tmp.file("cut.vti");
      { std::ofstream(path, std::ios::binary) << all.substr(0, cut); }
      Expected<VtiGrid3> r = read_vti(path);
      ASSERT_FALSE(r) << "cut at " << cut << " of " << all.size() << (compress ? " (compressed)" : " (raw)");
      EXPECT_NE(r.error().message.find(path), std::string::npos);
    }
  }
}
