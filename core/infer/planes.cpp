#include "core/infer/planes.h"

#include <algorithm>
#include <string>

namespace prismcad {

namespace {

// Coordinate where the array crosses the threshold between slice k and k + 1 (values at k + 0.5 and
// k + 1.5).
double crossing(double a, double b, int k, double thr) {
  const double d = b - a;
  const double t = d != 0 ? (thr - a) / d : 0.5;
  return k + 0.5 + std::min(1.0, std::max(0.0, t));
}

std::vector<float> signed_array(const std::vector<float>& a, float sign) {
  std::vector<float> out(a);
  for (float& v : out) v *= sign;
  return out;
}

}  // namespace

std::vector<double> start_plane_candidates(const std::vector<float>& s, const PlaneOptions& opt) {
  std::vector<double> out;
  if (s.empty()) return out;
  const float thr = opt.threshold;
  if (s[0] < thr) out.push_back(0.0);
  for (size_t k = 0; k + 1 < s.size(); ++k) {
    if (s[k] >= thr && s[k + 1] < thr) out.push_back(crossing(s[k], s[k + 1], int(k), thr));
  }
  return out;
}

std::vector<double> end_plane_candidates(const std::vector<float>& e, const PlaneOptions& opt) {
  std::vector<double> out;
  if (e.empty()) return out;
  const float thr = opt.threshold;
  for (size_t k = 0; k + 1 < e.size(); ++k) {
    if (e[k] < thr && e[k + 1] >= thr) out.push_back(crossing(e[k], e[k + 1], int(k), thr));
  }
  if (e.back() < thr) out.push_back(double(e.size()));
  return out;
}

Expected<RecipePlanes> extrusion_planes(const Recipe& recipe, const std::vector<std::vector<float>>& arrays,
                                        const PlaneOptions& opt) {
  const std::string where = std::string("planes of recipe ") + recipe.id;
  if (int(arrays.size()) != recipe.num_arrays()) {
    return Error{ErrorKind::InvalidValue, where + ": expected " + std::to_string(recipe.num_arrays()) + " envelope arrays, got " +
                                              std::to_string(arrays.size())};
  }
  for (size_t a = 0; a < arrays.size(); ++a) {
    if (arrays[a].empty() || arrays[a].size() != arrays[0].size()) {
      return Error{ErrorKind::InvalidValue, where + ": envelope array " + std::to_string(a) + " has " +
                                                std::to_string(arrays[a].size()) + " entries, expected " +
                                                std::to_string(arrays[0].size()) + " (and at least 1)"};
    }
  }
  RecipePlanes out;
  out.array_planes.assign(arrays.size(), 0.0);
  std::vector<bool> resolved(arrays.size(), false);
  for (int i = 0; i < recipe.num_extrusions(); ++i) {
    const ExtrusionSpec& ex = recipe.extrusions[size_t(i)];
    const int sa = ex.start.array, ea = ex.end.array;
    if (sa < 0 || ea < 0 || sa >= int(arrays.size()) || ea >= int(arrays.size())) {
      return Error{ErrorKind::InvalidValue, where + ": extrusion " + std::to_string(i) + " refers to a missing array"};
    }
    std::vector<double> starts = resolved[size_t(sa)] ? std::vector<double>{out.array_planes[size_t(sa)]}
                                                      : start_plane_candidates(signed_array(arrays[size_t(sa)], ex.start.sign), opt);
    std::vector<double> ends = resolved[size_t(ea)] ? std::vector<double>{out.array_planes[size_t(ea)]}
                                                    : end_plane_candidates(signed_array(arrays[size_t(ea)], ex.end.sign), opt);
    // Longest: the lowest start and highest end, as long as they are ordered.
    double best = -1, bs = 0, be = 0;
    for (double s : starts) {
      for (double e : ends) {
        if (e > s && e - s > best) {
          best = e - s;
          bs = s;
          be = e;
        }
      }
    }
    if (best < 0) {
      return Error{ErrorKind::InvalidValue, where + ": extrusion " + std::to_string(i) + " has no start plane below an end plane (" +
                                                std::to_string(starts.size()) + " start and " + std::to_string(ends.size()) +
                                                " end crossings)"};
    }
    out.array_planes[size_t(sa)] = bs;
    out.array_planes[size_t(ea)] = be;
    resolved[size_t(sa)] = resolved[size_t(ea)] = true;
    out.extrusions.emplace_back(bs, be);
  }
  return out;
}

}  // namespace prismcad
