// STEP input: the shared plate (CAX-IF xr2-ct-214) read, triangulated closed, volumes consistent,
// voxelized with the right inside fraction; bad files give errors naming the file.

#include <gtest/gtest.h>

#include <BRepBuilderAPI_MakeFace.hxx>
#include <TopoDS_Face.hxx>
#include <STEPControl_Writer.hxx>
#include <gp_Pln.hxx>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/cad/step_read.h"
#include "core/mesh/voxelize.h"

using namespace prismcad;
namespace fs = std::filesystem;

namespace {

const std::string kPlate = std::string(PRISMCAD_SHARED_DIR) + "/data/step/bug3883_xr2-ct-214_plate.stp";

struct TempDir {
  fs::path dir;
  TempDir() {
    dir = fs::temp_directory_path() / ("prismcad_step_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~TempDir() { fs::remove_all(dir); }
  std::string file(const std::string& n) const { return (dir / n).string(); }
};

}  // namespace

TEST(StepRead, PlateIsClosedWithConsistentVolume) {
  Expected<StepModel> m = read_step(kPlate);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_GE(m->solid_count, 1);
  EXPECT_GT(m->face_count, 0);
  EXPECT_TRUE(m->edges.closed()) << m->edges.summary();
  EXPECT_TRUE(m->warnings.empty()) << m->warnings.front();
  // The file's own validation property gives the volume as 530575.245529 mm³.
  EXPECT_NEAR(m->volume / 530575.245529, 1.0, 1e-3);
  const double mesh_volume = signed_volume(m->mesh);
  EXPECT_GT(mesh_volume, 0) << "faces must point outward";
  EXPECT_NEAR(mesh_volume / m->volume, 1.0, 0.005);
  const Box3d mb = mesh_bounds(m->mesh);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(mb.lo[a], m->bounds.lo[a], 1e-3 * norm(m->bounds.size()));
    EXPECT_NEAR(mb.hi[a], m->bounds.hi[a], 1e-3 * norm(m->bounds.size()));
  }
  std::printf("plate: %d solids, %d faces, %zu triangles, volume %.1f mm3 (mesh %.1f), bounds %.1f x %.1f x %.1f mm\n",
              m->solid_count, m->face_count, m->mesh.triangles.size(), m->volume, mesh_volume, m->bounds.size().x,
              m->bounds.size().y, m->bounds.size().z);
}

TEST(StepRead, PlateVoxelizedInsideFractionMatchesVolume) {
  Expected<StepModel> m = read_step(kPlate);
  ASSERT_TRUE(m) << m.error().message;
  const Vec3d s = m->bounds.size();
  const double expected = m->volume / (s.x * s.y * s.z);
  Expected<VoxelizeResult> v = voxelize_in_bounds(m->mesh, m->bounds, 64);
  ASSERT_TRUE(v) << v.error().message;
  EXPECT_TRUE(v->warnings.empty()) << v->warnings.front();
  const double fraction = double(v->inside_voxels) / double(v->sdf.size());
  std::printf("plate voxelized in its bounds: inside fraction %.4f, volume / bounds volume %.4f\n", fraction, expected);
  EXPECT_NEAR(fraction / expected, 1.0, 0.02);

  // Canonical frame (cubic voxels of 3 mm, margin 2): the 20 mm plate is under 7 voxels thick, so
  // count partial voxels from the SDF (a voxel at signed distance d holds clamp(0.5 - d, 0, 1)).
  Expected<VoxelizeResult> c = voxelize_canonical(m->mesh);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_DOUBLE_EQ(c->transform.scale, 180.0 / 60.0);
  double partial = 0;
  for (float d : c->sdf.values()) partial += std::clamp(0.5 - double(d), 0.0, 1.0);
  const double canon_volume = partial * c->transform.scale * c->transform.scale * c->transform.scale;
  std::printf("plate canonical: %zu inside voxels, sub-voxel volume %.1f mm3\n", c->inside_voxels, canon_volume);
  EXPECT_NEAR(canon_volume / m->volume, 1.0, 0.02);
}

TEST(StepRead, DeflectionOptionControlsTessellation) {
  StepReadOptions coarse;
  coarse.relative_deflection = 0.05;
  coarse.angular_deflection = 1.0;
  StepReadOptions fine;
  fine.relative_deflection = 0.0002;
  fine.angular_deflection = 0.1;
  Expected<StepModel> a = read_step(kPlate, coarse);
  Expected<StepModel> b = read_step(kPlate, fine);
  ASSERT_TRUE(a && b);
  EXPECT_TRUE(a->edges.closed() && b->edges.closed());
  EXPECT_LT(a->mesh.triangles.size(), b->mesh.triangles.size());
  EXPECT_LT(std::abs(signed_volume(b->mesh) - b->volume), std::abs(signed_volume(a->mesh) - a->volume));
}

TEST(StepRead, BadFilesNameTheFile) {
  TempDir tmp;
  const std::string missing = tmp.file("missing.step");
  Expected<StepModel> r = read_step(missing);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, ErrorKind::Io);
  EXPECT_NE(r.error().message.find(missing), std::string::npos);

  const std::string text = tmp.file("text.step");
  { std::ofstream(text) << "solid not a step file\n"; }
  r = read_step(text);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find(text), std::string::npos);
  EXPECT_NE(r.error().message.find("not a STEP file"), std::string::npos);

  const std::string empty = tmp.file("empty.stp");
  { std::ofstream(empty) << ""; }
  r = read_step(empty);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("empty file"), std::string::npos);

  // The first half of the plate: a STEP header without a complete model.
  const std::string cut = tmp.file("cut.stp");
  {
    std::ifstream in(kPlate, std::ios::binary);
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary) << all.substr(0, all.size() / 2);
  }
  r = read_step(cut);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find(cut), std::string::npos);
  std::printf("truncated STEP: %s\n", r.error().message.c_str());

  // A valid STEP file holding a single planar face: no solid.
  const std::string face = tmp.file("face.step");
  {
    BRepBuilderAPI_MakeFace mk(gp_Pln(gp::Origin(), gp::DZ()), 0.0, 10.0, 0.0, 5.0);
    STEPControl_Writer w;
    const TopoDS_Shape shape = mk.Face();
    ASSERT_EQ(w.Transfer(shape, STEPControl_AsIs), IFSelect_RetDone);
    ASSERT_EQ(w.Write(face.c_str()), IFSelect_RetDone);
  }
  r = read_step(face);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find(face), std::string::npos);
  EXPECT_NE(r.error().message.find("no solid"), std::string::npos) << r.error().message;
}
