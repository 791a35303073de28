// Fine profiles (ReconstructOptions::fine_profiles): with a fine input the input's optimal profiles are
// taken at its resolution, so a small hole's loop has its real shape. Plates built with OCCT, written as
// STL (their STEP's tessellation), through load_input (the fine input at 256³) and Reconstructor::run:
//  * 80 x 50 x 10 with two Ø12 holes: both holes circles, of equal diameter, within 2 % of 12 mm;
//  * 80 x 50 x 10 with one Ø6.5 hole (about 5 voxels at 64³): a circle;
//  * 80 x 50 x 10 with one Ø3.5 hole (2.6 voxels, 5.4 voxel²: the 64² profiles drop loops under 8): a
//    circle;
//  * 80 x 50 x 10 with a 12 x 12 square hole: no circle, a loop of four lines about 12 mm a side;
//  * a 60 x 50 x 4 plate on a tapered rib, two Ø3.2 holes through the plate (through_holes.h): the
//    section along the rib explains it as one extrusion within a few wrong voxels, but fills the
//    holes; the model kept is the plate with its holes as circles and the rib along another axis;
//  * a strip under a voxel thick with a hole under two voxels across: the hole's circle within 15 %
//    of its size (the fine input's through hole gives it);
//  * a block with a slanted groove in its top (a 7-sided section): one extrusion of a polygon;
//  * 80 x 50 x 10 with a Ø6.5 hole, a Ø3.5 hole and a 24 x 20 hole with corners of radius 2: the
//    circles and the corners take the radius of the input's cylinders (fine_refine.h exact_arcs).
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepGProp.hxx>
#include <GProp_GProps.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <STEPControl_Writer.hxx>
#include <TopoDS_Shape.hxx>
#include <gp_Ax2.hxx>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/cad/step_read.h"
#include "core/infer/reconstruct.h"
#include "core/input/load_input.h"
#include "core/mesh/mesh_io.h"

namespace prismcad {
namespace {

namespace fs = std::filesystem;

std::string asset(const std::string& rel) { return std::string(PRISMCAD_ASSETS_DIR) + "/" + rel; }

const Reconstructor& reconstructor() {
  static const Reconstructor* r = [] {
    ReconstructAssets a{asset("weights/extrusion_net.pt"), asset("weights/profile_ae.pt"), asset("templates/retrieval_index.bin"),
                        asset("templates")};
    auto x = Reconstructor::load(a);
    EXPECT_TRUE(x) << (x ? "" : x.error().message);
    return x ? new Reconstructor(*x) : nullptr;
  }();
  return *r;
}

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("pc_fineprof_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};
const TempDir& temp() {
  static const TempDir d;
  return d;
}

TopoDS_Shape plate() { return BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(80, 50, 10)).Shape(); }
TopoDS_Shape round_hole(const TopoDS_Shape& s, double x, double y, double d) {
  return BRepAlgoAPI_Cut(s, BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(x, y, -1), gp_Dir(0, 0, 1)), d / 2, 12).Shape()).Shape();
}

/// The shape as STL (its STEP's tessellation).
std::string write_stl(const TopoDS_Shape& s, const std::string& name) {
  const std::string step = (temp().path / (name + ".step")).string(), stl = (temp().path / (name + ".stl")).string();
  STEPControl_Writer w;
  EXPECT_EQ(w.Transfer(s, STEPControl_AsIs), IFSelect_RetDone);
  EXPECT_EQ(w.Write(step.c_str()), IFSelect_RetDone);
  auto m = read_step(step);
  EXPECT_TRUE(m) << (m ? "" : m.error().message);
  if (!m) return {};
  EXPECT_TRUE(write_mesh(stl, m->mesh));
  return stl;
}

struct Loop {
  bool circle = false;
  int curves = 0;
  double size = 0;  ///< circle: diameter; else the mean side of its box (mm)
};

/// load_input -> canonical grid -> Reconstructor::run with the fine input (default options, keep_phi
/// off, fine_profiles as given); `tr` gets the input's transform. nullopt, with a test failure, when a
/// step fails.
std::optional<ReconstructResult> reconstruct_stl(const std::string& stl, CanonicalTransform& tr, bool fine_profiles = true,
                                                 bool exact_arcs = true) {
  auto in = load_input(stl, InputOptions());
  EXPECT_TRUE(in) << (in ? "" : in.error().message);
  if (!in) return std::nullopt;
  EXPECT_TRUE(in->fine);
  auto canon = canonical_grid(*in);
  EXPECT_TRUE(canon);
  if (!canon) return std::nullopt;
  tr = input_transform(*in, canon->transform);
  ReconstructOptions opt;
  opt.keep_phi = false;
  opt.fine_profiles = fine_profiles;
  opt.fine_refine.exact_arcs = exact_arcs;
  auto res = reconstructor().run(canon->sdf, tr, opt, nullptr, in->fine);
  EXPECT_TRUE(res) << (res ? "" : res.error().message);
  if (!res) return std::nullopt;
  return std::move(*res);
}

/// reconstruct_stl; the holes (loops of the plate's sketch beyond its outer one) in mm.
std::vector<Loop> holes_of(const std::string& stl, bool fine_profiles, bool* valid) {
  std::vector<Loop> out;
  *valid = false;
  CanonicalTransform tr;
  const std::optional<ReconstructResult> res = reconstruct_stl(stl, tr, fine_profiles);
  if (!res) return out;
  *valid = res->valid;
  for (const ModelExtrusion& x : res->model.extrusions)
    for (const ModelSketch& s : x.sketches) {
      const Profile p = s.placed_profile();
      for (size_t l = 1; l < p.loops.size(); ++l) {
        Loop lp;
        lp.curves = int(p.loops[l].size());
        lp.circle = lp.curves == 1 && p.loops[l][0].kind == CurveKind::Circle;
        if (lp.circle) {
          lp.size = 2 * p.loops[l][0].radius * tr.scale;
        } else {
          Box2d b;
          for (const Curve2& c : p.loops[l])
            for (int q = 0; q <= 8; ++q) b.add(c.at(q / 8.0));
          lp.size = 0.5 * (b.size().x + b.size().y) * tr.scale;
        }
        out.push_back(lp);
      }
    }
  for (const Loop& l : out)
    std::printf("%s (fine profiles %s): hole %s, %d curves, %.3f mm\n", fs::path(stl).stem().c_str(), fine_profiles ? "on" : "off",
                l.circle ? "circle" : "not a circle", l.curves, l.size);
  return out;
}

TEST(FineProfiles, TwoTwelveMillimetreHolesAreEqualCircles) {
  const std::string stl = write_stl(round_hole(round_hole(plate(), 20, 25, 12), 60, 25, 12), "plate_two_holes");
  ASSERT_FALSE(stl.empty());
  bool valid = false;
  const std::vector<Loop> holes = holes_of(stl, true, &valid);
  ASSERT_TRUE(valid);
  ASSERT_EQ(holes.size(), 2u);
  for (const Loop& h : holes) {
    EXPECT_TRUE(h.circle);
    EXPECT_NEAR(h.size, 12.0, 0.02 * 12.0);
  }
  EXPECT_NEAR(holes[0].size, holes[1].size, 0.02 * 12.0);
}

TEST(FineProfiles, AFiveVoxelHoleIsACircle) {
  // 80 mm is 60 voxels: Ø6.5 mm is 4.9 voxels at 64³.
  const std::string stl = write_stl(round_hole(plate(), 30, 25, 6.5), "plate_small_hole");
  ASSERT_FALSE(stl.empty());
  bool valid = false;
  const std::vector<Loop> holes = holes_of(stl, true, &valid);
  ASSERT_TRUE(valid);
  ASSERT_EQ(holes.size(), 1u);
  EXPECT_TRUE(holes[0].circle);
  EXPECT_NEAR(holes[0].size, 6.5, 0.1 * 6.5);
}

TEST(FineProfiles, AHoleUnderThreeVoxelsIsKept) {
  const std::string stl = write_stl(round_hole(plate(), 50, 20, 3.5), "plate_tiny_hole");
  ASSERT_FALSE(stl.empty());
  bool valid = false;
  const std::vector<Loop> holes = holes_of(stl, true, &valid);
  ASSERT_TRUE(valid);
  ASSERT_EQ(holes.size(), 1u);
  EXPECT_TRUE(holes[0].circle);
  EXPECT_NEAR(holes[0].size, 3.5, 0.15 * 3.5);
  // The same part with the 64² profiles, for the log (the hole is a speck there).
  bool valid64 = false;
  const std::vector<Loop> holes64 = holes_of(stl, false, &valid64);
  std::printf("plate_tiny_hole: %zu hole(s) with fine profiles, %zu without\n", holes.size(), holes64.size());
}

TEST(FineProfiles, ASquareHoleStaysARectangle) {
  const TopoDS_Shape s = BRepAlgoAPI_Cut(plate(), BRepPrimAPI_MakeBox(gp_Pnt(34, 19, -1), gp_Pnt(46, 31, 11)).Shape()).Shape();
  const std::string stl = write_stl(s, "plate_square_hole");
  ASSERT_FALSE(stl.empty());
  bool valid = false;
  const std::vector<Loop> holes = holes_of(stl, true, &valid);
  ASSERT_TRUE(valid);
  ASSERT_EQ(holes.size(), 1u);
  EXPECT_FALSE(holes[0].circle);
  EXPECT_EQ(holes[0].curves, 4);
  EXPECT_NEAR(holes[0].size, 12.0, 0.1 * 12.0);  // 12.7 mm with fine profiles, 13.2 without: a rectangle hole comes back about half a voxel large
}

TEST(FineProfiles, PlateHolesBesideARibAreKept) {
  // The plate z 36..40 over a rib in the x-z plane, 6 thick along y, tapering down to z = 5.
  TopoDS_Shape s = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 36), gp_Pnt(60, 50, 40)).Shape();
  BRepBuilderAPI_MakePolygon outline(gp_Pnt(20, 22, 36), gp_Pnt(60, 22, 36), gp_Pnt(60, 22, 5), gp_Pnt(50, 22, 5), true);
  const TopoDS_Shape rib = BRepPrimAPI_MakePrism(BRepBuilderAPI_MakeFace(outline.Wire()).Face(), gp_Vec(0, 6, 0)).Shape();
  s = BRepAlgoAPI_Fuse(s, rib).Shape();
  for (double y : {14.0, 36.0})
    s = BRepAlgoAPI_Cut(s, BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(12, y, 33), gp_Dir(0, 0, 1)), 1.6, 10).Shape()).Shape();
  const std::string stl = write_stl(s, "plate_on_rib");
  ASSERT_FALSE(stl.empty());
  CanonicalTransform tr;
  const std::optional<ReconstructResult> res = reconstruct_stl(stl, tr);
  ASSERT_TRUE(res);
  ASSERT_TRUE(res->valid);
  std::vector<double> circles;
  std::vector<int> axes;
  for (const ModelExtrusion& x : res->model.extrusions) {
    axes.push_back(int(x.axis));
    for (const ModelSketch& sk : x.sketches) {
      const Profile p = sk.placed_profile();
      for (size_t l = 1; l < p.loops.size(); ++l)
        if (p.loops[l].size() == 1 && p.loops[l][0].kind == CurveKind::Circle) circles.push_back(2 * p.loops[l][0].radius * tr.scale);
    }
  }
  for (const std::string& r : res->repairs) std::printf("  %s\n", r.substr(0, 200).c_str());
  std::sort(axes.begin(), axes.end());
  EXPECT_GE(std::unique(axes.begin(), axes.end()) - axes.begin(), 2) << "the plate and the rib along two axes";
  ASSERT_EQ(circles.size(), 2u);
  for (double d : circles) EXPECT_NEAR(d, 3.2, 0.15 * 3.2);
  EXPECT_NEAR(circles[0], circles[1], 1e-6);
}

TEST(FineProfiles, ASmallHoleInALongStripKeepsItsSize) {
  // A strip 406 x 38 x 5.3 mm (6.35 mm voxels: under a voxel thick) with two Ø31.75 holes and one
  // Ø12 hole, under two voxels across. The sketch refit left the small hole 45 % too wide (its few fine
  // cells barely move the whole model's fine IoU); the through hole the fine input shows there gives
  // the circle its size.
  TopoDS_Shape s = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(406.4, 38.1, 5.334)).Shape();
  for (const auto& [x, d] : std::vector<std::pair<double, double>>{{88.9, 12.065}, {146.05, 31.75}, {260.35, 31.75}})
    s = BRepAlgoAPI_Cut(s, BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(x, 19.05, -1), gp_Dir(0, 0, 1)), d / 2, 8).Shape()).Shape();
  const std::string stl = write_stl(s, "strip_small_hole");
  ASSERT_FALSE(stl.empty());
  bool valid = false;
  const std::vector<Loop> holes = holes_of(stl, true, &valid);
  ASSERT_TRUE(valid);
  ASSERT_EQ(holes.size(), 3u);
  std::vector<double> sizes;
  for (const Loop& h : holes) {
    EXPECT_TRUE(h.circle);
    sizes.push_back(h.size);
  }
  std::sort(sizes.begin(), sizes.end());
  EXPECT_NEAR(sizes[0], 12.065, 0.15 * 12.065);
  EXPECT_NEAR(sizes[1], 31.75, 0.15 * 31.75);
  EXPECT_NEAR(sizes[2], 31.75, 0.15 * 31.75);
}

TEST(FineProfiles, ABlockWithASlantedGrooveIsOneExtrusion) {
  // A block 25 wide and 32 high (x, z), 22 long along y, with a groove in its top, one side vertical
  // and one slanted: a 7-sided section extruded once. A template covers that section at between 0.95
  // and 0.99 in pixels; with a polygon only below 0.95 this block came back as one extrusion of that
  // template (IoU 0.92 with the input), and as DeepCAD JSON as an orthogonal join of two (exact IoU 0.964).
  BRepBuilderAPI_MakePolygon section;
  for (const auto& [x, z] : std::vector<std::pair<double, double>>{{0, 0}, {25, 0}, {25, 32}, {19, 32}, {8, 26}, {8, 32}, {0, 32}})
    section.Add(gp_Pnt(x, 0, z));
  section.Close();
  const TopoDS_Shape s = BRepPrimAPI_MakePrism(BRepBuilderAPI_MakeFace(section.Wire()).Face(), gp_Vec(0, 22, 0)).Shape();
  const std::string stl = write_stl(s, "groove_block");
  ASSERT_FALSE(stl.empty());
  CanonicalTransform tr;
  const std::optional<ReconstructResult> res = reconstruct_stl(stl, tr);
  ASSERT_TRUE(res);
  ASSERT_TRUE(res->valid);
  int extrusions = 0;
  for (const ModelExtrusion& x : res->model.extrusions) extrusions += !x.sketches.empty();
  EXPECT_EQ(extrusions, 1) << "recipe " << res->model.recipe_row().id;
  EXPECT_GT(res->model_iou, 0.97);
}

TEST(FineProfiles, CirclesAndRoundCornersTakeTheRadiusOfTheInputsCylinders) {
  // 80 mm is 60 voxels: the Ø6.5 hole is 4.9 voxels across, the Ø3.5 one 2.6, the corners 1.5 voxels.
  TopoDS_Shape s = round_hole(round_hole(plate(), 14, 25, 6.5), 26, 14, 3.5);
  const double x0 = 40, y0 = 15, x1 = 64, y1 = 35, r = 2;
  TopoDS_Shape tool = BRepAlgoAPI_Fuse(BRepPrimAPI_MakeBox(gp_Pnt(x0, y0 + r, -1), gp_Pnt(x1, y1 - r, 11)).Shape(),
                                       BRepPrimAPI_MakeBox(gp_Pnt(x0 + r, y0, -1), gp_Pnt(x1 - r, y1, 11)).Shape())
                          .Shape();
  for (double x : {x0 + r, x1 - r})
    for (double y : {y0 + r, y1 - r})
      tool = BRepAlgoAPI_Fuse(tool, BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(x, y, -1), gp_Dir(0, 0, 1)), r, 12).Shape()).Shape();
  s = BRepAlgoAPI_Cut(s, tool).Shape();
  const std::string stl = write_stl(s, "plate_exact_arcs");
  ASSERT_FALSE(stl.empty());
  // The arcs and circles of the model, radii in mm, with and without the exact cylinders.
  auto radii = [&](bool exact, std::vector<double>& circles, std::vector<double>& arcs) {
    CanonicalTransform tr;
    const std::optional<ReconstructResult> res = reconstruct_stl(stl, tr, true, exact);
    ASSERT_TRUE(res);
    ASSERT_TRUE(res->valid);
    for (const ModelExtrusion& x : res->model.extrusions)
      for (const ModelSketch& sk : x.sketches)
        for (const Loop2& loop : sk.placed_profile().loops)
          for (const Curve2& cv : loop) {
            if (cv.kind == CurveKind::Circle) circles.push_back(cv.radius * tr.scale);
            if (cv.kind == CurveKind::Arc) arcs.push_back(cv.radius * tr.scale);
          }
    std::sort(circles.begin(), circles.end());
    for (double v : circles) std::printf("exact arcs %s: circle r %.4f mm\n", exact ? "on" : "off", v);
    for (double v : arcs) std::printf("exact arcs %s: arc r %.4f mm\n", exact ? "on" : "off", v);
  };
  std::vector<double> circles, arcs, circles_off, arcs_off;
  radii(true, circles, arcs);
  radii(false, circles_off, arcs_off);
  ASSERT_EQ(circles.size(), 2u);
  EXPECT_NEAR(circles[0], 1.75, 1e-4 * 1.75);  // 1.7949 without (2.6 % large)
  EXPECT_NEAR(circles[1], 3.25, 1e-4 * 3.25);  // 3.3210 without
  ASSERT_EQ(arcs.size(), 4u) << "the 24 x 20 hole with its four round corners";
  for (double v : arcs) EXPECT_NEAR(v, 2.0, 1e-4 * 2.0);  // 2.1236 without (6 % large)
}

TEST(FineProfiles, SideHolesBecomeHoleFeaturesWithTheInputsRadius) {
  // An 80 x 50 x 10 plate with two blind Ø4 holes drilled 20 mm into its end face along x, and a
  // Ø6 hole through it along z. A plate along z has no profile the side holes are in: without hole
  // features the model fills them.
  TopoDS_Shape s = round_hole(plate(), 60, 25, 6);
  for (double y : {15.0, 35.0})
    s = BRepAlgoAPI_Cut(s, BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(-1, y, 5), gp_Dir(1, 0, 0)), 2.0, 21).Shape()).Shape();
  const std::string stl = write_stl(s, "plate_side_holes");
  ASSERT_FALSE(stl.empty());
  GProp_GProps props;
  BRepGProp::VolumeProperties(s, props);
  const double volume = props.Mass();
  CanonicalTransform tr;
  const std::optional<ReconstructResult> res = reconstruct_stl(stl, tr);
  ASSERT_TRUE(res);
  ASSERT_TRUE(res->valid);
  const ParametricModel& m = res->model;
  ASSERT_TRUE(m.has_hole_features()) << "recipe " << m.recipe_row().id;
  ASSERT_EQ(m.extrusions.size(), m.recipe_extrusions() + 1) << "both side holes are one feature";
  const ModelExtrusion& x = m.extrusions.back();
  EXPECT_EQ(x.op, BoolOp::Cut);
  ASSERT_EQ(x.sketches.size(), 2u);
  const Vec3d a = model_recipe_to_world(m, profile_point(x.axis, {0, 0}, x.start));
  const Vec3d b = model_recipe_to_world(m, profile_point(x.axis, {0, 0}, x.end));
  EXPECT_NEAR(std::abs(b.x - a.x), norm(b - a), 1e-9) << "the feature runs along x";
  EXPECT_NEAR(std::max(a.x, b.x), 20.0, 1e-3) << "the blind end stays at the holes' floor";
  EXPECT_LT(std::min(a.x, b.x), 0.0) << "the open end goes past the end face";
  std::vector<double> ys;
  for (const ModelSketch& sk : x.sketches) {
    EXPECT_EQ(sk.template_name, "circle");
    const Profile p = sk.placed_profile();
    ASSERT_EQ(p.loops.size(), 1u);
    ASSERT_EQ(p.loops[0].size(), 1u);
    ASSERT_EQ(p.loops[0][0].kind, CurveKind::Circle);
    const Vec3d c = model_recipe_to_world(m, profile_point(x.axis, p.loops[0][0].center, x.start));
    const Vec3d rim = model_recipe_to_world(m, profile_point(x.axis, p.loops[0][0].center + Vec2d{p.loops[0][0].radius, 0}, x.start));
    std::printf("hole feature: circle at y %.5f z %.5f, radius %.5f mm\n", c.y, c.z, norm(rim - c));
    EXPECT_NEAR(norm(rim - c), 2.0, 1e-4);
    EXPECT_NEAR(c.z, 5.0, 1e-4);
    ys.push_back(c.y);
  }
  std::sort(ys.begin(), ys.end());
  EXPECT_NEAR(ys[0], 15.0, 1e-4);
  EXPECT_NEAR(ys[1], 35.0, 1e-4);
  EXPECT_NEAR(res->solid.volume() / volume, 1.0, 0.005);

  // Without them the plate fills the holes.
  auto in = load_input(stl, InputOptions());
  ASSERT_TRUE(in);
  auto canon = canonical_grid(*in);
  ASSERT_TRUE(canon);
  ReconstructOptions opt;
  opt.keep_phi = false;
  opt.hole_features.enabled = false;
  auto off = reconstructor().run(canon->sdf, input_transform(*in, canon->transform), opt, nullptr, in->fine);
  ASSERT_TRUE(off);
  EXPECT_FALSE(off->model.has_hole_features());
}

}  // namespace
}  // namespace prismcad
