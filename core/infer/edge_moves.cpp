// Straight sketch edges onto given lines: see edge_moves.h.
#include "core/infer/edge_moves.h"

#include <algorithm>
#include <cmath>

#include "core/common/format.h"

#include "core/infer/fit_sketch.h"
#include "core/infer/polygon_sketch.h"
#include "core/model/model_repair.h"

namespace prismcad {

Expected<ModelSketch> move_sketch_edges(const ModelSketch& s, const std::vector<SketchEdgeMove>& moves, double cell, int* moved,
                                        int* evaluations) {
  if (moved) *moved = 0;
  if (moves.empty()) return Error(ErrorKind::InvalidValue, "move_sketch_edges: no edge to move");
  if (s.sketch.family == polygon_family()) {
    std::vector<PolygonEdgeMove> pm;
    for (const SketchEdgeMove& mv : moves)
      if (mv.loop == 0) pm.push_back({mv.curve, mv.coord, mv.target});
    int count = 0;
    auto r = move_polygon_edges(s, pm, &count);
    if (!r) return r.error();
    if (count == 0) return Error(ErrorKind::InvalidValue, "move_sketch_edges: no outline edge of the polygon moves");
    r->fitted_iou = s.fitted_iou;
    if (moved) *moved = count;
    return r;
  }
  const Profile p0 = s.placed_profile();
  std::vector<std::vector<bool>> matched(p0.loops.size());
  for (size_t l = 0; l < p0.loops.size(); ++l) matched[l].assign(p0.loops[l].size(), false);
  for (const SketchEdgeMove& mv : moves) {
    if (mv.loop >= p0.loops.size() || mv.curve >= p0.loops[mv.loop].size() || p0.loops[mv.loop][mv.curve].kind != CurveKind::Line)
      return Error(ErrorKind::InvalidValue, "move_sketch_edges: a move names no straight edge of the profile");
    matched[mv.loop][mv.curve] = true;
  }
  // Squared distances, voxels²: the moved edges to their lines, the rest from where they were.
  struct Cost {
    double edges = 0, rest = 0;  // the largest of each
    double sum = 0;              // all of them, what the refit minimises (smoother than the largest)
    bool ok = false;
  };
  auto cost = [&](const Profile& q) {
    Cost out;
    if (q.loops.size() != p0.loops.size()) return out;
    for (size_t l = 0; l < q.loops.size(); ++l) {
      if (q.loops[l].size() != p0.loops[l].size()) return out;
      for (size_t c = 0; c < q.loops[l].size(); ++c) {
        const Curve2 &a = q.loops[l][c], &b = p0.loops[l][c];
        if (a.kind != b.kind) return out;
        if (matched[l][c]) continue;
        if (a.kind == CurveKind::Line) {
          // A line may slide along itself (its ends follow the moved edges), not move off it.
          const Vec2d d = b.b - b.a;
          const double len = norm(d);
          if (!(len > 0)) continue;
          const Vec2d nrm{-d.y / len, d.x / len};
          const double da = dot(a.a - b.a, nrm), db = dot(a.b - b.a, nrm);
          out.rest = std::max({out.rest, da * da, db * db});
          out.sum += da * da + db * db;
        } else {
          const double dc = dot(a.center - b.center, a.center - b.center), dr = (a.radius - b.radius) * (a.radius - b.radius);
          out.rest = std::max({out.rest, dc, dr});
          out.sum += dc + dr;
        }
      }
    }
    for (const SketchEdgeMove& mv : moves) {
      const Curve2& a = q.loops[mv.loop][mv.curve];
      const double at = mv.coord == 0 ? 0.5 * (a.a.x + a.b.x) : 0.5 * (a.a.y + a.b.y);
      out.edges = std::max(out.edges, (at - mv.target) * (at - mv.target));
      out.sum += (at - mv.target) * (at - mv.target);
    }
    out.ok = true;
    return out;
  };
  const PlacedProfileScore score = [&](const Profile& prof, Vec2d t, double sc) {
    const Cost c = cost(transform_profile(prof, t, sc));
    if (!c.ok) return 0.0;
    return 1.0 / (1.0 + c.sum / (cell * cell));
  };
  // The first simplex spans the largest move asked for, relative to the sketch's smaller side.
  const Vec2d size = profile_bounds(p0).size();
  double reach = 0;
  for (const SketchEdgeMove& mv : moves) reach = std::max(reach, std::abs(mv.at - mv.target));
  FitOptions fo;
  fo.max_evaluations = 250;
  fo.restarts = 1;
  fo.initial_step = std::clamp(reach / std::max(1e-3, std::min(size.x, size.y)), 0.0005, 0.5);
  fo.fit_scale = false;
  fo.xtol_rel = 1e-9;
  fo.ftol_abs = 1e-12;
  fo.stop_iou = 1.0 / (1.0 + 1e-4);  // done once the moves' RMS is a hundredth of a cell
  fo.widen = 1e3;  // the lines say where the edges go: the template's range does not
  auto r = refit_sketch(s, score, fo);
  if (!r) return r.error();
  if (evaluations) *evaluations += r->evaluations;
  const Cost c = cost(r->sketch.placed_profile());
  const double tol = 0.1 * cell;
  if (!c.ok || c.edges > tol * tol || c.rest > tol * tol)
    return Error(ErrorKind::Geometry, "move_sketch_edges: the sketch's constraints do not let the edges onto their lines alone");
  r->sketch.fitted_iou = s.fitted_iou;
  if (moved) *moved = int(moves.size());
  return std::move(r->sketch);
}

bool axis_edge(const Curve2& cv, double min_len, int& coord, int& sign, double& at) {
  if (cv.kind != CurveKind::Line) return false;
  const Vec2d d = cv.b - cv.a;
  const double len = norm(d);
  if (!(len > min_len)) return false;
  if (std::abs(d.y) <= 1e-9 * len) {
    coord = 1;
    sign = d.x > 0 ? -1 : 1;  // right-hand normal (d.y, -d.x)
  } else if (std::abs(d.x) <= 1e-9 * len) {
    coord = 0;
    sign = d.y > 0 ? 1 : -1;
  } else {
    return false;
  }
  at = coord == 0 ? cv.a.x : cv.a.y;
  return true;
}

std::vector<std::string> extend_cuts_to_faces(ParametricModel& m, double tol, double cell) {
  std::vector<std::string> out;
  struct Face {
    int axis, sign;
    double at;
  };
  std::vector<Face> faces;  // of the body so far
  MaterialExtent extent;    // its extent along each axis
  for (size_t i = 0; i < m.extrusions.size(); ++i) {
    ModelExtrusion& x = m.extrusions[i];
    const auto [au, av] = profile_axes(x.axis);
    const int axes[2] = {int(au), int(av)};
    if (x.op == BoolOp::Cut) {
      for (size_t si = 0; si < x.sketches.size(); ++si) {
        const Profile p = x.sketches[si].placed_profile();
        if (p.loops.empty()) continue;
        std::vector<SketchEdgeMove> moves;
        for (size_t c = 0; c < p.loops[0].size(); ++c) {
          int coord, sign;
          double at;
          if (!axis_edge(p.loops[0][c], cell, coord, sign, at)) continue;
          const Face* pick = nullptr;
          for (const Face& f : faces) {
            const double beyond = double(sign) * (f.at - at);
            if (f.axis == axes[coord] && f.sign == sign && beyond >= -1e-9 && beyond <= tol &&
                (!pick || beyond < double(sign) * (pick->at - at)))
              pick = &f;
          }
          if (!pick) continue;
          // The outermost face of the material that way: the cut goes a cell through it, so that the
          // Boolean leaves no skin of rounding error on it (also when the edge lies on it already).
          const bool outermost = sign > 0 ? pick->at >= extent.hi[pick->axis] - 1e-9 : pick->at <= extent.lo[pick->axis] + 1e-9;
          if (!outermost && double(sign) * (pick->at - at) <= 1e-9) continue;
          moves.push_back({0, c, coord, at, pick->at + (outermost ? double(sign) * cell : 0.0)});
        }
        if (moves.empty()) continue;
        int moved = 0;
        auto r = move_sketch_edges(x.sketches[si], moves, cell, &moved);
        if (!r) continue;
        double most = 0;
        for (const SketchEdgeMove& mv : moves) most = std::max(most, std::abs(mv.target - mv.at));
        x.sketches[si] = std::move(*r);
        out.push_back("extrusions[" + std::to_string(i) + "].sketches[" + std::to_string(si) + "] (" + x.sketches[si].template_name +
                      "): " + std::to_string(moved) + " cut edges onto the body's faces (up to " + format_sig(most) + " voxel)");
      }
      continue;
    }
    if (x.op != BoolOp::New && x.op != BoolOp::Join) continue;
    faces.push_back({int(x.axis), -1, x.start});
    faces.push_back({int(x.axis), 1, x.end});
    extent.add_planes(x);
    for (const ModelSketch& s : x.sketches) {
      const Profile p = s.placed_profile();
      extent.add_profile(x, p);
      for (const Loop2& loop : p.loops)
        for (const Curve2& cv : loop) {
          int coord, sign;
          double at;
          if (axis_edge(cv, cell, coord, sign, at)) faces.push_back({axes[coord], sign, at});
        }
    }
  }
  return out;
}

}  // namespace prismcad
