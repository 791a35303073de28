// The cylinders of a signed distance grid along the coordinate axes: see sdf_cylinders.h.
#include "core/voxel/sdf_cylinders.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/common/angle.h"
#include "core/common/circle_fit.h"

namespace prismcad {
namespace {

constexpr double kPi = 3.14159265358979323846;

// One axis's view of the grid: slice s across axis `ax`, sample (p, q) on axes (i0, i1).
struct SliceView {
  const Grid3f& g;
  int ax, i0, i1, ns, np, nq;
  SliceView(const Grid3f& grid, int axis) : g(grid), ax(axis), i0(axis == 0 ? 1 : 0), i1(axis == 2 ? 1 : 2) {
    ns = g.dim(ax);
    np = g.dim(i0);
    nq = g.dim(i1);
  }
  double at(int s, int p, int q) const {
    s = std::clamp(s, 0, ns - 1);
    p = std::clamp(p, 0, np - 1);
    q = std::clamp(q, 0, nq - 1);
    int idx[3];
    idx[ax] = s;
    idx[i0] = p;
    idx[i1] = q;
    return g(idx[0], idx[1], idx[2]);
  }
  // Bilinear in slice s at (u, v) in sample units (sample (p, q) at (p, q)).
  double bilinear(int s, double u, double v) const {
    const int p = int(std::floor(u)), q = int(std::floor(v));
    const double fu = u - p, fv = v - q;
    return (1 - fu) * (1 - fv) * at(s, p, q) + fu * (1 - fv) * at(s, p + 1, q) + (1 - fu) * fv * at(s, p, q + 1) +
           fu * fv * at(s, p + 1, q + 1);
  }
};

// A contour point: position in the slice (canonical voxels on axes i0, i1) and whether the surface
// there runs along the axis.
struct ContourPoint {
  Vec2d p;
  Vec2d normal{0, 0};  ///< the gradient's direction in the slice (outward)
  bool along = false;
};

// The zero contours of slice s, inside on the left (see the header, step 1).
std::vector<std::vector<ContourPoint>> slice_contours(const SliceView& v, int s, double sin_tilt) {
  const int np = v.np, nq = v.nq;
  // Edge ids: horizontal (p, q)-(p + 1, q) is 2 (p nq + q), vertical (p, q)-(p, q + 1) is that + 1.
  auto hid = [&](int p, int q) { return 2 * (p * nq + q); };
  auto vid = [&](int p, int q) { return 2 * (p * nq + q) + 1; };
  const size_t edges = size_t(2) * size_t(np) * size_t(nq);
  std::vector<Vec2d> point(edges);
  std::vector<int> next(edges, -1);
  auto value = [&](int p, int q) { return v.at(s, p, q); };
  auto crossing = [&](int id) {
    const int cell = id / 2, p = cell / nq, q = cell % nq;
    const double f0 = value(p, q), f1 = (id & 1) ? value(p, q + 1) : value(p + 1, q);
    const double t = f0 / (f0 - f1);
    point[size_t(id)] = (id & 1) ? Vec2d{p + 0.5, q + 0.5 + t} : Vec2d{p + 0.5 + t, q + 0.5};
  };
  auto link = [&](int a, int b, Vec2d ref, bool ref_inside) {
    // Orient a -> b so that the inside is on the left: `ref` is a corner on a known side.
    const Vec2d A = point[size_t(a)], B = point[size_t(b)];
    const double side = cross(B - A, ref - A);
    if ((side > 0) != ref_inside) std::swap(a, b);
    next[size_t(a)] = b;
  };
  for (int p = 0; p + 1 < np; ++p)
    for (int q = 0; q + 1 < nq; ++q) {
      const double c[4] = {value(p, q), value(p + 1, q), value(p + 1, q + 1), value(p, q + 1)};
      const bool in[4] = {c[0] < 0, c[1] < 0, c[2] < 0, c[3] < 0};
      if (in[0] == in[1] && in[1] == in[2] && in[2] == in[3]) continue;
      const int e[4] = {hid(p, q), vid(p + 1, q), hid(p, q + 1), vid(p, q)};
      const Vec2d corner[4] = {{p + 0.5, q + 0.5}, {p + 1.5, q + 0.5}, {p + 1.5, q + 1.5}, {p + 0.5, q + 1.5}};
      // Edge k joins corners k and k + 1 (edge 2: corners 3 and 2; edge 3: corners 0 and 3).
      const int ca[4] = {0, 1, 3, 0}, cb[4] = {1, 2, 2, 3};
      std::vector<int> cut;
      for (int k = 0; k < 4; ++k)
        if (in[ca[k]] != in[cb[k]]) {
          crossing(e[k]);
          cut.push_back(k);
        }
      if (cut.size() == 2) {
        // The corner farthest from the chord decides the side.
        const Vec2d A = point[size_t(e[cut[0]])], B = point[size_t(e[cut[1]])];
        int best = 0;
        double far = -1;
        for (int k = 0; k < 4; ++k) {
          const double d = std::abs(cross(B - A, corner[k] - A));
          if (d > far) {
            far = d;
            best = k;
          }
        }
        link(e[cut[0]], e[cut[1]], corner[best], in[best]);
      } else if (cut.size() == 4) {
        const bool centre_in = (c[0] + c[1] + c[2] + c[3]) * 0.25 < 0;
        if (centre_in == in[0]) {
          // Corners 0 and 2 join through the centre: corners 1 and 3 are cut off.
          link(e[0], e[1], corner[1], in[1]);
          link(e[2], e[3], corner[3], in[3]);
        } else {
          link(e[3], e[0], corner[0], in[0]);
          link(e[1], e[2], corner[2], in[2]);
        }
      }
    }
  // The gradient's direction in the slice at a contour point, and whether the surface there runs
  // along the axis (step 2).
  auto make_point = [&](Vec2d pt) {
    ContourPoint c{pt};
    if (s <= 0 || s + 1 >= v.ns) return c;
    const double u = pt.x - 0.5, w = pt.y - 0.5;
    const double gu = v.bilinear(s, u + 0.5, w) - v.bilinear(s, u - 0.5, w);
    const double gv = v.bilinear(s, u, w + 0.5) - v.bilinear(s, u, w - 0.5);
    const double ga = 0.5 * (v.bilinear(s + 1, u, w) - v.bilinear(s - 1, u, w));
    const double len = std::sqrt(gu * gu + gv * gv + ga * ga), in_plane = std::hypot(gu, gv);
    if (!(len > 0) || !(in_plane > 0)) return c;
    c.normal = Vec2d{gu, gv} / in_plane;
    c.along = std::abs(ga) <= sin_tilt * len;
    return c;
  };
  std::vector<std::vector<ContourPoint>> out;
  std::vector<char> seen(edges, 0);
  for (size_t start = 0; start < edges; ++start) {
    if (next[start] < 0 || seen[start]) continue;
    std::vector<ContourPoint> chain;
    size_t at = start;
    bool closed = false;
    while (!seen[at]) {
      seen[at] = 1;
      chain.push_back(make_point(point[at]));
      if (next[at] < 0) break;
      at = size_t(next[at]);
      if (at == start) closed = true;
    }
    if (closed) out.push_back(std::move(chain));
  }
  return out;
}

struct Run {
  int slice = 0;
  FittedCircle c;
  int sign = 1;
  double turn = 0;  // about c.centre, signed
  std::vector<Vec2d> pts;
};

double angle_of(Vec2d d) { return std::atan2(d.y, d.x); }

// The signed angle the points sweep about `centre`, point to point.
double swept(const std::vector<Vec2d>& pts, Vec2d centre) {
  double t = 0;
  for (size_t i = 1; i < pts.size(); ++i) t += wrapped_angle(angle_of(pts[i] - centre) - angle_of(pts[i - 1] - centre));
  return t;
}

// The circular runs of one closed contour (step 3).
void contour_runs(const std::vector<ContourPoint>& chain, int slice, const SdfCylinderOptions& opt, std::vector<Run>& out) {
  const int m = int(chain.size());
  const double cos_normal = std::cos(opt.max_normal_deg * kPi / 180.0);
  // The point's normal lies along the circle's radius, all one way (+1 away from the centre).
  auto radial = [&](const ContourPoint& cp, const FittedCircle& c) {
    const Vec2d d = cp.p - c.centre;
    const double len = norm(d);
    if (!(len > 0)) return 0;
    const double cosine = dot(cp.normal, d / len);
    return cosine >= cos_normal ? 1 : cosine <= -cos_normal ? -1 : 0;
  };
  auto idx = [&](int i) { return ((i % m) + m) % m; };
  // The points (unwrapped indices) all radial to c, one way: that way, or 0.
  auto all_radial = [&](const std::vector<int>& members, const FittedCircle& c) {
    const int first = radial(chain[size_t(idx(members.front()))], c);
    if (first == 0) return 0;
    for (int i : members)
      if (radial(chain[size_t(idx(i))], c) != first) return 0;
    return first;
  };
  const int k = std::max(3, opt.seed_points);
  if (m < k) return;
  struct Candidate {
    int lo, hi;  // unwrapped, inclusive (points skipped within are not members)
    FittedCircle c;
    std::vector<Vec2d> pts;
    double turn;
  };
  std::vector<Candidate> candidates;
  std::vector<char> inside(size_t(m), 0);  // interior to a candidate: a seed there finds it again
  for (int seed = 0; seed < m; ++seed) {
    bool ok = !inside[size_t(seed)];
    for (int j = 0; j < k && ok; ++j) ok = chain[size_t(idx(seed + j))].along;
    if (!ok) continue;
    std::vector<int> members;
    std::vector<Vec2d> pts;
    for (int j = 0; j < k; ++j) {
      members.push_back(seed + j);
      pts.push_back(chain[size_t(idx(seed + j))].p);
    }
    FittedCircle c = fit_circle(pts);
    if (!c.ok || c.radius > 4 * opt.max_radius || max_circle_residual(pts, c) > opt.max_residual || all_radial(members, c) == 0) continue;
    int lo = seed, hi = seed + k - 1;
    // Adds point i (unwrapped) when the refitted circle still holds every member; false otherwise.
    auto take = [&](int i, int dir) {
      const ContourPoint& cp = chain[size_t(idx(i))];
      if (!cp.along || std::abs(norm(cp.p - c.centre) - c.radius) > opt.max_residual) return false;
      std::vector<Vec2d> trial = pts;
      std::vector<int> tm = members;
      if (dir > 0) {
        trial.push_back(cp.p);
        tm.push_back(i);
      } else {
        trial.insert(trial.begin(), cp.p);
        tm.insert(tm.begin(), i);
      }
      const FittedCircle t = fit_circle(trial, c, 2);
      if (!t.ok || max_circle_residual(trial, t) > opt.max_residual || all_radial(tm, t) == 0) return false;
      pts.swap(trial);
      members.swap(tm);
      c = t;
      return true;
    };
    // Grows one way; one point that does not fit (a crossing the interpolation put off the circle)
    // may be stepped over when the next one does.
    auto grow = [&](int dir) {
      while (hi - lo + 1 < m) {
        const int i = dir > 0 ? hi + 1 : lo - 1;
        if (take(i, dir)) {
          (dir > 0 ? hi : lo) = i;
          continue;
        }
        if (hi - lo + 2 < m && take(i + dir, dir)) {
          (dir > 0 ? hi : lo) = i + dir;
          continue;
        }
        return;
      }
    };
    grow(1);
    grow(-1);
    const bool full = hi - lo + 1 >= m;
    // Ends where the normal leaves the radius: a tangent edge the residual let in.
    if (!full && opt.trim_normal_deg > 0) {
      const double cos_trim = std::cos(opt.trim_normal_deg * kPi / 180.0);
      auto off = [&](const Vec2d& p, int i) {
        const Vec2d d = p - c.centre;
        return std::abs(dot(chain[size_t(idx(i))].normal, d / norm(d))) < cos_trim;
      };
      bool trimmed = false;
      while (members.size() > size_t(k) && off(pts.back(), members.back())) {
        pts.pop_back();
        members.pop_back();
        trimmed = true;
      }
      while (members.size() > size_t(k) && off(pts.front(), members.front())) {
        pts.erase(pts.begin());
        members.erase(members.begin());
        trimmed = true;
      }
      if (trimmed) {
        lo = members.front();
        hi = members.back();
        c = fit_circle(pts, c, 2);
        if (!c.ok) continue;
      }
    }
    if (full) pts.push_back(pts.front());
    const double turn = swept(pts, c.centre);
    if (full) pts.pop_back();
    double sagitta = 1e300;
    if (!full) {
      sagitta = 0;
      const Vec2d a = pts.front(), b = pts.back();
      const double len = norm(b - a);
      for (const Vec2d& p : pts) sagitta = std::max(sagitta, len > 0 ? std::abs(cross(b - a, p - a)) / len : norm(p - a));
    }
    if (c.radius < opt.min_radius || c.radius > opt.max_radius || std::abs(turn) < opt.min_turn || sagitta < opt.min_sagitta) continue;
    for (int i = lo + 1; i < hi; ++i) inside[size_t(idx(i))] = 1;
    candidates.push_back({lo, hi, c, std::move(pts), full ? (turn > 0 ? 2 * kPi : -2 * kPi) : turn});
  }
  // The longest runs first, each on points no run kept has.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.pts.size() > b.pts.size(); });
  std::vector<char> used(size_t(m), 0);
  for (Candidate& cand : candidates) {
    bool free = true;
    for (int i = cand.lo; i <= cand.hi && free; ++i) free = !used[size_t(idx(i))];
    if (!free) continue;
    for (int i = cand.lo; i <= cand.hi; ++i) used[size_t(idx(i))] = 1;
    out.push_back({slice, cand.c, cand.turn > 0 ? 1 : -1, cand.turn, std::move(cand.pts)});
  }
}

}  // namespace

std::array<std::vector<AxisCylinder>, 3> sdf_cylinders(const Grid3f& sdf, const SdfCylinderOptions& opt) {
  std::array<std::vector<AxisCylinder>, 3> out;
  std::array<std::vector<char>, 3> short_run;  // per cylinder: its runs have under min_run_points points
  if (sdf.empty() || sdf.nx() < 3 || sdf.ny() < 3 || sdf.nz() < 3) return out;
  const double sin_tilt = std::sin(opt.max_tilt_deg * kPi / 180.0);
  for (int ax = 0; ax < 3; ++ax) {
    const SliceView view(sdf, ax);
    std::vector<Run> runs;
    for (int s = 1; s + 1 < view.ns; ++s)
      for (const auto& chain : slice_contours(view, s, sin_tilt)) contour_runs(chain, s, opt, runs);
    // Step 4: runs on one cylinder, the longest first.
    std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.pts.size() > b.pts.size(); });
    std::vector<std::vector<size_t>> groups;
    std::vector<FittedCircle> means;
    std::vector<int> signs;
    for (size_t i = 0; i < runs.size(); ++i) {
      const Run& r = runs[i];
      bool placed = false;
      for (size_t g = 0; g < groups.size() && !placed; ++g) {
        const double tol = std::max(opt.agree_voxels, opt.agree * std::max(means[g].radius, r.c.radius));
        if (signs[g] != r.sign || norm(means[g].centre - r.c.centre) > tol || std::abs(means[g].radius - r.c.radius) > tol) continue;
        groups[g].push_back(i);
        placed = true;
      }
      if (!placed) {
        groups.push_back({i});
        means.push_back(r.c);
        signs.push_back(r.sign);
      }
    }
    for (size_t g = 0; g < groups.size(); ++g) {
      std::set<int> slices;
      std::vector<Vec2d> pts;
      for (size_t i : groups[g]) {
        slices.insert(runs[i].slice);
        pts.insert(pts.end(), runs[i].pts.begin(), runs[i].pts.end());
      }
      if (int(slices.size()) < opt.min_slices) continue;
      const FittedCircle c = fit_circle(pts, means[g]);
      if (!c.ok || max_circle_residual(pts, c) > 2 * opt.max_residual) continue;
      // The union of the runs' angles about the fitted centre, in half-degree bins.
      constexpr int kBins = 720;
      std::vector<char> bin(kBins, 0);
      for (size_t i : groups[g]) {
        const Run& r = runs[i];
        const double a0 = angle_of(r.pts.front() - c.centre);
        const int steps = int(std::ceil(std::abs(r.turn) / (2 * kPi) * kBins));
        for (int t = 0; t <= steps && t < kBins; ++t) {
          const double a = a0 + (r.turn > 0 ? 1 : -1) * (2 * kPi) * t / kBins;
          int b = int(std::floor((wrapped_angle(a) + kPi) / (2 * kPi) * kBins));
          bin[size_t(std::clamp(b, 0, kBins - 1))] = 1;
        }
      }
      const double turn = std::min(2 * kPi, 2 * kPi * double(std::count(bin.begin(), bin.end(), 1)) / kBins);
      AxisCylinder cyl;
      cyl.a = c.centre.x;
      cyl.b = c.centre.y;
      cyl.radius = c.radius;
      cyl.sign = signs[g];
      cyl.lo = double(*slices.begin());
      cyl.hi = double(*slices.rbegin()) + 1.0;
      cyl.turn = turn;
      cyl.area = c.radius * turn * (cyl.hi - cyl.lo);
      out[size_t(ax)].push_back(cyl);
      short_run[size_t(ax)].push_back(double(pts.size()) / double(groups[g].size()) < opt.min_run_points);
    }
  }
  // Step 5: the rounding radius.
  double rounding = 0;
  if (opt.drop_rounding) {
    // (radius, axis) of the convex corner arcs, by radius.
    std::vector<std::pair<double, int>> corners;
    for (int ax = 0; ax < 3; ++ax)
      for (const AxisCylinder& c : out[size_t(ax)])
        if (c.sign > 0 && c.turn <= opt.corner_turn) corners.emplace_back(c.radius, ax);
    std::sort(corners.begin(), corners.end());
    for (size_t i = 0; i < corners.size() && rounding == 0; ++i) {
      int near = 0;
      bool axes[3] = {false, false, false};
      for (size_t j = i; j < corners.size() && corners[j].first <= 1.2 * corners[i].first; ++j) {
        ++near;
        axes[corners[j].second] = true;
      }
      if (near >= opt.rounding_corners && int(axes[0]) + int(axes[1]) + int(axes[2]) >= 2) rounding = corners[i].first;
    }
  }
  // Step 6: partial cylinders seen on short runs only, and the rounding's arcs.
  for (int ax = 0; ax < 3; ++ax) {
    std::vector<AxisCylinder> kept;
    for (size_t i = 0; i < out[size_t(ax)].size(); ++i) {
      const AxisCylinder& c = out[size_t(ax)][i];
      const bool full = c.turn >= 0.95 * 2 * kPi;
      if (!full && opt.min_run_points > 0 && short_run[size_t(ax)][i]) continue;
      if (!full && c.sign > 0 && c.radius <= opt.rounding_share * rounding) continue;
      kept.push_back(c);
    }
    out[size_t(ax)] = std::move(kept);
  }
  return out;
}

}  // namespace prismcad
