// Triangle BVH: closest point and hierarchical generalized winding number. See triangle_bvh.h.

#include "core/mesh/triangle_bvh.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace prismcad {

double point_triangle_distance2(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c, Vec3d* nearest) {
  const Vec3d ab = b - a, ac = c - a, ap = p - a;
  Vec3d r;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) {
    r = a;
  } else {
    const Vec3d bp = p - b;
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) {
      r = b;
    } else {
      const double vc = d1 * d4 - d3 * d2;
      if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        const double v = d1 / (d1 - d3);
        r = a + ab * v;
      } else {
        const Vec3d cp = p - c;
        const double d5 = dot(ab, cp), d6 = dot(ac, cp);
        if (d6 >= 0 && d5 <= d6) {
          r = c;
        } else {
          const double vb = d5 * d2 - d1 * d6;
          if (vb <= 0 && d2 >= 0 && d6 <= 0) {
            const double w = d2 / (d2 - d6);
            r = a + ac * w;
          } else {
            const double va = d3 * d6 - d5 * d4;
            if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
              const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
              r = b + (c - b) * w;
            } else {
              const double sum = va + vb + vc;
              if (sum > 0 && std::isfinite(sum)) {
                const double denom = 1.0 / sum;
                r = a + ab * (vb * denom) + ac * (vc * denom);
              } else {
                // Degenerate (collinear) triangle: nearest of the three edges.
                Vec3d best = a;
                double bd = std::numeric_limits<double>::infinity();
                const Vec3d e0[3] = {a, b, c}, e1[3] = {b, c, a};
                for (int e = 0; e < 3; ++e) {
                  Vec3d d = e1[e] - e0[e];
                  double len2 = dot(d, d);
                  double t = len2 > 0 ? std::clamp(dot(p - e0[e], d) / len2, 0.0, 1.0) : 0.0;
                  Vec3d x = e0[e] + d * t;
                  double dd = dot(p - x, p - x);
                  if (dd < bd) { bd = dd; best = x; }
                }
                r = best;
              }
            }
          }
        }
      }
    }
  }
  if (nearest) *nearest = r;
  const Vec3d d = p - r;
  return dot(d, d);
}

double triangle_winding(const Vec3d& q, const Vec3d& A, const Vec3d& B, const Vec3d& C) {
  const Vec3d a = A - q, b = B - q, c = C - q;
  const double la = norm(a), lb = norm(b), lc = norm(c);
  const double det = dot(a, cross(b, c));
  const double den = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
  if (det == 0 && den == 0) return 0;
  return std::atan2(det, den) / (2.0 * M_PI);  // 2 atan2(...) / (4 pi)
}

TriangleBvh::TriangleBvh(const TriMesh& mesh, const TriangleBvhOptions& opts) : opts_(opts) {
  opts_.leaf_size = std::max(1, opts_.leaf_size);
  tris_.reserve(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& ix = mesh.triangles[t];
    const Vec3d& a = mesh.vertices[ix[0]];
    const Vec3d& b = mesh.vertices[ix[1]];
    const Vec3d& c = mesh.vertices[ix[2]];
    const Vec3d n = cross(b - a, c - a);
    const double len = norm(n);
    tris_.push_back({a, b, c, len > 0 && std::isfinite(len) ? n / len : Vec3d(), int(t)});
  }
  if (tris_.empty()) return;
  nodes_.reserve(2 * tris_.size() / opts_.leaf_size + 2);
  build(0, int(tris_.size()), 0);
  boxes_.resize(nodes_.size());
  for (size_t i = 0; i < nodes_.size(); ++i) {
    const Node& n = nodes_[i];
    Box& b = boxes_[i];
    for (int a = 0; a < 3; ++a) { b.lo[a] = n.lo[a]; b.hi[a] = n.hi[a]; }
    b.left = n.left;
    b.right = n.right;
    b.first = n.first;
    b.count = n.count;
  }
  leaf_of_tri_.assign(mesh.triangles.size(), -1);
  for (size_t i = 0; i < tris_.size(); ++i) leaf_of_tri_[tris_[i].id] = int(i);
}

int TriangleBvh::build(int first, int count, int depth) {
  const int idx = int(nodes_.size());
  nodes_.emplace_back();
  Box3d box, cbox;
  Vec3d nsum, csum;
  double asum = 0;
  for (int i = first; i < first + count; ++i) {
    const Tri& t = tris_[i];
    box.add(t.a); box.add(t.b); box.add(t.c);
    const Vec3d cen = (t.a + t.b + t.c) / 3.0;
    cbox.add(cen);
    const Vec3d n2 = cross(t.b - t.a, t.c - t.a);  // 2 * area * normal
    const double area = 0.5 * norm(n2);
    nsum += n2 * 0.5;
    csum += cen * area;
    asum += area;
  }
  {
    Node& n = nodes_[idx];
    n.lo = box.lo;
    n.hi = box.hi;
    n.normal_sum = nsum;
    n.centre = asum > 0 ? csum / asum : box.center();
    double r2 = 0;
    for (int corner = 0; corner < 8; ++corner) {
      Vec3d p((corner & 1) ? box.hi.x : box.lo.x, (corner & 2) ? box.hi.y : box.lo.y, (corner & 4) ? box.hi.z : box.lo.z);
      r2 = std::max(r2, dot(p - n.centre, p - n.centre));
    }
    n.radius = std::sqrt(r2);
    n.first = first;
    n.count = count;
  }
  if (count <= opts_.leaf_size || depth > 60) return idx;
  const Vec3d ext = cbox.size();
  int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  const int mid = first + count / 2;
  std::nth_element(tris_.begin() + first, tris_.begin() + mid, tris_.begin() + first + count,
                   [axis](const Tri& p, const Tri& q) { return (p.a[axis] + p.b[axis] + p.c[axis]) < (q.a[axis] + q.b[axis] + q.c[axis]); });
  const int l = build(first, mid - first, depth + 1);
  const int r = build(mid, first + count - mid, depth + 1);
  nodes_[idx].left = l;
  nodes_[idx].right = r;
  nodes_[idx].count = 0;
  return idx;
}

namespace {
inline double box_distance2(const double q[3], const double lo[3], const double hi[3]) {
  double d = 0;
  for (int a = 0; a < 3; ++a) {
    const double v = std::max(std::max(lo[a] - q[a], q[a] - hi[a]), 0.0);
    d += v * v;
  }
  return d;
}
}  // namespace

TriangleBvh::Closest TriangleBvh::closest(const Vec3d& q, double bound2, int hint) const {
  Closest best;
  best.distance2 = bound2;
  if (boxes_.empty()) return best;
  if (hint >= 0 && size_t(hint) < leaf_of_tri_.size() && leaf_of_tri_[hint] >= 0) {
    const Tri& t = tris_[leaf_of_tri_[hint]];
    Vec3d p;
    double d2 = point_triangle_distance2(q, t.a, t.b, t.c, &p);
    if (d2 < best.distance2) { best.distance2 = d2; best.triangle = t.id; best.point = p; }
  }
  const double qa[3] = {q.x, q.y, q.z};
  struct Entry { int node; double d2; };
  Entry stack[128];
  int sp = 0;
  stack[sp++] = {0, box_distance2(qa, boxes_[0].lo, boxes_[0].hi)};
  while (sp > 0) {
    const Entry e = stack[--sp];
    if (e.d2 >= best.distance2) continue;
    const Box& n = boxes_[e.node];
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const Tri& t = tris_[i];
        const double plane = dot(t.n, q - t.a);  // the triangle is no closer than its plane
        if (plane * plane >= best.distance2) continue;
        Vec3d p;
        double d2 = point_triangle_distance2(q, t.a, t.b, t.c, &p);
        if (d2 < best.distance2) { best.distance2 = d2; best.triangle = t.id; best.point = p; }
      }
      continue;
    }
    const Box& L = boxes_[n.left];
    const Box& R = boxes_[n.right];
    const double dl = box_distance2(qa, L.lo, L.hi);
    const double dr = box_distance2(qa, R.lo, R.hi);
    // Push the farther first so the nearer is popped first.
    if (dl < dr) {
      if (dr < best.distance2) stack[sp++] = {n.right, dr};
      if (dl < best.distance2) stack[sp++] = {n.left, dl};
    } else {
      if (dl < best.distance2) stack[sp++] = {n.left, dl};
      if (dr < best.distance2) stack[sp++] = {n.right, dr};
    }
  }
  return best;
}

double TriangleBvh::winding_number(const Vec3d& q) const {
  if (nodes_.empty()) return 0;
  double w = 0;
  int stack[128];
  int sp = 0;
  stack[sp++] = 0;
  const double beta = opts_.winding_beta;
  while (sp > 0) {
    const Node& n = nodes_[stack[--sp]];
    const Vec3d d = n.centre - q;
    const double dist = norm(d);
    if (dist > beta * n.radius && dist > 0) {
      w += dot(n.normal_sum, d) / (4.0 * M_PI * dist * dist * dist);
      continue;
    }
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i) w += triangle_winding(q, tris_[i].a, tris_[i].b, tris_[i].c);
      continue;
    }
    stack[sp++] = n.left;
    stack[sp++] = n.right;
  }
  return w;
}

std::vector<Box3d> TriangleBvh::leaf_bounds() const {
  std::vector<Box3d> out;
  for (const Node& n : nodes_)
    if (n.left < 0) {
      Box3d b;
      b.lo = n.lo;
      b.hi = n.hi;
      out.push_back(b);
    }
  return out;
}

double TriangleBvh::winding_number_exact(const Vec3d& q) const {
  double w = 0;
  for (const Tri& t : tris_) w += triangle_winding(q, t.a, t.b, t.c);
  return w;
}

}  // namespace prismcad
