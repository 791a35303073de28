// Fillets for rounded inputs. See fillets.h.

#include "core/cad/fillets.h"

#include <BRepAdaptor_Curve.hxx>
#include <BRepClass3d_SolidClassifier.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRep_Tool.hxx>
#include <GCPnts_AbscissaPoint.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Shape.hxx>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <cmath>
#include <utility>

#include "core/cad/occt_ops.h"
#include "core/cad/occt_shape.h"
#include "core/voxel/normalize.h"

namespace prismcad {

namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3d vec(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }

struct EdgeSample {
  double angle_degrees = 180;  ///< interior angle (mean over the samples)
  double radius = 0;           ///< the edge's own radius estimate (world units; 0 when none)
  double length = 0;
  Vec3d mid;
};

// The cross-section of the solid at point p of an edge (unit tangent t): which directions of a small
// circle around the edge are inside. A convex or concave edge between two faces has one inside sector;
// its ends are the directions of the two faces away from the edge.
struct Section {
  bool ok = false;
  double angle = 0;        ///< interior angle, radians
  gp_Vec m1, m2;           ///< unit directions of the two faces, away from the edge (3D)
  double n1[2], n2[2];     ///< the faces' outward normals in the section's (a, b) coordinates
  double u1[2], u2[2];     ///< m1, m2 in (a, b) coordinates
};

Section section(BRepClass3d_SolidClassifier& clf, const gp_Pnt& p, const gp_Vec& t, double eps, int n) {
  Section sec;
  gp_Vec a = std::fabs(t.X()) < 0.9 ? gp_Vec(1, 0, 0).Crossed(t) : gp_Vec(0, 1, 0).Crossed(t);
  a.Normalize();
  gp_Vec b = t.Crossed(a);
  b.Normalize();
  auto inside_at = [&](double th) {
    clf.Perform(p.Translated(a * (eps * std::cos(th)) + b * (eps * std::sin(th))), eps * 1e-3);
    return clf.State() == TopAbs_IN;
  };
  std::vector<char> in(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) in[size_t(k)] = inside_at(2 * kPi * k / n);
  // Exactly one inside run (circularly): find where it starts and ends.
  int starts = 0, first = -1, last = -1;
  for (int k = 0; k < n; ++k) {
    const bool here = in[size_t(k)], prev = in[size_t((k + n - 1) % n)], next = in[size_t((k + 1) % n)];
    if (here && !prev) {
      ++starts;
      first = k;
    }
    if (here && !next) last = k;
  }
  if (starts != 1) return sec;
  // Each end refined by bisection between the last sample inside and the first outside.
  auto refine = [&](double th_in, double th_out) {
    for (int it = 0; it < 12; ++it) {
      const double mid = 0.5 * (th_in + th_out);
      (inside_at(mid) ? th_in : th_out) = mid;
    }
    return 0.5 * (th_in + th_out);
  };
  const double step = 2 * kPi / n;
  const double th1 = refine(first * step, (first - 1) * step);
  double th2 = refine(last * step, (last + 1) * step);
  while (th2 < th1) th2 += 2 * kPi;
  sec.angle = th2 - th1;
  sec.u1[0] = std::cos(th1), sec.u1[1] = std::sin(th1);
  sec.u2[0] = std::cos(th2), sec.u2[1] = std::sin(th2);
  // The inside sector runs counter-clockwise from th1 to th2: face 1's outside is at th1 - 90 degrees,
  // face 2's at th2 + 90 degrees.
  sec.n1[0] = std::cos(th1 - 0.5 * kPi), sec.n1[1] = std::sin(th1 - 0.5 * kPi);
  sec.n2[0] = std::cos(th2 + 0.5 * kPi), sec.n2[1] = std::sin(th2 + 0.5 * kPi);
  sec.m1 = a * sec.u1[0] + b * sec.u1[1];
  sec.m2 = a * sec.u2[0] + b * sec.u2[1];
  sec.ok = true;
  return sec;
}

// Signed distance in the section's plane (coordinates x, y along a, b from the edge point) of the
// wedge {n1 . x <= -d1, n2 . x <= -d2} opened by r (eroded by r, then dilated: its corner rounded
// with radius r). Exact: the distance to a convex set is the distance to its nearest face piece or
// corner.
double opened_wedge(const Section& s, double d1, double d2, double r, double x, double y) {
  const double c1 = d1 + r, c2 = d2 + r;
  const double g1 = s.n1[0] * x + s.n1[1] * y + c1, g2 = s.n2[0] * x + s.n2[1] * y + c2;
  if (g1 <= 0 && g2 <= 0) return std::max(g1, g2) - r;
  const double det = s.n1[0] * s.n2[1] - s.n1[1] * s.n2[0];
  const double cx = (-c1 * s.n2[1] + s.n1[1] * c2) / det, cy = (-s.n1[0] * c2 + c1 * s.n2[0]) / det;
  double best = std::hypot(x - cx, y - cy);
  // Face 1's piece: the foot on line 1 must satisfy g2 <= 0 (and the other way round).
  if (g1 > 0) {
    const double fx = x - g1 * s.n1[0], fy = y - g1 * s.n1[1];
    if (s.n2[0] * fx + s.n2[1] * fy + c2 <= 0) best = std::min(best, g1);
  }
  if (g2 > 0) {
    const double fx = x - g2 * s.n2[0], fy = y - g2 * s.n2[1];
    if (s.n1[0] * fx + s.n1[1] * fy + c1 <= 0) best = std::min(best, g2);
  }
  return best - r;
}

// The grid's value at world point p of a shape given by its exact distance `exact` (world points):
// trilinear between the shape's exact values at the 8 surrounding samples, as the input's own
// values are interpolated.
template <typename F>
double sampled_like_grid(const FilletInput& in, const Vec3d& p, F&& exact) {
  const Grid3f& g = *in.sdf;
  const CanonicalTransform& t = in.grid_to_world;
  const Vec3d c = t.to_canonical(p);
  const Vec3d o = g.origin(), h = g.spacing();
  const double fx = (c.x - o.x) / h.x - 0.5, fy = (c.y - o.y) / h.y - 0.5, fz = (c.z - o.z) / h.z - 0.5;
  const double bx = std::floor(fx), by = std::floor(fy), bz = std::floor(fz);
  const double wx = fx - bx, wy = fy - by, wz = fz - bz;
  double v = 0;
  for (int k = 0; k < 8; ++k) {
    const int ix = k & 1, iy = (k >> 1) & 1, iz = (k >> 2) & 1;
    const Vec3d q{o.x + (bx + ix + 0.5) * h.x, o.y + (by + iy + 0.5) * h.y, o.z + (bz + iz + 0.5) * h.z};
    const double w = (ix ? wx : 1 - wx) * (iy ? wy : 1 - wy) * (iz ? wz : 1 - wz);
    v += w * exact(t.to_world(q));
  }
  return v;
}

// The radius of the round the input shows at a convex edge point p: the r for which the opened
// wedge of the offset faces, sampled like the grid, reads d at p (see fillets.h). 0 when even the
// sharp wedge reads as much; r_max when no r up to it does.
double section_radius(const FilletInput& in, const Section& s, const gp_Pnt& p, const gp_Vec& a, const gp_Vec& b,
                      double d1, double d2, double d, double r_max) {
  const double det = s.n1[0] * s.n2[1] - s.n1[1] * s.n2[0];
  if (std::fabs(det) < 1e-6) return 0;
  const Vec3d pv = vec(p);
  const Vec3d av{a.X(), a.Y(), a.Z()}, bv{b.X(), b.Y(), b.Z()};
  auto reads = [&](double r) {
    return sampled_like_grid(in, pv, [&](const Vec3d& q) {
      const Vec3d dq = q - pv;
      return opened_wedge(s, d1, d2, r, dot(dq, av), dot(dq, bv));
    });
  };
  if (reads(0) >= d) return 0;
  if (reads(r_max) < d) return r_max;
  double lo = 0, hi = r_max;
  for (int it = 0; it < 30; ++it) {
    const double mid = 0.5 * (lo + hi);
    (reads(mid) < d ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The input's distance on the model's face that leaves the edge at p in direction m (outward normal
// nv): as far along the face as `reach`, nearer where the face ends sooner (the point must lie on
// the solid's boundary: inside just below it, outside just above). False when no point qualifies.
bool face_offset(BRepClass3d_SolidClassifier& clf, const std::function<double(const Vec3d&)>& input, const gp_Pnt& p, const gp_Vec& m,
                 const gp_Vec& nv, double reach, double eps, double* out) {
  for (double l = reach; l >= 0.1 * reach; l *= 0.5) {
    const gp_Pnt q = p.Translated(m * l);
    clf.Perform(q.Translated(nv * -eps), eps * 1e-3);
    if (clf.State() != TopAbs_IN) continue;
    clf.Perform(q.Translated(nv * eps), eps * 1e-3);
    if (clf.State() != TopAbs_OUT) continue;
    *out = input(vec(q));
    return true;
  }
  return false;
}

EdgeSample sample_edge(BRepClass3d_SolidClassifier& clf, const TopoDS_Edge& e, const FilletInput& fin, double voxel,
                       const FilletOptions& opt) {
  const std::function<double(const Vec3d&)> input = [&](const Vec3d& w) {
    return fin.grid_to_world.distance_to_world(sample_extrapolated(*fin.sdf, fin.grid_to_world.to_canonical(w)));
  };
  EdgeSample s;
  BRepAdaptor_Curve c(e);
  const double u0 = c.FirstParameter(), u1 = c.LastParameter();
  s.length = GCPnts_AbscissaPoint::Length(c);
  s.mid = vec(c.Value(0.5 * (u0 + u1)));
  const double eps = 0.05 * voxel;
  double angle_sum = 0;
  std::vector<double> radii;
  int used = 0;
  for (double f : {0.25, 0.5, 0.75}) {
    gp_Pnt p;
    gp_Vec t;
    c.D1(u0 + f * (u1 - u0), p, t);
    if (t.Magnitude() < 1e-12) continue;
    t.Normalize();
    const Section sec = section(clf, p, t, eps, opt.angle_samples);
    if (!sec.ok) continue;
    angle_sum += sec.angle * 180.0 / kPi;
    ++used;
    if (!(sec.angle * 180.0 / kPi < opt.convex_below_degrees)) continue;
    gp_Vec a = std::fabs(t.X()) < 0.9 ? gp_Vec(1, 0, 0).Crossed(t) : gp_Vec(0, 1, 0).Crossed(t);
    a.Normalize();
    gp_Vec b = t.Crossed(a);
    b.Normalize();
    const gp_Vec nv1 = a * sec.n1[0] + b * sec.n1[1], nv2 = a * sec.n2[0] + b * sec.n2[1];
    double d1 = 0, d2 = 0;
    const double reach = opt.face_reach_voxels * voxel;
    if (!face_offset(clf, input, p, sec.m1, nv1, reach, eps, &d1)) continue;
    if (!face_offset(clf, input, p, sec.m2, nv2, reach, eps, &d2)) continue;
    radii.push_back(section_radius(fin, sec, p, a, b, d1, d2, input(vec(p)), opt.max_radius_voxels * voxel));
  }
  if (used == 0) return s;
  s.angle_degrees = angle_sum / used;
  if (!radii.empty()) {
    std::sort(radii.begin(), radii.end());
    s.radius = radii[radii.size() / 2];
  }
  return s;
}

double weighted_median(std::vector<std::pair<double, double>> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  double total = 0;
  for (auto& x : v) total += x.second;
  double acc = 0;
  for (auto& x : v) {
    acc += x.second;
    if (acc >= 0.5 * total) return x.first;
  }
  return v.back().first;
}

// The shape with fillets of radius r on `edges` (indices into map), or a null shape when OCCT fails.
TopoDS_Shape fillet(const TopoDS_Shape& shape, const TopTools_IndexedMapOfShape& map, const std::vector<int>& edges, double r) {
  try {
    BRepFilletAPI_MakeFillet mk(shape);
    for (int i : edges) mk.Add(r, TopoDS::Edge(map(i)));
    mk.Build();
    if (!mk.IsDone()) return {};
    return mk.Shape();
  } catch (const Standard_Failure&) {
    return {};
  }
}

}  // namespace

Expected<FilletPlan> plan_fillets(const CadSolid& solid, const FilletInput& input, const FilletOptions& opt) {
  if (solid.empty()) return Error(ErrorKind::InvalidValue, "fillets: no solid");
  if (!input.sdf || input.sdf->empty()) return Error(ErrorKind::InvalidValue, "fillets: no input grid");
  const double voxel_size = input.grid_to_world.scale * input.sdf->spacing().x;
  FilletPlan plan;
  try {
    const TopoDS_Shape& shape = cad_shape(solid);
    TopTools_IndexedMapOfShape map;
    TopExp::MapShapes(shape, TopAbs_EDGE, map);
    plan.edges = map.Extent();
    BRepClass3d_SolidClassifier clf(shape);
    std::vector<EdgeSample> samples(size_t(map.Extent()) + 1);
    std::vector<std::pair<double, double>> radii;
    for (int i = 1; i <= map.Extent(); ++i) {
      const TopoDS_Edge e = TopoDS::Edge(map(i));
      if (BRep_Tool::Degenerated(e)) continue;
      samples[size_t(i)] = sample_edge(clf, e, input, voxel_size, opt);
      const EdgeSample& s = samples[size_t(i)];
      if (s.angle_degrees < opt.convex_below_degrees) {
        ++plan.convex_edges;
        radii.push_back({s.radius, s.length});
      }
    }
    if (plan.convex_edges == 0) {
      plan.note = "no convex edge";
      return plan;
    }
    double r = opt.radius;
    if (!(r > 0)) {
      r = weighted_median(radii);
      plan.estimated = true;
      plan.estimate_voxels = r / voxel_size;
      if (plan.estimate_voxels < opt.min_radius_voxels) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "the input shows no rounding (estimated radius %.3g voxels, under %.3g)",
                      plan.estimate_voxels, opt.min_radius_voxels);
        plan.note = buf;
        return plan;
      }
    }
    for (int i = 1; i <= map.Extent(); ++i) {
      const EdgeSample& s = samples[size_t(i)];
      if (!(s.angle_degrees < opt.convex_below_degrees)) continue;
      if (plan.estimated && s.radius < opt.edge_share * r) continue;
      plan.edge_indices.push_back(i);
      plan.edge_points.push_back(s.mid);
    }
    plan.radius = plan.edge_indices.empty() ? 0 : r;
    if (plan.edge_indices.empty()) plan.note = "no convex edge is rounded in the input";
  } catch (const Standard_Failure& e) {
    return Error(ErrorKind::Geometry, "fillets: " + occt_failure_text(e));
  }
  return plan;
}

Expected<FilletResult> apply_fillets(const CadSolid& solid, const FilletPlan& plan) {
  FilletResult out;
  out.solid = solid;
  if (solid.empty()) return Error(ErrorKind::InvalidValue, "fillets: no solid");
  if (plan.edge_indices.empty() || !(plan.radius > 0)) {
    out.note = plan.note.empty() ? "no fillets planned" : plan.note;
    return out;
  }
  const TopoDS_Shape& shape = cad_shape(solid);
  TopTools_IndexedMapOfShape map;
  TopExp::MapShapes(shape, TopAbs_EDGE, map);
  for (int i : plan.edge_indices)
    if (i < 1 || i > map.Extent()) return Error(ErrorKind::InvalidValue, "fillets: the plan is for another solid");
  auto valid_solid = [&](const TopoDS_Shape& s, CadSolid& made) {
    if (s.IsNull()) return false;
    made = make_cad_solid(s);
    return made.validity().valid && made.validity().solids == solid.validity().solids;
  };
  std::vector<int> kept = plan.edge_indices;
  CadSolid made;
  if (!valid_solid(fillet(shape, map, kept, plan.radius), made)) {
    // One edge at a time: an edge whose fillet OCCT cannot make (a face too small for the radius,
    // a corner where three fillets meet badly) stays sharp.
    kept.clear();
    made = CadSolid();
    for (int i : plan.edge_indices) {
      std::vector<int> trial = kept;
      trial.push_back(i);
      CadSolid t;
      if (valid_solid(fillet(shape, map, trial, plan.radius), t)) {
        kept = std::move(trial);
        made = t;
      }
    }
  }
  out.failed = int(plan.edge_indices.size() - kept.size());
  if (kept.empty() || made.empty()) {
    out.failed = int(plan.edge_indices.size());
    out.note = "OpenCASCADE could make none of the " + std::to_string(plan.edge_indices.size()) + " fillets; the solid stays sharp";
    return out;
  }
  out.solid = made;
  out.filleted = int(kept.size());
  for (size_t k = 0; k < plan.edge_indices.size(); ++k)
    if (std::find(kept.begin(), kept.end(), plan.edge_indices[k]) != kept.end()) out.points.push_back(plan.edge_points[k]);
  char buf[200];
  std::snprintf(buf, sizeof buf, "%d edge%s filleted with radius %.4g%s", out.filleted, out.filleted == 1 ? "" : "s",
                plan.radius, out.failed ? (" (" + std::to_string(out.failed) + " left sharp: OpenCASCADE could not fillet them)").c_str() : "");
  out.note = buf;
  return out;
}

}  // namespace prismcad
