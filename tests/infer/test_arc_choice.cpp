// The loop choice between a free-form outline with arcs and the straight one (core/infer/intent.cpp
// choose_by_boundary, LoopCandidate::needs_surface): an outline with arcs that traces the loop's mask
// worse than the straight outline stays only where the input's surface says its arcs follow it.
#include <gtest/gtest.h>

#include <cmath>

#include "core/infer/polygon_sketch.h"
#include "core/infer/reconstruct_stages.h"
#include "core/sketch/geometry.h"
#include "core/sketch/rasterize.h"

namespace prismcad {
namespace {

// A cam: the hull of a disc of radius 8 about (22, 32) and one of radius 4 about (38, 32), voxels;
// with `notch`, a 3 x 3 square cut from the middle of its upper edge.
std::vector<Vec2d> cam(bool notch) {
  const Vec2d c1{22, 32}, c2{38, 32};
  const double r1 = 8, r2 = 4, beta = std::acos((r1 - r2) / 16.0);
  std::vector<Vec2d> c;
  for (int k = 0; k <= 96; ++k) {
    const double a = beta + (2 * M_PI - 2 * beta) * k / 96.0;
    c.push_back(c1 + Vec2d{r1 * std::cos(a), r1 * std::sin(a)});
  }
  for (int k = 0; k <= 48; ++k) {
    const double a = -beta + 2 * beta * k / 48.0;
    c.push_back(c2 + Vec2d{r2 * std::cos(a), r2 * std::sin(a)});
  }
  if (notch) {  // the upper edge runs from the small disc's tangent point back to the big one's
    const Vec2d a = c2 + Vec2d{r2 * std::cos(beta), r2 * std::sin(beta)}, b = c1 + Vec2d{r1 * std::cos(beta), r1 * std::sin(beta)};
    const Vec2d d = (b - a) / norm(b - a), in{d.y, -d.x};  // inward: to the right of the travel
    const Vec2d m = (a + b) * 0.5;
    for (const Vec2d& q : {m - d * 1.5, m - d * 1.5 + in * 3.0, m + d * 1.5 + in * 3.0, m + d * 1.5}) c.push_back(q);
  }
  return c;
}

Profile outline_profile(const std::vector<Vec2d>& c) {
  Profile p;
  Loop2 loop;
  for (size_t i = 0; i < c.size(); ++i) loop.push_back(Curve2::line(c[i], c[(i + 1) % c.size()]));
  p.loops.push_back(loop);
  return p;
}

// 128² query pixels of half a voxel over [0, 64]², as a ProfileLoop's frame.
RasterFrame query_frame() {
  RasterFrame f;
  f.offset = {0, 0};
  f.scale = 0.5;
  return f;
}

// The input's field (loop_choice.h): the signed distance of the outline at the 64² column centres.
Grid2f field_of(const std::vector<Vec2d>& c) {
  RasterFrame f;
  f.offset = {0, 0};
  f.scale = 1.0;
  RasterOptions ro;
  ro.size = 64;
  return rasterize_sdf(outline_profile(c), f, ro);
}

LoopCandidate polygon_candidate(const std::vector<Vec2d>& traced, bool arcs, const Grid2u8& mask) {
  PolygonSketchOptions po;
  po.arcs = arcs;
  std::vector<std::pair<std::string, double>> values;
  auto s = polygon_sketch(rasterize_sdf(outline_profile(traced), query_frame()), query_frame(), po, &values);
  EXPECT_TRUE(s) << s.error().message;
  LoopCandidate c;
  if (!s) return c;
  c.template_name = polygon_template_name();
  c.fitted = true;
  c.sketch.template_name = c.template_name;
  c.sketch.parameters = values;
  c.sketch.sketch = *s;
  auto prof = sketch_profile(*s);
  EXPECT_TRUE(prof);
  if (prof) c.sketch.profile = *prof;
  c.fitted_iou = c.pose_iou = c.sketch.fitted_iou = mask_iou(rasterize_mask(c.sketch.profile, query_frame()), mask);
  c.score = c.fitted_iou;
  return c;
}

// The loop of `truth` with a straight polygon traced from it and a polygon with arcs traced from
// `arcs_from`, the arcs marked as tracing the mask worse than the polygon_arc_max_loss allows.
LoopResult two_polygons(const std::vector<Vec2d>& truth, const std::vector<Vec2d>& arcs_from) {
  const Grid2u8 mask = rasterize_mask(outline_profile(truth), query_frame());
  LoopResult lr;
  lr.candidates.push_back(polygon_candidate(truth, false, mask));
  lr.candidates.push_back(polygon_candidate(arcs_from, true, mask));
  EXPECT_FALSE(lr.candidates[1].sketch.sketch.arcs.empty());
  lr.candidates[1].needs_surface = true;
  return lr;
}

TEST(ArcChoice, ArcsTheSurfaceFollowsWinOverTheStraightOutline) {
  LoopResult lr = two_polygons(cam(false), cam(false));
  reconstruct_stages::choose_by_boundary(lr, field_of(cam(false)), LoopChoiceOptions{});
  ASSERT_EQ(lr.candidates.size(), 2u);
  EXPECT_EQ(lr.candidates[0].sketch.sketch.arcs.size(), 2u);  // the cam's two arcs, fewer dimensions
  EXPECT_LT(lr.candidates[0].boundary_rms, 0.15);
}

TEST(ArcChoice, ArcsAcrossABendTheyDoNotFollowAreDropped) {
  // The part has a notch in the cam's edge: the straight outline follows it, the arcs (traced without
  // it) cut across it, and their fewer dimensions must not win.
  LoopResult lr = two_polygons(cam(true), cam(false));
  reconstruct_stages::choose_by_boundary(lr, field_of(cam(true)), LoopChoiceOptions{});
  ASSERT_EQ(lr.candidates.size(), 1u);
  EXPECT_TRUE(lr.candidates[0].sketch.sketch.arcs.empty());
}

TEST(ArcChoice, WhereTheSurfaceDoesNotShowTheLoopTheArcsAreDropped) {
  // A field far from every boundary (the loop lies where another extrusion covers it): the surface
  // cannot judge, so the mask's pixels do, and the arcs traced it worse.
  LoopResult lr = two_polygons(cam(false), cam(false));
  Grid2f far(64, 64, 5.0f);
  reconstruct_stages::choose_by_boundary(lr, far, LoopChoiceOptions{});
  ASSERT_EQ(lr.candidates.size(), 1u);
  EXPECT_TRUE(lr.candidates[0].sketch.sketch.arcs.empty());
}

TEST(ArcChoice, ArcsThatTraceTheMaskWellNeedNoSurface) {
  // Not marked needs_surface: the arcs compete as any candidate does, also where the surface is far.
  LoopResult lr = two_polygons(cam(false), cam(false));
  lr.candidates[1].needs_surface = false;
  Grid2f far(64, 64, 5.0f);
  reconstruct_stages::choose_by_boundary(lr, far, LoopChoiceOptions{});
  EXPECT_EQ(lr.candidates.size(), 2u);
}

}  // namespace
}  // namespace prismcad
