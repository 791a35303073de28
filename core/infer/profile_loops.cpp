#include "core/infer/profile_loops.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/voxel/distance_transform.h"

namespace prismcad {

namespace {

// Neighbour offsets: the first 4 are the 4-neighbourhood.
const int kDi[8] = {1, -1, 0, 0, 1, 1, -1, -1};
const int kDj[8] = {0, 0, 1, -1, 1, -1, 1, -1};

}  // namespace

Grid2u8 binarize_profile(const Grid2f& image, const ProfileLoopOptions& opt) {
  Grid2u8 out(image.nu(), image.nv(), 0);
  out.set_origin(image.origin());
  out.set_spacing(image.spacing());
  for (size_t i = 0; i < image.size(); ++i) {
    const float v = image[i];
    out[i] = uint8_t(opt.inside_below ? (v < opt.threshold) : (v > opt.threshold));
  }
  return out;
}

int label_components(const Grid2u8& mask, int connectivity, std::vector<int>* labels) {
  const int nu = mask.nu(), nv = mask.nv();
  const int nn = connectivity == 4 ? 4 : 8;
  labels->assign(mask.size(), 0);
  std::vector<int> stack;
  int count = 0;
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const size_t idx = mask.index(i, j);
      if (!mask[idx] || (*labels)[idx]) continue;
      ++count;
      (*labels)[idx] = count;
      stack.assign(1, int(idx));
      while (!stack.empty()) {
        const int cur = stack.back();
        stack.pop_back();
        const int ci = cur / nv, cj = cur % nv;
        for (int d = 0; d < nn; ++d) {
          const int a = ci + kDi[d], b = cj + kDj[d];
          if (a < 0 || b < 0 || a >= nu || b >= nv) continue;
          const size_t n = mask.index(a, b);
          if (mask[n] && !(*labels)[n]) {
            (*labels)[n] = count;
            stack.push_back(int(n));
          }
        }
      }
    }
  }
  return count;
}

Grid2u8 fill_holes(const Grid2u8& region, int background_connectivity) {
  const int nu = region.nu(), nv = region.nv();
  const int nn = background_connectivity == 4 ? 4 : 8;
  // reached = background connected to the border.
  std::vector<uint8_t> reached(region.size(), 0);
  std::vector<int> stack;
  auto seed = [&](int i, int j) {
    const size_t idx = region.index(i, j);
    if (!region[idx] && !reached[idx]) {
      reached[idx] = 1;
      stack.push_back(int(idx));
    }
  };
  for (int i = 0; i < nu; ++i) {
    seed(i, 0);
    seed(i, nv - 1);
  }
  for (int j = 0; j < nv; ++j) {
    seed(0, j);
    seed(nu - 1, j);
  }
  while (!stack.empty()) {
    const int cur = stack.back();
    stack.pop_back();
    const int ci = cur / nv, cj = cur % nv;
    for (int d = 0; d < nn; ++d) {
      const int a = ci + kDi[d], b = cj + kDj[d];
      if (a < 0 || b < 0 || a >= nu || b >= nv) continue;
      seed(a, b);
    }
  }
  Grid2u8 filled(nu, nv, 0);
  filled.set_origin(region.origin());
  filled.set_spacing(region.spacing());
  for (size_t i = 0; i < region.size(); ++i) filled[i] = uint8_t(!reached[i]);
  return filled;
}

Status make_loop_query(const Grid2u8& region, const ProfileLoopOptions& opt, ProfileLoop* loop) {
  const int nu = region.nu(), nv = region.nv();
  int lo[2] = {nu, nv}, hi[2] = {-1, -1}, count = 0;
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      if (!region(i, j)) continue;
      ++count;
      lo[0] = std::min(lo[0], i);
      lo[1] = std::min(lo[1], j);
      hi[0] = std::max(hi[0], i);
      hi[1] = std::max(hi[1], j);
    }
  }
  if (count == 0) return Error{ErrorKind::InvalidValue, "loop query: the loop's region is empty"};
  const int q = opt.query_size;
  const double span = q - 2.0 * opt.margin;
  if (q <= 0 || span <= 0) {
    return Error{ErrorKind::InvalidValue, "loop query: query_size " + std::to_string(q) + " leaves no room inside margin " +
                                              std::to_string(opt.margin)};
  }
  loop->pixels = count;
  for (int a = 0; a < 2; ++a) {
    loop->lo[a] = lo[a];
    loop->hi[a] = hi[a];
  }
  const double w = hi[0] + 1 - lo[0], h = hi[1] + 1 - lo[1];
  const double side = std::max(w, h);
  const Vec2d centre{lo[0] + 0.5 * w, lo[1] + 0.5 * h};
  LoopCrop crop;
  crop.scale = side / span;
  crop.offset = centre - Vec2d{0.5 * q, 0.5 * q} * crop.scale;
  loop->crop = crop;
  loop->frame.width = q;
  loop->frame.height = q;
  loop->frame.offset = Vec2d{opt.image_origin, opt.image_origin} + crop.offset * opt.image_spacing;
  loop->frame.scale = crop.scale * opt.image_spacing;

  Grid2u8 qm(q, q, 0);
  if (opt.resample == LoopResample::Nearest) {
    for (int a = 0; a < q; ++a) {
      const int i = int(std::floor(crop.offset.x + crop.scale * (a + 0.5)));
      if (i < 0 || i >= nu) continue;
      for (int b = 0; b < q; ++b) {
        const int j = int(std::floor(crop.offset.y + crop.scale * (b + 0.5)));
        if (j >= 0 && j < nv && region(i, j)) qm(a, b) = 1;
      }
    }
  } else {
    // Separable overlap weights of each query pixel's footprint with the profile pixels.
    struct Span {
      int i0 = 0;
      std::vector<double> w;
    };
    auto spans = [&](double off, int n) {
      std::vector<Span> out(static_cast<size_t>(q));
      for (int a = 0; a < q; ++a) {
        const double x0 = off + crop.scale * a, x1 = x0 + crop.scale;
        const int i0 = std::max(0, int(std::floor(x0))), i1 = std::min(n - 1, int(std::ceil(x1)) - 1);
        out[size_t(a)].i0 = i0;
        for (int i = i0; i <= i1; ++i) out[size_t(a)].w.push_back(std::max(0.0, std::min(x1, i + 1.0) - std::max(x0, double(i))));
      }
      return out;
    };
    const std::vector<Span> su = spans(crop.offset.x, nu), sv = spans(crop.offset.y, nv);
    const double area = crop.scale * crop.scale;
    for (int a = 0; a < q; ++a) {
      const Span& pu = su[size_t(a)];
      for (int b = 0; b < q; ++b) {
        const Span& pv = sv[size_t(b)];
        double cover = 0;
        for (size_t di = 0; di < pu.w.size(); ++di) {
          for (size_t dj = 0; dj < pv.w.size(); ++dj) {
            if (region(pu.i0 + int(di), pv.i0 + int(dj))) cover += pu.w[di] * pv.w[dj];
          }
        }
        if (cover >= 0.5 * area) qm(a, b) = 1;
      }
    }
  }
  loop->query_sdf = signed_distance_from_occupancy(qm);
  loop->query_mask = std::move(qm);
  return {};
}

Expected<ProfileLoops> extract_profile_loops(const Grid2f& image, const ProfileLoopOptions& opt) {
  if (image.empty()) return Error{ErrorKind::InvalidValue, "profile loops: the profile image is empty"};
  if (opt.connectivity != 4 && opt.connectivity != 8) {
    return Error{ErrorKind::InvalidValue, "profile loops: connectivity must be 4 or 8, got " + std::to_string(opt.connectivity)};
  }
  if (!(opt.image_spacing > 0)) {
    return Error{ErrorKind::InvalidValue, "profile loops: image_spacing must be positive"};
  }
  const int background = opt.connectivity == 8 ? 4 : 8;
  ProfileLoops out;
  out.binary = binarize_profile(image, opt);
  std::vector<int> labels;
  const int n = label_components(out.binary, opt.connectivity, &labels);
  std::vector<int> sizes(size_t(n) + 1, 0);
  for (int l : labels) ++sizes[size_t(l)];
  const int nu = image.nu(), nv = image.nv();
  for (int c = 1; c <= n; ++c) {
    if (sizes[size_t(c)] < opt.min_pixels) continue;
    Grid2u8 region(nu, nv, 0);
    for (size_t i = 0; i < labels.size(); ++i) region[i] = uint8_t(labels[i] == c);
    Grid2u8 filled = fill_holes(region, background);
    Grid2u8 holes(nu, nv, 0);
    for (size_t i = 0; i < holes.size(); ++i) holes[i] = uint8_t(filled[i] && !region[i]);

    const int component = out.components++;
    ProfileLoop outer;
    outer.component = component;
    outer.mask = std::move(filled);
    if (Status st = make_loop_query(outer.mask, opt, &outer); !st) return st.error();
    out.loops.push_back(std::move(outer));

    std::vector<int> hole_labels;
    const int nh = label_components(holes, background, &hole_labels);
    std::vector<int> hole_sizes(size_t(nh) + 1, 0);
    for (int l : hole_labels) ++hole_sizes[size_t(l)];
    for (int h = 1; h <= nh; ++h) {
      if (hole_sizes[size_t(h)] < opt.min_pixels) continue;
      ProfileLoop hole;
      hole.hole = true;
      hole.component = component;
      hole.mask = Grid2u8(nu, nv, 0);
      for (size_t i = 0; i < hole_labels.size(); ++i) hole.mask[i] = uint8_t(hole_labels[i] == h);
      if (Status st = make_loop_query(hole.mask, opt, &hole); !st) return st.error();
      out.loops.push_back(std::move(hole));
    }
  }
  return out;
}

}  // namespace prismcad
