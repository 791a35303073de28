#include "core/sketch/variations.h"

#include <cmath>
#include <memory>
#include <queue>
#include <set>

#include "core/sketch/solver.h"

namespace prismcad {

std::string junction_signature(const Profile& p) {
  std::string sig;
  for (const auto& loop : p.loops) {
    const size_t n = loop.size();
    for (size_t i = 0; i < n; ++i) {
      const Curve2& c = loop[i];
      if (c.kind != CurveKind::Line) sig += c.sweep >= 0 ? '+' : '-';
      if (c.kind == CurveKind::Circle) continue;
      Vec2d t0 = c.tangent(1.0), t1 = loop[(i + 1) % n].tangent(0.0);
      double cr = cross(t0, t1), d = dot(t0, t1);
      if (std::fabs(cr) < 1e-6) sig += d > 0 ? 'T' : 'C';
      else sig += cr > 0 ? 'L' : 'R';
    }
    sig += '|';
  }
  return sig;
}

std::vector<double> normalized_descriptor(const Profile& p) {
  Box2d b = profile_bounds(p);
  double side = std::max(b.size().x, b.size().y);
  double s = side > 0 ? 1.0 / side : 1.0;
  std::vector<double> d;
  for (const auto& loop : p.loops)
    for (const auto& c : loop) {
      Vec2d a = (c.start() - b.lo) * s, e = (c.end() - b.lo) * s;
      d.insert(d.end(), {a.x, a.y, e.x, e.y});
      if (c.kind != CurveKind::Line) {
        Vec2d m = (c.at(0.5) - b.lo) * s;
        d.insert(d.end(), {m.x, m.y, c.radius * s});
      }
    }
  return d;
}

Status check_design_intent(const Sketch& tmpl, const Sketch& solved, const ProfileCheckOptions& opt) {
  auto ctx = [&](const Error& e) { return e.context("template '" + tmpl.name + "'"); };
  auto p = sketch_profile(solved);
  if (!p) return ctx(p.error());
  if (auto st = check_profile(*p, opt); !st) return ctx(st.error());
  auto p0 = sketch_profile(tmpl);
  if (!p0) return ctx(p0.error());
  if (junction_signature(*p) != junction_signature(*p0))
    return Error(ErrorKind::Geometry, "template '" + tmpl.name +
                                          "': these values change the shape's corners or tangent joints (a corner flips or "
                                          "a tangent joint breaks), so the sketch no longer keeps its design intent");
  return {};
}

namespace {
struct Node {
  double priority;
  long order;
  std::vector<int> key;
  std::shared_ptr<const Sketch> parent;  // solved neighbour to warm start from
  bool operator>(const Node& o) const { return priority != o.priority ? priority > o.priority : order > o.order; }
};

double step_of(const Dimension& d) { return d.step > 0 ? d.step : (d.max - d.min) / 20.0; }
}  // namespace

Expected<std::vector<SketchVariation>> generate_variations(const Sketch& tmpl, int count, const VariationOptions& opt,
                                                           const Progress* progress) {
  std::vector<SketchVariation> out;
  if (count <= 0) return out;
  SolveOptions sopt;
  sopt.find_failed = false;
  auto solver = SketchSolver::create(tmpl, sopt);
  if (!solver) return solver.error();
  Sketch start = tmpl;
  SolveReport first = solver->solve(start);
  if (!first.solved())
    return Error(ErrorKind::Solver, "template '" + tmpl.name + "' does not solve at its defaults: " + first.describe(start));
  auto prof0 = sketch_profile(start);
  if (!prof0) return prof0.error();
  const std::string signature = junction_signature(*prof0);

  const size_t k = tmpl.dimensions.size();
  std::vector<std::vector<double>> accepted;
  std::set<std::vector<int>> seen;
  std::priority_queue<Node, std::vector<Node>, std::greater<Node>> queue;
  long order = 0;
  queue.push({0.0, order++, std::vector<int>(k, 0), std::make_shared<Sketch>(start)});
  seen.insert(std::vector<int>(k, 0));
  int visits = 0;
  while (!queue.empty() && int(out.size()) < count && visits < opt.max_visits) {
    if (progress && progress->cancelled()) return Error(ErrorKind::Cancelled, "variation generation cancelled");
    Node node = queue.top();
    queue.pop();
    ++visits;
    Sketch s = *node.parent;
    bool in_range = true;
    for (size_t i = 0; i < k; ++i) {
      const Dimension& d = tmpl.dimensions[i];
      double v = d.value + node.key[i] * step_of(d);
      if (v < d.min - 1e-9 || v > d.max + 1e-9) in_range = false;
      s.dimensions[i].value = std::min(std::max(v, d.min), d.max);
    }
    if (!in_range) continue;
    SolveReport rep = solver->solve(s);
    if (!rep.solved()) continue;
    auto prof = sketch_profile(s);
    if (!prof) continue;
    if (junction_signature(*prof) != signature) continue;
    double diag = norm(profile_bounds(*prof).size());
    bool tiny = false;
    for (const auto& loop : prof->loops)
      for (const auto& c : loop) tiny = tiny || c.length() < opt.min_curve_length * diag;
    if (tiny) continue;
    if (!check_profile(*prof, opt.check)) continue;
    std::vector<double> desc = normalized_descriptor(*prof);
    bool dup = false;
    for (const auto& a : accepted) {
      if (a.size() != desc.size()) continue;
      double m = 0;
      for (size_t i = 0; i < a.size() && m < opt.duplicate_tolerance; ++i) m = std::max(m, std::fabs(a[i] - desc[i]));
      if (m < opt.duplicate_tolerance) {
        dup = true;
        break;
      }
    }
    if (dup) continue;
    accepted.push_back(std::move(desc));
    SketchVariation v;
    v.template_name = tmpl.name;
    v.index = int(out.size());
    for (const auto& d : s.dimensions) v.parameters.push_back(d.value);
    v.profile = std::move(*prof);
    out.push_back(std::move(v));
    if (progress) progress->report(double(out.size()) / count, tmpl.name);
    auto solved = std::make_shared<const Sketch>(std::move(s));
    for (size_t i = 0; i < k; ++i)
      for (int dir : {-1, 1}) {
        std::vector<int> key = node.key;
        key[i] += dir;
        if (!seen.insert(key).second) continue;
        double r2 = 0;
        for (int x : key) r2 += double(x) * x;
        queue.push({std::sqrt(r2), order++, key, solved});
      }
  }
  return out;
}

int variation_count_for(const TemplateLibrary& lib, size_t i, const VariationOptions& opt) {
  auto it = opt.counts.find(lib.templates[i].name);
  if (it != opt.counts.end()) return it->second;
  if (i < lib.variation_counts.size() && lib.variation_counts[i] >= 0) return lib.variation_counts[i];
  return opt.default_count >= 0 ? opt.default_count : lib.default_variations;
}

Expected<VariationSet> generate_library_variations(const TemplateLibrary& lib, const VariationOptions& opt,
                                                   const Progress* progress) {
  VariationSet set;
  const size_t n = lib.templates.size();
  for (size_t i = 0; i < n; ++i) {
    const Sketch& t = lib.templates[i];
    Progress child = progress ? progress->child(double(i) / n, double(i + 1) / n) : Progress();
    auto vars = generate_variations(t, variation_count_for(lib, i, opt), opt, progress ? &child : nullptr);
    if (!vars) return vars.error();
    VariationTemplateInfo info;
    info.name = t.name;
    info.family = t.family;
    for (const auto& d : t.dimensions) {
      info.parameters.push_back(d.name);
      info.units.push_back(d.unit);
    }
    info.count = int(vars->size());
    set.templates.push_back(info);
    for (auto& v : *vars) set.variations.push_back(std::move(v));
  }
  return set;
}

}  // namespace prismcad
