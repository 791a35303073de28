// principal_frame: clustered area-weighted normals, with inertia and world-axis fallbacks. See the
// header for the method and its rules.
#include "core/align/principal_frame.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

#include "core/common/angle.h"

namespace prismcad {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

struct Facet {
  Vec3d n;   // unit normal
  double a;  // area
};

/// Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations: eigenvalues in `w`,
/// eigenvectors in the columns of `v`, sorted by decreasing eigenvalue.
void symmetric_eigen(const Mat3d& s, std::array<double, 3>& w, Mat3d& v) {
  Mat3d a = s;
  v = Mat3d::identity();
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = a(0, 1) * a(0, 1) + a(0, 2) * a(0, 2) + a(1, 2) * a(1, 2);
    const double diag = a(0, 0) * a(0, 0) + a(1, 1) * a(1, 1) + a(2, 2) * a(2, 2);
    if (off <= 1e-30 * diag || off == 0.0) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (a(p, q) == 0.0) continue;
        const double theta = (a(q, q) - a(p, p)) / (2.0 * a(p, q));
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), sn = t * c;
        for (int k = 0; k < 3; ++k) {  // a = a J
          const double akp = a(k, p), akq = a(k, q);
          a(k, p) = c * akp - sn * akq;
          a(k, q) = sn * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {  // a = Jᵀ a
          const double apk = a(p, k), aqk = a(q, k);
          a(p, k) = c * apk - sn * aqk;
          a(q, k) = sn * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          const double vkp = v(k, p), vkq = v(k, q);
          v(k, p) = c * vkp - sn * vkq;
          v(k, q) = sn * vkp + c * vkq;
        }
      }
  }
  std::array<int, 3> idx{0, 1, 2};
  std::stable_sort(idx.begin(), idx.end(), [&](int i, int j) { return a(i, i) > a(j, j); });
  Mat3d sorted;
  for (int c = 0; c < 3; ++c) {
    w[c] = a(idx[c], idx[c]);
    for (int r = 0; r < 3; ++r) sorted(r, c) = v(r, idx[c]);
  }
  v = sorted;
}

/// The rotation nearest to `h` (polar decomposition h = R S): R = h (hᵀh)^(-1/2). False when h is
/// singular or would give a reflection.
bool nearest_rotation(const Mat3d& h, Mat3d& r) {
  if (!(h.determinant() > 0)) return false;
  std::array<double, 3> w;
  Mat3d v;
  symmetric_eigen(h.transposed() * h, w, v);
  if (!(w[2] > 0)) return false;
  Mat3d d;
  d.m = {1 / std::sqrt(w[0]), 0, 0, 0, 1 / std::sqrt(w[1]), 0, 0, 0, 1 / std::sqrt(w[2])};
  r = h * (v * d * v.transposed());
  return true;
}

/// Mean shift of an axis: the area-weighted, sign-aligned mean of the normals within the window.
Vec3d shift_axis(const std::vector<Facet>& f, Vec3d d, double cos_w, int max_iter = 30) {
  for (int it = 0; it < max_iter; ++it) {
    Vec3d s;
    for (const Facet& t : f) {
      const double c = dot(t.n, d);
      if (c >= cos_w) s += t.n * t.a;
      else if (c <= -cos_w) s -= t.n * t.a;
    }
    if (!(norm(s) > 0)) break;
    const Vec3d nd = normalized(s);
    const bool settled = norm(nd - d) < 1e-13;
    d = nd;
    if (settled) break;
  }
  return d;
}

double axis_support(const std::vector<Facet>& f, const Vec3d& d, double cos_w) {
  double s = 0;
  for (const Facet& t : f)
    if (std::abs(dot(t.n, d)) >= cos_w) s += t.a;
  return s;
}

/// Unit vector perpendicular to `a`: the world axis most perpendicular to it (lowest index on a tie)
/// with its component along `a` removed.
Vec3d world_perpendicular(const Vec3d& a) {
  int m = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(a[k]) < std::abs(a[m])) m = k;
  Vec3d e;
  e[m] = 1;
  return normalized(e - a * dot(e, a));
}

/// Rows a1, a2, a1 x a2 (a proper rotation when a1 ⟂ a2 are unit).
Mat3d frame_rows(const Vec3d& a1, const Vec3d& a2) { return Mat3d::from_rows(a1, a2, cross(a1, a2)); }

/// Of the 24 proper rotations P r (P a signed permutation, det P = +1), the one with the largest
/// trace, i.e. the smallest angle from the identity; the first in enumeration order on a tie.
Mat3d closest_to_identity(const Mat3d& r) {
  static const int perms[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
  static const int perm_sign[6] = {1, 1, 1, -1, -1, -1};
  Mat3d best = r;
  double best_tr = -1e300;
  for (int p = 0; p < 6; ++p)
    for (int s = 0; s < 8; ++s) {
      const int sx = (s & 1) ? -1 : 1, sy = (s & 2) ? -1 : 1, sz = (s & 4) ? -1 : 1;
      if (perm_sign[p] * sx * sy * sz != 1) continue;  // keep det +1
      const int sg[3] = {sx, sy, sz};
      Mat3d c;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) c(i, j) = sg[i] * r(perms[p][i], j);
      const double tr = c.trace();
      if (tr > best_tr + 1e-12) {
        best_tr = tr;
        best = c;
      }
    }
  return best;
}

/// Least-squares rotation fitting the normals near each axis to it (rows of `axes` are the axes):
/// each normal within the window of ±axis k is assigned to it, H = Σ_k s_k e_kᵀ with s_k the
/// area-weighted, sign-aligned sum of its normals, and the fitted rotation is the polar factor of H
/// (orthogonal Procrustes). Axes with no normal nearby keep their direction with a tiny weight.
/// Repeated until it settles.
Mat3d refine_frame(const std::vector<Facet>& f, Mat3d axes, double cos_w, double total_area, int iterations) {
  for (int it = 0; it < iterations; ++it) {
    std::array<Vec3d, 3> s{};
    for (const Facet& t : f) {
      int best = -1;
      double best_c = cos_w;
      double sign = 1;
      for (int k = 0; k < 3; ++k) {
        const double c = dot(t.n, axes.row(k));
        if (std::abs(c) >= best_c) {
          best = k;
          best_c = std::abs(c);
          sign = c >= 0 ? 1 : -1;
        }
      }
      if (best >= 0) s[best] += t.n * (t.a * sign);
    }
    for (int k = 0; k < 3; ++k)
      if (!(norm(s[k]) > 1e-9 * total_area)) s[k] = axes.row(k) * (1e-6 * total_area);
    // The fitted rotation maps e_k to axis k, so the axes are its columns.
    const Mat3d h = Mat3d::from_columns(s[0], s[1], s[2]);
    Mat3d fit;
    if (!nearest_rotation(h, fit)) break;
    const Mat3d next = fit.transposed();
    double change = 0;
    for (int k = 0; k < 9; ++k) change = std::max(change, std::abs(next.m[k] - axes.m[k]));
    axes = next;
    if (change < 1e-14) break;
  }
  return axes;
}

/// Dominant axis within the plane perpendicular to `a1`: histogram of the doubled in-plane angle of
/// the near-perpendicular normals, then mean shift of the doubled angle. Returns in `peak` the
/// contrast of the fullest window of ±cluster_degrees over the emptiest, (full - empty) / full (0 for
/// a uniform spread or an empty band).
Vec3d second_axis(const std::vector<Facet>& f, const Vec3d& a1, const PrincipalFrameOptions& o, double& peak) {
  const Vec3d u = world_perpendicular(a1), v = cross(a1, u);
  const double sin_band = std::sin(o.perpendicular_degrees * kDeg);
  struct InPlane {
    double psi;  // doubled angle in (-pi, pi]
    double a;
  };
  std::vector<InPlane> band;
  double band_area = 0;
  for (const Facet& t : f) {
    if (std::abs(dot(t.n, a1)) > sin_band) continue;
    const double x = dot(t.n, u), y = dot(t.n, v);
    if (x == 0 && y == 0) continue;
    band.push_back({wrapped_angle(2.0 * std::atan2(y, x)), t.a});
    band_area += t.a;
  }
  peak = 0;
  if (band.empty() || !(band_area > 0)) return u;
  const int bins = 180;  // 2° of doubled angle, 1° of axis angle
  std::vector<double> hist(bins, 0.0);
  for (const InPlane& p : band) {
    int b = int(std::floor((p.psi + kPi) / (2 * kPi) * bins));
    hist[std::clamp(b, 0, bins - 1)] += p.a;
  }
  const int half = std::max(1, int(std::lround(o.cluster_degrees)));  // bins within ±cluster_degrees
  int best_bin = 0;
  double best = -1, floor = 1e300;
  for (int b = 0; b < bins; ++b) {
    double s = 0;
    for (int k = -half; k <= half; ++k) s += hist[(b + k + bins) % bins];
    if (s > best + 1e-12 * band_area) {
      best = s;
      best_bin = b;
    }
    floor = std::min(floor, s);
  }
  // Contrast of the peak over the emptiest window: a uniform spread (a cylinder's sides, noise that
  // scatters facets everywhere) fills every window alike; a face direction stands above its floor.
  peak = best > 0 ? (best - floor) / best : 0;
  double psi = -kPi + (best_bin + 0.5) * (2 * kPi / bins);
  const double win = 2 * o.cluster_degrees * kDeg;
  for (int it = 0; it < 30; ++it) {
    double c = 0, s = 0;
    for (const InPlane& p : band)
      if (std::abs(wrapped_angle(p.psi - psi)) <= win) {
        c += p.a * std::cos(p.psi);
        s += p.a * std::sin(p.psi);
      }
    if (c == 0 && s == 0) break;
    const double next = std::atan2(s, c);
    const bool settled = std::abs(wrapped_angle(next - psi)) < 1e-13;
    psi = next;
    if (settled) break;
  }
  return normalized(u * std::cos(psi / 2) + v * std::sin(psi / 2));
}

/// Dominant axis on the sphere: cube-map histogram seeds, mean shift, most support wins.
Vec3d dominant_axis(const std::vector<Facet>& f, const PrincipalFrameOptions& o, double& support) {
  const int nb = o.histogram_bins;
  std::vector<double> hist(size_t(3) * nb * nb, 0.0);
  auto bin_of = [nb](double c) { return std::clamp(int(std::floor((c + 1.0) * 0.5 * nb)), 0, nb - 1); };
  for (const Facet& t : f) {
    Vec3d n = t.n;
    int m = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(n[k]) > std::abs(n[m])) m = k;
    if (n[m] < 0) n = -n;
    const double p = n[(m + 1) % 3] / n[m], q = n[(m + 2) % 3] / n[m];
    hist[(size_t(m) * nb + bin_of(p)) * nb + bin_of(q)] += t.a;
  }
  // Smoothed (3x3 within a face) scores; the best few bins seed the mean shift.
  struct Seed {
    double score;
    int index;
  };
  std::vector<Seed> seeds;
  for (int m = 0; m < 3; ++m)
    for (int i = 0; i < nb; ++i)
      for (int j = 0; j < nb; ++j) {
        double s = 0;
        for (int di = -1; di <= 1; ++di)
          for (int dj = -1; dj <= 1; ++dj) {
            const int ii = i + di, jj = j + dj;
            if (ii >= 0 && ii < nb && jj >= 0 && jj < nb) s += hist[(size_t(m) * nb + ii) * nb + jj];
          }
        if (hist[(size_t(m) * nb + i) * nb + j] > 0) seeds.push_back({s, (m * nb + i) * nb + j});
      }
  std::stable_sort(seeds.begin(), seeds.end(), [](const Seed& a, const Seed& b) { return a.score > b.score; });
  const size_t max_seeds = 6;
  const double cos_cluster = std::cos(o.cluster_degrees * kDeg), cos_agree = std::cos(o.agree_degrees * kDeg);
  Vec3d best_axis{0, 0, 1};
  support = -1;
  std::vector<Vec3d> tried;
  for (size_t s = 0; s < seeds.size() && tried.size() < max_seeds; ++s) {
    const int idx = seeds[s].index, m = idx / (nb * nb), i = (idx / nb) % nb, j = idx % nb;
    Vec3d d;
    d[m] = 1;
    d[(m + 1) % 3] = -1.0 + (i + 0.5) * 2.0 / nb;
    d[(m + 2) % 3] = -1.0 + (j + 0.5) * 2.0 / nb;
    d = normalized(d);
    bool near_tried = false;  // a seed in the window of an earlier one would converge to the same axis
    for (const Vec3d& t : tried) near_tried |= std::abs(dot(t, d)) >= cos_cluster;
    if (near_tried) continue;
    tried.push_back(d);
    const Vec3d axis = shift_axis(f, d, cos_cluster);
    const double sup = axis_support(f, axis, cos_agree);
    if (sup > support * (1 + 1e-9)) {
      support = sup;
      best_axis = axis;
    }
  }
  return best_axis;
}

/// Area-weighted second moment of the surface about its centroid (exact per triangle).
Mat3d surface_covariance(const TriMesh& mesh, const Vec3d& origin) {
  double area = 0;
  Vec3d first;
  Mat3d second;
  second.m.fill(0.0);
  for (const auto& tr : mesh.triangles) {
    const Vec3d p0 = mesh.vertices[tr[0]] - origin, p1 = mesh.vertices[tr[1]] - origin,
                p2 = mesh.vertices[tr[2]] - origin;
    const double a = 0.5 * norm(cross(p1 - p0, p2 - p0));
    if (!(a > 0)) continue;
    const Vec3d s = p0 + p1 + p2;
    area += a;
    first += s * (a / 3.0);
    // ∫ x xᵀ dA = A/12 (Σ p_k p_kᵀ + s sᵀ)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        second(r, c) += a / 12.0 * (p0[r] * p0[c] + p1[r] * p1[c] + p2[r] * p2[c] + s[r] * s[c]);
  }
  const Vec3d mean = first / area;
  Mat3d cov;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) cov(r, c) = second(r, c) / area - mean[r] * mean[c];
  return cov;
}

Status check_options(const PrincipalFrameOptions& o) {
  auto angle_ok = [](double d) { return std::isfinite(d) && d > 0 && d < 45; };
  if (!angle_ok(o.cluster_degrees) || !angle_ok(o.refine_degrees) || !angle_ok(o.agree_degrees) ||
      !angle_ok(o.perpendicular_degrees))
    return make_error(ErrorKind::InvalidValue,
                      "principal frame: cluster, refine, agree and perpendicular angles must lie in (0°, 45°)");
  auto share_ok = [](double s) { return std::isfinite(s) && s >= 0 && s <= 1; };
  if (!share_ok(o.min_dominant_share) || !share_ok(o.isotropy_tolerance))
    return make_error(ErrorKind::InvalidValue,
                      "principal frame: min_dominant_share and isotropy_tolerance must lie in [0, 1]");
  if (!share_ok(o.min_second_peak))
    return make_error(ErrorKind::InvalidValue, "principal frame: min_second_peak must lie in [0, 1]");
  if (!std::isfinite(o.snap_degrees) || o.snap_degrees < 0)
    return make_error(ErrorKind::InvalidValue, "principal frame: snap_degrees must be finite and >= 0");
  if (o.histogram_bins < 2 || o.histogram_bins > 256)
    return make_error(ErrorKind::InvalidValue, "principal frame: histogram_bins must lie in [2, 256]");
  if (!std::isfinite(o.tight_degrees) || !(o.tight_degrees > 0) || o.tight_degrees > o.refine_degrees ||
      !std::isfinite(o.tight_share) || o.tight_share < 0 || o.tight_share > 1)
    return make_error(ErrorKind::InvalidValue,
                      "principal frame: tight_degrees must lie in (0°, refine_degrees] and tight_share in [0, 1]");
  if (o.refine_iterations < 0 || o.refine_iterations > 100)
    return make_error(ErrorKind::InvalidValue, "principal frame: refine_iterations must lie in [0, 100]");
  return {};
}

}  // namespace

const char* frame_method_name(FrameMethod m) {
  switch (m) {
    case FrameMethod::Normals: return "normals";
    case FrameMethod::Inertia: return "inertia";
    case FrameMethod::Identity: return "identity";
  }
  return "unknown";
}

Expected<PrincipalFrame> principal_frame(const TriMesh& mesh, const PrincipalFrameOptions& opts) {
  if (Status st = check_options(opts); !st) return st.error();
  if (mesh.empty()) return make_error(ErrorKind::InvalidValue, "principal frame: the mesh has no triangles");
  const int nv = int(mesh.vertices.size());
  for (size_t i = 0; i < mesh.triangles.size(); ++i)
    for (int k : mesh.triangles[i])
      if (k < 0 || k >= nv)
        return make_error(ErrorKind::InvalidValue, "principal frame: triangle " + std::to_string(i) + " uses vertex " +
                                                       std::to_string(k) + " of " + std::to_string(nv));
  std::vector<Facet> facets;
  facets.reserve(mesh.triangles.size());
  double total = 0;
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& tr = mesh.triangles[i];
    const Vec3d &p0 = mesh.vertices[tr[0]], &p1 = mesh.vertices[tr[1]], &p2 = mesh.vertices[tr[2]];
    for (const Vec3d* p : {&p0, &p1, &p2})
      if (!std::isfinite(p->x) || !std::isfinite(p->y) || !std::isfinite(p->z))
        return make_error(ErrorKind::InvalidValue,
                          "principal frame: triangle " + std::to_string(i) + " has a non-finite vertex");
    const Vec3d c = cross(p1 - p0, p2 - p0);
    const double len = norm(c);
    if (!(len > 0) || !std::isfinite(len)) continue;  // degenerate
    facets.push_back({c / len, 0.5 * len});
    total += 0.5 * len;
  }
  if (facets.empty() || !(total > 0))
    return make_error(ErrorKind::InvalidValue, "principal frame: all " + std::to_string(mesh.triangles.size()) +
                                                   " triangles are degenerate (zero total area)");

  PrincipalFrame out;
  out.centre = mesh_bounds(mesh).center();
  const double cos_agree = std::cos(opts.agree_degrees * kDeg);
  const double cos_refine = std::cos(opts.refine_degrees * kDeg);

  Mat3d axes;  // rows: the axes, unordered
  double dominant = 0;
  const Vec3d a1_seed = dominant_axis(facets, opts, dominant);
  if (dominant / total >= opts.min_dominant_share) {
    out.method = FrameMethod::Normals;
    double second_peak = 0;
    const Vec3d a1 = shift_axis(facets, a1_seed, cos_refine);
    const Vec3d a2 = second_axis(facets, a1, opts, second_peak);
    if (second_peak >= opts.min_second_peak) {
      out.found_axes = 3;  // the third is implied by the first two
      axes = refine_frame(facets, frame_rows(a1, a2), cos_refine, total, opts.refine_iterations);
      // Clean, exactly planar faces (CAD tessellations): refit within the tight window, which leaves out
      // the fillet and chamfer facets that lie near an axis on one side only.
      const double cos_tight = std::cos(opts.tight_degrees * kDeg);
      double tight = 0, wide = 0;
      for (const Facet& t : facets) {
        double best = 0;
        for (int k = 0; k < 3; ++k) best = std::max(best, std::abs(dot(t.n, axes.row(k))));
        if (best >= cos_refine) wide += t.a;
        if (best >= cos_tight) tight += t.a;
      }
      if (tight >= opts.tight_share * wide) axes = refine_frame(facets, axes, cos_tight, total, opts.refine_iterations);
    } else {
      out.found_axes = 1;
      axes = frame_rows(a1, world_perpendicular(a1));
    }
  } else {
    // No face direction dominates: inertia axes of the surface.
    const Mat3d cov = surface_covariance(mesh, out.centre);
    std::array<double, 3> w;
    Mat3d v;
    symmetric_eigen(cov, w, v);
    const double scale = std::max(std::abs(w[0]), 1e-300);
    const bool gap01 = (w[0] - w[1]) > opts.isotropy_tolerance * scale;
    const bool gap12 = (w[1] - w[2]) > opts.isotropy_tolerance * scale;
    if (!gap01 && !gap12) {
      out.method = FrameMethod::Identity;
      out.found_axes = 0;
      axes = Mat3d::identity();
    } else {
      out.method = FrameMethod::Inertia;
      if (gap01 && gap12) {
        out.found_axes = 3;
        axes = frame_rows(normalized(v.col(0)), normalized(v.col(1)));
      } else {
        out.found_axes = 1;  // a moment distinct from two equal ones: the axis of symmetry
        const Vec3d a1 = normalized(gap01 ? v.col(0) : v.col(2));
        axes = frame_rows(a1, world_perpendicular(a1));
      }
    }
  }

  if (axes.determinant() < 0) axes = Mat3d::from_rows(axes.row(0), axes.row(1), -axes.row(2));
  Mat3d r = closest_to_identity(axes);
  if (rotation_angle(r) <= opts.snap_degrees * kDeg) r = Mat3d::identity();
  out.rotation = r;
  out.angle_degrees = rotation_angle(r) / kDeg;
  double agree = 0;
  for (const Facet& t : facets) {
    for (int k = 0; k < 3; ++k)
      if (std::abs(dot(t.n, r.row(k))) >= cos_agree) {
        out.axis_share[k] += t.a / total;
        agree += t.a;
        break;
      }
  }
  out.agreeing_share = agree / total;
  return out;
}

Vec3d to_aligned(const PrincipalFrame& frame, const Vec3d& p) {
  if (frame.rotation == Mat3d::identity()) return p;
  return frame.centre + frame.rotation * (p - frame.centre);
}

Vec3d from_aligned(const PrincipalFrame& frame, const Vec3d& q) {
  if (frame.rotation == Mat3d::identity()) return q;
  return frame.centre + frame.rotation.transposed() * (q - frame.centre);
}

TriMesh align_mesh(const TriMesh& mesh, const PrincipalFrame& frame) {
  TriMesh out = mesh;
  for (Vec3d& p : out.vertices) p = to_aligned(frame, p);
  return out;
}

TriMesh unalign_mesh(const TriMesh& mesh, const PrincipalFrame& frame) {
  TriMesh out = mesh;
  for (Vec3d& p : out.vertices) p = from_aligned(frame, p);
  return out;
}

std::string frame_summary(const PrincipalFrame& frame) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "method %s, %.3f° from identity, %.1f%% of the area agrees",
                frame_method_name(frame.method), frame.angle_degrees, 100.0 * frame.agreeing_share);
  return buf;
}

}  // namespace prismcad
