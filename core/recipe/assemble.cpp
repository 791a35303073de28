// CPU assembly of φ; see assemble.h for every convention.
#include "core/recipe/assemble.h"

#include <algorithm>
#include <string>

namespace prismcad {

Grid2f downsample_profile(const Grid2f& image, float weight) {
  const int nu = image.nu() / 2, nv = image.nv() / 2;
  Grid2f out(nu, nv, 0.0f);
  out.set_spacing(1.0);
  for (int o = 0; o < nu; ++o)
    for (int p = 0; p < nv; ++p) {
      float s = 0;
      for (int du = -1; du <= 1; ++du) {
        int a = 2 * o + du;
        if (a < 0 || a >= image.nu()) continue;  // zero padding
        for (int dv = -1; dv <= 1; ++dv) {
          int b = 2 * p + dv;
          if (b < 0 || b >= image.nv()) continue;
          s += image(a, b);
        }
      }
      out(o, p) = s * weight;
    }
  return out;
}

Grid2f centre_sample_profile(const Grid2f& image) {
  Grid2f out(image.nu() / 2, image.nv() / 2, 0.0f);
  for (int o = 0; o < out.nu(); ++o)
    for (int p = 0; p < out.nv(); ++p) out(o, p) = image(2 * o, 2 * p);
  return out;
}

Status extrusion_envelopes(const Recipe& recipe, const std::vector<std::vector<float>>& arrays,
                           std::vector<std::vector<float>>* starts, std::vector<std::vector<float>>* ends) {
  if (int(arrays.size()) != recipe.num_arrays())
    return Error(ErrorKind::InvalidValue, std::string("recipe ") + recipe.id + " needs " +
                                              std::to_string(recipe.num_arrays()) + " envelope arrays, got " +
                                              std::to_string(arrays.size()));
  starts->clear();
  ends->clear();
  auto apply = [&](const PlaneRef& ref) {
    std::vector<float> v = arrays[size_t(ref.array)];
    for (float& x : v) x *= ref.sign;
    return v;
  };
  for (const ExtrusionSpec& e : recipe.extrusions) {
    starts->push_back(apply(e.start));
    ends->push_back(apply(e.end));
  }
  return {};
}

Expected<Grid3f> assemble_phi(const Recipe& recipe, const std::vector<Grid2f>& profiles,
                              const std::vector<std::vector<float>>& starts,
                              const std::vector<std::vector<float>>& ends, const AssemblyOptions& opt) {
  const int n = opt.n, ne = recipe.num_extrusions();
  const std::string who = std::string("assembly of recipe ") + recipe.id;
  if (ne == 0) return Error(ErrorKind::InvalidValue, who + ": recipe has no extrusions");
  if (int(profiles.size()) != ne || int(starts.size()) != ne || int(ends.size()) != ne)
    return Error(ErrorKind::InvalidValue, who + ": expected " + std::to_string(ne) +
                                              " profiles/starts/ends, got " + std::to_string(profiles.size()) + "/" +
                                              std::to_string(starts.size()) + "/" + std::to_string(ends.size()));
  std::vector<Grid2f> small;
  std::vector<std::vector<float>> env(static_cast<size_t>(ne), std::vector<float>(static_cast<size_t>(n), 0.0f));
  for (int e = 0; e < ne; ++e) {
    if (profiles[e].nu() != 2 * n || profiles[e].nv() != 2 * n)
      return Error(ErrorKind::InvalidValue, who + ": profile " + std::to_string(e) + " is " +
                                                std::to_string(profiles[e].nu()) + "x" + std::to_string(profiles[e].nv()) +
                                                ", expected " + std::to_string(2 * n) + "x" + std::to_string(2 * n));
    if (int(starts[e].size()) != n || int(ends[e].size()) != n)
      return Error(ErrorKind::InvalidValue, who + ": start/end arrays of extrusion " + std::to_string(e) +
                                                " must have " + std::to_string(n) + " entries");
    small.push_back(opt.centre_sample ? centre_sample_profile(profiles[e])
                                      : downsample_profile(profiles[e], opt.downsample_weight));
    for (int k = 0; k < n; ++k) env[e][k] = std::max(starts[e][k], ends[e][k]);
  }
  Grid3f phi(n, n, n, 0.0f);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const int idx[3] = {i, j, k};
        float acc = 0;
        for (int e = 0; e < ne; ++e) {
          const ExtrusionSpec& ex = recipe.extrusions[e];
          const int a = int(ex.axis);
          const int u = idx[(a + 1) % 3], v = idx[(a + 2) % 3], w = idx[a];
          const float f = std::max(small[e](u, v), env[e][w]);
          if (e == 0) {
            acc = f;
            continue;
          }
          switch (ex.op) {
            case BoolOp::New:
            case BoolOp::Join: acc = std::min(acc, f); break;
            case BoolOp::Cut: acc = std::max(acc, -f); break;
            case BoolOp::Intersect: acc = std::max(acc, f); break;
          }
        }
        phi(i, j, k) = acc;
      }
  return phi;
}

Expected<Grid3f> assemble_phi_from_arrays(const Recipe& recipe, const std::vector<Grid2f>& profiles,
                                          const std::vector<std::vector<float>>& arrays,
                                          const AssemblyOptions& opt) {
  std::vector<std::vector<float>> s, e;
  if (Status st = extrusion_envelopes(recipe, arrays, &s, &e); !st) return st.error();
  return assemble_phi(recipe, profiles, s, e, opt);
}

std::vector<float> start_array_from_plane(double start, int n) {
  std::vector<float> a(static_cast<size_t>(n), 0.0f);
  for (int k = 0; k < n; ++k) a[k] = (k + 0.5 < start) ? 1.0f : 0.0f;
  return a;
}

std::vector<float> end_array_from_plane(double end, int n) {
  std::vector<float> a(static_cast<size_t>(n), 0.0f);
  for (int k = 0; k < n; ++k) a[k] = (k + 0.5 > end) ? 1.0f : 0.0f;
  return a;
}

std::vector<float> signed_from_binary(const std::vector<float>& b) {
  std::vector<float> s(b.size());
  for (size_t i = 0; i < b.size(); ++i) s[i] = b[i] > 0.5f ? 1.0f : -1.0f;
  return s;
}

Grid2f signed_from_binary(const Grid2f& b) {
  Grid2f s = b;
  for (size_t i = 0; i < b.size(); ++i) s[i] = b[i] > 0.5f ? 1.0f : -1.0f;
  return s;
}

Expected<Grid3u8> voxelize_recipe(const Recipe& recipe, const std::vector<Grid2f>& binary_profiles,
                                  const std::vector<std::pair<double, double>>& planes,
                                  const AssemblyOptions& opt) {
  if (int(planes.size()) != recipe.num_extrusions())
    return Error(ErrorKind::InvalidValue, std::string("voxelize recipe ") + recipe.id + ": expected " +
                                              std::to_string(recipe.num_extrusions()) + " plane pairs");
  std::vector<Grid2f> p;
  std::vector<std::vector<float>> s, e;
  for (size_t i = 0; i < planes.size(); ++i) {
    if (i < binary_profiles.size()) p.push_back(signed_from_binary(binary_profiles[i]));
    s.push_back(signed_from_binary(start_array_from_plane(planes[i].first, opt.n)));
    e.push_back(signed_from_binary(end_array_from_plane(planes[i].second, opt.n)));
  }
  AssemblyOptions o = opt;
  o.centre_sample = true;
  auto phi = assemble_phi(recipe, p, s, e, o);
  if (!phi) return phi.error();
  Grid3u8 occ(opt.n, opt.n, opt.n, 0);
  for (size_t i = 0; i < occ.size(); ++i) occ[i] = (*phi)[i] < 0 ? 1 : 0;
  return occ;
}

Grid3f outside_target(const Grid3u8& occupancy) {
  Grid3f t = Grid3f::like(occupancy, 0.0f);
  for (size_t i = 0; i < t.size(); ++i) t[i] = occupancy[i] ? 0.0f : 1.0f;
  return t;
}

}  // namespace prismcad
