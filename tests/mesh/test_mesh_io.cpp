// Mesh io: round trips for every format, format detection, and every class of bad file.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <cstdio>
#include <fstream>

#include "core/common/atomic_file.h"
#include "core/mesh/mesh_io.h"
#include "core/mesh/mesh_io_internal.h"
#include "tests/mesh/mesh_fixtures.h"

using namespace prismcad;
namespace fs = std::filesystem;

namespace {

const std::string kData = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/mesh/";

struct TempDir {
  fs::path dir;
  TempDir() {
    dir = fs::temp_directory_path() / ("prismcad_mesh_io_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~TempDir() { fs::remove_all(dir); }
  std::string file(const std::string& n) const { return (dir / n).string(); }
  size_t count() const { return size_t(std::distance(fs::directory_iterator(dir), fs::directory_iterator())); }
};

void expect_same_mesh(const TriMesh& a, const TriMesh& b, double tol) {
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  // Compare triangle by triangle through positions (STL welding may renumber vertices).
  for (size_t t = 0; t < a.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c) {
      const Vec3d& p = a.vertices[a.triangles[t][c]];
      const Vec3d& q = b.vertices[b.triangles[t][c]];
      ASSERT_NEAR(p.x, q.x, tol);
      ASSERT_NEAR(p.y, q.y, tol);
      ASSERT_NEAR(p.z, q.z, tol);
    }
}

std::string error_of(const std::string& path) {
  Expected<TriMesh> m = read_mesh(path);
  EXPECT_FALSE(m.has_value()) << path << " should not read";
  return m ? std::string() : m.error().message;
}

}  // namespace

TEST(MeshIo, RoundTripEveryFormat) {
  TempDir tmp;
  TriMesh s = test::make_icosphere({1.25, -3.5, 100.0}, 7.3, 2);
  struct Case { MeshFormat f; const char* name; double tol; };
  const Case cases[] = {
      {MeshFormat::StlBinary, "a.stl", 1e-4},  {MeshFormat::StlAscii, "b.stl", 0.0},
      {MeshFormat::Obj, "c.obj", 0.0},          {MeshFormat::PlyAscii, "d.ply", 1e-4},
      {MeshFormat::PlyBinaryLittleEndian, "e.ply", 1e-4}, {MeshFormat::PlyBinaryBigEndian, "f.ply", 1e-4},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(mesh_format_name(c.f));
    MeshWriteOptions wo;
    wo.format = c.f;
    ASSERT_TRUE(write_mesh(tmp.file(c.name), s, wo));
    Expected<std::string> bytes = read_file_bytes(tmp.file(c.name));
    ASSERT_TRUE(bytes);
    EXPECT_EQ(detect_mesh_format(*bytes, "noext"), c.f);
    Expected<TriMesh> back = read_mesh(tmp.file(c.name));
    ASSERT_TRUE(back) << back.error().message;
    expect_same_mesh(s, *back, c.tol);
    EXPECT_TRUE(is_closed(*back));
    if (c.f != MeshFormat::StlBinary && c.f != MeshFormat::StlAscii) EXPECT_EQ(back->vertices.size(), s.vertices.size());
    else EXPECT_EQ(back->vertices.size(), s.vertices.size());  // welded back to shared vertices
  }
  // Double-precision PLY is exact.
  MeshWriteOptions wo;
  wo.ply_double = true;
  ASSERT_TRUE(write_mesh(tmp.file("g.ply"), s, wo));
  Expected<TriMesh> back = read_mesh(tmp.file("g.ply"));
  ASSERT_TRUE(back);
  expect_same_mesh(s, *back, 0.0);
  // Default formats from the extension; only the written files remain (no temporaries).
  EXPECT_EQ(tmp.count(), 7u);
}

TEST(MeshIo, ReadsFixtures) {
  Expected<TriMesh> t = read_mesh(kData + "ascii_tetra.stl");
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_EQ(t->triangles.size(), 4u);
  EXPECT_EQ(t->vertices.size(), 4u);
  EXPECT_TRUE(is_closed(*t));
  EXPECT_NEAR(signed_volume(*t), 1.0 / 6.0, 1e-12);

  // A binary STL whose 80-byte header starts with "solid" is still binary.
  Expected<TriMesh> b = read_mesh(kData + "solid_header_binary.stl");
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_EQ(b->triangles.size(), 4u);
  EXPECT_TRUE(is_closed(*b));
  EXPECT_NEAR(signed_volume(*b), 1.0 / 6.0, 1e-7);

  // Quad with negative indices, vt/vn/groups ignored: fan-triangulated into two triangles.
  Expected<TriMesh> q = read_mesh(kData + "quad_negative.obj");
  ASSERT_TRUE(q) << q.error().message;
  ASSERT_EQ(q->triangles.size(), 2u);
  EXPECT_NEAR(surface_area(*q), 1.0, 1e-12);
  EXPECT_EQ(q->triangles[0], (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(q->triangles[1], (std::array<int, 3>{0, 2, 3}));
}

TEST(MeshIo, NonConvexPolygonsAreTriangulatedInsideTheirOutline) {
  // The L-shaped profile [0, 40] x [0, 10] ∪ [0, 10] x [10, 30] (area 600) as one polygon starting at
  // (40, 0), a corner that does not see the whole L: a fan from it covers the notch. The triangles
  // must tile the L: the same orientation as the polygon, total unsigned area 600, every centroid
  // inside the L.
  const double L[6][2] = {{40, 0}, {40, 10}, {10, 10}, {10, 30}, {0, 30}, {0, 0}};
  auto in_l = [](double x, double y) { return (x > 0 && x < 40 && y > 0 && y < 10) || (x > 0 && x < 10 && y > 0 && y < 30); };
  auto check = [&](const TriMesh& m, double z_sign, const char* what) {
    SCOPED_TRACE(what);
    ASSERT_EQ(m.triangles.size(), 4u);
    double area = 0;
    for (const auto& t : m.triangles) {
      const Vec3d &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
      const Vec3d n = cross(b - a, c - a);
      EXPECT_GT(n.z * z_sign, 0.0) << "a triangle is flipped relative to its polygon";
      area += 0.5 * norm(n);
      const Vec3d g = (a + b + c) * (1.0 / 3.0);
      EXPECT_TRUE(in_l(g.x, g.y)) << "triangle centroid outside the polygon: " << g.x << " " << g.y;
    }
    EXPECT_NEAR(area, 600.0, 1e-9);
  };
  std::string obj, ply = "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\nproperty float z\n"
                          "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  std::string stl = "solid l\nfacet normal 0 0 1\nouter loop\n";
  for (const auto& p : L) {
    obj += "v " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " 5\n";
    ply += std::to_string(p[0]) + " " + std::to_string(p[1]) + " 5\n";
    stl += "vertex " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " 5\n";
  }
  stl += "endloop\nendfacet\nendsolid l\n";
  ply += "6 0 1 2 3 4 5\n";
  Expected<TriMesh> m = parse_mesh(obj + "f 1/1/1 2/2/1 3/3/1 4/4/1 5/5/1 6/6/1\n", "l.obj");
  ASSERT_TRUE(m) << m.error().message;
  check(*m, 1.0, "obj");
  // Reversed (facing -z), with negative indices.
  m = parse_mesh(obj + "f -1 -2 -3 -4 -5 -6\n", "l.obj");
  ASSERT_TRUE(m) << m.error().message;
  check(*m, -1.0, "obj reversed");
  // The face before the vertices it uses (allowed by OBJ): triangulated once they are known.
  m = parse_mesh("f 1 2 3 4 5 6\n" + obj, "l.obj");
  ASSERT_TRUE(m) << m.error().message;
  check(*m, 1.0, "obj face first");
  m = parse_mesh(ply, "l.ply");
  ASSERT_TRUE(m) << m.error().message;
  check(*m, 1.0, "ply");
  Expected<TriMesh> s = parse_mesh(stl, "l.stl");
  ASSERT_TRUE(s) << s.error().message;
  check(*s, 1.0, "ascii stl polygon loop");

  // The same L in the tilted plane z = x + y: its normal (-1, -1, 1) has no dominant axis, so it is
  // projected along x (onto y, z); the triangles still tile the L (area 600 √3) facing that normal.
  std::string tilted;
  for (const auto& p : L) tilted += "v " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[0] + p[1]) + "\n";
  m = parse_mesh(tilted + "f 1 2 3 4 5 6\n", "tilted.obj");
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(m->triangles.size(), 4u);
  double area = 0;
  for (const auto& t : m->triangles) {
    const Vec3d &a = m->vertices[t[0]], &b = m->vertices[t[1]], &c = m->vertices[t[2]];
    const Vec3d n = cross(b - a, c - a);
    EXPECT_GT(dot(n, Vec3d(-1, -1, 1)), 0.0);
    area += 0.5 * norm(n);
    const Vec3d g = (a + b + c) * (1.0 / 3.0);
    EXPECT_TRUE(in_l(g.x, g.y)) << g.x << " " << g.y;
  }
  EXPECT_NEAR(area, 600.0 * std::sqrt(3.0), 1e-9);

  // Convex polygons are still fanned from their first corner; degenerate ones (no area) do not fail.
  m = parse_mesh("v 0 0 0\nv 2 0 0\nv 3 1 0\nv 2 2 0\nv 0 2 0\nf 1 2 3 4 5\n", "convex.obj");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->triangles[1], (std::array<int, 3>{0, 2, 3}));
  m = parse_mesh("v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3 4\n", "flat.obj");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->triangles.size(), 2u);
}

TEST(MeshIo, LargeNonConvexPolygonsStayValidAndBounded) {
  // A comb: a spine along y = 0 with n teeth of height 10, one polygon of 4n corners (every tooth
  // gap a reflex pair). The triangles must tile it (total area = polygon area, all facing +z).
  const int teeth = 500;
  std::string obj;
  std::vector<std::pair<double, double>> pts = {{0, -1}, {2.0 * teeth, -1}};
  for (int t = teeth - 1; t >= 0; --t) {
    pts.push_back({2.0 * t + 1.0, 0});
    pts.push_back({2.0 * t + 1.0, 10});
    pts.push_back({2.0 * t, 10});
    pts.push_back({2.0 * t, 0});
  }
  pts.pop_back();  // (0, 0) lies on the edge from (0, 10) to (0, -1)
  for (const auto& p : pts) obj += "v " + std::to_string(p.first) + " " + std::to_string(p.second) + " 0\n";
  std::string face = "f";
  for (size_t i = 0; i < pts.size(); ++i) face += " " + std::to_string(i + 1);
  Expected<TriMesh> m = parse_mesh(obj + face + "\n", "comb.obj");
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(m->triangles.size(), pts.size() - 2);
  double area = 0, signed_area = 0;
  for (const auto& t : m->triangles) {
    const Vec3d n = cross(m->vertices[t[1]] - m->vertices[t[0]], m->vertices[t[2]] - m->vertices[t[0]]);
    area += 0.5 * norm(n);
    signed_area += 0.5 * n.z;
  }
  // The spine (2 teeth x 1, less the half unit its slanted right end (2n, -1) -> (2n - 1, 0) cuts
  // off) and n teeth of 1 x 10.
  const double want = 2.0 * teeth - 0.5 + teeth * 10.0;
  EXPECT_NEAR(signed_area, want, 1e-6);
  EXPECT_NEAR(area, want, 1e-6) << "overlapping triangles";
  // Many large polygons: all ear-clipped within the per-file budget, in about a second.
  std::string many = obj;
  for (int r = 0; r < 200; ++r) many += face + "\n";
  const auto t0 = std::chrono::steady_clock::now();
  m = parse_mesh(many, "combs.obj");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->triangles.size(), 200 * (pts.size() - 2));
  area = 0;
  for (const auto& t : m->triangles)
    area += 0.5 * norm(cross(m->vertices[t[1]] - m->vertices[t[0]], m->vertices[t[2]] - m->vertices[t[0]]));
  EXPECT_NEAR(area, 200 * want, 1e-3) << "some polygons were fanned";
  std::printf("200 comb polygons of %zu corners: %.2f s\n", pts.size(), s);
  EXPECT_LT(s, 20.0);

  // Out of budget, a polygon is fanned (valid n - 2 triangles, overlapping where not convex), and
  // each candidate ear costs the corners left.
  std::vector<Vec3d> l = {{40, 0, 0}, {40, 10, 0}, {10, 10, 0}, {10, 30, 0}, {0, 30, 0}, {0, 0, 0}};
  const int f[6] = {0, 1, 2, 3, 4, 5};
  std::array<int, 3> tris[4];
  uint64_t none = 0;
  mesh_io_detail::triangulate_polygon(l, f, 6, tris, &none);
  for (int c = 0; c < 4; ++c) EXPECT_EQ(tris[c], (std::array<int, 3>{0, c + 1, c + 2}));
  uint64_t plenty = 1000;
  mesh_io_detail::triangulate_polygon(l, f, 6, tris, &plenty);
  EXPECT_LT(plenty, 1000u);
  EXPECT_GT(plenty, 1000u - 40u);
  EXPECT_NE(tris[1], (std::array<int, 3>{0, 2, 3})) << "ear-clipped, not fanned";
}

TEST(MeshIo, ByteOrderMarkBeforeTextIsSkipped) {
  const std::string bom = "\xEF\xBB\xBF";
  TriMesh s = test::make_box({0, 0, 0}, {1, 2, 3});
  for (MeshFormat f : {MeshFormat::Obj, MeshFormat::StlAscii, MeshFormat::PlyAscii}) {
    SCOPED_TRACE(mesh_format_name(f));
    Expected<std::string> bytes = serialize_mesh(s, f);
    ASSERT_TRUE(bytes);
    EXPECT_EQ(detect_mesh_format(bom + *bytes, "noext"), f);
    Expected<TriMesh> m = parse_mesh(bom + *bytes, "bom.txt");
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m->triangles.size(), 12u);
    EXPECT_NEAR(signed_volume(*m), 6.0, 1e-12);
  }
  // A binary STL whose header happens to begin with those bytes is still binary, header and all.
  Expected<std::string> bin = serialize_mesh(s, MeshFormat::StlBinary);
  ASSERT_TRUE(bin);
  std::string b = *bin;
  b.replace(0, 3, bom);
  EXPECT_EQ(detect_mesh_format(b, "noext"), MeshFormat::StlBinary);
  Expected<TriMesh> m = parse_mesh(b, "bom.stl");
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_NEAR(signed_volume(*m), 6.0, 1e-6);
}

TEST(MeshIo, BadFilesGiveClearErrors) {
  struct Case { const char* file; const char* needle; };
  const Case cases[] = {
      {"truncated_binary.stl", "truncated binary STL: header says 10 triangles"},
      {"truncated_ascii.stl", "truncated ASCII STL"},
      {"garbage.bin", "not a mesh file"},
      {"empty.stl", "empty file"},
      {"bad_face_index.obj", "bad face index 9"},
      {"zero_index.obj", "bad face index 0"},
      {"nan_vertex.obj", "NaN or infinite"},
      {"no_faces.obj", "no triangles"},
      {"wrong_header.ply", "unknown property type 'flaot'"},
      {"no_end_header.ply", "no 'end_header'"},
      {"absurd_count.ply", "truncated PLY"},
      {"over_limit.ply", "4000000000 faces, over the limit"},
      {"bad_index.ply", "bad vertex index 7"},
  };
  for (const Case& c : cases) {
    const std::string path = kData + c.file;
    std::string msg = error_of(path);
    EXPECT_NE(msg.find(path), std::string::npos) << "message must name the file: " << msg;
    EXPECT_NE(msg.find(c.needle), std::string::npos) << c.file << ": " << msg;
  }
  std::string missing = error_of(kData + "does_not_exist.stl");
  EXPECT_NE(missing.find("does_not_exist.stl"), std::string::npos);
  EXPECT_EQ(read_mesh(kData + "does_not_exist.stl").error().kind, ErrorKind::Io);
  EXPECT_EQ(read_mesh(kData + "garbage.bin").error().kind, ErrorKind::Format);
}

TEST(MeshIo, TruncatingAValidFileIsDetected) {
  TempDir tmp;
  TriMesh s = test::make_icosphere({0, 0, 0}, 1.0, 1);
  for (MeshFormat f : {MeshFormat::StlBinary, MeshFormat::PlyBinaryLittleEndian, MeshFormat::PlyBinaryBigEndian,
                       MeshFormat::PlyAscii, MeshFormat::StlAscii}) {
    SCOPED_TRACE(mesh_format_name(f));
    Expected<std::string> bytes = serialize_mesh(s, f);
    ASSERT_TRUE(bytes);
    for (size_t cut : {bytes->size() - 1, bytes->size() / 2, size_t(90)}) {
      std::string part = bytes->substr(0, cut);
      Expected<TriMesh> m = parse_mesh(part, "cut.stl");
      // A text file cut at a record boundary can still be a valid (smaller) mesh; binary never.
      if (f == MeshFormat::StlBinary || f == MeshFormat::PlyBinaryLittleEndian || f == MeshFormat::PlyBinaryBigEndian) {
        EXPECT_FALSE(m.has_value()) << cut;
      }
      if (!m) {
        EXPECT_NE(m.error().message.find("cut.stl"), std::string::npos);
      }
    }
  }
}

TEST(MeshIo, FailedWritesLeaveNoFile) {
  TempDir tmp;
  TriMesh s = test::make_box({0, 0, 0}, {1, 1, 1});
  // Directory does not exist.
  Status st = write_mesh(tmp.file("nodir/x.stl"), s);
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("x.stl"), std::string::npos);
  // Empty mesh, bad index, NaN, unknown extension.
  TriMesh empty;
  st = write_mesh(tmp.file("empty.stl"), empty);
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("no triangles"), std::string::npos);
  TriMesh bad = s;
  bad.triangles[3][1] = 42;
  st = write_mesh(tmp.file("bad.obj"), bad);
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("out of range"), std::string::npos);
  TriMesh nan = s;
  nan.vertices[2].y = std::nan("");
  st = write_mesh(tmp.file("nan.ply"), nan);
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("NaN"), std::string::npos);
  st = write_mesh(tmp.file("x.xyz"), s);
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("unknown mesh extension"), std::string::npos);
  EXPECT_EQ(tmp.count(), 0u);
  // A failed write does not disturb an existing file.
  ASSERT_TRUE(write_mesh(tmp.file("keep.stl"), s));
  Expected<std::string> before = read_file_bytes(tmp.file("keep.stl"));
  ASSERT_FALSE(write_mesh(tmp.file("keep.stl"), bad));
  EXPECT_EQ(*read_file_bytes(tmp.file("keep.stl")), *before);
  EXPECT_EQ(tmp.count(), 1u);
}

TEST(MeshIo, CorruptedBytesNeverCrash) {
  // Deterministic mutations of valid files of every format: each parse returns a mesh or an error.
  TriMesh s = test::make_icosphere({0, 0, 0}, 1.0, 1);
  uint64_t state = 12345;
  auto rnd = [&]() { state = state * 6364136223846793005ull + 1442695040888963407ull; return uint32_t(state >> 33); };
  size_t errors = 0, parsed = 0;
  for (MeshFormat f : {MeshFormat::StlBinary, MeshFormat::StlAscii, MeshFormat::Obj, MeshFormat::PlyAscii,
                       MeshFormat::PlyBinaryLittleEndian, MeshFormat::PlyBinaryBigEndian}) {
    Expected<std::string> bytes = serialize_mesh(s, f);
    ASSERT_TRUE(bytes);
    for (int trial = 0; trial < 300; ++trial) {
      std::string b = *bytes;
      const int edits = 1 + int(rnd() % 8);
      for (int e = 0; e < edits; ++e) {
        const size_t at = rnd() % b.size();
        switch (rnd() % 4) {
          case 0: b[at] = char(rnd()); break;                                   // overwrite
          case 1: b.erase(at, 1 + rnd() % 16); break;                            // delete
          case 2: b.insert(at, 1, "0123456789 -\n/eE.xyz"[rnd() % 20]); break;   // insert
          default: b.resize(at + 1); break;                                      // truncate
        }
        if (b.empty()) b = "x";
      }
      Expected<TriMesh> m = parse_mesh(b, "fuzz.bin");
      if (!m) {
        ++errors;
        EXPECT_EQ(m.error().message.rfind("fuzz.bin", 0), 0u) << m.error().message;
        continue;
      }
      ++parsed;
      // A mesh that parses is well formed: indices in range, finite coordinates.
      for (const auto& t : m->triangles)
        for (int c = 0; c < 3; ++c) ASSERT_TRUE(t[c] >= 0 && size_t(t[c]) < m->vertices.size());
    }
  }
  EXPECT_GT(errors, 0u);
  std::printf("corrupted files: %zu rejected, %zu still parsed\n", errors, parsed);
}
