#pragma once
// Hand-built parametric models from the real templates (assets/templates), solved with libslvs, with
// their analytic volumes. Used by tests/model, tests/cad and tests/bench/bench_cad.cpp.
//
// All models are in the recipe frame with identity orientation and transform unless a test changes
// them; the base plate is 40 x 30 voxels at u in [12, 52], v in [17, 47].

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/model/parametric_model.h"
#include "core/sketch/solver.h"
#include "core/sketch/template_library.h"

namespace prismcad::fixtures {

inline const TemplateLibrary& library() {
  static const TemplateLibrary lib = [] {
    Expected<TemplateLibrary> l = load_template_library(std::string(PRISMCAD_ASSETS_DIR) + "/templates");
    if (!l) throw std::runtime_error(l.error().message);
    return std::move(*l);
  }();
  return lib;
}

/// Template `name` instantiated with `values`, placed at `translation` with `scale`.
inline ModelSketch sketch(const std::string& name, const std::vector<std::pair<std::string, double>>& values,
                          Vec2d translation = {0, 0}, double scale = 1.0, double iou = -1.0) {
  const Sketch* t = library().find(name);
  if (!t) throw std::runtime_error("no template " + name);
  Expected<Sketch> s = instantiate_template(*t, values);
  if (!s) throw std::runtime_error(s.error().message);
  Expected<ModelSketch> ms = make_model_sketch(*s, translation, scale, iou);
  if (!ms) throw std::runtime_error(ms.error().message);
  return std::move(*ms);
}

/// Where a template's anchor-relative geometry lands: the lower-left corner of its bounding box.
inline Vec2d lower_left(const ModelSketch& s) { return profile_bounds(s.profile).lo; }

/// Places `s` so that its profile's bounding box starts at (u0, v0) (voxel units).
inline ModelSketch at_corner(ModelSketch s, double u0, double v0) {
  const Vec2d lo = lower_left(s);
  s.translation = Vec2d{u0, v0} - lo * s.scale;
  return s;
}

/// Places `s` so that its profile's bounding-box centre is at (u, v).
inline ModelSketch at_center(ModelSketch s, double u, double v) {
  const Box2d b = profile_bounds(s.profile);
  s.translation = Vec2d{u, v} - b.center() * s.scale;
  return s;
}

inline ModelExtrusion extrusion(Axis axis, BoolOp op, double start, double end, std::vector<ModelSketch> sketches) {
  ModelExtrusion e;
  e.axis = axis;
  e.op = op;
  e.start = start;
  e.end = end;
  e.sketches = std::move(sketches);
  return e;
}

inline ModelSketch base_plate() {  // 40 x 30 at [12, 52] x [17, 47]
  return at_corner(sketch("rectangle", {{"width", 40}, {"height", 30}}), 12, 17);
}

constexpr double kPi = 3.14159265358979323846;

/// Recipe A: plate 80 x 60 sketch units with a 20 diameter hole, scale 0.5 (40 x 30 voxels, hole 10),
/// z in [10, 20]. Volume (1200 - 25 pi) * 10.
inline ParametricModel plate_with_hole(double* volume = nullptr) {
  ParametricModel m;
  m.recipe = 0;
  ModelSketch s = sketch("plate_with_hole", {{"width", 80}, {"height", 60}, {"hole_diameter", 20}}, {0, 0}, 0.5, 0.97);
  m.extrusions.push_back(extrusion(Axis::Z, BoolOp::New, 10, 20, {at_corner(std::move(s), 12, 17)}));
  if (volume) *volume = (1200.0 - 25.0 * kPi) * 10.0;
  return m;
}

/// Recipe B: the plate z in [10, 20], a 16 diameter boss on its top face centred, z in [20, 30].
inline ParametricModel boss_on_base(double* volume = nullptr) {
  ParametricModel m;
  m.recipe = 1;
  m.extrusions.push_back(extrusion(Axis::Z, BoolOp::New, 10, 20, {base_plate()}));
  m.extrusions.push_back(
      extrusion(Axis::Z, BoolOp::Join, 20, 30, {at_center(sketch("circle", {{"diameter", 16}}, {0, 0}), 32, 32)}));
  if (volume) *volume = 1200.0 * 10.0 + kPi * 64.0 * 10.0;
  return m;
}

/// Recipe C: the plate z in [10, 30], a 10 x 10 square pocket cut from the top, z in [20, 30].
inline ParametricModel cut_from_top(double* volume = nullptr) {
  ParametricModel m;
  m.recipe = 2;
  m.extrusions.push_back(extrusion(Axis::Z, BoolOp::New, 10, 30, {base_plate()}));
  m.extrusions.push_back(extrusion(Axis::Z, BoolOp::Cut, 20, 30,
                                   {at_corner(sketch("rectangle", {{"width", 10}, {"height", 10}}), 27, 27)}));
  if (volume) *volume = 1200.0 * 20.0 - 100.0 * 10.0;
  return m;
}

/// Recipe E: the plate z in [10, 30], a through hole of diameter 8 along x (profile u = y, v = z)
/// centred at y = 32, z = 20, x in [0, 64]. Volume 1200 * 20 - 16 pi * 40.
inline ParametricModel orthogonal_cut(double* volume = nullptr) {
  ParametricModel m;
  m.recipe = 4;
  m.extrusions.push_back(extrusion(Axis::Z, BoolOp::New, 10, 30, {base_plate()}));
  m.extrusions.push_back(
      extrusion(Axis::X, BoolOp::Cut, 0, 64, {at_center(sketch("circle", {{"diameter", 8}}, {0, 0}), 32, 20)}));
  if (volume) *volume = 1200.0 * 20.0 - 16.0 * kPi * 40.0;
  return m;
}

/// Recipe A with a hole feature (core/infer/hole_features.h): the plate z in [10, 20], and after it a
/// cut along x (profile u = y, v = z) of two diameter-4 blind holes at y = 25 and 39, z = 15, x in
/// [8, 22] (10 deep from the face x = 12). Volume 1200 * 10 - 2 * 4 pi * 10.
inline ParametricModel side_holes(double* volume = nullptr) {
  ParametricModel m;
  m.recipe = 0;
  m.extrusions.push_back(extrusion(Axis::Z, BoolOp::New, 10, 20, {base_plate()}));
  m.extrusions.push_back(extrusion(Axis::X, BoolOp::Cut, 8, 22,
                                   {at_center(sketch("circle", {{"diameter", 8}}, {0, 0}, 0.5), 25, 15),
                                    at_center(sketch("circle", {{"diameter", 8}}, {0, 0}, 0.5), 39, 15)}));
  if (volume) *volume = 1200.0 * 10.0 - 2.0 * 4.0 * kPi * 10.0;
  return m;
}

}  // namespace prismcad::fixtures
