// The cylindrical faces of a mesh along the coordinate axes: see axis_cylinders.h.
#include "core/mesh/axis_cylinders.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <utility>

#include "core/common/circle_fit.h"

namespace prismcad {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A triangle along the axis seen along it: its two farthest corners, its outward normal, its extent
// along the axis and its area (merged over the triangles that give the same segment).
struct Segment {
  Vec2d p, q, normal;
  double lo = 0, hi = 0, area = 0;
};

int find(std::vector<int>& parent, int i) {
  while (parent[size_t(i)] != i) i = parent[size_t(i)] = parent[size_t(parent[size_t(i)])];
  return i;
}

}  // namespace

std::array<std::vector<AxisCylinder>, 3> axis_cylinders(const TriMesh& mesh, const AxisCylinderOptions& opt) {
  std::array<std::vector<AxisCylinder>, 3> out;
  double volume6 = 0;
  for (const auto& t : mesh.triangles)
    volume6 += dot(mesh.vertices[size_t(t[0])], cross(mesh.vertices[size_t(t[1])], mesh.vertices[size_t(t[2])]));
  const double turn = volume6 < 0 ? -1.0 : 1.0;
  const double sin_tilt = std::sin(opt.max_tilt_deg * kPi / 180.0);
  const double cos_min = std::cos(opt.min_turn_deg * kPi / 180.0), cos_max = std::cos(opt.max_turn_deg * kPi / 180.0);
  using Key = std::pair<int64_t, int64_t>;
  auto key = [](Vec2d p) { return Key{std::llround(p.x * 1e4), std::llround(p.y * 1e4)}; };
  for (int ax = 0; ax < 3; ++ax) {
    const int i0 = ax == 0 ? 1 : 0, i1 = ax == 2 ? 1 : 2;
    // The segments, one per distinct pair of ends and normal direction.
    std::vector<Segment> segs;
    std::map<std::pair<Key, Key>, size_t> seen;
    for (const auto& t : mesh.triangles) {
      const Vec3d v[3] = {mesh.vertices[size_t(t[0])], mesh.vertices[size_t(t[1])], mesh.vertices[size_t(t[2])]};
      const Vec3d nrm = cross(v[1] - v[0], v[2] - v[0]);
      const double len = norm(nrm);
      if (!(len > 1e-14)) continue;
      const Vec3d u = nrm * (turn / len);
      const double comp[3] = {u.x, u.y, u.z};
      if (std::abs(comp[ax]) > sin_tilt) continue;
      Vec2d n2{comp[i0], comp[i1]};
      n2 = n2 / norm(n2);
      Vec2d pts[3];
      double along[3];
      for (int c = 0; c < 3; ++c) {
        const double pc[3] = {v[c].x, v[c].y, v[c].z};
        pts[c] = {pc[i0], pc[i1]};
        along[c] = pc[ax];
      }
      int bi = 0, bj = 1;
      double best = -1;
      for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j)
          if (norm(pts[i] - pts[j]) > best) {
            best = norm(pts[i] - pts[j]);
            bi = i;
            bj = j;
          }
      if (!(best > 1e-6)) continue;
      Key ka = key(pts[bi]), kb = key(pts[bj]);
      Vec2d p = pts[bi], q = pts[bj];
      if (kb < ka) {
        std::swap(ka, kb);
        std::swap(p, q);
      }
      const double lo = std::min({along[0], along[1], along[2]}), hi = std::max({along[0], along[1], along[2]});
      const double area = 0.5 * len;
      auto it = seen.find({ka, kb});
      if (it != seen.end() && dot(segs[it->second].normal, n2) > 0.5) {
        Segment& s = segs[it->second];
        s.lo = std::min(s.lo, lo);
        s.hi = std::max(s.hi, hi);
        s.area += area;
        continue;
      }
      seen[{ka, kb}] = segs.size();
      segs.push_back({p, q, n2, lo, hi, area});
    }
    // Joints: an end shared by exactly two segments whose normals turn by a small angle.
    std::map<Key, std::vector<size_t>> at_end;
    for (size_t s = 0; s < segs.size(); ++s) {
      at_end[key(segs[s].p)].push_back(s);
      at_end[key(segs[s].q)].push_back(s);
    }
    struct Joint {
      size_t s0, s1;
      FittedCircle c;
      int sign;
    };
    std::vector<Joint> joints;
    std::map<Key, size_t> joint_at;
    for (const auto& [k, list] : at_end) {
      if (list.size() != 2) continue;
      const Segment &s0 = segs[list[0]], &s1 = segs[list[1]];
      const double cn = dot(s0.normal, s1.normal);
      if (cn > cos_min || cn < cos_max) continue;
      const Vec2d x = key(s0.p) == k ? s0.p : s0.q;
      const Vec2d a = key(s0.p) == k ? s0.q : s0.p;
      const Vec2d b = key(s1.p) == k ? s1.q : s1.p;
      const FittedCircle c = circle_through(a, x, b);
      if (!c.ok) continue;
      const double side0 = dot((s0.p + s0.q) * 0.5 - c.centre, s0.normal), side1 = dot((s1.p + s1.q) * 0.5 - c.centre, s1.normal);
      if ((side0 > 0) != (side1 > 0)) continue;
      joint_at[k] = joints.size();
      joints.push_back({list[0], list[1], c, side0 > 0 ? 1 : -1});
    }
    // Consecutive joints on one circle: one cylinder.
    std::vector<int> parent(joints.size());
    std::iota(parent.begin(), parent.end(), 0);
    for (const Segment& s : segs) {
      auto jp = joint_at.find(key(s.p)), jq = joint_at.find(key(s.q));
      if (jp == joint_at.end() || jq == joint_at.end()) continue;
      const Joint &a = joints[jp->second], &b = joints[jq->second];
      const double r = std::max(a.c.radius, b.c.radius);
      if (a.sign == b.sign && norm(a.c.centre - b.c.centre) <= opt.agree * r && std::abs(a.c.radius - b.c.radius) <= opt.agree * r)
        parent[size_t(find(parent, int(jp->second)))] = find(parent, int(jq->second));
    }
    std::map<int, std::vector<size_t>> groups;
    for (size_t j = 0; j < joints.size(); ++j) groups[find(parent, int(j))].push_back(j);
    for (const auto& [root, members] : groups) {
      std::vector<size_t> ss;
      for (size_t j : members) {
        ss.push_back(joints[j].s0);
        ss.push_back(joints[j].s1);
      }
      std::sort(ss.begin(), ss.end());
      ss.erase(std::unique(ss.begin(), ss.end()), ss.end());
      // A segment belongs when it lies on the joints' circle (a joint's other segment may be a plane
      // that meets the cylinder at a tangent).
      const FittedCircle guess = joints[size_t(root)].c;
      std::vector<Vec2d> pts;
      std::vector<size_t> on;
      for (size_t s : ss) {
        const double dp = std::abs(norm(segs[s].p - guess.centre) - guess.radius), dq = std::abs(norm(segs[s].q - guess.centre) - guess.radius);
        if (dp > opt.agree * guess.radius || dq > opt.agree * guess.radius) continue;
        on.push_back(s);
        pts.push_back(segs[s].p);
        pts.push_back(segs[s].q);
      }
      if (on.size() < 2) continue;
      const FittedCircle c = fit_circle(pts, guess);
      if (!c.ok) continue;
      if (max_circle_residual(pts, c) > opt.max_residual * c.radius + 1e-4) continue;
      double swept = 0, area = 0, lo = 1e300, hi = -1e300;
      for (size_t s : on) {
        const Vec2d a = segs[s].p - c.centre, b = segs[s].q - c.centre;
        swept += std::abs(std::atan2(a.x * b.y - a.y * b.x, dot(a, b)));
        area += segs[s].area;
        lo = std::min(lo, segs[s].lo);
        hi = std::max(hi, segs[s].hi);
      }
      swept = std::min(swept, 2 * kPi);
      if (swept < opt.min_turn) continue;
      // Pieces of one cylinder (a face split by another feature, a chain broken where three segments
      // meet) are one: their angles add up.
      bool merged = false;
      for (AxisCylinder& o : out[size_t(ax)]) {
        const double tol = 1e-3 * std::max(o.radius, c.radius) + 1e-6;
        if (o.sign != joints[size_t(root)].sign || std::hypot(o.a - c.centre.x, o.b - c.centre.y) > tol || std::abs(o.radius - c.radius) > tol)
          continue;
        o.turn = std::min(2 * kPi, o.turn + swept);
        o.area += area;
        o.lo = std::min(o.lo, lo);
        o.hi = std::max(o.hi, hi);
        merged = true;
        break;
      }
      if (merged) continue;
      AxisCylinder cyl;
      cyl.a = c.centre.x;
      cyl.b = c.centre.y;
      cyl.radius = c.radius;
      cyl.sign = joints[size_t(root)].sign;
      cyl.lo = lo;
      cyl.hi = hi;
      cyl.turn = swept;
      cyl.area = area;
      out[size_t(ax)].push_back(cyl);
    }
  }
  return out;
}

}  // namespace prismcad
