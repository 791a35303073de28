// Hole features: see hole_features.h.
#include "core/infer/hole_features.h"

#include <algorithm>
#include <cmath>

#include "core/common/format.h"
#include "core/infer/compose_sketch.h"
#include "core/infer/fine_refine.h"
#include "core/infer/through_holes.h"
#include "core/model/model_repair.h"
#include "core/sketch/solver.h"

namespace prismcad {
namespace {

// A hole in the recipe frame: its axis, its centre in that axis's (u, v) (profile_axes), its radius and
// extent along the axis, voxel units.
struct Hole {
  Axis axis = Axis::Z;
  Vec2d centre{0, 0};
  double radius = 0;
  double lo = 0, hi = 0;
  const char* source = "";
  double lo0 = 0, hi0 = 0;  // the extent to the faces its open ends reach, before open_end
};

// A prefix "holeK_" no dimension of `s` starts with (compose_sketch.h merge_hole_sketch).
std::string free_hole_prefix(const Sketch& s) {
  for (int k = 1;; ++k) {
    const std::string prefix = "hole" + std::to_string(k) + "_";
    bool used = false;
    for (const Dimension& d : s.dimensions) used = used || d.name.rfind(prefix, 0) == 0;
    if (!used) return prefix;
  }
}

// Cells of one disc, recipe frame: those whose centres lie within `r` of the hole's axis, with their
// centres along it in [lo, hi].
struct DiscCount {
  long cells = 0, model = 0, input_empty = 0;
};

class Cells {
 public:
  Cells(const FineOccupancy& input, const FineOccupancy& model) : in_(input), model_(model), n_(input.n), h_(input.cell()) {}

  DiscCount disc(const Hole& hole, double r, double lo, double hi) const {
    DiscCount c;
    const int w0 = std::max(0, int(std::ceil(lo / h_ - 0.5))), w1 = std::min(n_ - 1, int(std::floor(hi / h_ - 0.5)));
    columns(hole, 0.0, r, [&](int* q, int a) {
      for (int w = w0; w <= w1; ++w) {
        q[a] = w;
        ++c.cells;
        c.model += model_.at(q[0], q[1], q[2]);
        c.input_empty += !in_.at(q[0], q[1], q[2]);
      }
    });
    return c;
  }

  // The extent along the hole's axis of the input's cells in the ring from r to 2 r about it: the
  // wall a through hole runs through. {1, 0} when the ring is empty.
  std::pair<double, double> wall(const Hole& hole) const {
    int lo = n_, hi = -1;
    columns(hole, hole.radius, 2 * hole.radius + h_, [&](int* q, int a) {
      for (int w = 0; w < n_; ++w) {
        q[a] = w;
        if (!in_.at(q[0], q[1], q[2])) continue;
        lo = std::min(lo, w);
        hi = std::max(hi, w);
      }
    });
    if (hi < lo) return {1, 0};
    return {lo * h_, (hi + 1) * h_};
  }

  double cell() const { return h_; }

 private:
  // Calls f(q, a) for each column along the hole's axis whose centre lies from r0 to r1 of it: q the
  // cell's coordinates with the two across the axis set, a the axis (f sets q[a]).
  template <typename F>
  void columns(const Hole& hole, double r0, double r1, const F& f) const {
    const auto [au, av] = profile_axes(hole.axis);
    const int u0 = std::max(0, int(std::floor((hole.centre.x - r1) / h_))), u1 = std::min(n_ - 1, int(std::ceil((hole.centre.x + r1) / h_)));
    const int v0 = std::max(0, int(std::floor((hole.centre.y - r1) / h_))), v1 = std::min(n_ - 1, int(std::ceil((hole.centre.y + r1) / h_)));
    int q[3] = {0, 0, 0};
    for (int iu = u0; iu <= u1; ++iu)
      for (int iv = v0; iv <= v1; ++iv) {
        const double du = (iu + 0.5) * h_ - hole.centre.x, dv = (iv + 0.5) * h_ - hole.centre.y;
        const double d2 = du * du + dv * dv;
        if (d2 < r0 * r0 || d2 > r1 * r1) continue;
        q[int(au)] = iu;
        q[int(av)] = iv;
        f(q, int(hole.axis));
      }
  }

  const FineOccupancy& in_;
  const FineOccupancy& model_;
  int n_;
  double h_;
};

}  // namespace

Expected<ModelSketch> circle_sketch(Vec2d centre, double radius) {
  if (!(radius > 0) || !std::isfinite(radius) || !std::isfinite(centre.x) || !std::isfinite(centre.y))
    return Error(ErrorKind::InvalidValue, "circle sketch: the radius must be positive and the centre finite");
  // The library's "circle": radius 20 sketch units, so the diameter's range [1, 400] is the template's.
  Sketch s;
  s.name = "circle";
  s.family = "circle";
  s.description = "A circle. Its diameter is its only dimension.";
  s.free_dof = 2;
  const PointId p = s.add_point({0, 0}, "p0");
  const CircleId c = s.add_circle(p, 20.0, "c0");
  Dimension d;
  d.name = "diameter";
  d.unit = DimensionUnit::Length;
  d.value = 40.0;
  d.min = 1.0;
  d.max = 400.0;
  d.step = 4.0;
  d.description = "diameter";
  s.dimensions.push_back(d);
  s.constraints.push_back({ConstraintKind::Diameter, {EntityRef(c)}, "diameter", 0});
  s.loops.push_back({{EntityRef(c)}});
  if (Status st = s.validate(); !st) return st.error();
  auto solved = solve_sketch(s);
  if (!solved) return solved.error().context("circle sketch");
  return make_model_sketch(s, centre, radius / 20.0);
}

Expected<HoleFeatureReport> add_hole_features(ParametricModel& m, const FineOccupancy& fine, const HoleFeatureOptions& opt) {
  HoleFeatureReport rep;
  if (fine.empty() || m.extrusions.empty()) return rep;
  auto created = FineModelVoxelizer::create(m, fine);
  if (!created) return created.error().context("hole features");
  rep.iou_before = rep.iou_after = created->iou();
  if (!opt.enabled) return rep;
  const FineOccupancy model = created->occupancy();
  const Cells cells(created->input(), model);
  const double h = cells.cell();

  // Candidates: the input's full concave cylinders, then the round through holes no cylinder stands on.
  std::vector<Hole> candidates;
  for (int r = 0; r < 3; ++r) {
    const Axis axis = Axis(r);
    for (const AxisCylinder& c : fine.cylinders[size_t(m.orientation.src[size_t(r)])]) {
      if (c.sign >= 0 || c.turn < opt.min_turn * 2 * M_PI || c.radius < opt.min_radius_cells * h || c.hi - c.lo < h) continue;
      const AxisCylinder rc = recipe_cylinder(c, m.orientation, axis);
      candidates.push_back({axis, {rc.a, rc.b}, rc.radius, rc.lo, rc.hi, "the input's cylinder"});
    }
  }
  const size_t from_cylinders = candidates.size();
  for (const ThroughHole& t : round_through_holes(created->input())) {
    const Axis axis = Axis(t.axis);
    const auto [au, av] = profile_axes(axis);
    Hole hole{axis, int(au) < int(av) ? t.centre : Vec2d{t.centre.y, t.centre.x}, t.radius, 0, 0, "a through hole"};
    bool stands = false;
    for (size_t i = 0; i < from_cylinders && !stands; ++i)
      stands = candidates[i].axis == axis && norm(candidates[i].centre - hole.centre) < std::max(candidates[i].radius, hole.radius);
    if (stands) continue;
    std::tie(hole.lo, hole.hi) = cells.wall(hole);
    if (hole.hi - hole.lo < h) continue;
    candidates.push_back(hole);
  }

  // The holes the model fills, with their ends opened where the input is empty beyond them.
  std::vector<Hole> missing;
  for (Hole hole : candidates) {
    const double inner = std::max(hole.radius - 0.5 * h, 0.5 * hole.radius);
    const DiscCount d = cells.disc(hole, inner, hole.lo, hole.hi);
    if (d.cells < 4 || double(d.model) < opt.filled_share * double(d.cells) || double(d.input_empty) < opt.empty_share * double(d.cells))
      continue;
    // An end that opens onto empty input is carried on a voxel at a time while the model still fills
    // the disc there (filled_share: a grid's measured cylinder stops where the round of its rim
    // begins), then open_end past it.
    auto open_end = [&](double& end, double& end0, int dir) {
      bool opened = false;
      for (int step = 0; step < 64; ++step) {
        const DiscCount beyond = dir > 0 ? cells.disc(hole, inner, end, end + 1.0) : cells.disc(hole, inner, end - 1.0, end);
        if (beyond.cells > 0 && double(beyond.input_empty) < opt.empty_share * double(beyond.cells)) break;
        opened = true;
        if (double(beyond.model) < opt.filled_share * double(beyond.cells)) break;  // open there (open_end covers the rest)
        end += dir;
      }
      end0 = end;
      if (opened) end += dir * opt.open_end;
    };
    open_end(hole.hi, hole.hi0, 1);
    open_end(hole.lo, hole.lo0, -1);
    missing.push_back(hole);
  }
  if (missing.empty()) return rep;

  // A hole that runs from one plane of a recipe extrusion along its axis to the other, through a
  // sketch of it that adds material there, is a hole of that sketch (as the designer drew it, in the
  // plate's sketch): merged into it (compose_sketch.h), the sketch's holes at once, kept when the fine
  // IoU rises and no two loops come to touch.
  if (opt.into_sketches) {
    const size_t rows = m.recipe_extrusions();
    std::vector<bool> merged(missing.size(), false);
    for (size_t e = 0; e < rows; ++e) {
      ModelExtrusion& x = m.extrusions[e];
      if (x.op != BoolOp::New && x.op != BoolOp::Join) continue;
      for (size_t si = 0; si < x.sketches.size(); ++si) {
        const Profile before = x.sketches[si].placed_profile();
        std::vector<size_t> mine;
        for (size_t i = 0; i < missing.size(); ++i) {
          const Hole& hole = missing[i];
          if (merged[i] || hole.axis != x.axis || std::abs(hole.lo0 - x.start) > opt.plane_tolerance ||
              std::abs(hole.hi0 - x.end) > opt.plane_tolerance || !point_in_profile(before, hole.centre))
            continue;
          mine.push_back(i);
        }
        if (mine.empty()) continue;
        ModelSketch s = x.sketches[si];
        bool ok = true;
        for (size_t i : mine) {
          auto c = circle_sketch(missing[i].centre, missing[i].radius);
          if (!c) return c.error().context("hole features");
          auto ms = merge_hole_sketch(s, *c, free_hole_prefix(s.sketch));
          if (!ms) {
            ok = false;
            break;
          }
          s = std::move(*ms);
        }
        if (!ok || comes_to_touch(before, s.placed_profile())) continue;
        ParametricModel trial = m;
        trial.extrusions[e].sketches[si] = s;
        auto v = FineModelVoxelizer::create(trial, fine);
        if (!v) return v.error().context("hole features");
        const double iou = v->iou();
        if (!(iou > rep.iou_after)) continue;
        rep.changes.push_back("extrusion " + std::to_string(e) + " sketch " + std::to_string(si) + " (" + s.template_name + "): " +
                              std::to_string(mine.size()) + " hole(s) of " + missing[mine[0]].source + " merged in (diameter " +
                              format_sig(2 * missing[mine[0]].radius, 4) + " voxels" + (mine.size() > 1 ? " and others" : "") +
                              "): fine IoU " + format_sig(rep.iou_after, 6) + " -> " + format_sig(iou, 6));
        x.sketches[si] = std::move(s);  // in place: `x` refers into m.extrusions
        rep.iou_after = iou;
        rep.holes += int(mine.size());
        rep.merged += int(mine.size());
        for (size_t i : mine) merged[i] = true;
      }
    }
    std::vector<Hole> rest;
    for (size_t i = 0; i < missing.size(); ++i)
      if (!merged[i]) rest.push_back(missing[i]);
    missing = std::move(rest);
  }

  // One cut per axis and extent, the largest groups first; each kept when the fine IoU rises.
  std::vector<std::vector<Hole>> groups;
  const double same = 1e-4;
  for (const Hole& hole : missing) {
    auto g = std::find_if(groups.begin(), groups.end(), [&](const std::vector<Hole>& k) {
      return k[0].axis == hole.axis && std::abs(k[0].lo - hole.lo) < same && std::abs(k[0].hi - hole.hi) < same;
    });
    if (g == groups.end())
      groups.push_back({hole});
    else
      g->push_back(hole);
  }
  std::stable_sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  for (const std::vector<Hole>& g : groups) {
    ModelExtrusion x;
    x.axis = g[0].axis;
    x.op = BoolOp::Cut;
    x.start = g[0].lo;
    x.end = g[0].hi;
    for (const Hole& hole : g) {
      auto sk = circle_sketch(hole.centre, hole.radius);
      if (!sk) return sk.error().context("hole features");
      x.sketches.push_back(std::move(*sk));
    }
    ParametricModel trial = m;
    trial.extrusions.push_back(x);
    auto v = FineModelVoxelizer::create(trial, fine);
    if (!v) return v.error().context("hole features");
    const double iou = v->iou();
    if (!(iou > rep.iou_after)) continue;
    rep.changes.push_back("extrusion " + std::to_string(m.extrusions.size()) + ": " + std::to_string(g.size()) + " hole(s) of " +
                          g[0].source + " cut along " + axis_name(x.axis) + " from " + format_sig(x.start, 4) + " to " +
                          format_sig(x.end, 4) + " (diameter " + format_sig(2 * g[0].radius, 4) + " voxels" +
                          (g.size() > 1 ? " and others" : "") + "): fine IoU " + format_sig(rep.iou_after, 6) + " -> " +
                          format_sig(iou, 6));
    m = std::move(trial);
    rep.iou_after = iou;
    rep.holes += int(g.size());
    ++rep.features;
  }
  return rep;
}

}  // namespace prismcad
