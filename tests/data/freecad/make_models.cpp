// Writes the model JSONs of tests/data/freecad for the FreeCAD round trip
// (tests/cad/test_freecad_roundtrip.sh): parametric models whose build needs the loop repair
// (core/cad/build_repair.h; each unrepaired model gives no valid solid, `prismcad build` repairs it, and
// the FreeCAD script it writes must rebuild the repaired solid), and in polygon/ free-form polygon
// sketches traced from a trough's section (core/infer/polygon_sketch.h), with straight edges and with
// arcs, which build as they are. Run by hand (target prismcad-make-freecad-models, not built by
// default) when a model changes:
//   ninja -C build prismcad-make-freecad-models && build/bin/prismcad-make-freecad-models tests/data/freecad

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/infer/compose_sketch.h"
#include "core/infer/polygon_sketch.h"
#include "core/sketch/geometry.h"
#include "core/sketch/rasterize.h"
#include "core/model/model_json.h"
#include "tests/model/model_fixtures.h"

using namespace prismcad;
using namespace prismcad::fixtures;

namespace {

ParametricModel one_extrusion(std::vector<ModelSketch> sketches, double start = 10, double end = 20) {
  ParametricModel m;
  m.recipe = 0;
  m.extrusions.push_back(extrusion(Axis::Z, BoolOp::New, start, end, std::move(sketches)));
  return m;
}

// A 40 x 15 plate (scale 0.5) whose 17 wide hole crosses both long sides: the hole's diameter is its
// own dimension, so the shrink is expressed in the sketch.
ParametricModel touching_hole() {
  return one_extrusion({at_corner(sketch("plate_with_hole", {{"width", 80}, {"height", 30}, {"hole_diameter", 34}}, {0, 0}, 0.5), 12, 17)});
}

// Two holes driven by one diameter, both crossing the plate's long sides: neither shrink alone is a
// change of a dimension, both together are (hole_diameter).
ParametricModel shared_diameter_holes() {
  return one_extrusion({at_corner(
      sketch("plate_with_two_holes", {{"width", 90}, {"height", 24}, {"hole_diameter", 26}, {"hole_spacing", 44}}, {0, 0}, 0.5), 8,
      20)});
}

// Two overlapping holes driven by one diameter: the first is shrunk until it clears the second, which no
// dimension of the template expresses, so the script carries the shrunk loop as built.
ParametricModel overlapping_holes() {
  return one_extrusion({at_corner(
      sketch("plate_with_two_holes", {{"width", 90}, {"height", 24}, {"hole_diameter", 16}, {"hole_spacing", 14}}, {0, 0}, 0.5), 8,
      20)});
}

// A rectangle with a circle hole merged into its sketch (as the reconstruction composes them), the hole
// crossing the right side: its diameter and offsets hole1_dx / hole1_dy are its own dimensions.
ParametricModel merged_hole_at_edge() {
  ModelSketch outer = at_corner(sketch("rectangle", {{"width", 40}, {"height", 24}}), 10, 12);
  ModelSketch hole = at_center(sketch("circle", {{"diameter", 12}}), 46, 20);
  Expected<ModelSketch> merged = merge_hole_sketch(outer, hole, "hole1_");
  if (!merged) throw std::runtime_error(merged.error().message);
  return one_extrusion({std::move(*merged)});
}

// Two components in one extrusion (Part features, not a body): a plate with a touching hole, and a plate
// with a hole too small to be a face (area under 0.25 voxel²), which the repair drops.
ParametricModel two_components() {
  ModelSketch a = at_corner(sketch("plate_with_hole", {{"width", 60}, {"height", 24}, {"hole_diameter", 26}}, {0, 0}, 0.5), 4, 8);
  ModelSketch b = at_corner(sketch("plate_with_hole", {{"width", 40}, {"height", 40}, {"hole_diameter", 0.8}}, {0, 0}, 0.5), 40, 30);
  return one_extrusion({std::move(a), std::move(b)}, 6, 14);
}

// A base plate with a boss on its top face (recipe B: z+, zu joined), the boss's hole crossing the
// boss's long sides: the repair shrinks it in the second extrusion's sketch.
ParametricModel boss_with_touching_hole() {
  ParametricModel m;
  m.recipe = 1;
  m.extrusions.push_back(extrusion(Axis::Z, BoolOp::New, 10, 20, {base_plate()}));
  m.extrusions.push_back(extrusion(
      Axis::Z, BoolOp::Join, 20, 32,
      {at_center(sketch("plate_with_hole", {{"width", 30}, {"height", 16}, {"hole_diameter", 18}}, {0, 0}, 0.5), 32, 32)}));
  return m;
}

}  // namespace

// A trough's section (half an annulus, radii 9 and 12 about (24, 30), with a lip on one side) traced as a
// polygon sketch, extruded 30 voxels.
ParametricModel traced_trough(bool arcs) {
  std::vector<Vec2d> c;
  for (int k = 0; k <= 64; ++k) c.push_back({24 + 12 * std::cos(M_PI + M_PI * k / 64.0), 30 + 12 * std::sin(M_PI + M_PI * k / 64.0)});
  c.push_back({42, 30});
  c.push_back({42, 33});
  c.push_back({33, 33});
  for (int k = 0; k <= 64; ++k) c.push_back({24 + 9 * std::cos(-M_PI * k / 64.0), 30 + 9 * std::sin(-M_PI * k / 64.0)});
  Profile p;
  Loop2 loop;
  for (size_t i = 0; i < c.size(); ++i) loop.push_back(Curve2::line(c[i], c[(i + 1) % c.size()]));
  p.loops.push_back(loop);
  RasterFrame frame;  // 128² pixels over [0, 64]², as a loop's query image
  frame.scale = 0.5;
  PolygonSketchOptions opt;
  opt.arcs = arcs;
  ModelSketch ms;
  ms.template_name = polygon_template_name();
  auto s = polygon_sketch(rasterize_sdf(p, frame), frame, opt, &ms.parameters);
  if (!s) {
    std::fprintf(stderr, "prismcad-make-freecad-models: %s\n", s.error().message.c_str());
    std::exit(2);
  }
  ms.sketch = *s;
  ms.profile = *sketch_profile(*s);
  return one_extrusion({ms}, 10, 40);
}
ParametricModel traced_trough_lines() { return traced_trough(false); }
ParametricModel traced_trough_arcs() { return traced_trough(true); }

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: prismcad-make-freecad-models DIR\n");
    return 1;
  }
  const std::string dir = argv[1];
  const std::pair<const char*, ParametricModel (*)()> models[] = {
      {"touching_hole", touching_hole},
      {"shared_diameter_holes", shared_diameter_holes},
      {"overlapping_holes", overlapping_holes},
      {"merged_hole_at_edge", merged_hole_at_edge},
      {"two_components", two_components},
      {"boss_with_touching_hole", boss_with_touching_hole},
      {"polygon/traced_trough", traced_trough_lines},
      {"polygon/traced_trough_arcs", traced_trough_arcs},
  };
  for (const auto& [name, make] : models) {
    const std::string path = dir + "/" + name + ".json";
    if (Status st = write_model_file(path, make()); !st) {
      std::fprintf(stderr, "prismcad-make-freecad-models: %s\n", st.error().message.c_str());
      return 2;
    }
    std::printf("wrote %s\n", path.c_str());
  }
  return 0;
}
