// Sketch fitting timings: one fit of a template (from its default dimensions) to a rasterised variation
// at a known pose in a 128² target, and the parts of one evaluation (re-solve, profile + raster).
// Counters: iou (of the last fit), evals (objective evaluations per fit), ms_per_eval.
// The refinement against the input (core/infer/refine_model.h): one objective evaluation of the
// bit-packed model IoU after a profile change, an optimal profile, and refine_model of a plate with a
// hole whose planes and sketch are off by a few voxels. The fine refinement (core/infer/fine_refine.h):
// fine_refine of a plate with a hole whose faces and hole lie between voxel boundaries, at n = 128 and
// 256, from the model a 64³ refinement leaves (planes and edges on voxel boundaries). Hole features
// (core/infer/hole_features.h): add_hole_features on that plate with a hole of radius 2 drilled
// through it along x, which the model along z fills (a through hole of the cells: no exact cylinder).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "core/infer/fine_refine.h"
#include "core/infer/fit_sketch.h"
#include "core/infer/hole_features.h"
#include "core/infer/refine_model.h"
#include "core/sketch/solver.h"
#include "core/sketch/template_library.h"

namespace prismcad {
namespace {

const TemplateLibrary& library() {
  static const TemplateLibrary lib = [] {
    auto l = load_template_library(std::string(PRISMCAD_ASSETS_DIR) + "/templates");
    if (!l) std::fprintf(stderr, "bench_fit: %s\n", l.error().message.c_str());
    return l ? *l : TemplateLibrary{};
  }();
  return lib;
}

struct Case {
  const char* name;
  std::vector<std::pair<std::string, double>> truth;
  Vec2d t;
  double s;
};

const Case& case_of(int i) {
  static const std::vector<Case> cases = {
      {"rectangle", {{"width", 70}, {"height", 40}}, {6, 9}, 0.3},
      {"circle", {{"diameter", 90}}, {16, 15}, 0.28},
      {"l_shape", {{"width", 80}, {"height", 60}, {"leg_y", 22}, {"leg_x", 30}}, {4, 5}, 0.3},
      {"rounded_rectangle", {{"width", 100}, {"height", 60}, {"radius", 16}}, {3, 6}, 0.25},
  };
  return cases[size_t(i)];
}

RasterFrame target_frame() {
  RasterFrame f;
  f.scale = 0.25;  // 128 pixels over 32 voxel units
  return f;
}

Grid2u8 target_of(const Case& c) {
  const Sketch* tmpl = library().find(c.name);
  if (!tmpl) return {};
  auto truth = instantiate_template(*tmpl, c.truth);
  if (!truth) return {};
  auto prof = sketch_profile(*truth);
  if (!prof) return {};
  return rasterize_mask(transform_profile(*prof, c.t, c.s), target_frame());
}

void BM_Fit(benchmark::State& state) {
  const Case& c = case_of(int(state.range(0)));
  state.SetLabel(c.name);
  const Sketch* tmpl = library().find(c.name);
  if (!tmpl) {
    state.SkipWithError("template missing");
    return;
  }
  const Grid2u8 target = target_of(c);
  double iou = 0, evals = 0, seconds = 0;
  int fits = 0;
  for (auto _ : state) {
    auto fit = fit_sketch(*tmpl, target, target_frame());
    if (!fit) {
      state.SkipWithError(fit.error().message.c_str());
      return;
    }
    iou = fit->iou;
    evals += fit->evaluations;
    seconds += fit->seconds;
    ++fits;
  }
  state.counters["iou"] = iou;
  state.counters["evals"] = evals / std::max(1, fits);
  state.counters["ms_per_eval"] = 1e3 * seconds / std::max(1.0, evals);
}
BENCHMARK(BM_Fit)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

void BM_Resolve(benchmark::State& state) {
  const Case& c = case_of(int(state.range(0)));
  state.SetLabel(c.name);
  const Sketch* tmpl = library().find(c.name);
  if (!tmpl) {
    state.SkipWithError("template missing");
    return;
  }
  Sketch s = *tmpl;
  SolveOptions opt;
  opt.find_failed = false;
  auto solver = SketchSolver::create(s, opt);
  if (!solver) {
    state.SkipWithError(solver.error().message.c_str());
    return;
  }
  Dimension& d = s.dimensions[0];
  const double v0 = d.value;
  int k = 0;
  for (auto _ : state) {
    d.value = v0 * (1.0 + 0.01 * (k++ % 7));
    benchmark::DoNotOptimize(solver->solve(s));
  }
}
BENCHMARK(BM_Resolve)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

void BM_ProfileRaster(benchmark::State& state) {
  const Case& c = case_of(int(state.range(0)));
  state.SetLabel(c.name);
  const Sketch* tmpl = library().find(c.name);
  if (!tmpl) {
    state.SkipWithError("template missing");
    return;
  }
  auto solved = instantiate_template(*tmpl, c.truth);
  if (!solved) {
    state.SkipWithError(solved.error().message.c_str());
    return;
  }
  RasterFrame f;
  f.width = f.height = 128;
  f.offset = {-16, -16};
  f.scale = 0.5 / c.s;
  for (auto _ : state) {
    auto prof = sketch_profile(*solved);
    benchmark::DoNotOptimize(rasterize_mask(*prof, f));
  }
}
BENCHMARK(BM_ProfileRaster)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

// A recipe A plate with a hole, z in [10, 20], as refine_model sees it, and its true input.
struct PlateCase {
  ParametricModel truth, off;
  Grid3f input{64, 64, 64, 1.0f};
};

const PlateCase& plate_case() {
  static const PlateCase c = [] {
    PlateCase pc;
    const Sketch* t = library().find("plate_with_hole");
    auto inst = instantiate_template(*t, {{"width", 80}, {"height", 60}, {"hole_diameter", 20}});
    auto ms = make_model_sketch(*inst, {32, 32}, 0.5, -1);
    ModelExtrusion x;
    x.axis = Axis::Z;
    x.op = BoolOp::New;
    x.start = 10;
    x.end = 20;
    x.sketches = {*ms};
    pc.truth.recipe = 0;
    pc.truth.extrusions = {x};
    auto v = ModelVoxelizer::create(pc.truth, pc.input);
    const Grid3u8 occ = v->occupancy();  // identity orientation: the recipe frame is the input's
    for (size_t i = 0; i < occ.size(); ++i) pc.input.data()[i] = occ.data()[i] ? -1.0f : 1.0f;
    pc.off = pc.truth;
    ModelExtrusion& o = pc.off.extrusions[0];
    o.start = 12.5;
    o.end = 18.5;
    o.sketches[0].translation = o.sketches[0].translation + Vec2d{1.5, -1.0};
    return pc;
  }();
  return c;
}

void BM_ModelIouAfterProfileChange(benchmark::State& st) {
  const PlateCase& c = plate_case();
  auto v = ModelVoxelizer::create(c.off, c.input);
  const std::vector<uint8_t> mask = ModelVoxelizer::extrusion_mask(c.truth.extrusions[0]);
  double iou = 0;
  for (auto _ : st) {
    std::vector<uint8_t> m(64 * 64, 0);
    ModelVoxelizer::add_profile(c.truth.extrusions[0].sketches[0].placed_profile(), m);
    v->set_profile(0, m);
    iou = v->iou();
    benchmark::DoNotOptimize(iou);
  }
  st.counters["iou"] = iou;
}
BENCHMARK(BM_ModelIouAfterProfileChange)->Unit(benchmark::kMicrosecond);

void BM_OptimalProfile(benchmark::State& st) {
  const PlateCase& c = plate_case();
  auto v = ModelVoxelizer::create(c.truth, c.input);
  for (auto _ : st) benchmark::DoNotOptimize(v->optimal_profile(0));
}
BENCHMARK(BM_OptimalProfile)->Unit(benchmark::kMicrosecond);

void BM_RefinePlate(benchmark::State& st) {
  const PlateCase& c = plate_case();
  RefineReport last;
  for (auto _ : st) {
    ParametricModel m = c.off;
    auto r = refine_model(m, c.input);
    if (r) last = *r;
  }
  st.counters["iou_before"] = last.iou_before;
  st.counters["iou_after"] = last.iou_after;
  st.counters["evals"] = last.evaluations;
}
BENCHMARK(BM_RefinePlate)->Unit(benchmark::kMillisecond);

/// plate_with_hole 39.7 x 29.5 voxels, hole 10.7, z in [10.6, 20.2], set cell by cell at n³.
FineOccupancy fine_plate(int n) {
  const double x0 = 12.4, x1 = 52.1, y0 = 17.3, y1 = 46.8, z0 = 10.6, z1 = 20.2, d = 10.7;
  const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2, h = 64.0 / n;
  FineOccupancy f(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const double x = (i + 0.5) * h, y = (j + 0.5) * h, z = (k + 0.5) * h;
        if (x >= x0 && x <= x1 && y >= y0 && y <= y1 && z >= z0 && z <= z1 && std::hypot(x - cx, y - cy) > d / 2) f.set(i, j, k);
      }
  return f;
}

/// The plate_with_hole model a 64³ refinement leaves: 40 x 30 voxels at [12, 52] x [17, 47], hole 10,
/// z in [10, 20].
ParametricModel plate_model() {
  const Sketch* t = library().find("plate_with_hole");
  auto inst = instantiate_template(*t, {{"width", 80}, {"height", 60}, {"hole_diameter", 20}});
  auto ms = make_model_sketch(*inst, {12, 17}, 0.5, -1);
  ParametricModel start;
  start.recipe = 0;
  ModelExtrusion x;
  x.axis = Axis::Z;
  x.op = BoolOp::New;
  x.start = 10;
  x.end = 20;
  x.sketches = {*ms};
  start.extrusions = {x};
  return start;
}

/// Runs `refine` on a fresh copy of `start` each iteration; the last iteration's report.
template <typename Report, typename Refine>
Report last_report(benchmark::State& st, const ParametricModel& start, Refine refine) {
  Report last;
  for (auto _ : st) {
    ParametricModel m = start;
    auto r = refine(m);
    if (r) last = *r;
  }
  return last;
}

void BM_FineRefinePlate(benchmark::State& st) {
  const int n = int(st.range(0));
  const FineOccupancy fine = fine_plate(n);
  const ParametricModel start = plate_model();
  const FineRefineReport last =
      last_report<FineRefineReport>(st, start, [&](ParametricModel& m) { return fine_refine(m, fine); });
  st.counters["iou_before"] = last.iou_before;
  st.counters["iou_after"] = last.iou_after;
  st.counters["evals"] = last.evaluations;
}
BENCHMARK(BM_FineRefinePlate)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond);

void BM_HoleFeatures(benchmark::State& st) {
  FineOccupancy fine = fine_plate(256);
  const double h = fine.cell();
  for (int i = 0; i < fine.n; ++i)
    for (int j = 0; j < fine.n; ++j)
      for (int k = 0; k < fine.n; ++k)
        if (std::hypot((j + 0.5) * h - 24.0, (k + 0.5) * h - 15.4) < 2.0) fine.set(i, j, k, false);
  const ParametricModel start = plate_model();
  const HoleFeatureReport last =
      last_report<HoleFeatureReport>(st, start, [&](ParametricModel& m) { return add_hole_features(m, fine); });
  st.counters["features"] = last.features;
  st.counters["iou_before"] = last.iou_before;
  st.counters["iou_after"] = last.iou_after;
}
BENCHMARK(BM_HoleFeatures)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace prismcad

BENCHMARK_MAIN();
