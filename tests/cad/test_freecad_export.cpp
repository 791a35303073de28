// FreeCAD script export: content, Python syntax (python3's ast), and a rebuild in FreeCAD's headless
// interpreter (freecadcmd, Debian package freecad-python3, required: scripts/install-deps installs it)
// whose volume must equal ours, repaired models included, and whose named dimension can be edited.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>

#include <unistd.h>

#include "core/cad/build_repair.h"
#include "core/cad/cad_solid.h"
#include "core/cad/freecad_export.h"
#include "core/infer/compose_sketch.h"
#include "core/infer/corner_fillets.h"
#include "core/model/design_intent.h"
#include "tests/model/model_fixtures.h"

namespace prismcad {
namespace {

namespace fs = std::filesystem;

std::string temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("pc_freecad_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d.string();
}

// Runs a shell command, returns its exit status and output (stdout and stderr).
int run(const std::string& cmd, std::string& out) {
  out.clear();
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  return ::pclose(p);
}

ParametricModel intersection_model() {
  ParametricModel m;
  m.recipe = 11;  // L: z+, x∩
  m.extrusions.push_back(fixtures::extrusion(Axis::Z, BoolOp::New, 10, 30, {fixtures::base_plate()}));
  m.extrusions.push_back(fixtures::extrusion(
      Axis::X, BoolOp::Intersect, 20, 40, {fixtures::at_center(fixtures::sketch("circle", {{"diameter", 20}}), 32, 20)}));
  return m;
}

// Every template of the library at its default dimensions, side by side in one recipe-A sketch plane
// (scale 0.1, 8 voxel grid), so one rebuild exercises every constraint kind the templates use.
ParametricModel all_templates_model() {
  ParametricModel m;
  m.recipe = 0;
  std::vector<ModelSketch> sketches;
  const TemplateLibrary& lib = fixtures::library();
  for (size_t i = 0; i < lib.templates.size(); ++i) {
    ModelSketch s = fixtures::sketch(lib.templates[i].name, {}, {0, 0}, 0.1);
    const Box2d b = profile_bounds(s.profile);
    const double size = std::max(b.size().x, b.size().y) * 0.1;
    if (size > 7.5) s.scale *= 7.5 / size;
    sketches.push_back(fixtures::at_corner(std::move(s), 0.25 + 8.0 * double(i % 8), 0.25 + 8.0 * double(i / 8)));
  }
  m.extrusions.push_back(fixtures::extrusion(Axis::Z, BoolOp::New, 2, 6, std::move(sketches)));
  // Non-identity frames: the script must carry them.
  m.orientation = all_orientations()[5];
  m.transform = {{-3, 4, 5}, 0.5};
  return m;
}

// Two overlapping components in one extrusion (their regions are united), as a reconstruction that read
// a recipe with fewer extrusions can give: one sketch with both would make the overlap a hole.
ParametricModel overlapping_components() {
  ParametricModel m;
  m.recipe = 0;
  m.extrusions.push_back(fixtures::extrusion(
      Axis::Z, BoolOp::New, 10, 20,
      {fixtures::at_corner(fixtures::sketch("rectangle", {{"width", 30}, {"height", 20}}), 10, 10),
       fixtures::at_corner(fixtures::sketch("circle", {{"diameter", 16}}), 32, 22)}));
  return m;
}

// Models whose build needs the loop repair: a hole crossing the plate's sides (the shrink is in the
// sketch's hole_diameter), and two overlapping holes driven by one diameter (only the first is shrunk,
// which no dimension expresses: the script carries the shrunk loop as built).
ParametricModel touching_hole() {
  ParametricModel m;
  m.recipe = 0;
  m.extrusions.push_back(fixtures::extrusion(
      Axis::Z, BoolOp::New, 10, 20,
      {fixtures::at_corner(fixtures::sketch("plate_with_hole", {{"width", 80}, {"height", 30}, {"hole_diameter", 34}}, {0, 0}, 0.5), 12, 17)}));
  return m;
}
ParametricModel overlapping_holes() {
  ParametricModel m;
  m.recipe = 0;
  m.extrusions.push_back(fixtures::extrusion(
      Axis::Z, BoolOp::New, 10, 20,
      {fixtures::at_corner(fixtures::sketch("plate_with_two_holes",
                                            {{"width", 90}, {"height", 24}, {"hole_diameter", 16}, {"hole_spacing", 14}}, {0, 0}, 0.5),
                           8, 20)}));
  return m;
}

struct Named {
  const char* name;
  ParametricModel model;
};

// Models with design-intent relations (core/model/design_intent.h), as a reconstruction leaves them:
// holes merged into the plate's sketch (compose_sketch.h), nearly related, then apply_design_intent.
ModelSketch plate_with_holes(const std::vector<std::pair<Vec2d, double>>& holes) {
  ModelSketch s = fixtures::at_corner(fixtures::sketch("rectangle", {{"width", 80}, {"height", 60}}, {0, 0}, 0.5), 12, 17);
  int i = 1;
  for (const auto& [c, d] : holes) {
    ModelSketch h = fixtures::at_center(fixtures::sketch("circle", {{"diameter", 2 * d}}, {0, 0}, 0.5), c.x, c.y);
    Expected<ModelSketch> m = merge_hole_sketch(s, h, "hole" + std::to_string(i++) + "_");
    if (!m) throw std::runtime_error(m.error().message);
    s = std::move(*m);
  }
  return s;
}
ParametricModel with_relations(ParametricModel m, const std::vector<std::string>& rules) {
  const DesignIntentReport r = apply_design_intent(m);
  for (const std::string& rule : rules)
    if (r.count(rule) == 0) throw std::runtime_error("relation " + rule + " did not fire: " + r.describe());
  return m;
}
// A bolt pattern: four holes nearly symmetric about both centre lines, and a fifth hole at nearly the
// same distance from the left and bottom edges (one edge-distance dimension).
ParametricModel bolt_pattern() {
  ParametricModel m;
  m.recipe = 0;
  m.extrusions.push_back(fixtures::extrusion(
      Axis::Z, BoolOp::New, 10, 20,
      {plate_with_holes({{{18.1, 23.0}, 3.0}, {{45.8, 23.2}, 3.0}, {{18.0, 41.1}, 3.0}, {{46.1, 40.8}, 3.0}, {{25.9, 32.0}, 2.0}})}));
  return with_relations(m, {"symmetric"});
}
// Hole 1 6 voxels from the left edge, hole 2 6.2 from the right edge: one hole_edge_distance.
ParametricModel edge_distance_plate() {
  ParametricModel m;
  m.recipe = 0;
  m.extrusions.push_back(fixtures::extrusion(Axis::Z, BoolOp::New, 10, 20, {plate_with_holes({{{18.0, 38.0}, 3.0}, {{45.8, 21.0}, 3.0}})}));
  return with_relations(m, {"edge_distance"});
}
// Recipe C: a round boss z in [10, 30], a bore cut from its top z in [20, 30], nearly concentric.
ParametricModel boss_with_bore() {
  ParametricModel m;
  m.recipe = 2;
  m.extrusions.push_back(fixtures::extrusion(Axis::Z, BoolOp::New, 10, 30, {fixtures::at_center(fixtures::sketch("circle", {{"diameter", 20}}), 32, 32)}));
  m.extrusions.push_back(fixtures::extrusion(Axis::Z, BoolOp::Cut, 20, 30, {fixtures::at_center(fixtures::sketch("circle", {{"diameter", 8}}), 32.5, 31.7)}));
  return with_relations(m, {"concentric"});
}
// Recipe C: the plate z in [10, 30] with a hole, and a cut circle z in [20, 30] of nearly its size and
// centre: one through hole.
ParametricModel through_hole() {
  ParametricModel m;
  m.recipe = 2;
  m.extrusions.push_back(fixtures::extrusion(Axis::Z, BoolOp::New, 10, 30, {plate_with_holes({{{30, 33}, 6}})}));
  m.extrusions.push_back(fixtures::extrusion(Axis::Z, BoolOp::Cut, 20, 30, {fixtures::at_center(fixtures::sketch("circle", {{"diameter", 6.4}}), 30.3, 33.1)}));
  return with_relations(m, {"through_hole"});
}

std::vector<Named> models() {
  ParametricModel moved = fixtures::cut_from_top();
  moved.orientation = all_orientations()[9];
  moved.transform = {{10, 20, -30}, 2.0};
  return {{"plate_with_hole", fixtures::plate_with_hole()}, {"boss_on_base", fixtures::boss_on_base()},
          {"cut_from_top", fixtures::cut_from_top()},       {"orthogonal_cut", fixtures::orthogonal_cut()},
          {"intersection", intersection_model()},           {"moved_cut", moved},
          {"overlapping_components", overlapping_components()}};
}

TEST(FreeCadExport, ScriptCarriesSketchesConstraintsAndFeatures) {
  Expected<std::string> a = freecad_script(fixtures::plate_with_hole());
  ASSERT_TRUE(a) << a.error().message;
  EXPECT_TRUE(std::regex_search(*a, std::regex("renameConstraint\\([0-9]+, 'width'\\)")));
  EXPECT_TRUE(std::regex_search(*a, std::regex("renameConstraint\\([0-9]+, 'hole_diameter'\\)")));
  EXPECT_NE(a->find("Sketcher.Constraint('Diameter', 5, 10.0)"), std::string::npos);  // 20 sketch units x 0.5
  EXPECT_NE(a->find("PartDesign::Pad"), std::string::npos);
  Expected<std::string> c = freecad_script(fixtures::cut_from_top());
  ASSERT_TRUE(c);
  EXPECT_NE(c->find("PartDesign::Pocket"), std::string::npos);
  Expected<std::string> l = freecad_script(intersection_model());
  ASSERT_TRUE(l);
  EXPECT_NE(l->find("Part::Common"), std::string::npos);
  EXPECT_EQ(l->find("PartDesign"), std::string::npos);
  FreeCadExportOptions part;
  part.prefer_part_design = false;
  Expected<std::string> p = freecad_script(fixtures::cut_from_top(), part);
  ASSERT_TRUE(p);
  EXPECT_NE(p->find("Part::Cut"), std::string::npos);
  // An invalid model is an error.
  ParametricModel bad = fixtures::boss_on_base();
  bad.extrusions[1].start = 25;
  EXPECT_FALSE(freecad_script(bad));
}

TEST(FreeCadExport, ScriptsAreValidPython) {
  if (std::string(PRISMCAD_PYTHON3).empty()) GTEST_SKIP() << "python3 not found at configure time";
  const std::string dir = temp_dir();
  std::vector<Named> all = models();
  all.push_back({"all_templates", all_templates_model()});
  for (const Named& n : all) {
    SCOPED_TRACE(n.name);
    const std::string path = dir + "/" + n.name + ".py";
    Status w = write_freecad_script(path, n.model);
    ASSERT_TRUE(w) << w.error().message;
    std::string out;
    const int rc = run(std::string(PRISMCAD_PYTHON3) + " -c \"import ast, sys; ast.parse(open(sys.argv[1]).read())\" '" +
                           path + "'",
                       out);
    EXPECT_EQ(rc, 0) << out;
  }
  // The check can fail: a broken script is rejected.
  std::ofstream(dir + "/broken.py") << "doc = App.newDocument('x'\n";
  std::string out;
  EXPECT_NE(run(std::string(PRISMCAD_PYTHON3) + " -c \"import ast, sys; ast.parse(open(sys.argv[1]).read())\" '" + dir +
                    "/broken.py'",
                out),
            0);
  fs::remove_all(dir);
}

// Parses "prismcad: <tag> V valid True" from FreeCAD's output.
bool parse_volume(const std::string& out, const std::string& tag, double& volume, bool& valid) {
  std::smatch m;
  const std::regex re("prismcad: " + tag + " ([-+0-9.eE]+) valid (True|False)");
  if (!std::regex_search(out, m, re)) return false;
  volume = std::stod(m[1].str());
  valid = m[2].str() == "True";
  return true;
}

TEST(FreeCadExport, RepairedLoopsReachTheScript) {
  // Expressed in the sketch: the script's hole diameter is the shrunk one, nothing is carried.
  Expected<RepairedBuild> a = build_solid_repaired(touching_hole());
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_TRUE(a->repaired());
  Expected<std::string> sa = freecad_script(a->model);
  ASSERT_TRUE(sa) << sa.error().message;
  const double d = a->model.extrusions[0].sketches[0].profile.loops[1][0].radius * 2 * 0.5;  // world units
  EXPECT_LT(d, 15.0);
  std::smatch dm;
  ASSERT_TRUE(std::regex_search(*sa, dm, std::regex("Sketcher.Constraint\\('Diameter', 5, ([0-9.eE+-]+)\\)"))) << *sa;
  EXPECT_NEAR(std::stod(dm[1].str()), d, 1e-7);
  EXPECT_EQ(sa->find("Block"), std::string::npos);
  // Not expressible: the template's holes are construction geometry, the shrunk loops are carried.
  Expected<RepairedBuild> b = build_solid_repaired(overlapping_holes());
  ASSERT_TRUE(b) << b.error().message;
  Expected<std::string> sb = freecad_script(b->model);
  ASSERT_TRUE(sb) << sb.error().message;
  EXPECT_NE(sb->find("# Repaired: "), std::string::npos);
  EXPECT_NE(sb->find("profile loop 1 is carried as built"), std::string::npos);
  EXPECT_NE(sb->find("Sketcher.Constraint('Block', "), std::string::npos);
  EXPECT_NE(sb->find("construction.append(True)  # c0"), std::string::npos);
}

// Every model, built as prismcad builds it (with repair), and its script (with the solid count).
struct Built {
  std::string name;
  ParametricModel model;
  CadSolid solid;
};
std::vector<Built> built_models() {
  std::vector<Named> all = models();
  all.push_back({"all_templates", all_templates_model()});
  all.push_back({"touching_hole", touching_hole()});
  all.push_back({"overlapping_holes", overlapping_holes()});
  all.push_back({"bolt_pattern", bolt_pattern()});
  all.push_back({"edge_distance_plate", edge_distance_plate()});
  all.push_back({"boss_with_bore", boss_with_bore()});
  all.push_back({"through_hole", through_hole()});
  all.push_back({"side_holes", fixtures::side_holes()});
  std::vector<Built> out;
  for (Named& n : all) {
    Expected<RepairedBuild> b = build_solid_repaired(n.model);
    if (!b) throw std::runtime_error(std::string(n.name) + ": " + b.error().message);
    out.push_back({n.name, b->model, b->solid});
  }
  return out;
}

TEST(FreeCadRebuild, VolumeMatchesOurSolid) {
  const std::string fc = PRISMCAD_FREECADCMD;
  ASSERT_TRUE(fs::exists(fc)) << "freecadcmd '" << fc << "' is not there (scripts/install-deps installs freecad-python3)";
  const std::string dir = temp_dir();
  for (const Built& n : built_models()) {
    SCOPED_TRACE(n.name);
    const CadSolid* ours = &n.solid;
    ASSERT_TRUE(ours->validity().valid);
    const std::string path = dir + "/" + n.name + ".py";
    FreeCadExportOptions fo;
    fo.solids = ours->validity().solids;
    ASSERT_TRUE(write_freecad_script(path, n.model, fo));
    std::string out;
    const int rc = run("cd '" + dir + "' && '" + fc + "' '" + path + "'", out);
    ASSERT_EQ(rc, 0) << out;
    double v = 0;
    bool valid = false;
    ASSERT_TRUE(parse_volume(out, "volume", v, valid)) << out;
    EXPECT_TRUE(valid);
    EXPECT_NEAR(v, ours->volume(), 1e-6 * ours->volume());
  }
  fs::remove_all(dir);
}

TEST(FreeCadRebuild, NamedDimensionIsEditable) {
  const std::string fc = PRISMCAD_FREECADCMD;
  ASSERT_TRUE(fs::exists(fc)) << "freecadcmd '" << fc << "' is not there (scripts/install-deps installs freecad-python3)";
  const std::string dir = temp_dir();
  const std::string path = dir + "/edit.py";
  Expected<std::string> s = freecad_script(fixtures::plate_with_hole());
  ASSERT_TRUE(s);
  // Width 40 -> 50 (world units): volume (50 * 30 - 25 pi) * 10.
  std::ofstream(path) << *s << "sk0.setDatum('width', App.Units.Quantity('50 mm'))\n"
                      << "doc.recompute()\n"
                      << "print('prismcad: edited %.12g valid %s' % (result.Shape.Volume, result.Shape.isValid()))\n";
  std::string out;
  ASSERT_EQ(run("cd '" + dir + "' && '" + fc + "' '" + path + "'", out), 0) << out;
  double v = 0;
  bool valid = false;
  ASSERT_TRUE(parse_volume(out, "edited", v, valid)) << out;
  EXPECT_TRUE(valid);
  EXPECT_NEAR(v, (1500.0 - 25.0 * fixtures::kPi) * 10.0, 1e-6 * 15000);
  fs::remove_all(dir);
}

// FreeCAD's rebuild of `m` from its script: the solid's volume and validity, whether sketch sk0 is fully
// constrained, and the solid after setDatum('fillet_radius', 3 mm) on sk0. `ok` is false (with a
// failure recorded) when the script could not be written or FreeCAD or the parse failed.
struct FilletRadiusEdit {
  bool ok = false;
  double before = 0, edited = 0;
  bool before_valid = false, edited_valid = false, fully = false;
  std::string out;
};
FilletRadiusEdit fillet_radius_edit(const ParametricModel& m, const std::string& file) {
  FilletRadiusEdit e;
  const std::string fc = PRISMCAD_FREECADCMD;
  Expected<std::string> script = freecad_script(m);
  if (!script) {
    ADD_FAILURE() << script.error().message;
    return e;
  }
  const std::string dir = temp_dir();
  const std::string path = dir + "/" + file;
  std::ofstream(path) << *script << "print('prismcad: before %.12g valid %s' % (result.Shape.Volume, result.Shape.isValid()))\n"
                      << "print('prismcad: fully %s' % sk0.FullyConstrained)\n"
                      << "sk0.setDatum('fillet_radius', App.Units.Quantity('3 mm'))\n"
                      << "doc.recompute()\n"
                      << "print('prismcad: edited %.12g valid %s' % (result.Shape.Volume, result.Shape.isValid()))\n";
  const int rc = run("cd '" + dir + "' && '" + fc + "' '" + path + "'", e.out);
  fs::remove_all(dir);
  if (rc != 0 || !parse_volume(e.out, "before", e.before, e.before_valid) || !parse_volume(e.out, "edited", e.edited, e.edited_valid)) {
    ADD_FAILURE() << "FreeCAD: " << e.out;
    return e;
  }
  e.fully = e.out.find("prismcad: fully True") != std::string::npos;
  e.ok = true;
  return e;
}

// FreeCAD rebuilds `m` valid with the volume `before`, sk0 fully constrained, and with fillet_radius set
// to 3 mm valid with the volume `edited`.
void expect_fillet_radius_edit(const ParametricModel& m, const std::string& file, double before, double edited) {
  const FilletRadiusEdit e = fillet_radius_edit(m, file);
  if (!e.ok) return;  // the failure is recorded
  EXPECT_TRUE(e.before_valid);
  EXPECT_NEAR(e.before, before, 1e-6 * e.before);
  EXPECT_TRUE(e.fully) << e.out;
  EXPECT_TRUE(e.edited_valid);
  EXPECT_NEAR(e.edited, edited, 1e-6 * e.edited);
}

TEST(FreeCadRebuild, RoundedCornersAreFullyConstrainedAndOneRadiusDrivesThem) {
  // The plate with a hole, its four corners rounded by 2 (corner_fillets.h): FreeCAD's solid is ours,
  // the sketch is fully constrained, and setting fillet_radius to 3 rounds all four corners to 3.
  const std::string fc = PRISMCAD_FREECADCMD;
  ASSERT_TRUE(fs::exists(fc));
  ParametricModel m = fixtures::plate_with_hole();
  ModelSketch& s = m.extrusions[0].sketches[0];
  std::vector<CornerFillet> corners;
  for (size_t c = 0; c < s.sketch.loops[0].curves.size(); ++c) corners.push_back({0, c, 2.0});
  int made = 0;
  auto rounded = fillet_corners(s, corners, 0.02, &made);
  ASSERT_TRUE(rounded) << rounded.error().message;
  ASSERT_EQ(made, 4);
  s = *rounded;
  auto ours = build_solid_repaired(m);
  ASSERT_TRUE(ours) << ours.error().message;
  const double area = 1200.0 - 25.0 * fixtures::kPi;
  EXPECT_NEAR(ours->solid.volume(), (area - (4 - fixtures::kPi) * 4) * 10, 1e-6 * 12000);
  expect_fillet_radius_edit(m, "fillets.py", ours->solid.volume(), (area - (4 - fixtures::kPi) * 9) * 10);
}

TEST(FreeCadRebuild, FilletsBetweenAnArcAndAnEdgeAreTangentToBothAndFullyConstrained) {
  // A half disc of diameter 20 (placed), both corners between its flat and its arc rounded by 2
  // (corner_fillets.h): FreeCAD's solid is ours, the sketch is fully constrained, and setting
  // fillet_radius to 3 gives the solid our own fillets of 3 give.
  const std::string fc = PRISMCAD_FREECADCMD;
  ASSERT_TRUE(fs::exists(fc));
  ParametricModel m;
  m.recipe = 0;
  m.extrusions.push_back(fixtures::extrusion(Axis::Z, BoolOp::New, 10, 20,
                                             {fixtures::at_corner(fixtures::sketch("half_disc", {{"diameter", 40}}, {0, 0}, 0.5), 12, 17)}));
  const ModelSketch plain = m.extrusions[0].sketches[0];
  auto rounded_by = [&](double r) {
    std::vector<CornerFillet> corners;
    for (size_t c = 0; c < plain.sketch.loops[0].curves.size(); ++c) corners.push_back({0, c, r});
    int made = 0;
    auto out = fillet_corners(plain, corners, 0.02, &made);
    EXPECT_TRUE(out) << out.error().message;
    EXPECT_EQ(made, 2);
    ParametricModel mm = m;
    if (out) mm.extrusions[0].sketches[0] = *out;
    return mm;
  };
  m = rounded_by(2.0);
  auto ours = build_solid_repaired(m);
  ASSERT_TRUE(ours) << ours.error().message;
  auto ours3 = build_solid_repaired(rounded_by(3.0));
  ASSERT_TRUE(ours3) << ours3.error().message;
  EXPECT_LT(ours->solid.volume(), 50 * fixtures::kPi * 10);
  EXPECT_LT(ours3->solid.volume(), ours->solid.volume());
  expect_fillet_radius_edit(m, "arc_fillets.py", ours->solid.volume(), ours3->solid.volume());
}

// Runs `script` with `edit` appended and the circles of every sketch printed (sketch-local
// coordinates: the voxel (u, v) of these models), and returns them as name -> list of (x, y, r).
std::map<std::string, std::vector<std::array<double, 3>>> circles_after(const std::string& script, const std::string& edit,
                                                                       double* volume = nullptr) {
  const std::string fc = PRISMCAD_FREECADCMD;
  const std::string dir = temp_dir();
  const std::string path = dir + "/edit_relations.py";
  std::ofstream(path) << script << edit << "doc.recompute()\n"
                      << "for o in doc.Objects:\n"
                      << "    if o.TypeId == 'Sketcher::SketchObject':\n"
                      << "        for i, g in enumerate(o.Geometry):\n"
                      << "            if type(g).__name__ == 'Circle' and not o.getConstruction(i):\n"
                      << "                print('prismcad: circle %s %.12g %.12g %.12g' % (o.Name, g.Center.x, g.Center.y, g.Radius))\n"
                      << "print('prismcad: edited %.12g valid %s' % (result.Shape.Volume, result.Shape.isValid()))\n";
  std::string out;
  const int rc = run("cd '" + dir + "' && '" + fc + "' '" + path + "'", out);
  fs::remove_all(dir);
  if (rc != 0) throw std::runtime_error(out);
  std::map<std::string, std::vector<std::array<double, 3>>> cs;
  const std::regex re("prismcad: circle (\\S+) ([-+0-9.eE]+) ([-+0-9.eE]+) ([-+0-9.eE]+)");
  for (auto it = std::sregex_iterator(out.begin(), out.end(), re); it != std::sregex_iterator(); ++it)
    cs[(*it)[1].str()].push_back({std::stod((*it)[2].str()), std::stod((*it)[3].str()), std::stod((*it)[4].str())});
  bool valid = false;
  double v = 0;
  if (!parse_volume(out, "edited", v, valid) || !valid) throw std::runtime_error("no valid edited solid: " + out);
  if (volume) *volume = v;
  return cs;
}

TEST(FreeCadRebuild, RelationsDriveTheBoundFeatures) {
  ASSERT_TRUE(fs::exists(PRISMCAD_FREECADCMD));
  {
    // One edge distance drives both holes: 5 world units from the left and the right edge.
    Expected<std::string> s = freecad_script(edge_distance_plate());
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_TRUE(std::regex_search(*s, std::regex("renameConstraint\\([0-9]+, 'hole_edge_distance'\\)")));
    auto c = circles_after(*s, "sk0.setDatum('hole_edge_distance', App.Units.Quantity('5 mm'))\n");
    ASSERT_EQ(c["Sketch0"].size(), 2u);
    EXPECT_NEAR(c["Sketch0"][0][0], 17.0, 1e-6);
    EXPECT_NEAR(c["Sketch0"][1][0], 47.0, 1e-6);
  }
  {
    // Symmetric about the centre lines: widening the plate by 10 keeps each pair mirrored about x = 37.
    Expected<std::string> s = freecad_script(bolt_pattern());
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_NE(s->find("Sketcher.Constraint('Symmetric'"), std::string::npos);
    auto c = circles_after(*s, "sk0.setDatum('width', App.Units.Quantity('50 mm'))\n");
    const auto& h = c["Sketch0"];
    ASSERT_EQ(h.size(), 5u);
    EXPECT_NEAR(h[0][0] + h[1][0], 74.0, 1e-6);
    EXPECT_NEAR(h[0][1], h[1][1], 1e-6);
    EXPECT_NEAR(h[2][0] + h[3][0], 74.0, 1e-6);
    EXPECT_NEAR(h[0][1] + h[2][1], 64.0, 1e-6);
  }
  {
    // The bore follows the boss: moving the boss's centre by 3 moves the bore's by 3.
    const ParametricModel m = boss_with_bore();
    Expected<std::string> s = freecad_script(m);
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_NE(s->find("sk1.setExpression('Constraints["), std::string::npos);
    EXPECT_NE(s->find("Sketch0.Constraints.anchor_x"), std::string::npos) << *s;
    auto c0 = circles_after(*s, "");
    auto c = circles_after(*s, "sk0.setDatum('anchor_x', App.Units.Quantity('" + std::to_string(c0["Sketch0"][0][0] + 3.0) + " mm'))\n");
    ASSERT_EQ(c["Sketch1"].size(), 1u);
    EXPECT_NEAR(c["Sketch0"][0][0], 35.0, 1e-6);
    EXPECT_NEAR(c["Sketch1"][0][0], 35.0, 1e-6);
    EXPECT_NEAR(c["Sketch1"][0][1], 32.0, 1e-6);
  }
  {
    // A through hole: the cut's circle takes the plate hole's diameter and follows its position.
    Expected<std::string> s = freecad_script(through_hole());
    ASSERT_TRUE(s) << s.error().message;
    auto c = circles_after(*s, "sk0.setDatum('hole1_diameter', App.Units.Quantity('8 mm'))\n"
                               "sk0.setDatum('hole1_dx', sk0.getDatum('hole1_dx') + App.Units.Quantity('2 mm'))\n");
    ASSERT_EQ(c["Sketch0"].size(), 1u);
    ASSERT_EQ(c["Sketch1"].size(), 1u);
    EXPECT_NEAR(c["Sketch0"][0][2], 4.0, 1e-6);
    EXPECT_NEAR(c["Sketch1"][0][2], 4.0, 1e-6);
    EXPECT_NEAR(c["Sketch1"][0][0], c["Sketch0"][0][0], 1e-6);
    EXPECT_NEAR(c["Sketch1"][0][1], c["Sketch0"][0][1], 1e-6);
    EXPECT_NEAR(c["Sketch0"][0][0], 32.0, 1e-6);
  }
  {
    // A hole feature's equal holes: the first one's diameter drives the other's, and the feature's two
    // circles are a Pocket each in the PartDesign body.
    double volume = 0;
    const ParametricModel m = fixtures::side_holes(&volume);
    Expected<std::string> s = freecad_script(m);
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_NE(s->find("PartDesign::Pocket', 'Pocket1_1'"), std::string::npos) << *s;
    EXPECT_NE(s->find("a hole feature"), std::string::npos);
    EXPECT_NE(s->find("sk1_1.setExpression('Constraints["), std::string::npos) << *s;
    double edited = 0;
    auto c = circles_after(*s, "sk1_0.setDatum('s0_diameter', App.Units.Quantity('6 mm'))\n", &edited);
    ASSERT_EQ(c["Sketch1_0"].size(), 1u);
    ASSERT_EQ(c["Sketch1_1"].size(), 1u);
    EXPECT_NEAR(c["Sketch1_0"][0][2], 3.0, 1e-6);
    EXPECT_NEAR(c["Sketch1_1"][0][2], 3.0, 1e-6);
    EXPECT_NEAR(edited, 1200.0 * 10.0 - 2.0 * 9.0 * fixtures::kPi * 10.0, 1e-6 * volume);
  }
}

}  // namespace
}  // namespace prismcad
