// Document tests of the fine input in the GUI: a mesh opens with its own (aligned) triangles as the
// surface the viewer shows and the network's 64³ grid's surface beside it, a voxel file above 64³ with
// its own resolution's surface; the fine resolution is an undoable, scripted setting that makes the
// model again (the frame kept); the network grid toggle is an undoable display edit; the deviation
// target is exact to a mesh and the fine SDF of a grid, and the CAD preview is measured against it.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "core/document/command_json.h"
#include "core/document/deviation_target.h"
#include "core/document/document.h"
#include "core/mesh/marching_cubes.h"
#include "core/mesh/mesh_io.h"
#include "core/mesh/triangle_bvh.h"
#include "core/voxel/normalize.h"
#include "core/voxel/npy_io.h"

namespace fs = std::filesystem;
using namespace prismcad;

namespace {

const std::string kAssets = std::string(PRISMCAD_ASSETS_DIR) + "/";
// An L-bracket prism 40 x 24 x 16 turned 25 degrees about (1, 2, 3) (tests/screenshots/data).
const std::string kTurned = std::string(PRISMCAD_SOURCE_DIR) + "/tests/screenshots/data/turned_bracket.stl";
// A 40 x 30 x 20 box with a 10 x 10 square hole through it along z (tests/data/mesh/README.md).
const std::string kHoledBox = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/mesh/dup_vertices_holed_box.stl";
const std::string kGrid = kAssets + "samples/bracket.npy";

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("prismcad_fine_" + std::to_string(::getpid()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string file(const std::string& n) const { return (path / n).string(); }
};

void open_and_wait(Document& d, const std::string& path) {
  ASSERT_TRUE(d.apply(cmd::Open{path}));
  d.wait_idle();
  ASSERT_NE(d.model(), nullptr) << (d.error() ? d.error()->message : "");
}

bool have_assets() {
  for (const char* f : {"weights/extrusion_net.pt", "weights/profile_ae.pt", "templates/retrieval_index.bin"})
    if (!fs::exists(kAssets + f)) return false;
  return true;
}

DocumentOptions pipeline_options() {
  DocumentOptions o;
  o.extrusion_weights = kAssets + "weights/extrusion_net.pt";
  o.heads.orientations = OrientationSet::Paper3;
  o.heads.surfaces = false;
  o.assets = {o.extrusion_weights, kAssets + "weights/profile_ae.pt", kAssets + "templates/retrieval_index.bin",
              kAssets + "templates"};
  return o;
}

/// Signed distance of a sphere of radius r about c, sampled on an n³ grid (voxel units).
Grid3f sphere_sdf(int n, Vec3d c, double r) {
  Grid3f g(n, n, n, 0.0f);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) g(i, j, k) = float(norm(Vec3d{i + 0.5, j + 0.5, k + 0.5} - c) - r);
  return g;
}

/// A scan-like STL plate: the marching cubes of a 100 x 60 x 8 plate with four round holes (radius 6)
/// and one of radius 9, sampled every unit, written to `path`.
void write_plate_stl(const std::string& path) {
  const int nx = 108, ny = 68, nz = 16;
  Grid3f g(nx, ny, nz, 0.0f);
  const double holes[5][3] = {{16, 16, 6}, {88, 16, 6}, {16, 48, 6}, {88, 48, 6}, {52, 32, 9}};
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        const Vec3d c{i + 0.5, j + 0.5, k + 0.5};
        const double dx = std::max(4 - c.x, c.x - 104), dy = std::max(4 - c.y, c.y - 64), dz = std::max(4 - c.z, c.z - 12);
        const double out = std::sqrt(std::pow(std::max(dx, 0.0), 2) + std::pow(std::max(dy, 0.0), 2) + std::pow(std::max(dz, 0.0), 2));
        double d = out > 0 ? out : std::max({dx, dy, dz});
        for (const auto& h : holes) d = std::max(d, h[2] - std::hypot(c.x - h[0], c.y - h[1]));
        g(i, j, k) = float(d);
      }
  auto mesh = marching_cubes(g);
  ASSERT_TRUE(mesh);
  ASSERT_TRUE(write_mesh(path, *mesh));
}

double max_vertex_distance(const TriMesh& from, const TriMesh& to) {
  TriangleBvh bvh(to);
  double worst = 0;
  for (const Vec3d& p : from.vertices) worst = std::max(worst, std::sqrt(bvh.closest(p, 1e300).distance2));
  return worst;
}

}  // namespace

TEST(DocumentFine, MeshShowsItsOwnTrianglesInTheAlignedFrame) {
  Document d;
  open_and_wait(d, kTurned);
  const Model& m = *d.model();
  EXPECT_EQ(m.fine_resolution, 256);
  ASSERT_NE(m.aligned_mesh, nullptr);
  EXPECT_TRUE(m.alignment.rotated);
  // The shown surface is the input's own triangles (creases split: the same triangles), turned into
  // the frame the grid is in: it lies on the 64³ grid's surface to within a voxel, and on the source.
  EXPECT_EQ(m.surface.triangle_count(), m.source->mesh.triangles.size());
  EXPECT_EQ(m.surface.triangle_count(), m.aligned_mesh->triangles.size());
  EXPECT_LT(max_vertex_distance(m.surface, *m.aligned_mesh), 1e-9);
  const double voxel = m.sdf.spacing().x;
  EXPECT_LT(max_vertex_distance(m.surface, m.network_surface), 1.0 * voxel);
  EXPECT_LT(max_vertex_distance(m.network_surface, m.surface), 1.0 * voxel);
  // Not the same mesh: the network grid's surface is the marching cubes of the 64³ grid.
  EXPECT_NE(m.network_surface.triangle_count(), m.surface.triangle_count());
  EXPECT_NE(m.surface_label.find("mesh"), std::string::npos) << m.surface_label;
  // The fit box stays the 64³ surface's, so the camera does not move when the toggle flips.
  const Box3d nb = mesh_bounds(m.network_surface);
  EXPECT_NEAR(norm(nb.lo - m.bounds.lo), 0.0, 1e-12);
}

TEST(DocumentFine, FineOffShowsThe64GridAsBefore) {
  DocumentOptions o;
  o.fine_resolution = 0;
  Document d(o);
  open_and_wait(d, kTurned);
  const Model& m = *d.model();
  EXPECT_EQ(m.fine_resolution, 0);
  EXPECT_EQ(m.fine, nullptr);
  EXPECT_EQ(m.aligned_mesh, nullptr);
  EXPECT_EQ(m.surface.triangle_count(), m.network_surface.triangle_count());
  EXPECT_EQ(m.surface.vertices, m.network_surface.vertices);
}

TEST(DocumentFine, GridAbove64ShowsItsOwnResolution) {
  TempDir dir;
  const std::string path = dir.file("sphere128.npy");
  ASSERT_TRUE(write_npy(path, sphere_sdf(128, {64, 64, 64}, 40)));
  Document d;
  open_and_wait(d, path);
  const Model& m = *d.model();
  EXPECT_EQ(m.sdf.nx(), 128);
  EXPECT_EQ(m.aligned_mesh, nullptr);
  EXPECT_NE(m.surface_label.find("128x128x128"), std::string::npos) << m.surface_label;
  // Marching cubes at 128³ against the 64³ canonical resample (the sphere 60 voxels across there, 80
  // here): (80 / 60)² = 1.8 times the triangles, and both on the sphere (world units: the file's voxels).
  EXPECT_GT(double(m.surface.triangle_count()), 1.5 * double(m.network_surface.triangle_count()));
  for (const TriMesh* s : {&m.surface, &m.network_surface}) {
    double worst = 0;
    for (const Vec3d& p : s->vertices) worst = std::max(worst, std::abs(norm(p - Vec3d{64, 64, 64}) - 40));
    EXPECT_LT(worst, s == &m.surface ? 0.05 : 0.5);
  }
}

TEST(DocumentFine, FineResolutionIsAnUndoableScriptedEdit) {
  Document d;
  // Without a model the setting waits for the next open.
  ASSERT_TRUE(d.apply(cmd::SetFineResolution{128}));
  EXPECT_EQ(d.state().fine_resolution, 128);
  open_and_wait(d, kTurned);
  EXPECT_EQ(d.model()->fine_resolution, 128);
  EXPECT_EQ(d.model()->fine->n, 128);
  const Model* opened = d.model();
  const Mat3d rot = opened->alignment.rotation;

  ASSERT_TRUE(d.apply(cmd::SetFineResolution{256}));
  d.wait_idle();
  ASSERT_FALSE(d.error()) << d.error()->message;
  ASSERT_NE(d.model(), opened);
  EXPECT_EQ(d.state().fine_resolution, 256);
  EXPECT_EQ(d.model()->fine->n, 256);
  // The same frame, and its record: the model is made again, not aligned again.
  EXPECT_TRUE(d.model()->alignment.rotated);
  for (size_t k = 0; k < 9; ++k) EXPECT_NEAR(d.model()->alignment.rotation.m[k], rot.m[k], 1e-12);
  EXPECT_EQ(d.model()->alignment.method, opened->alignment.method);
  EXPECT_EQ(d.model()->surface.triangle_count(), opened->surface.triangle_count());
  EXPECT_NEAR(norm(d.model()->alignment.centre - opened->alignment.centre), 0.0, 1e-9);
  EXPECT_EQ(d.model()->surface.vertices, opened->surface.vertices);  // the same aligned triangles

  ASSERT_TRUE(d.apply(cmd::SetFineResolution{0}));
  d.wait_idle();
  EXPECT_EQ(d.model()->fine, nullptr);
  EXPECT_EQ(d.model()->aligned_mesh, nullptr);

  ASSERT_TRUE(d.apply(cmd::Undo{}));
  EXPECT_EQ(d.state().fine_resolution, 256);
  EXPECT_EQ(d.model()->fine->n, 256);
  ASSERT_TRUE(d.apply(cmd::Undo{}));
  EXPECT_EQ(d.model(), opened);
  EXPECT_EQ(d.state().fine_resolution, 128);

  // Bad values change nothing and say why.
  for (int bad : {-64, 100, 2048}) {
    EXPECT_FALSE(d.apply(cmd::SetFineResolution{bad}));
    ASSERT_TRUE(d.error());
    EXPECT_NE(d.error()->message.find("multiple of 64"), std::string::npos);
    EXPECT_EQ(d.model(), opened);
  }

  // Scripts: "fine" and "network_grid" parse and round-trip.
  auto s = parse_script(R"([{"fine": 512}, {"fine": "off"}, {"network_grid": true}])");
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->size(), 3u);
  EXPECT_EQ(std::get<cmd::SetFineResolution>((*s)[0]).cells, 512);
  EXPECT_EQ(std::get<cmd::SetFineResolution>((*s)[1]).cells, 0);
  EXPECT_TRUE(std::get<cmd::SetNetworkGrid>((*s)[2]).on);
  EXPECT_EQ(command_to_json((*s)[0]), R"({"fine":512})");
  EXPECT_EQ(command_to_json((*s)[2]), R"({"network_grid":true})");
  EXPECT_FALSE(parse_script(R"([{"fine": "fine"}])"));
  EXPECT_FALSE(parse_script(R"([{"network_grid": 1}])"));
}

TEST(DocumentFine, GridFileGoneGivesAClearError) {
  TempDir dir;
  const std::string path = dir.file("sphere128.npy");
  ASSERT_TRUE(write_npy(path, sphere_sdf(128, {64, 64, 64}, 40)));
  Document d;
  open_and_wait(d, path);
  const Model* opened = d.model();
  fs::remove(path);
  ASSERT_TRUE(d.apply(cmd::SetFineResolution{128}));  // queued: the read fails on the worker
  d.wait_idle();
  ASSERT_TRUE(d.error());
  EXPECT_NE(d.error()->message.find("sphere128.npy"), std::string::npos) << d.error()->message;
  EXPECT_EQ(d.model(), opened);
  EXPECT_EQ(d.state().fine_resolution, 256);
}

TEST(DocumentFine, NetworkGridToggleIsUndoable) {
  Document d;
  open_and_wait(d, kGrid);
  EXPECT_FALSE(d.state().network_grid);
  ASSERT_TRUE(d.apply(cmd::SetNetworkGrid{true}));
  EXPECT_TRUE(d.state().network_grid);
  ASSERT_TRUE(d.apply(cmd::Undo{}));
  EXPECT_FALSE(d.state().network_grid);
  ASSERT_TRUE(d.apply(cmd::Redo{}));
  EXPECT_TRUE(d.state().network_grid);
}

TEST(DeviationTarget, ExactToTheMeshAndFineSdfOfAGrid) {
  Document d;
  open_and_wait(d, kHoledBox);
  const Model& m = *d.model();
  auto t = make_deviation_target(m);
  ASSERT_EQ(t->source, DeviationSource::Mesh);
  EXPECT_NE(t->label.find("exact"), std::string::npos);
  // The box is 40 x 30 x 20 with a 10 x 10 hole along z through x in [15, 25], y in [10, 20]; opened
  // without a turn, in its own coordinates.
  ASSERT_FALSE(m.alignment.rotated);
  EXPECT_NEAR(t->distance({20, 15, 25}), std::sqrt(50.0), 1e-9);  // over the hole: its rim 5 across, 5 down
  EXPECT_NEAR(t->distance({5, 5, 23}), 3.0, 1e-9);       // 3 above the top face
  EXPECT_NEAR(t->distance({5, 5, 18}), -2.0, 1e-9);      // 2 below the top face, inside
  EXPECT_NEAR(t->distance({5, 5, 19.9}), -0.1, 1e-9);    // just inside: the winding number's sign
  EXPECT_NEAR(t->distance({20, 15, 10}), 5.0, 1e-9);     // in the hole, 5 from its walls
  EXPECT_NEAR(t->distance({-1, 5, 10}), 1.0, 1e-9);      // just outside the x = 0 face
  // Every triangle's outward side is known (the box's walls are 10 or more units thick).
  for (signed char o : t->orientation) EXPECT_EQ(o, 1);

  // Inconsistent winding (every third triangle reversed): the orientations say so, and the signs agree
  // with the fine input (ray parity, right however the triangles are wound) on both sides of the faces;
  // the winding number alone would be wrong next to a reversed triangle.
  Document f;
  open_and_wait(f, std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/mesh/flipped_l_bracket.stl");
  auto tf = make_deviation_target(*f.model());
  ASSERT_EQ(tf->source, DeviationSource::Mesh);
  int plus = 0, minus = 0;
  for (signed char o : tf->orientation) (o > 0 ? plus : o < 0 ? minus : plus) += o != 0;
  EXPECT_GT(minus, 0);
  EXPECT_GT(plus, minus);
  const TriMesh& fm = *tf->mesh;
  for (size_t i = 0; i < fm.triangles.size(); i += 3) {
    const auto& tr = fm.triangles[i];
    const Vec3d a = fm.vertices[size_t(tr[0])], b = fm.vertices[size_t(tr[1])], e = fm.vertices[size_t(tr[2])];
    const Vec3d c = (a + b + e) / 3.0, n = normalized(cross(b - a, e - a)) * 0.6;
    for (Vec3d q : {c + n, c - n}) {
      const double dq = tf->distance(q);
      EXPECT_LE(std::abs(dq), 0.6 + 1e-9);
      if (std::abs(dq) > tf->far_band) EXPECT_EQ(dq < 0, tf->fine_inside(q)) << "triangle " << i;
    }
  }

  // A fine grid: the sphere's fine SDF within a cell of the true distance near its surface.
  TempDir dir;
  const std::string path = dir.file("sphere128.npy");
  ASSERT_TRUE(write_npy(path, sphere_sdf(128, {64, 64, 64}, 40)));
  Document g;
  open_and_wait(g, path);
  auto ts = make_deviation_target(*g.model());
  ASSERT_EQ(ts->source, DeviationSource::FineSdf);
  EXPECT_NE(ts->label.find("256"), std::string::npos) << ts->label;
  const double gcell = 80.0 / 60.0 / 4.0;  // file voxels per fine cell
  for (double r : {36.0, 39.0, 41.0, 44.0})
    for (Vec3d dirv : {Vec3d{1, 0, 0}, normalized(Vec3d{1, 1, 0}), normalized(Vec3d{1, 2, 3})}) {
      const Vec3d p = Vec3d{64, 64, 64} + dirv * r;
      EXPECT_NEAR(ts->distance(p), r - 40, gcell) << r;
    }
  // The viewer's copy is the same field, coarser.
  EXPECT_LE(std::max({ts->display.nx(), ts->display.ny(), ts->display.nz()}), 160);
  EXPECT_NEAR(sample_extrapolated(ts->display, Vec3d{64, 64, 64} + Vec3d{1, 0, 0} * 42.0), 2.0, 2 * gcell);

  // Without a fine input: the model's grid, as before.
  DocumentOptions o;
  o.fine_resolution = 0;
  Document c(o);
  open_and_wait(c, kHoledBox);
  auto tc = make_deviation_target(*c.model());
  EXPECT_EQ(tc->source, DeviationSource::Grid64);
  EXPECT_EQ(tc->sdf.nx(), c.model()->sdf.nx());
}

TEST(DocumentFine, CadDeviationIsMeasuredAgainstTheFineInput) {
  if (!have_assets()) GTEST_SKIP() << "no reconstruction assets";
  TempDir dir;
  const std::string plate = dir.file("plate.stl");
  write_plate_stl(plate);
  for (const std::string& path : {kHoledBox, plate, kGrid, kAssets + "samples/angle.npy"}) {
    Document d(pipeline_options());
    open_and_wait(d, path);
    ASSERT_FALSE(d.error()) << d.error()->message;
    const CadPreview* cad = d.cad_preview();
    ASSERT_NE(cad, nullptr) << path;
    ASSERT_NE(d.deviation_target(), nullptr);
    const bool mesh = path == kHoledBox || path == plate;
    // A 64³ grid's fine input has nothing finer: the grid itself, as before.
    EXPECT_EQ(cad->deviation_source, mesh ? DeviationSource::Mesh : DeviationSource::Grid64) << path;
    EXPECT_EQ(cad->deviation_label, d.deviation_target()->label);
    if (cad->surface.empty()) continue;
    // Each vertex's deviation is the target's distance there; the 64³ grid's (the measure before)
    // is beside it for the report.
    const DeviationTarget& t = *d.deviation_target();
    auto g = grid_deviation_target(d.model()->sdf);
    double fine_sum = 0, grid_sum = 0;
    for (size_t i = 0; i < cad->surface.vertices.size(); ++i) {
      EXPECT_NEAR(cad->deviation[i], t.distance(cad->surface.vertices[i]), 1e-5);
      fine_sum += std::abs(cad->deviation[i]);
      grid_sum += std::abs(g->distance(cad->surface.vertices[i]));
    }
    const double n = double(cad->surface.vertices.size());
    EXPECT_NEAR(cad->mean_abs_deviation, fine_sum / n, 1e-6);
    std::printf("%s: mean |d| %.4f against %s, %.4f against the 64³ grid (%zu vertices, voxel %.4f; target %.0f ms, "
                "preview %.0f ms)\n",
                fs::path(path).filename().c_str(), fine_sum / n, t.label.c_str(), grid_sum / n,
                cad->surface.vertices.size(), d.model()->canonical->transform.scale, t.build_ms, cad->rebuild_ms);
  }
}
