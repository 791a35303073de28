// Synthetic samples: ground truth, exact input SDF, rejection rules, generator (see synth.h).
#include "core/data/synth.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/recipe/assemble.h"
#include "core/sketch/rasterize.h"
#include "core/voxel/rounding.h"

namespace prismcad {

const char* rejection_name(Rejection r) {
  switch (r) {
    case Rejection::None: return "accepted";
    case Rejection::Design: return "design";
    case Rejection::Short: return "short";
    case Rejection::OutOfBounds: return "out_of_bounds";
    case Rejection::NoEffect: return "no_effect";
    case Rejection::Disconnected: return "disconnected";
    case Rejection::Thin: return "thin";
  }
  return "?";
}

std::vector<double> recipe_weights(const SynthOptions& opt) {
  std::vector<double> w;
  double total = 0;
  for (const Recipe& r : all_recipes()) {
    w.push_back(std::max(r.deepcad_share, opt.recipe_floor));
    total += w.back();
  }
  for (double& x : w) x /= total;
  return w;
}

namespace {
constexpr int kN = 64;

int coord(const int c[3], Axis a) { return c[int(a)]; }
}  // namespace

std::vector<Grid2f> model_profile_images(const SynthModel& m) {
  std::vector<Grid2f> out;
  RasterFrame f;
  f.width = f.height = 2 * kN;
  f.offset = {profile_image_origin(), profile_image_origin()};
  f.scale = profile_image_spacing();
  RasterOptions ro;
  ro.size = 2 * kN;
  for (const SynthExtrusion& e : m.extrusions) {
    const Grid2u8 mask = rasterize_mask(extrusion_profile(e), f, ro);
    Grid2f img(2 * kN, 2 * kN, 1.0f);
    img.set_origin({profile_image_origin(), profile_image_origin()});
    img.set_spacing(profile_image_spacing());
    for (size_t i = 0; i < img.size(); ++i) img[i] = mask[i] ? 0.0f : 1.0f;
    out.push_back(std::move(img));
  }
  return out;
}

std::vector<Grid3u8> extrusion_occupancies(const SynthModel& m, const std::vector<Grid2f>& images) {
  const Recipe& r = recipe_at(m.recipe);
  std::vector<Grid3u8> out;
  for (int e = 0; e < r.num_extrusions(); ++e) {
    const Axis a = r.extrusions[e].axis;
    auto [ua, va] = profile_axes(a);
    const double s = m.extrusions[e].start, t = m.extrusions[e].end;
    Grid3u8 g(kN, kN, kN, 0);
    int c[3];
    for (c[0] = 0; c[0] < kN; ++c[0])
      for (c[1] = 0; c[1] < kN; ++c[1])
        for (c[2] = 0; c[2] < kN; ++c[2]) {
          const double w = coord(c, a) + 0.5;
          if (!(w > s && w < t)) continue;
          if (images[e](2 * coord(c, ua), 2 * coord(c, va)) < 0.5f) g(c[0], c[1], c[2]) = 1;
        }
    out.push_back(std::move(g));
  }
  return out;
}

Grid3u8 combine_occupancies(int recipe, const std::vector<Grid3u8>& occ, int skip) {
  const Recipe& r = recipe_at(recipe);
  Grid3u8 g(kN, kN, kN, 0);
  bool first = true;
  for (int e = 0; e < r.num_extrusions(); ++e) {
    if (e == skip) continue;
    const BoolOp op = first ? BoolOp::New : r.extrusions[e].op;
    first = false;
    for (size_t i = 0; i < g.size(); ++i) {
      switch (op) {
        case BoolOp::New: g[i] = occ[e][i]; break;
        case BoolOp::Join: g[i] = g[i] | occ[e][i]; break;
        case BoolOp::Cut: g[i] = g[i] && !occ[e][i]; break;
        case BoolOp::Intersect: g[i] = g[i] && occ[e][i]; break;
      }
    }
  }
  return g;
}

Grid3f model_sdf(const SynthModel& m) {
  const Recipe& r = recipe_at(m.recipe);
  RasterFrame f;
  f.width = f.height = kN;
  f.offset = {0, 0};
  f.scale = 1.0;
  RasterOptions ro;
  ro.size = kN;
  Grid3f phi(kN, kN, kN, 0.0f);
  for (int e = 0; e < r.num_extrusions(); ++e) {
    const Axis a = r.extrusions[e].axis;
    auto [ua, va] = profile_axes(a);
    const Grid2f d2 = rasterize_sdf(extrusion_profile(m.extrusions[e]), f, ro);
    const double s = m.extrusions[e].start, t = m.extrusions[e].end;
    const BoolOp op = r.extrusions[e].op;
    int c[3];
    for (c[0] = 0; c[0] < kN; ++c[0])
      for (c[1] = 0; c[1] < kN; ++c[1])
        for (c[2] = 0; c[2] < kN; ++c[2]) {
          const double w = coord(c, a) + 0.5;
          const double d1 = std::max(s - w, w - t);
          const double dp = d2(coord(c, ua), coord(c, va));
          const float fv = float(dp > 0 && d1 > 0 ? std::hypot(dp, d1) : std::max(dp, d1));
          float& p = phi(c[0], c[1], c[2]);
          switch (op) {
            case BoolOp::New: p = fv; break;
            case BoolOp::Join: p = std::min(p, fv); break;
            case BoolOp::Cut: p = std::max(p, -fv); break;
            case BoolOp::Intersect: p = std::max(p, fv); break;
          }
        }
  }
  // One prism: the formula above is its exact distance already (redistance would only approximate
  // it). Booleans of several prisms are not distances (min / max are exact only on one side), so they
  // are re-initialised from the zero level set.
  if (r.num_extrusions() == 1) return phi;
  return redistance(phi);
}

int count_components(const Grid3u8& occ) {
  std::vector<uint8_t> seen(occ.size(), 0);
  std::vector<size_t> stack;
  const int nx = occ.nx(), ny = occ.ny(), nz = occ.nz();
  int comps = 0;
  for (size_t s = 0; s < occ.size(); ++s) {
    if (!occ[s] || seen[s]) continue;
    ++comps;
    seen[s] = 1;
    stack.push_back(s);
    while (!stack.empty()) {
      const size_t id = stack.back();
      stack.pop_back();
      const int k = int(id % nz), j = int((id / nz) % ny), i = int(id / (size_t(nz) * ny));
      const int nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k}, {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= nx || q[1] >= ny || q[2] >= nz) continue;
        const size_t n = occ.index(q[0], q[1], q[2]);
        if (occ[n] && !seen[n]) {
          seen[n] = 1;
          stack.push_back(n);
        }
      }
    }
  }
  return comps;
}

std::pair<int, int> thin_voxels(const Grid3u8& occ) {
  const int nx = occ.nx(), ny = occ.ny(), nz = occ.nz();
  auto at = [&](int i, int j, int k) { return occ.in_bounds(i, j, k) && occ(i, j, k); };
  Grid3u8 ero(nx, ny, nz, 0), lost(nx, ny, nz, 0);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        bool all = true;
        for (int d = 0; d < 8 && all; ++d) all = at(i + (d & 1), j + ((d >> 1) & 1), k + ((d >> 2) & 1));
        ero(i, j, k) = all;
      }
  int n_lost = 0;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        if (!occ(i, j, k)) continue;
        bool kept = false;
        for (int d = 0; d < 8 && !kept; ++d) {
          const int a = i - (d & 1), b = j - ((d >> 1) & 1), c = k - ((d >> 2) & 1);
          kept = ero.in_bounds(a, b, c) && ero(a, b, c);
        }
        if (!kept) {
          lost(i, j, k) = 1;
          ++n_lost;
        }
      }
  int sheet = 0;
  auto l = [&](int i, int j, int k) { return lost.in_bounds(i, j, k) && lost(i, j, k) ? 1 : 0; };
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        if (!lost(i, j, k)) continue;
        // On a sheet: both neighbours lost along at least two axes.
        const int axes = (l(i - 1, j, k) && l(i + 1, j, k)) + (l(i, j - 1, k) && l(i, j + 1, k)) +
                         (l(i, j, k - 1) && l(i, j, k + 1));
        if (axes >= 2) ++sheet;
      }
  return {n_lost, sheet};
}

Rejection check_model(const SynthModel& m, const std::vector<Grid2f>& images, const RejectOptions& opt) {
  const Recipe& r = recipe_at(m.recipe);
  if (opt.short_extrusions)
    for (const SynthExtrusion& e : m.extrusions)
      if (e.end - e.start < opt.min_extrusion) return Rejection::Short;
  const auto occ = extrusion_occupancies(m, images);
  const Grid3u8 full = combine_occupancies(m.recipe, occ);
  long volume = 0;
  bool outside = false;
  const int lo = opt.margin, hi = kN - opt.margin;
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j)
      for (int k = 0; k < kN; ++k)
        if (full(i, j, k)) {
          ++volume;
          if (i < lo || j < lo || k < lo || i >= hi || j >= hi || k >= hi) outside = true;
        }
  if (volume == 0 || (opt.bounds && outside)) return Rejection::OutOfBounds;
  if (opt.no_effect) {
    const double need = std::max(double(opt.no_effect_min_voxels), opt.no_effect_min_fraction * double(volume));
    for (int e = 1; e < r.num_extrusions(); ++e) {
      const Grid3u8 without = combine_occupancies(m.recipe, occ, e);
      long diff = 0;
      for (size_t i = 0; i < full.size(); ++i) diff += full[i] != without[i];
      if (double(diff) < need) return Rejection::NoEffect;
    }
  }
  if (opt.disconnected && count_components(full) != 1) return Rejection::Disconnected;
  if (opt.thin) {
    auto [lost, sheet] = thin_voxels(full);
    if (double(sheet) > std::max(double(opt.thin_min_voxels), opt.thin_fraction * double(volume)) ||
        double(lost) > opt.max_lost_fraction * double(volume))
      return Rejection::Thin;
  }
  return Rejection::None;
}

// ---- generator ----
SynthGenerator::SynthGenerator(std::shared_ptr<const LoopLibrary> lib, SynthOptions opt)
    : lib_(std::move(lib)), opt_(std::move(opt)), weights_(recipe_weights(opt_)) {}

namespace {
long inside_count(const Grid3f& sdf) {
  long n = 0;
  for (size_t i = 0; i < sdf.size(); ++i) n += sdf[i] < 0;
  return n;
}
}  // namespace

Expected<Sample> SynthGenerator::build(const SynthModel& m, double rounding) const {
  const Recipe& r = recipe_at(m.recipe);
  Sample s;
  s.recipe = m.recipe;
  s.profiles = model_profile_images(m);
  std::vector<std::pair<double, double>> planes;
  for (const SynthExtrusion& e : m.extrusions) {
    planes.push_back({e.start, e.end});
    s.starts.push_back(start_array_from_plane(e.start, kN));
    s.ends.push_back(end_array_from_plane(e.end, kN));
  }
  auto target = voxelize_recipe(r, s.profiles, planes);
  if (!target) return target.error();
  s.target = std::move(*target);
  const Grid3f sdf = model_sdf(m);
  s.input_sdf = rounding > 0 ? round_sdf(sdf, rounding) : sdf;
  return s;
}

Expected<SynthResult> SynthGenerator::generate(uint64_t seed, uint64_t index) const {
  SynthRng rng(sample_seed(seed, index));
  SynthResult res;
  SynthInfo& info = res.info;
  info.seed = seed;
  info.index = index;
  info.recipe = opt_.force_recipe >= 0 ? opt_.force_recipe : rng.pick(weights_);
  int radius_index = -1;
  if (opt_.rounding >= 0 || opt_.rounding_radii.empty()) {
    info.rounding_drawn = std::max(0.0, opt_.rounding);
  } else {
    radius_index = rng.below(int(opt_.rounding_radii.size()));
    info.rounding_drawn = opt_.rounding_radii[size_t(radius_index)];
  }
  for (int attempt = 1; attempt <= opt_.max_attempts; ++attempt) {
    info.attempts = attempt;
    auto model = design_model(info.recipe, *lib_, rng, opt_.design);
    if (!model) {
      ++info.rejections[int(Rejection::Design)];
      continue;
    }
    normalize_model(*model, opt_.normalize);
    const std::vector<Grid2f> images = model_profile_images(*model);
    const Rejection why = check_model(*model, images, opt_.reject);
    if (why != Rejection::None) {
      ++info.rejections[int(why)];
      continue;
    }
    res.model = std::move(*model);
    double r = info.rounding_drawn;
    auto sample = build(res.model, 0.0);
    if (!sample) return sample.error();
    const Grid3f unrounded = sample->input_sdf;
    long target_volume = 0;
    for (size_t i = 0; i < sample->target.size(); ++i) target_volume += sample->target[i];
    while (r > 0) {
      sample->input_sdf = round_sdf(unrounded, r);
      if (radius_index < 0 || opt_.min_rounded_volume <= 0 ||
          double(inside_count(sample->input_sdf)) >= opt_.min_rounded_volume * double(target_volume))
        break;
      // Next smaller radius of the list.
      double next = 0;
      for (double x : opt_.rounding_radii)
        if (x < r) next = std::max(next, x);
      r = next;
      if (r <= 0) sample->input_sdf = unrounded;
    }
    info.rounding = r;
    for (const SynthExtrusion& e : res.model.extrusions) {
      info.planes.push_back({e.start, e.end});
      info.families.emplace_back();
      info.templates.emplace_back();
      info.holes.emplace_back();
      for (const SynthLoop& l : e.loops) {
        info.families.back().push_back(l.family);
        info.templates.back().push_back(l.template_name);
        info.holes.back().push_back(l.hole);
      }
    }
    res.sample = std::move(*sample);
    return res;
  }
  return Error(ErrorKind::InvalidValue, "synth: sample " + std::to_string(index) + " of seed " + std::to_string(seed) +
                                            " (recipe " + recipe_at(info.recipe).id + "): every one of " +
                                            std::to_string(opt_.max_attempts) + " designs was rejected");
}

std::string SynthInfo::to_json() const {
  const Recipe& r = recipe_at(recipe);
  nlohmann::json j;
  j["seed"] = seed;
  j["index"] = index;
  j["rounding_radius"] = rounding;
  j["rounding_radius_drawn"] = rounding_drawn;
  j["attempts"] = attempts;
  nlohmann::json ex = nlohmann::json::array();
  for (size_t e = 0; e < planes.size(); ++e) {
    nlohmann::json loops = nlohmann::json::array();
    for (size_t l = 0; l < families[e].size(); ++l)
      loops.push_back({{"family", families[e][l]}, {"template", templates[e][l]}, {"hole", bool(holes[e][l])}});
    ex.push_back({{"axis", axis_name(r.extrusions[e].axis)},
                  {"op", op_name(r.extrusions[e].op)},
                  {"start", planes[e].first},
                  {"end", planes[e].second},
                  {"loops", loops}});
  }
  j["extrusions"] = ex;
  nlohmann::json rej;
  for (int i = 1; i < kRejectionCount; ++i)
    if (rejections[i]) rej[rejection_name(Rejection(i))] = rejections[i];
  if (!rej.empty()) j["rejected"] = rej;
  return j.dump();
}

void SynthStats::add(const SynthInfo& info) {
  ++samples;
  ++recipes[size_t(info.recipe)];
  for (int i = 0; i < kRejectionCount; ++i) rejections[i] += info.rejections[i];
  for (size_t e = 0; e < info.families.size(); ++e)
    for (size_t l = 0; l < info.families[e].size(); ++l) {
      ++loops;
      if (info.holes[e][l]) ++holes;
      const std::string& f = info.families[e][l];
      auto it = std::find_if(families.begin(), families.end(), [&](const auto& p) { return p.first == f; });
      if (it == families.end()) families.push_back({f, 1});
      else ++it->second;
    }
  auto it = std::find_if(radii.begin(), radii.end(), [&](const auto& p) { return p.first == info.rounding; });
  if (it == radii.end()) radii.push_back({info.rounding, 1});
  else ++it->second;
}

std::string SynthStats::report() const {
  std::ostringstream os;
  char buf[160];
  os << samples << " samples\nrecipes:";
  for (int i = 0; i < 18; ++i) {
    std::snprintf(buf, sizeof buf, " %c %.1f%%", recipe_at(i).id, samples ? 100.0 * recipes[i] / samples : 0.0);
    os << buf;
  }
  std::snprintf(buf, sizeof buf, "\nloops: %d (%.2f per sample, %d holes); families:", loops,
                samples ? double(loops) / samples : 0.0, holes);
  os << buf;
  auto fam = families;
  std::sort(fam.begin(), fam.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  for (const auto& [f, n] : fam) {
    std::snprintf(buf, sizeof buf, " %s %.2f%%", f.c_str(), loops ? 100.0 * n / loops : 0.0);
    os << buf;
  }
  long attempts = samples;
  for (int i = 1; i < kRejectionCount; ++i) attempts += rejections[i];
  std::snprintf(buf, sizeof buf, "\nattempts: %ld (%.2f per sample); rejected:", attempts,
                samples ? double(attempts) / samples : 0.0);
  os << buf;
  for (int i = 1; i < kRejectionCount; ++i) {
    std::snprintf(buf, sizeof buf, " %s %ld (%.1f%%)", rejection_name(Rejection(i)), rejections[i],
                  attempts ? 100.0 * rejections[i] / attempts : 0.0);
    os << buf;
  }
  auto rad = radii;
  std::sort(rad.begin(), rad.end());
  os << "\nrounding radii:";
  for (const auto& [r, n] : rad) {
    std::snprintf(buf, sizeof buf, " %.1f: %.1f%%", r, samples ? 100.0 * n / samples : 0.0);
    os << buf;
  }
  os << "\n";
  return os.str();
}

}  // namespace prismcad
