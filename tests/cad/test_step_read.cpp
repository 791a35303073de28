// STEP input: the fixtures of tests/data/step (the plate with holes, Fusion 360 styling, an illegal
// presentation type, AP242, inches, two bodies, an assembly) read with their analytic volumes,
// triangulated closed, voxelized with the right inside fraction; entities that failed to load are
// skipped when no solid uses them and refused when the geometry does; bad files give errors naming
// the file. Optional: the CAx-IF plate xr2-ct-214 (PRISMCAD_EXTERNAL_DATA, tests/common/external_data.h).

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
#include <regex>

#include "core/cad/step_read.h"
#include "core/mesh/voxelize.h"
#include "tests/common/external_data.h"

using namespace prismcad;
namespace fs = std::filesystem;

namespace {

std::string fixture(const std::string& name) { return std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/step/" + name; }

// The plate of tests/data/step: 180 x 150 x 20 mm, four holes of diameter 20 and one of 40.
const std::string kPlate = fixture("plate_holes.step");
const double kPlateVolume = 180.0 * 150.0 * 20.0 - 20.0 * M_PI * (4 * 10.0 * 10.0 + 20.0 * 20.0);
// The CAx-IF round-robin plate (bug3883_xr2-ct-214), when PRISMCAD_EXTERNAL_DATA holds it.
const char* kThirdPartyPlate = "step/bug3883_xr2-ct-214_plate.stp";

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// The number of the first entity of the text whose keyword is `keyword` ("COLOUR_RGB"), or "".
std::string first_id(const std::string& text, const std::string& keyword) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex("#([0-9]+)=" + keyword + "\\("))) return "";
  return m[1];
}

/// `text` with the first match of `pattern` replaced by `replacement` (ECMAScript $1 groups); fails the
/// test when nothing matches.
std::string replace_first(const std::string& text, const std::string& pattern, const std::string& replacement) {
  const std::regex re(pattern);
  EXPECT_TRUE(std::regex_search(text, re)) << "no match for " << pattern;
  return std::regex_replace(text, re, replacement, std::regex_constants::format_first_only);
}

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
  EXPECT_TRUE(m->skipped.empty());
  EXPECT_NEAR(m->volume / kPlateVolume, 1.0, 1e-6);
  EXPECT_NEAR(m->bounds.lo.x, 0.0, 1e-6);
  EXPECT_NEAR(m->bounds.hi.x, 180.0, 1e-6);
  EXPECT_NEAR(m->bounds.hi.y, 150.0, 1e-6);
  EXPECT_NEAR(m->bounds.hi.z, 20.0, 1e-6);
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
    const std::string all = read_text(kPlate);
    ASSERT_FALSE(all.empty());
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

// Each fixture with its analytic volume (mm³), solid count and bounds (mm). See tests/data/step/README.md.
struct FixtureCase {
  const char* file;
  double volume;
  int solids;
  Box3d bounds;
  size_t skipped;  ///< entities that failed to load and that no solid uses
};

Box3d box(double x0, double y0, double z0, double x1, double y1, double z1) {
  Box3d b;
  b.add({x0, y0, z0});
  b.add({x1, y1, z1});
  return b;
}

TEST(StepRead, FixturesLoadWithTheirAnalyticVolume) {
  const double inch3 = 25.4 * 25.4 * 25.4;
  const FixtureCase cases[] = {
      {"plate_holes.step", kPlateVolume, 1, box(0, 0, 0, 180, 150, 20), 0},
      {"fusion_style_unset_rendering.step", 60.0 * 40 * 10 - M_PI * 8 * 8 * 10, 1, box(0, 0, 0, 60, 40, 10), 2},
      {"presentation_illegal_type.step", 50.0 * 30 * 12 - 2 * M_PI * 4 * 4 * 12, 1, box(-25, -15, 0, 25, 15, 12), 1},
      {"ap242_header.step", 80.0 * 50 * 15 - 2 * M_PI * 6 * 6 * 15, 1, box(0, 0, 0, 80, 50, 15), 0},
      // 4 x 3 x 1 in with a hole of diameter 1 in: read in mm.
      {"inch_units.step", (12.0 - M_PI * 0.25) * inch3, 1, box(0, 0, 0, 101.6, 76.2, 25.4), 0},
      {"two_bodies.step", 50.0 * 40 * 10 + 60.0 * 30 * 25 - M_PI * 7 * 7 * 25, 2, box(0, 0, 0, 130, 40, 25), 0},
      // The part (40 x 30 x 10, a hole of diameter 10) at the origin and, turned 90° about z, at (100, 20, 5).
      {"assembly_two_instances.step", 2 * (40.0 * 30 * 10 - M_PI * 5 * 5 * 10), 2, box(0, 0, 0, 100, 60, 15), 0},
  };
  for (const FixtureCase& c : cases) {
    SCOPED_TRACE(c.file);
    Expected<StepModel> m = read_step(fixture(c.file));
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m->solid_count, c.solids);
    EXPECT_NEAR(m->volume / c.volume, 1.0, 1e-6) << m->volume << " mm3, analytic " << c.volume;
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(m->bounds.lo[a], c.bounds.lo[a], 1e-4) << "axis " << a;
      EXPECT_NEAR(m->bounds.hi[a], c.bounds.hi[a], 1e-4) << "axis " << a;
    }
    // The triangles are placed like the solids (the assembly's second instance included).
    EXPECT_TRUE(m->edges.closed()) << m->edges.summary();
    EXPECT_NEAR(signed_volume(m->mesh) / c.volume, 1.0, 0.01);
    const Box3d mb = mesh_bounds(m->mesh);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(mb.lo[a], c.bounds.lo[a], 1e-3 * norm(c.bounds.size()));
      EXPECT_NEAR(mb.hi[a], c.bounds.hi[a], 1e-3 * norm(c.bounds.size()));
    }
    EXPECT_EQ(m->skipped.size(), c.skipped);
    EXPECT_EQ(m->warnings.size(), c.skipped > 0 ? 1u : 0u) << (m->warnings.empty() ? "" : m->warnings.front());
    std::printf("%-36s %d solid(s), volume %.6f mm3 (analytic %.6f), %zu skipped\n", c.file, m->solid_count,
                m->volume, c.volume, m->skipped.size());
  }
}

// Fusion 360 writes SURFACE_STYLE_RENDERING_WITH_PROPERTIES($,...): OCCT fails to load the entity
// (the rendering method is an enumeration). Only styling refers to it: the solid loads, the two
// renderings are listed and summed up in one warning.
TEST(StepRead, UnsetRenderingMethodIsSkippedWithAWarning) {
  Expected<StepModel> m = read_step(fixture("fusion_style_unset_rendering.step"));
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(m->skipped.size(), 2u);
  for (const StepSkippedEntity& s : m->skipped) {
    EXPECT_EQ(s.type, "SURFACE_STYLE_RENDERING_WITH_PROPERTIES");
    EXPECT_EQ(s.label.rfind('#', 0), 0u) << s.label;
    EXPECT_NE(s.reason.find("rendering_method"), std::string::npos) << s.reason;
  }
  ASSERT_EQ(m->warnings.size(), 1u);
  const std::string& w = m->warnings.front();
  EXPECT_EQ(w.rfind("skipped 2 entities that no solid uses", 0), 0u) << w;
  EXPECT_NE(w.find("SURFACE_STYLE_RENDERING_WITH_PROPERTIES " + m->skipped[0].label + ", " + m->skipped[1].label),
            std::string::npos)
      << w;
  std::printf("warning: %s\n", w.c_str());
}

// A POINT_STYLE whose marker is a colour: "Entity has illegal type". Skipped likewise.
TEST(StepRead, PresentationEntityOfIllegalTypeIsSkipped) {
  Expected<StepModel> m = read_step(fixture("presentation_illegal_type.step"));
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(m->skipped.size(), 1u);
  EXPECT_EQ(m->skipped[0].type, "POINT_STYLE");
  EXPECT_NE(m->skipped[0].reason.find("(marker) : Entity has illegal type"), std::string::npos) << m->skipped[0].reason;
  ASSERT_EQ(m->warnings.size(), 1u);
  EXPECT_NE(m->warnings[0].find("skipped 1 entity that no solid uses"), std::string::npos) << m->warnings[0];
}

// What the geometry uses stays fatal: the files are the fixtures with one reference of the geometry
// or of the product structure pointed at an entity of the wrong type. Transferred anyway with
// STEPControl_Reader (OCCT 7.6.3), the first crashes (SIGSEGV), the plate comes out with no solid
// and the inch block in inches (25.4³ times too small); the assembly ones happen to transfer.
TEST(StepRead, FailedEntitiesThatTheShapeUsesAreRefused) {
  TempDir tmp;
  struct Mutation {
    const char* fixture;
    const char* what;
    std::string (*apply)(const std::string&);
    const char* needle;
  };
  const Mutation mutations[] = {
      // The fixture's geometry hangs off SHAPE_REPRESENTATION_RELATIONSHIP (Fusion 360's layout): a
      // VECTOR's direction replaced by a colour is reached through the relationship. The skipped
      // styling is counted in the message too.
      {"fusion_style_unset_rendering.step", "vector of a line",
       [](const std::string& t) {
         return replace_first(t, "(=VECTOR\\('',)#[0-9]+", "$1#" + first_id(t, "COLOUR_RGB"));
       },
       "entity failed to load (entity #"},
      // A face's plane given a product where its placement belongs.
      {"plate_holes.step", "plane placement",
       [](const std::string& t) { return replace_first(t, "(=PLANE\\('',)#[0-9]+", "$1#" + first_id(t, "PRODUCT")); },
       " PLANE: "},
      // The assembly's second placement (ITEM_DEFINED_TRANSFORMATION) pointed at a product: only the
      // representation relationship of the assembly reaches it.
      {"assembly_two_instances.step", "assembly placement",
       [](const std::string& t) {
         return replace_first(t, "(=ITEM_DEFINED_TRANSFORMATION\\('','',#[0-9]+,)#[0-9]+", "$1#" + first_id(t, "PRODUCT"));
       },
       " ITEM_DEFINED_TRANSFORMATION: "},
      // A NEXT_ASSEMBLY_USAGE_OCCURRENCE whose related product definition (the part) is a product.
      {"assembly_two_instances.step", "assembly usage",
       [](const std::string& t) {
         return replace_first(t, "(=NEXT_ASSEMBLY_USAGE_OCCURRENCE\\('1','block:1','',#[0-9]+,)#[0-9]+",
                              "$1#" + first_id(t, "PRODUCT"));
       },
       " NEXT_ASSEMBLY_USAGE_OCCURRENCE: "},
      // The length unit of the representation context: an inch file whose conversion factor is broken.
      {"inch_units.step", "length unit",
       [](const std::string& t) {
         return replace_first(t, "(=LENGTH_MEASURE_WITH_UNIT\\(LENGTH_MEASURE\\(25.4\\),)#[0-9]+",
                              "$1#" + first_id(t, "PRODUCT"));
       },
       " LENGTH_MEASURE_WITH_UNIT: "},
  };
  for (const Mutation& mu : mutations) {
    SCOPED_TRACE(std::string(mu.fixture) + ": " + mu.what);
    const std::string text = read_text(fixture(mu.fixture));
    ASSERT_FALSE(text.empty());
    const std::string broken = mu.apply(text);
    ASSERT_NE(broken, text);
    const std::string path = tmp.file(std::string("broken_") + mu.fixture);
    { std::ofstream(path, std::ios::binary) << broken; }
    Expected<StepModel> r = read_step(path);
    ASSERT_FALSE(r) << "accepted with volume " << r->volume;
    EXPECT_EQ(r.error().kind, ErrorKind::Format);
    EXPECT_EQ(r.error().message.rfind(path + ": malformed STEP data: ", 0), 0u) << r.error().message;
    EXPECT_NE(r.error().message.find(mu.needle), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("and the shape uses it"), std::string::npos) << r.error().message;
    std::printf("%s (%s): %s\n", mu.fixture, mu.what, r.error().message.c_str());
  }
  // The Fusion-style file also has the two skipped renderings: the message counts them.
  const std::string fusion = tmp.file("broken_fusion_style_unset_rendering.step");
  Expected<StepModel> r = read_step(fusion);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("(and 2 that no solid uses)"), std::string::npos) << r.error().message;
}

// The CAx-IF round-robin plate the tests used before the fixtures (optional: third-party data).
TEST(StepRead, ThirdPartyPlateIsClosedWithItsValidationVolume) {
  const std::string p = prismcad::testing::external_data_file(kThirdPartyPlate);
  if (p.empty()) GTEST_SKIP() << prismcad::testing::external_data_missing(kThirdPartyPlate);
  Expected<StepModel> m = read_step(p);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_GE(m->solid_count, 1);
  EXPECT_TRUE(m->edges.closed()) << m->edges.summary();
  EXPECT_TRUE(m->warnings.empty()) << m->warnings.front();
  // The file's own validation property gives the volume as 530575.245529 mm³.
  EXPECT_NEAR(m->volume / 530575.245529, 1.0, 1e-3);
  EXPECT_NEAR(signed_volume(m->mesh) / m->volume, 1.0, 0.005);
  const Vec3d s = m->bounds.size();
  EXPECT_NEAR(s.x, 180.0, 1e-3);
  EXPECT_NEAR(s.y, 150.0, 1e-3);
  EXPECT_NEAR(s.z, 20.0, 1e-3);
}
