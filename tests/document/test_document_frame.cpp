// Document tests of the part's frame: meshes open in their own frame (DocumentOptions::align), the
// frame commands (turn_frame, snap_frame, set_frame) voxelize the input's surface again in the new
// frame as one undoable edit, grids refuse them, the script commands parse and round-trip, and an
// export of an aligned model lies where the input did.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/document/command_json.h"
#include "core/document/document.h"
#include "core/mesh/mesh_io.h"

using namespace prismcad;

namespace {

const std::string kAssets = std::string(PRISMCAD_ASSETS_DIR) + "/";
// An L-bracket prism 40 x 24 x 16 turned 25 degrees about (1, 2, 3) (tests/screenshots/data).
const std::string kTurned = std::string(PRISMCAD_SOURCE_DIR) + "/tests/screenshots/data/turned_bracket.stl";
const std::string kGrid = kAssets + "samples/bracket.npy";

void open_and_wait(Document& d, const std::string& path) {
  ASSERT_TRUE(d.apply(cmd::Open{path}));
  d.wait_idle();
  ASSERT_NE(d.model(), nullptr) << (d.error() ? d.error()->message : "");
}

Vec3d extent(const Document& d) { return d.model()->bounds.hi - d.model()->bounds.lo; }

double max_diff(const Mat3d& a, const Mat3d& b) {
  double m = 0;
  for (size_t k = 0; k < 9; ++k) m = std::max(m, std::abs(a.m[k] - b.m[k]));
  return m;
}

Mat3d rotation_of(const Document& d) {
  const InputAlignment& al = d.model()->alignment;
  return al.rotated ? al.rotation : Mat3d::identity();
}

}  // namespace

TEST(DocumentFrame, MeshOpensInItsOwnFrame) {
  Document d;
  open_and_wait(d, kTurned);
  const InputAlignment& al = d.model()->alignment;
  EXPECT_EQ(al.mode, AlignMode::Auto);
  EXPECT_TRUE(al.rotated);
  EXPECT_NEAR(al.angle_degrees, 25.0, 0.2);
  EXPECT_EQ(al.method, "normals");
  EXPECT_GT(al.agreeing_share, 0.9);
  ASSERT_NE(d.model()->source, nullptr);
  // Aligned, the bracket's box is its own 40 x 24 x 16 (in some axis order), not the turned part's.
  Vec3d e = extent(d);
  double s[3] = {e.x, e.y, e.z};
  std::sort(s, s + 3);
  EXPECT_NEAR(s[0], 16, 1.0);
  EXPECT_NEAR(s[1], 24, 1.0);
  EXPECT_NEAR(s[2], 40, 1.0);
}

TEST(DocumentFrame, AlignNoneKeepsTheInputPose) {
  DocumentOptions o;
  o.align = AlignMode::None;
  Document d(o);
  open_and_wait(d, kTurned);
  EXPECT_FALSE(d.model()->alignment.rotated);
  const Box3d input = mesh_bounds(d.model()->source->mesh);
  EXPECT_NEAR(extent(d).x, (input.hi - input.lo).x, 1.0);
}

TEST(DocumentFrame, QuarterTurnIsAnUndoableEdit) {
  Document d;
  open_and_wait(d, kTurned);
  const Model* before = d.model();
  const Mat3d r0 = rotation_of(d);
  const Vec3d e0 = extent(d);
  ASSERT_TRUE(d.apply(cmd::TurnFrame{2, 1}));
  d.wait_idle();
  ASSERT_FALSE(d.error()) << d.error()->message;
  ASSERT_NE(d.model(), before);
  EXPECT_EQ(d.model()->alignment.mode, AlignMode::Given);
  // A quarter turn about z: x -> y, y -> -x, applied after the frame found.
  const Mat3d qz = Mat3d::from_rows({0, -1, 0}, {1, 0, 0}, {0, 0, 1});
  EXPECT_LT(max_diff(rotation_of(d), qz * r0), 1e-9);
  EXPECT_NEAR(extent(d).x, e0.y, 1.0);
  EXPECT_NEAR(extent(d).y, e0.x, 1.0);
  EXPECT_NEAR(extent(d).z, e0.z, 1.0);

  ASSERT_TRUE(d.apply(cmd::Undo{}));
  d.wait_idle();
  EXPECT_EQ(d.model(), before);
  ASSERT_TRUE(d.apply(cmd::Redo{}));
  d.wait_idle();
  EXPECT_LT(max_diff(rotation_of(d), qz * r0), 1e-9);
  // Four quarter turns come back to the frame found.
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(d.apply(cmd::TurnFrame{2, 1}));
    d.wait_idle();
  }
  EXPECT_LT(max_diff(rotation_of(d), r0), 1e-9);
  // Zero quarters change nothing (no undo state).
  const Model* m = d.model();
  ASSERT_TRUE(d.apply(cmd::TurnFrame{0, 4}));
  d.wait_idle();
  EXPECT_EQ(d.model(), m);
}

TEST(DocumentFrame, SnapTakesTheFaceNormalToZ) {
  Document d;
  open_and_wait(d, kTurned);
  const Mat3d r0 = rotation_of(d);
  const Vec3d e0 = extent(d);
  ASSERT_TRUE(d.apply(cmd::SnapFrame{{1, 0, 0}}));  // the face looking along +x becomes the top
  d.wait_idle();
  ASSERT_FALSE(d.error()) << d.error()->message;
  const Mat3d turn = rotation_of(d) * r0.transposed();
  const Vec3d z = turn * Vec3d{1, 0, 0};
  EXPECT_NEAR(z.z, 1.0, 1e-9);
  EXPECT_NEAR(extent(d).z, e0.x, 1.0);
  // Snapping the top again changes nothing visible; the straight-down face flips the part over.
  ASSERT_TRUE(d.apply(cmd::SnapFrame{{0, 0, -1}}));
  d.wait_idle();
  EXPECT_NEAR(extent(d).z, e0.x, 1.0);
  EXPECT_NEAR((rotation_of(d) * r0.transposed() * Vec3d{1, 0, 0}).z, -1.0, 1e-9);
  // A zero normal is an error that leaves the document as it was.
  const Model* m = d.model();
  EXPECT_FALSE(d.apply(cmd::SnapFrame{{0, 0, 0}}));
  ASSERT_TRUE(d.error());
  EXPECT_EQ(d.model(), m);
}

TEST(DocumentFrame, SetFrameNoneThenAuto) {
  Document d;
  open_and_wait(d, kTurned);
  ASSERT_TRUE(d.apply(cmd::SetFrame{"none"}));
  d.wait_idle();
  EXPECT_FALSE(d.model()->alignment.rotated);
  ASSERT_TRUE(d.apply(cmd::SetFrame{"auto"}));
  d.wait_idle();
  EXPECT_TRUE(d.model()->alignment.rotated);
  EXPECT_NEAR(d.model()->alignment.angle_degrees, 25.0, 0.2);
  ASSERT_TRUE(d.apply(cmd::SetFrame{"0,0,1,90"}));  // axis-angle, as --align takes it
  d.wait_idle();
  EXPECT_NEAR(d.model()->alignment.angle_degrees, 90.0, 1e-6);
  const Model* m = d.model();
  EXPECT_FALSE(d.apply(cmd::SetFrame{"sideways"}));
  ASSERT_TRUE(d.error());
  EXPECT_NE(d.error()->message.find("sideways"), std::string::npos);
  EXPECT_EQ(d.model(), m);
  // Undo walks back through every frame edit to the frame found on opening.
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(d.apply(cmd::Undo{}));
  d.wait_idle();
  EXPECT_NEAR(d.model()->alignment.angle_degrees, 25.0, 0.2);
  EXPECT_EQ(d.model()->alignment.mode, AlignMode::Auto);
}

TEST(DocumentFrame, GridsKeepTheirFrame) {
  Document d;
  open_and_wait(d, kGrid);
  EXPECT_EQ(d.model()->source, nullptr);
  EXPECT_FALSE(d.model()->alignment.rotated);
  const Model* m = d.model();
  EXPECT_FALSE(d.apply(cmd::TurnFrame{0, 1}));
  ASSERT_TRUE(d.error());
  EXPECT_NE(d.error()->message.find("voxel grid"), std::string::npos) << d.error()->message;
  EXPECT_EQ(d.model(), m);
  EXPECT_FALSE(d.apply(cmd::TurnFrame{3, 1}));  // no such axis
}

TEST(DocumentFrame, ScriptCommandsParseAndRoundTrip) {
  auto s = parse_script(R"([{"turn_frame": {"axis": "y", "quarters": -1}}, {"turn_frame": {"axis": "x"}},
                            {"snap_frame": [0, 1, 0]}, {"set_frame": "auto"}, {"panel": "frame"}])");
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->size(), 5u);
  const auto* t = std::get_if<cmd::TurnFrame>(&(*s)[0]);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->axis, 1);
  EXPECT_EQ(t->quarters, -1);
  EXPECT_EQ(std::get<cmd::TurnFrame>((*s)[1]).quarters, 1);
  EXPECT_EQ(std::get<cmd::SnapFrame>((*s)[2]).normal[1], 1.0);
  EXPECT_EQ(std::get<cmd::SetFrame>((*s)[3]).align, "auto");
  EXPECT_EQ(std::get<cmd::Panel>((*s)[4]).id, PanelId::Frame);
  for (const Command& c : *s) {
    auto back = parse_script("[" + command_to_json(c) + "]");
    ASSERT_TRUE(back) << command_to_json(c);
    EXPECT_EQ(command_to_json((*back)[0]), command_to_json(c));
  }
  for (const char* bad : {R"([{"turn_frame": {"axis": "w"}}])", R"([{"turn_frame": {"axis": "x", "quarters": 0.5}}])",
                          R"([{"snap_frame": [0, 1]}])", R"([{"set_frame": 3}])"}) {
    auto b = parse_script(bad);
    EXPECT_FALSE(b) << bad;
    if (!b) {
      EXPECT_NE(b.error().message.find("script entry 0"), std::string::npos);
    }
  }
}

TEST(DocumentFrame, ExportLiesWhereTheInputDid) {
  for (const char* f : {"weights/extrusion_net.pt", "weights/profile_ae.pt", "templates/retrieval_index.bin"})
    if (!std::filesystem::exists(kAssets + f)) GTEST_SKIP() << "no " << f;
  DocumentOptions o;
  o.extrusion_weights = kAssets + "weights/extrusion_net.pt";
  o.heads.orientations = OrientationSet::Paper3;
  o.heads.surfaces = false;
  o.assets = {o.extrusion_weights, kAssets + "weights/profile_ae.pt", kAssets + "templates/retrieval_index.bin",
              kAssets + "templates"};
  Document d(o);
  open_and_wait(d, kTurned);
  d.wait_idle();
  ASSERT_NE(d.cad_preview(), nullptr) << (d.error() ? d.error()->message : "");
  const std::string out = (std::filesystem::temp_directory_path() / "prismcad_frame_export.stl").string();
  ASSERT_TRUE(d.apply(cmd::Export{ExportFormat::Stl, out}));
  d.wait_idle();
  ASSERT_FALSE(d.error()) << d.error()->message;
  auto mesh = read_mesh(out);
  ASSERT_TRUE(mesh) << mesh.error().message;
  std::filesystem::remove(out);
  // The exported solid lies on the turned input: the same box within about a voxel (0.7 mm here).
  const Box3d a = mesh_bounds(*mesh), b = mesh_bounds(d.model()->source->mesh);
  EXPECT_LT(norm(a.lo - b.lo), 1.5);
  EXPECT_LT(norm(a.hi - b.hi), 1.5);
}
