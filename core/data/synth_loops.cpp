// Loop library and loop poses for the synthetic data (see synth_loops.h).
#include "core/data/synth_loops.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/sketch/template_library.h"

namespace prismcad {

const std::vector<FamilyShare>& deepcad_loop_shares() {
  // Paper appendix A.2, figure "profile shapes", in the templates' family names.
  static const std::vector<FamilyShare> t = {
      {"circle", 0.4153},       {"rectangle", 0.2597},   {"crescent", 0.0150},  {"hexagon", 0.0095},
      {"rounded_rectangle", 0.0086}, {"u_shape", 0.0078}, {"l_shape", 0.0077}, {"slot", 0.0075},
      {"tapered_slot", 0.0067}, {"v_shape", 0.0067},     {"i_shape", 0.0034},   {"d_shape", 0.0025},
  };
  return t;
}

const std::vector<FamilyShare>& hole_family_shares() {
  static const std::vector<FamilyShare> t = {
      {"circle", 0.60}, {"rectangle", 0.14}, {"slot", 0.10}, {"rounded_rectangle", 0.10}, {"hexagon", 0.06},
  };
  return t;
}

Expected<std::shared_ptr<const LoopLibrary>> LoopLibrary::from_variations(const VariationSet& set,
                                                                          const LoopLibraryOptions& opt) {
  auto lib = std::make_shared<LoopLibrary>();
  std::map<std::string, std::string> family_of;
  for (const auto& t : set.templates) family_of[t.name] = t.family.empty() ? t.name : t.family;
  std::map<std::string, int> fam_index;
  std::map<std::pair<int, std::string>, int> tmpl_index;
  for (const SketchVariation& v : set.variations) {
    if (v.profile.loops.empty() || v.profile.loops[0].empty()) continue;
    auto it = family_of.find(v.template_name);
    const std::string fam = it == family_of.end() ? v.template_name : it->second;
    auto [fi, fnew] = fam_index.emplace(fam, int(lib->families_.size()));
    if (fnew) lib->families_.push_back({fam, {}, {}});
    Family& F = lib->families_[fi->second];
    auto [ti, tnew] = tmpl_index.emplace(std::make_pair(fi->second, v.template_name), int(F.templates.size()));
    if (tnew) {
      F.templates.emplace_back();
      F.template_names.push_back(v.template_name);
    }
    std::vector<Loop2> loops;
    for (const Loop2& l : v.profile.loops) {
      if (l.empty()) continue;
      loops.push_back(loop_signed_area(l) < 0 ? reverse_loop(l) : l);
      if (loops.size() == 3) break;  // at most 3 loops per profile
    }
    F.templates[ti->second].push_back(int(lib->loops_.size()));
    lib->loops_.push_back(std::move(loops));
  }
  if (lib->loops_.empty()) return Error(ErrorKind::InvalidValue, "loop library: the variation set has no loops");
  for (const Family& F : lib->families_) {
    double w = opt.family_floor;
    for (const FamilyShare& s : deepcad_loop_shares())
      if (s.family == F.name) w = std::max(s.share, opt.min_share);
    lib->weights_.push_back(w);
  }
  double total = 0;
  for (double w : lib->weights_) total += w;
  for (double& w : lib->weights_) w /= total;
  lib->source_ = "variation set";
  return std::shared_ptr<const LoopLibrary>(lib);
}

Expected<std::shared_ptr<const LoopLibrary>> LoopLibrary::load(const std::string& assets_dir,
                                                               const LoopLibraryOptions& opt) {
  const std::string var_path = assets_dir + "/templates/variations.json";
  std::error_code ec;
  if (std::filesystem::exists(var_path, ec)) {
    auto set = read_variations(var_path);
    if (!set) return set.error();
    auto lib = from_variations(*set, opt);
    if (!lib) return lib.error();
    const_cast<LoopLibrary&>(**lib).source_ = var_path;
    return lib;
  }
  auto tl = load_template_library(assets_dir + "/templates");
  if (!tl) return tl.error();
  VariationSet set;
  for (const Sketch& s : tl->templates) {
    auto p = sketch_profile(s);
    if (!p) return Error(p.error().kind, "loop library fallback: template " + s.name + ": " + p.error().message);
    set.templates.push_back({s.name, s.family, {}, {}, 1});
    set.variations.push_back({s.name, 0, {}, *p});
  }
  auto lib = from_variations(set, opt);
  if (!lib) return lib.error();
  const_cast<LoopLibrary&>(**lib).source_ = assets_dir + "/templates/library.json (template defaults only)";
  return lib;
}

int LoopLibrary::find_family(const std::string& name) const {
  for (size_t i = 0; i < families_.size(); ++i)
    if (families_[i].name == name) return int(i);
  return -1;
}

int LoopLibrary::sample_family_from(const std::vector<FamilyShare>& shares, SynthRng& rng) const {
  std::vector<int> idx;
  std::vector<double> w;
  for (const FamilyShare& s : shares) {
    int f = find_family(s.family);
    if (f >= 0) {
      idx.push_back(f);
      w.push_back(s.share);
    }
  }
  if (idx.empty()) return -1;
  return idx[size_t(rng.pick(w))];
}

const std::vector<Loop2>& LoopLibrary::sample_variation(int family, SynthRng& rng, std::string* template_name) const {
  const Family& F = families_[size_t(family)];
  const int t = rng.below(int(F.templates.size()));
  const auto& vars = F.templates[size_t(t)];
  if (template_name) *template_name = F.template_names[size_t(t)];
  return loops_[size_t(vars[size_t(rng.below(int(vars.size())))])];
}

std::string LoopLibrary::describe() const {
  std::ostringstream os;
  os << loops_.size() << " loops, " << families_.size() << " families (" << source_ << ");";
  for (size_t i = 0; i < families_.size(); ++i) {
    size_t nv = 0;
    for (const auto& t : families_[i].templates) nv += t.size();
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f%%", 100.0 * weights_[i]);
    os << " " << families_[i].name << " " << buf << " (" << families_[i].templates.size() << "t/" << nv << "v)";
    if (i + 1 < families_.size()) os << ",";
  }
  return os.str();
}

// ---- loop geometry ----
namespace {
Vec2d rot90(Vec2d p, int q) {
  switch (((q % 4) + 4) % 4) {
    case 1: return {-p.y, p.x};
    case 2: return {-p.x, -p.y};
    case 3: return {p.y, -p.x};
    default: return p;
  }
}
}  // namespace

Loop2 reverse_loop(const Loop2& loop) {
  Loop2 r;
  r.reserve(loop.size());
  for (size_t i = loop.size(); i-- > 0;) r.push_back(loop[i].reversed());
  return r;
}

Loop2 pose_loop(const Loop2& loop, int quarter_turns, bool mirror) {
  const double dq = ((quarter_turns % 4) + 4) % 4 * (M_PI / 2);
  Loop2 out;
  out.reserve(loop.size());
  for (Curve2 c : loop) {
    c.a = rot90(c.a, quarter_turns);
    c.b = rot90(c.b, quarter_turns);
    c.center = rot90(c.center, quarter_turns);
    c.angle0 += dq;
    if (mirror) {
      c.a.x = -c.a.x;
      c.b.x = -c.b.x;
      c.center.x = -c.center.x;
      c.angle0 = M_PI - c.angle0;
      c.sweep = -c.sweep;
    }
    out.push_back(c);
  }
  return mirror ? reverse_loop(out) : out;
}

Loop2 swap_loop_axes(const Loop2& loop) {
  Loop2 out;
  out.reserve(loop.size());
  for (Curve2 c : loop) {
    std::swap(c.a.x, c.a.y);
    std::swap(c.b.x, c.b.y);
    std::swap(c.center.x, c.center.y);
    c.angle0 = M_PI / 2 - c.angle0;
    c.sweep = -c.sweep;
    out.push_back(c);
  }
  return reverse_loop(out);
}

Box2d loop_bounds(const Loop2& loop) {
  Box2d b;
  for (const Curve2& c : loop) b.add(curve_bounds(c));
  return b;
}

Loop2 fit_loop(const Loop2& loop, const Box2d& box) {
  const Box2d b = loop_bounds(loop);
  const Vec2d s = b.size(), t = box.size();
  const double scale = std::min(t.x / std::max(s.x, 1e-12), t.y / std::max(s.y, 1e-12));
  const Vec2d offset = box.center() - b.center() * scale;
  Loop2 out;
  out.reserve(loop.size());
  for (const Curve2& c : loop) out.push_back(transform_curve(c, offset, scale));
  return out;
}

namespace {
double point_segment_distance(Vec2d p, Vec2d a, Vec2d b) {
  const Vec2d ab = b - a, ap = p - a;
  const double l2 = ab.x * ab.x + ab.y * ab.y;
  const double t = l2 > 0 ? std::clamp((ap.x * ab.x + ap.y * ab.y) / l2, 0.0, 1.0) : 0.0;
  const Vec2d q = a + ab * t;
  return std::hypot(p.x - q.x, p.y - q.y);
}
double cross(Vec2d o, Vec2d a, Vec2d b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }
bool segments_cross(Vec2d a, Vec2d b, Vec2d c, Vec2d d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}
}  // namespace

double loop_distance(const Loop2& a, const Loop2& b) {
  // On flattened loops (chords within 1e-3 of the arcs): robust for every pair of curve kinds, and
  // 0 when the loops cross.
  Profile pa, pb;
  pa.loops.push_back(a);
  pb.loops.push_back(b);
  const auto fa = flatten_profile(pa, 1e-3), fb = flatten_profile(pb, 1e-3);
  const auto& A = fa.front();
  const auto& B = fb.front();
  double d = 1e300;
  for (size_t i = 0; i < A.size(); ++i) {
    const Vec2d a0 = A[i], a1 = A[(i + 1) % A.size()];
    for (size_t j = 0; j < B.size(); ++j) {
      const Vec2d b0 = B[j], b1 = B[(j + 1) % B.size()];
      if (segments_cross(a0, a1, b0, b1)) return 0.0;
      d = std::min({d, point_segment_distance(a0, b0, b1), point_segment_distance(a1, b0, b1),
                    point_segment_distance(b0, a0, a1), point_segment_distance(b1, a0, a1)});
    }
  }
  return d;
}

bool point_in_loop(const Loop2& loop, Vec2d q) {
  Profile p;
  p.loops.push_back(loop);
  return point_in_profile(p, q);
}

}  // namespace prismcad
