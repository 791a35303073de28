// prismcad-measure-relations N SIGMA: how often each design-intent rule (core/model/design_intent.h)
// fires on synthetic parts, and how often wrongly. Parts are designed by the synthetic generator
// (core/data/synth_model.h, held-out test seed, recipes in turn). Each extrusion whose first outer loop
// is an axis-aligned rectangle or a circle becomes a model sketch (rectangle / circle template) with
// its circle holes merged in as a reconstruction merges them (compose_sketch.h); other extrusions
// become their bounding rectangle without holes. The truth model is built from the exact geometry; the
// measured model from the same geometry with every circle's centre coordinates and radius perturbed by
// Gaussian noise of SIGMA voxels (the fitting error a reconstruction leaves). A relation fired on the
// measured model is wrong when the truth does not have it (centres / distances / radii equal within
// 1e-6 voxels). Truth relations are also counted, so the share found can be read off ("symmetric":
// pairs mirrored through the outer loop's centre, as the generator makes them; "on_centre_line": the
// symmetric rule's single holes on a centre line, e.g. a template's own centred hole; "aligned":
// pairs on a common line, most of them symmetric pairs, which the symmetric rule binds first).
//
// Build: ninja -C build prismcad-measure-relations; run: build/bin/prismcad-measure-relations N SIGMA
// [TOLERANCE [plant]] (TOLERANCE: every rule's; plant: see plant()).

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <string>

#include "core/data/synth.h"
#include "core/data/synth_loops.h"
#include "core/data/synth_model.h"
#include "core/data/synth_rng.h"
#include "core/infer/compose_sketch.h"
#include "core/model/design_intent.h"
#include "core/sketch/solver.h"
#include "core/sketch/template_library.h"

using namespace prismcad;

namespace {

const TemplateLibrary* g_lib = nullptr;

Expected<ModelSketch> template_sketch(const std::string& name, const std::vector<std::pair<std::string, double>>& values,
                                      double scale) {
  const Sketch* t = g_lib->find(name);
  if (!t) return Error(ErrorKind::InvalidValue, "no template " + name);
  Expected<Sketch> s = instantiate_template(*t, values);
  if (!s) return s.error();
  return make_model_sketch(*s, {0, 0}, scale);
}

// Places `s` so that its profile's bounding box centre is at c (voxels).
void centre_at(ModelSketch& s, Vec2d c) { s.translation = c - profile_bounds(s.profile).center() * s.scale; }

bool axis_rectangle(const Loop2& l) {
  if (l.size() != 4) return false;
  for (const Curve2& c : l)
    if (c.kind != CurveKind::Line || (std::fabs(c.a.x - c.b.x) > 1e-9 && std::fabs(c.a.y - c.b.y) > 1e-9)) return false;
  return true;
}

struct CircleNoise {
  std::mt19937_64* rng = nullptr;
  double sigma = 0;
  double operator()() {
    if (!(sigma > 0)) return 0.0;
    std::normal_distribution<double> n(0.0, sigma);
    return n(*rng);
  }
};

// The model sketch of one synthetic extrusion; scale 0.5 (sketch units are twice voxels).
Expected<ModelSketch> extrusion_sketch(const SynthExtrusion& e, CircleNoise& noise, int& holes) {
  const double k = 0.5;
  const Loop2& outer = e.loops.front().loop;
  ModelSketch s;
  const Box2d b = profile_bounds(Profile{{outer}});
  const bool circle = outer.size() == 1 && outer[0].kind == CurveKind::Circle;
  if (circle) {
    auto c = template_sketch("circle", {{"diameter", 2 * (outer[0].radius + noise()) / k}}, k);
    if (!c) return c.error();
    s = std::move(*c);
    centre_at(s, outer[0].center + Vec2d{noise(), noise()});
  } else {
    auto r = template_sketch("rectangle", {{"width", b.size().x / k}, {"height", b.size().y / k}}, k);
    if (!r) return r.error();
    s = std::move(*r);
    centre_at(s, b.center());
  }
  if (!circle && !axis_rectangle(outer)) return s;  // no holes: its relations are not measured
  for (size_t i = 1; i < e.loops.size(); ++i) {
    const SynthLoop& h = e.loops[i];
    if (!h.hole || h.loop.size() != 1 || h.loop[0].kind != CurveKind::Circle) continue;
    auto c = template_sketch("circle", {{"diameter", 2 * (h.loop[0].radius + noise()) / k}}, k);
    if (!c) return c.error();
    centre_at(*c, h.loop[0].center + Vec2d{noise(), noise()});
    Expected<ModelSketch> m = merge_hole_sketch(s, *c, "hole" + std::to_string(++holes) + "_");
    if (!m) return m.error();
    s = std::move(*m);
  }
  return s;
}

Expected<ParametricModel> to_model(const SynthModel& sm, CircleNoise noise, int& holes) {
  ParametricModel m;
  m.recipe = sm.recipe;
  const Recipe& r = recipe_at(sm.recipe);
  for (size_t i = 0; i < sm.extrusions.size(); ++i) {
    ModelExtrusion x;
    x.axis = r.extrusions[i].axis;
    x.op = r.extrusions[i].op;
    x.start = sm.extrusions[i].start;
    x.end = sm.extrusions[i].end;
    Expected<ModelSketch> s = extrusion_sketch(sm.extrusions[i], noise, holes);
    if (!s) return s.error();
    x.sketches.push_back(std::move(*s));
    m.extrusions.push_back(std::move(x));
  }
  return m;
}

Vec2d circle_centre(const ParametricModel& m, const std::array<size_t, 3>& f) {
  const ModelSketch& s = m.extrusions[f[0]].sketches[f[1]];
  return s.translation + s.profile.loops[f[2]][0].center * s.scale;
}
double circle_radius(const ParametricModel& m, const std::array<size_t, 3>& f) {
  const ModelSketch& s = m.extrusions[f[0]].sketches[f[1]];
  return s.profile.loops[f[2]][0].radius * s.scale;
}
Vec2d outer_centre(const ParametricModel& m, size_t e) {
  const ModelSketch& s = m.extrusions[e].sketches[0];
  return s.translation + profile_bounds(Profile{{s.profile.loops[0]}}).center() * s.scale;
}
double edge_distance(const ParametricModel& m, const std::array<size_t, 3>& f, int line) {
  const ModelSketch& s = m.extrusions[f[0]].sketches[f[1]];
  const Sketch& k = s.sketch;
  const Vec2d a = s.translation + k.pos(k.line(LineId(line)).a) * s.scale, b = s.translation + k.pos(k.line(LineId(line)).b) * s.scale;
  const Vec2d c = circle_centre(m, f);
  return std::fabs(cross(b - a, c - a)) / norm(b - a);
}

// Whether the truth model has the relation that `a` applied.
bool truth_has(const ParametricModel& t, const AppliedRelation& a) {
  const double eps = 1e-6;
  const auto& f = a.features;
  if (a.rule == "aligned") {
    const int axis = a.detail == "horizontal" ? 1 : 0;
    return std::fabs(circle_centre(t, f[0])[axis] - circle_centre(t, f[1])[axis]) <= eps;
  }
  if (a.rule == "symmetric") {
    const Vec2d o = outer_centre(t, f[0][0]);
    if (a.detail == "on_vertical") return std::fabs(circle_centre(t, f[0]).x - o.x) <= eps;
    if (a.detail == "on_horizontal") return std::fabs(circle_centre(t, f[0]).y - o.y) <= eps;
    const Vec2d ca = circle_centre(t, f[0]), cb = circle_centre(t, f[1]);
    if (a.detail == "point") return norm(ca + cb - o * 2.0) <= eps;
    const int across = a.detail == "vertical" ? 0 : 1;
    return std::fabs(ca[1 - across] - cb[1 - across]) <= eps && std::fabs(ca[across] + cb[across] - 2 * o[across]) <= eps;
  }
  if (a.rule == "edge_distance") return std::fabs(edge_distance(t, f[0], a.edges[0]) - edge_distance(t, f[1], a.edges[1])) <= eps;
  if (a.rule == "concentric") return norm(circle_centre(t, f[0]) - circle_centre(t, f[1])) <= eps;
  if (a.rule == "through_hole")
    return norm(circle_centre(t, f[0]) - circle_centre(t, f[1])) <= eps && std::fabs(circle_radius(t, f[0]) - circle_radius(t, f[1])) <= eps;
  return false;
}

// Truth relations of a model, per rule: pairs of hole circles of one sketch aligned / symmetric, and
// pairs of circles across extrusions concentric (cutter and boss) or one through hole (two cutters).
std::map<std::string, int> truth_relations(const ParametricModel& t) {
  std::map<std::string, int> n;
  const double eps = 1e-6;
  struct C {
    std::array<size_t, 3> f;
    Vec2d c;
    double r;
    bool boss, cutter;
    Axis axis;
  };
  std::vector<C> all;
  for (size_t e = 0; e < t.extrusions.size(); ++e) {
    const ModelExtrusion& x = t.extrusions[e];
    const ModelSketch& s = x.sketches[0];
    const bool adds = x.op == BoolOp::New || x.op == BoolOp::Join;
    for (size_t l = 0; l < s.profile.loops.size(); ++l) {
      if (s.profile.loops[l].size() != 1 || s.profile.loops[l][0].kind != CurveKind::Circle) continue;
      const std::array<size_t, 3> f{e, 0, l};
      all.push_back({f, circle_centre(t, f), circle_radius(t, f), l == 0 && adds, (l == 0 && x.op == BoolOp::Cut) || (l > 0 && adds), x.axis});
    }
  }
  for (const C& a : all)
    if (a.f[2] > 0 && t.extrusions[a.f[0]].sketches[0].profile.loops[0].size() == 4) {  // a hole of a rectangle
      const Vec2d o = outer_centre(t, a.f[0]);
      n["on_centre_line"] += (std::fabs(a.c.x - o.x) <= eps) + (std::fabs(a.c.y - o.y) <= eps);
    }
  for (size_t i = 0; i < all.size(); ++i)
    for (size_t j = i + 1; j < all.size(); ++j) {
      const C &a = all[i], &b = all[j];
      if (a.f[0] == b.f[0] && a.f[2] > 0 && b.f[2] > 0) {
        const Vec2d o = outer_centre(t, a.f[0]);
        n["aligned"] += (std::fabs(a.c.x - b.c.x) <= eps) + (std::fabs(a.c.y - b.c.y) <= eps);
        n["symmetric"] += norm(a.c + b.c - o * 2.0) <= eps;
      } else if (a.f[0] != b.f[0] && a.axis == b.axis && norm(a.c - b.c) <= eps) {
        if ((a.boss && b.cutter) || (a.cutter && b.boss)) n["concentric"] += 1;
        if (a.cutter && b.cutter && std::fabs(a.r - b.r) <= eps) n["through_hole"] += 1;
      }
    }
  return n;
}

// With PLANT: each cutting extrusion whose outer loop is a circle is moved onto an earlier boss circle
// along its axis that is larger (a bore in a boss), else made equal to an earlier circle hole (one hole
// through two extrusions), so that the cross-extrusion rules have true relations to find. Returns the
// number planted.
int plant(SynthModel& m) {
  const Recipe& r = recipe_at(m.recipe);
  int n = 0;
  for (size_t e = 0; e < m.extrusions.size(); ++e) {
    if (r.extrusions[e].op != BoolOp::Cut || m.extrusions[e].loops.empty()) continue;
    Loop2& cut = m.extrusions[e].loops.front().loop;
    if (cut.size() != 1 || cut[0].kind != CurveKind::Circle) continue;
    bool done = false;
    for (size_t b = 0; b < e && !done; ++b) {
      if (r.extrusions[b].axis != r.extrusions[e].axis || r.extrusions[b].op == BoolOp::Cut) continue;
      const Loop2& boss = m.extrusions[b].loops.front().loop;
      if (boss.size() == 1 && boss[0].kind == CurveKind::Circle && boss[0].radius > cut[0].radius) {
        cut[0].center = boss[0].center;
        done = true;
      }
    }
    for (size_t b = 0; b < e && !done; ++b) {
      if (r.extrusions[b].axis != r.extrusions[e].axis || r.extrusions[b].op == BoolOp::Cut) continue;
      for (size_t l = 1; l < m.extrusions[b].loops.size() && !done; ++l) {
        const Loop2& h = m.extrusions[b].loops[l].loop;
        if (m.extrusions[b].loops[l].hole && h.size() == 1 && h[0].kind == CurveKind::Circle) {
          cut[0].center = h[0].center;
          cut[0].radius = h[0].radius;
          done = true;
        }
      }
    }
    n += done;
  }
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::atoi(argv[1]) : 200;
  const double sigma = argc > 2 ? std::atof(argv[2]) : 0.2;
  DesignIntentOptions opt;
  const bool planting = argc > 4 && std::string(argv[4]) == "plant";
  if (argc > 3) {  // one tolerance for every rule
    const double t = std::atof(argv[3]);
    opt.symmetric_tolerance = opt.align_tolerance = opt.edge_tolerance = opt.through_tolerance = opt.concentric_tolerance = t;
  }
  Expected<TemplateLibrary> lib = load_template_library(std::string(PRISMCAD_ASSETS_DIR) + "/templates");
  if (!lib) {
    std::fprintf(stderr, "%s\n", lib.error().message.c_str());
    return 1;
  }
  g_lib = &*lib;
  auto loops = LoopLibrary::load(PRISMCAD_ASSETS_DIR);
  if (!loops) {
    std::fprintf(stderr, "%s\n", loops.error().message.c_str());
    return 1;
  }
  std::mt19937_64 noise_rng(12345);
  std::map<std::string, int> fired, wrong, truth, found;
  int parts = 0, holes = 0, skipped = 0, planted = 0;
  for (int i = 0; i < count; ++i) {
    SynthRng rng(sample_seed(kTestSeed, uint64_t(i)));
    Expected<SynthModel> sm = design_model(i % 18, **loops, rng);
    if (!sm) {
      ++skipped;
      continue;
    }
    normalize_model(*sm);
    if (planting) planted += plant(*sm);
    int h = 0, h2 = 0;
    Expected<ParametricModel> t = to_model(*sm, {&noise_rng, 0.0}, h);
    Expected<ParametricModel> m = to_model(*sm, {&noise_rng, sigma}, h2);
    if (!t || !m || h != h2) {
      ++skipped;
      continue;
    }
    ++parts;
    holes += h;
    for (const auto& [rule, n] : truth_relations(*t)) truth[rule] += n;
    const DesignIntentReport r = apply_design_intent(*m, opt);
    for (const AppliedRelation& a : r.applied) {
      const std::string key = a.detail.rfind("on_", 0) == 0 ? "on_centre_line" : a.rule;
      ++fired[key];
      const bool ok = truth_has(*t, a);
      if (!ok) ++wrong[key];
      else ++found[key];
    }
  }
  std::printf("parts %d (skipped %d), circle holes %d, sigma %.3g voxels, tolerances: symmetric %.3g aligned %.3g edge %.3g "
              "concentric %.3g through %.3g\n",
              parts, skipped, holes, sigma, opt.symmetric_tolerance, opt.align_tolerance, opt.edge_tolerance, opt.concentric_tolerance,
              opt.through_tolerance);
  if (planting) std::printf("planted cross-extrusion relations: %d\n", planted);
  std::printf("%-14s %8s %8s %8s %8s\n", "rule", "truth", "fired", "right", "wrong");
  for (const char* rule : {"symmetric", "on_centre_line", "aligned", "edge_distance", "concentric", "through_hole"})
    std::printf("%-14s %8d %8d %8d %8d\n", rule, truth[rule], fired[rule], found[rule], wrong[rule]);
  return 0;
}
