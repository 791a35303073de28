// Parts in any pose, end to end with the shipped weights, index and templates: simple prismatic parts
// (a plate with two holes, a block with a bored boss, an L bracket with holes) are built here with
// OCCT primitives, turned by a seeded random rotation of 19-45° about a random axis and written as
// STEP and as STL (the STEP's tessellation). Each goes through the real pipeline as the CLI runs it
// (load_input with AlignMode::Auto and its default fine input of 256³, canonical_grid, input_transform,
// Reconstructor::run given the fine input) and the result, which comes
// back in the input's pose, is scored by exact IoU against the rotated ground truth: it must be
// within 0.02 of the unrotated part's result. The outputs keep the pose: the STEP written reads back
// rotated, the model JSON carries the rotation and rebuilds the same solid, and FreeCAD rebuilds the
// script to the STEP solid (Boolean IoU >= 0.999). Scan-like copies (Gaussian vertex noise of 0.5% of
// the size, 2% of the triangles removed) must stay within 0.05 of the clean result.
#include <gtest/gtest.h>

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <STEPControl_Writer.hxx>
#include <TopoDS_Shape.hxx>
#include <gp_Ax1.hxx>
#include <gp_Ax2.hxx>
#include <gp_Dir.hxx>
#include <gp_Pnt.hxx>
#include <gp_Trsf.hxx>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/cad/cad_export.h"
#include "core/cad/cad_solid.h"
#include "core/cad/freecad_export.h"
#include "core/cad/solid_metrics.h"
#include "core/cad/step_read.h"
#include "core/infer/reconstruct.h"
#include "core/input/load_input.h"
#include "core/mesh/mesh_io.h"
#include "core/model/model_json.h"
#include "core/voxel/normalize.h"

namespace prismcad {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

std::string asset(const std::string& rel) { return std::string(PRISMCAD_ASSETS_DIR) + "/" + rel; }

const Reconstructor& reconstructor() {
  static const Reconstructor* r = [] {
    ReconstructAssets a{asset("weights/extrusion_net.pt"), asset("weights/profile_ae.pt"),
                        asset("templates/retrieval_index.bin"), asset("templates")};
    auto x = Reconstructor::load(a);
    EXPECT_TRUE(x) << (x ? "" : x.error().message);
    return x ? new Reconstructor(*x) : nullptr;
  }();
  return *r;
}

const std::string& temp_dir() {
  static const std::string d = [] {
    const fs::path p = fs::temp_directory_path() / ("pc_pose_" + std::to_string(::getpid()));
    fs::create_directories(p);
    return p.string();
  }();
  return d;
}

/// Removes this process's files when the tests end.
class TempDirCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(fs::temp_directory_path() / ("pc_pose_" + std::to_string(::getpid())), ec);
  }
};
const ::testing::Environment* const kCleanup = ::testing::AddGlobalTestEnvironment(new TempDirCleanup);

// ---- the parts (mm) ----

TopoDS_Shape cylinder_z(double x, double y, double z0, double r, double h) {
  return BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(x, y, z0), gp_Dir(0, 0, 1)), r, h).Shape();
}

/// 60 x 40 x 8 plate with two through-holes of radius 5.
TopoDS_Shape plate_two_holes() {
  TopoDS_Shape s = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(60, 40, 8)).Shape();
  s = BRepAlgoAPI_Cut(s, cylinder_z(15, 20, -1, 5, 10)).Shape();
  return BRepAlgoAPI_Cut(s, cylinder_z(45, 20, -1, 5, 10)).Shape();
}

/// 50 x 40 x 16 block with a boss (radius 10, top at 30) bored through (radius 5).
TopoDS_Shape block_bored_boss() {
  TopoDS_Shape s = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(50, 40, 16)).Shape();
  s = BRepAlgoAPI_Fuse(s, cylinder_z(25, 20, 0, 10, 30)).Shape();
  return BRepAlgoAPI_Cut(s, cylinder_z(25, 20, -1, 5, 32)).Shape();
}

/// L bracket: a 50 x 30 x 8 base and an 8 x 30 x 40 upright, a hole (radius 4) through each.
TopoDS_Shape l_bracket_holes() {
  TopoDS_Shape s = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(50, 30, 8)).Shape();
  s = BRepAlgoAPI_Fuse(s, BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(8, 30, 40)).Shape()).Shape();
  s = BRepAlgoAPI_Cut(s, cylinder_z(32, 15, -1, 4, 10)).Shape();
  return BRepAlgoAPI_Cut(s, BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(-1, 15, 26), gp_Dir(1, 0, 0)), 4, 10).Shape()).Shape();
}

struct PartSpec {
  const char* name;
  TopoDS_Shape (*make)();
  unsigned seed;
};
const std::array<PartSpec, 3> kParts = {{{"plate_two_holes", plate_two_holes, 101},
                                         {"block_bored_boss", block_bored_boss, 202},
                                         {"l_bracket_holes", l_bracket_holes, 303}}};

/// A seeded rotation of 19-45° about a random axis (uniform on the sphere).
Mat3d random_rotation(unsigned seed, Vec3d* axis_out = nullptr, double* degrees_out = nullptr) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Vec3d axis{g(rng), g(rng), g(rng)};
  while (norm(axis) < 1e-3) axis = {g(rng), g(rng), g(rng)};
  axis = normalized(axis);
  const double deg = std::uniform_real_distribution<double>(19.0, 45.0)(rng);
  if (axis_out) *axis_out = axis;
  if (degrees_out) *degrees_out = deg;
  return Mat3d::rotation(axis, deg * kPi / 180.0);
}

TopoDS_Shape rotated(const TopoDS_Shape& s, const Mat3d& q, const Vec3d& about) {
  gp_Trsf r;
  // x' = about + Q (x - about)
  const Vec3d t = about - q * about;
  r.SetValues(q(0, 0), q(0, 1), q(0, 2), t.x, q(1, 0), q(1, 1), q(1, 2), t.y, q(2, 0), q(2, 1), q(2, 2), t.z);
  return BRepBuilderAPI_Transform(s, r, /*Copy=*/true).Shape();
}

bool write_shape_step(const TopoDS_Shape& s, const std::string& path) {
  STEPControl_Writer w;
  if (w.Transfer(s, STEPControl_AsIs) != IFSelect_RetDone) return false;
  return w.Write(path.c_str()) == IFSelect_RetDone;
}

/// Conforming refinement until no edge is longer than `max_edge`: each pass splits every long edge
/// at its midpoint (shared by both triangles of the edge) and each triangle into 2, 3 or 4 by how
/// many of its edges were split. Orientation is kept.
TriMesh refined(const TriMesh& m, double max_edge) {
  TriMesh out = m;
  for (int pass = 0; pass < 30; ++pass) {
    std::map<std::pair<int, int>, int> mid;
    auto key = [](int a, int b) { return std::make_pair(std::min(a, b), std::max(a, b)); };
    for (const auto& t : out.triangles)
      for (int e = 0; e < 3; ++e) {
        const int a = t[size_t(e)], b = t[size_t((e + 1) % 3)];
        if (norm(out.vertices[size_t(a)] - out.vertices[size_t(b)]) > max_edge && !mid.count(key(a, b))) {
          mid[key(a, b)] = int(out.vertices.size());
          out.vertices.push_back((out.vertices[size_t(a)] + out.vertices[size_t(b)]) * 0.5);
        }
      }
    if (mid.empty()) break;
    std::vector<std::array<int, 3>> tris;
    for (const auto& t : out.triangles) {
      int ms[3];
      int count = 0;
      for (int e = 0; e < 3; ++e) {
        auto it = mid.find(key(t[size_t(e)], t[size_t((e + 1) % 3)]));
        ms[e] = it == mid.end() ? -1 : it->second;
        count += ms[e] >= 0;
      }
      if (count == 0) {
        tris.push_back(t);
      } else if (count == 3) {
        tris.push_back({t[0], ms[0], ms[2]});
        tris.push_back({ms[0], t[1], ms[1]});
        tris.push_back({ms[2], ms[1], t[2]});
        tris.push_back({ms[0], ms[1], ms[2]});
      } else {
        // Rotate so that edge 0 (a b) is split and, for two splits, edge 1 (b c) too.
        int r = 0;
        if (count == 1) {
          while (ms[r] < 0) ++r;
        } else {
          while (!(ms[r] >= 0 && ms[(r + 1) % 3] >= 0)) ++r;
        }
        const int a = t[size_t(r)], b = t[size_t((r + 1) % 3)], c = t[size_t((r + 2) % 3)];
        const int mab = ms[r], mbc = ms[(r + 1) % 3];
        if (count == 1) {
          tris.push_back({a, mab, c});
          tris.push_back({mab, b, c});
        } else {
          tris.push_back({mab, b, mbc});
          tris.push_back({a, mab, mbc});
          tris.push_back({a, mbc, c});
        }
      }
    }
    out.triangles = std::move(tris);
  }
  return out;
}

/// Scan-like: a scan's dense triangles (the tessellation refined to edges of at most kScanEdge of
/// the longest side), every vertex moved by Gaussian noise (sigma = `sigma_share` of the longest side),
/// `drop_share` of the triangles removed (seeded).
constexpr double kScanEdge = 0.02;
TriMesh scan_like(const TriMesh& m, unsigned seed, double sigma_share = 0.005, double drop_share = 0.02) {
  std::mt19937 rng(seed);
  const Box3d b = mesh_bounds(m);
  const Vec3d size = b.hi - b.lo;
  const double longest = std::max({size.x, size.y, size.z});
  const double sigma = sigma_share * longest;
  std::normal_distribution<double> g(0.0, sigma);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const TriMesh dense = refined(m, kScanEdge * longest);
  TriMesh out;
  out.vertices = dense.vertices;
  for (auto& v : out.vertices) v = v + Vec3d{g(rng), g(rng), g(rng)};
  for (const auto& t : dense.triangles)
    if (u(rng) >= drop_share) out.triangles.push_back(t);
  return out;
}

/// The smallest angle (degrees) between rotations a and b up to the 24 rotations that permute and
/// sign the axes: the angular error of a frame whose axes are unordered and unsigned.
double frame_error_degrees(const Mat3d& a, const Mat3d& b) {
  const std::array<std::array<int, 3>, 6> perms = {{{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  double best = 180;
  for (const auto& p : perms)
    for (int s = 0; s < 8; ++s) {
      Mat3d m;
      m.m.fill(0);
      for (int r = 0; r < 3; ++r) m(r, p[size_t(r)]) = (s >> r & 1) ? -1.0 : 1.0;
      if (m.determinant() < 0) continue;
      best = std::min(best, rotation_angle(m * a * b.transposed()) * 180.0 / kPi);
    }
  return best;
}

// ---- the pipeline ----

struct Outcome {
  bool ok = false;
  std::string error;
  ReconstructResult res;
  InputAlignment alignment;
  double iou = -1;   ///< exact IoU with the ground truth, in the input's pose
  double total_ms = 0;
};

/// load_input -> canonical_grid -> input_transform -> Reconstructor::run with load_input's fine input
/// (as `prismcad reconstruct` does), scored against `truth`.
Outcome reconstruct_file(const std::string& path, AlignMode mode, const ReferenceSolid& truth, bool polygons = true) {
  Outcome o;
  const auto t0 = std::chrono::steady_clock::now();
  InputOptions io;
  io.align = mode;
  auto in = load_input(path, io);
  if (!in) return o.error = in.error().message, o;
  o.alignment = in->alignment;
  auto c = canonical_grid(*in);
  if (!c) return o.error = c.error().message, o;
  // The network's ranking (--rank bce): under the default synthesis the turned block's STL gives a
  // solid (valid, volume within 0.1 % of the truth's) whose OCCT Booleans with the truth fail at every
  // retry of exact_iou, so the pose could not be scored on it.
  ReconstructOptions opt;
  opt.rank = RankCriterion::Bce;
  if (!polygons) opt.polygon_below = 0;
  auto res = reconstructor().run(c->sdf, input_transform(*in, c->transform), opt, nullptr, in->fine);
  if (!res) return o.error = res.error().message, o;
  o.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!res->valid) return o.error = "no valid solid", o;
  auto ours = reference_solid(res->solid);
  if (!ours) return o.error = ours.error().message, o;
  auto iou = exact_iou(*ours, truth);
  if (!iou) return o.error = iou.error().message, o;
  o.iou = iou->iou;
  o.res = std::move(*res);
  o.ok = true;
  return o;
}

struct PartRuns {
  std::string dir;
  Mat3d q;                 ///< the rotation applied to the part
  Vec3d axis;
  double degrees = 0;
  ReferenceSolid truth, truth_rotated;
  std::string plain_step, rotated_step, rotated_stl;
  TriMesh rotated_mesh;    ///< the rotated STEP's tessellation (what the STL holds)
  bool files_ok = false;
};

/// Each part's files, made once per process (ctest runs every test in its own).
const PartRuns& part_files(size_t k) {
  static std::map<size_t, PartRuns> cache;
  auto it = cache.find(k);
  if (it != cache.end()) return it->second;
  PartRuns& p = cache[k];
  const PartSpec& spec = kParts[k];
  p.dir = temp_dir() + "/" + spec.name;
  fs::create_directories(p.dir);
  const TopoDS_Shape shape = spec.make();
  p.q = random_rotation(spec.seed, &p.axis, &p.degrees);
  p.plain_step = p.dir + "/plain.step";
  p.rotated_step = p.dir + "/rotated.step";
  p.rotated_stl = p.dir + "/rotated.stl";
  EXPECT_TRUE(write_shape_step(shape, p.plain_step));
  EXPECT_TRUE(write_shape_step(rotated(shape, p.q, {25, 20, 10}), p.rotated_step));
  auto a = read_step(p.plain_step);
  auto b = read_step(p.rotated_step);
  EXPECT_TRUE(a && b);
  if (!a || !b) return p;
  p.truth = a->solid;
  p.truth_rotated = b->solid;
  p.rotated_mesh = b->mesh;
  p.files_ok = bool(write_mesh(p.rotated_stl, p.rotated_mesh));
  EXPECT_TRUE(p.files_ok);
  return p;
}

void print_outcome(const char* part, const char* what, const Outcome& o, const PartRuns& p) {
  std::printf("%s %s: exact IoU %.4f, rotated %s, angle %.3f deg, alignment error %.4f deg, agreeing share %.3f, "
              "alignment %.1f ms, pipeline %.0f ms\n",
              part, what, o.iou, o.alignment.rotated ? "yes" : "no", o.alignment.angle_degrees,
              frame_error_degrees(o.alignment.rotation, p.q.transposed()), o.alignment.agreeing_share, o.alignment.ms,
              o.total_ms);
}

class PosedPart : public ::testing::TestWithParam<size_t> {};

/// One test per part (each ctest process reconstructs its part once per input): the rotated STEP and
/// STL against the unrotated part, --align none for the before/after, the outputs' pose, and a
/// scan-like copy.
TEST_P(PosedPart, RotatedCopyReconstructsAsWellAsTheUnrotatedPartInItsPose) {
  const size_t k = GetParam();
  const char* name = kParts[k].name;
  const PartRuns& p = part_files(k);
  ASSERT_TRUE(p.files_ok);
  std::printf("%s: rotated %.2f deg about (%.3f, %.3f, %.3f)\n", name, p.degrees, p.axis.x, p.axis.y, p.axis.z);
  const Outcome unrotated = reconstruct_file(p.plain_step, AlignMode::Auto, p.truth);
  ASSERT_TRUE(unrotated.ok) << unrotated.error;
  print_outcome(name, "unrotated STEP, auto", unrotated, p);
  const Outcome step_auto = reconstruct_file(p.rotated_step, AlignMode::Auto, p.truth_rotated);
  ASSERT_TRUE(step_auto.ok) << step_auto.error;
  print_outcome(name, "rotated STEP, auto", step_auto, p);
  const Outcome stl_auto = reconstruct_file(p.rotated_stl, AlignMode::Auto, p.truth_rotated);
  ASSERT_TRUE(stl_auto.ok) << stl_auto.error;
  print_outcome(name, "rotated STL, auto", stl_auto, p);
  const Outcome step_none = reconstruct_file(p.rotated_step, AlignMode::None, p.truth_rotated);
  print_outcome(name, "rotated STEP, none", step_none, p);

  // An axis-aligned part is not turned: today's behaviour.
  EXPECT_FALSE(unrotated.alignment.rotated);
  EXPECT_TRUE(unrotated.res.model.transform.axis_aligned());
  EXPECT_EQ(model_to_json(unrotated.res.model)["transform"].count("rotation"), 0u);  // old files stay as they were
  EXPECT_GT(unrotated.iou, 0.5);
  // The rotated copies are turned back by the rotation applied (up to the axes' order and signs) and
  // reconstruct as well as the unrotated part, scored in the input's pose.
  for (const Outcome* o : {&step_auto, &stl_auto}) {
    EXPECT_TRUE(o->alignment.rotated);
    EXPECT_NEAR(o->alignment.angle_degrees, p.degrees, 0.5);
    EXPECT_LT(frame_error_degrees(o->alignment.rotation, p.q.transposed()), 0.1);
    EXPECT_GT(o->alignment.agreeing_share, 0.5);
    EXPECT_FALSE(o->res.model.transform.axis_aligned());
    EXPECT_GE(o->iou, unrotated.iou - 0.02);
  }
  // --align none is the pipeline as it was: the rotated copy fits worse (or not at all).
  EXPECT_FALSE(step_none.alignment.rotated);
  EXPECT_LT(step_none.ok ? step_none.iou : 0.0, step_auto.iou - 0.02);

  // Outputs. STEP: reads back in the rotated pose, with the solid's volume and bounds.
  const ReconstructResult& r = stl_auto.res;
  ASSERT_TRUE(write_step(r.solid, p.dir + "/out.step"));
  auto back = read_step(p.dir + "/out.step");
  ASSERT_TRUE(back) << back.error().message;
  auto ours = reference_solid(r.solid);
  ASSERT_TRUE(ours);
  EXPECT_NEAR(back->volume, r.solid.volume(), 1e-6 * r.solid.volume());
  // The bounds read back are the solid's own (in the rotated pose, not the aligned frame: the
  // aligned solid's box would be smaller on some axis than the rotated one's) ...
  const Box3d ob = ours->bounds(), bb = back->bounds;
  const double diag = norm(ob.hi - ob.lo);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(bb.lo[a], ob.lo[a], 1e-3 * diag) << "axis " << a;
    EXPECT_NEAR(bb.hi[a], ob.hi[a], 1e-3 * diag) << "axis " << a;
  }
  // ... and the solid read back is the result itself, in the rotated pose (exact IoU with it; against
  // the ground truth OCCT's common of the read-back block with its exactly coincident boss faces can
  // come out empty, so the pose is scored on the result above).
  auto iou_back = exact_iou(*ours, back->solid);
  ASSERT_TRUE(iou_back) << iou_back.error().message;
  EXPECT_GT(iou_back->iou, 0.999);
  // STL: the tessellation lies in the rotated pose too.
  ASSERT_TRUE(write_stl(r.solid, p.dir + "/out.stl"));
  auto stl = read_mesh(p.dir + "/out.stl");
  ASSERT_TRUE(stl);
  const Box3d sb = mesh_bounds(*stl);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(sb.lo[a], bb.lo[a], 1e-2 * diag);
    EXPECT_NEAR(sb.hi[a], bb.hi[a], 1e-2 * diag);
  }
  // Model JSON: the rotation is written, read back bit for bit, and build_solid (prismcad build)
  // gives the same solid in the same pose.
  ASSERT_TRUE(write_model_file(p.dir + "/out.json", r.model));
  std::ifstream f(p.dir + "/out.json");
  std::stringstream text;
  text << f.rdbuf();
  EXPECT_NE(text.str().find("\"rotation\""), std::string::npos);
  auto m = read_model_file(p.dir + "/out.json");
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_TRUE(models_equal(*m, r.model));
  auto rebuilt = build_solid(*m);
  ASSERT_TRUE(rebuilt) << rebuilt.error().message;
  auto rs = reference_solid(*rebuilt);
  ASSERT_TRUE(rs);
  auto same = exact_iou(*rs, *ours);
  ASSERT_TRUE(same);
  EXPECT_GT(same->iou, 0.9999);

  // Scan-like: the rotated tessellation with Gaussian vertex noise (0.5% of the size) and 2% of the
  // triangles removed comes out within 0.05 exact IoU of the clean result made from the templates
  // alone. (A clean input's outline may also be traced as a polygon sketch, which noise rules out: the
  // L bracket's clean STL gains 0.82 -> 0.96 from it, the noisy one keeps its template.)
  const TriMesh noisy = scan_like(p.rotated_mesh, kParts[k].seed + 7);
  ASSERT_GT(noisy.triangles.size(), 10 * p.rotated_mesh.triangles.size());
  std::printf("%s noisy: %zu triangles (the tessellation has %zu)\n", name, noisy.triangles.size(), p.rotated_mesh.triangles.size());
  ASSERT_TRUE(write_mesh(p.dir + "/noisy.stl", noisy));
  const Outcome n = reconstruct_file(p.dir + "/noisy.stl", AlignMode::Auto, p.truth_rotated);
  ASSERT_TRUE(n.ok) << n.error;
  print_outcome(name, "noisy rotated STL, auto", n, p);
  EXPECT_TRUE(n.alignment.rotated);
  EXPECT_LT(frame_error_degrees(n.alignment.rotation, p.q.transposed()), 1.0);
  const Outcome templates = reconstruct_file(p.rotated_stl, AlignMode::Auto, p.truth_rotated, false);
  ASSERT_TRUE(templates.ok) << templates.error;
  print_outcome(name, "rotated STL, auto, templates only", templates, p);
  EXPECT_GE(n.iou, templates.iou - 0.05);
  EXPECT_GE(stl_auto.iou, templates.iou - 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Parts, PosedPart, ::testing::Values(size_t(0), size_t(1), size_t(2)),
                         [](const ::testing::TestParamInfo<size_t>& i) { return std::string(kParts[i.param].name); });

/// FreeCAD rebuilds the rotated part's script to the STEP solid written beside it (the round-trip
/// checker of tests/cad, Boolean IoU >= 0.999), with every sketch in its own, rotated plane.
TEST(PosedPartFreeCad, ScriptRebuildsTheRotatedSolid) {
  const std::string fc = PRISMCAD_FREECADCMD;
  ASSERT_TRUE(fs::exists(fc)) << "freecadcmd '" << fc << "' is not there (scripts/install-deps installs freecad-python3)";
  const PartRuns& p = part_files(0);
  ASSERT_TRUE(p.files_ok);
  const Outcome o = reconstruct_file(p.rotated_stl, AlignMode::Auto, p.truth_rotated);
  ASSERT_TRUE(o.ok) << o.error;
  ASSERT_TRUE(o.alignment.rotated);
  const ReconstructResult& r = o.res;
  const std::string py = p.dir + "/fc.py", step = p.dir + "/fc.step", list = p.dir + "/fc.tsv";
  FreeCadExportOptions fo;
  fo.solids = r.solid.validity().solids;
  ASSERT_TRUE(write_freecad_script(py, r.model, fo));
  ASSERT_TRUE(write_step(r.solid, step));
  std::ofstream(list) << "rotated_" << kParts[0].name << "\t" << py << "\t" << step << "\n";
  const std::string cmd = "cd '" + p.dir + "' && PRISMCAD_ROUNDTRIP_LIST='" + list + "' '" + fc + "' '" +
                          PRISMCAD_SOURCE_DIR + "/tests/cad/freecad_roundtrip.py' 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  ASSERT_TRUE(pipe);
  std::string out;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int rc = ::pclose(pipe);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("PASS rotated_"), std::string::npos) << out;
}

}  // namespace
}  // namespace prismcad
