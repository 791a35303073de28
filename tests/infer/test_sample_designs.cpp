// The bundled samples (assets/samples, made by prismcad-make-samples) come back as what they are
// designed as when the pairs are ranked by synthesis (core/infer/pair_search.h): the bracket as a
// plate with two round holes and a bored round boss (recipe B, or a recipe that builds the same
// features), the angle as two orthogonal plates with a round hole in each (recipe F, or one that
// builds the same holes: J, an L-shaped base with the holes cut along two axes).
#include <gtest/gtest.h>

#include <cstdio>
#include <set>

#include "core/infer/reconstruct.h"
#include "core/input/load_input.h"

namespace prismcad {
namespace {

std::string asset(const std::string& rel) { return std::string(PRISMCAD_ASSETS_DIR) + "/" + rel; }

const Reconstructor& reconstructor() {
  static const Reconstructor* r = [] {
    auto x = Reconstructor::load({asset("weights/extrusion_net.pt"), asset("weights/profile_ae.pt"),
                                  asset("templates/retrieval_index.bin"), asset("templates")});
    EXPECT_TRUE(x) << (x ? "" : x.error().message);
    return x ? new Reconstructor(*x) : nullptr;
  }();
  return *r;
}

/// The sample as `prismcad reconstruct --rank synthesis` runs it: the network's 64³ grid and the fine
/// input (256³, from the grid's SDF) that load_input makes.
ReconstructResult reconstruct_sample(const std::string& name) {
  auto in = load_input(asset(name));
  EXPECT_TRUE(in && in->canonical && in->fine) << name;
  if (!in || !in->canonical) return {};
  ReconstructOptions opt;
  opt.rank = RankCriterion::Synthesis;
  auto res = reconstructor().run(in->canonical->sdf, in->canonical->transform, opt, nullptr, in->fine);
  EXPECT_TRUE(res) << (res ? "" : res.error().message);
  if (!res) return {};
  std::printf("%s: recipe %c, model IoU %.3f, search %.0f ms, total %.0f ms\n", name.c_str(), recipe_at(res->model.recipe).id,
              res->model_iou, res->timings.search_ms, res->timings.total_ms);
  return *res;
}

bool is_circle(const Loop2& l) { return l.size() == 1 && l[0].kind == CurveKind::Circle; }

/// A round feature of the model: a circle, with the input axis it runs along and what it is.
struct Round {
  int input_axis = 0;
  BoolOp op = BoolOp::New;  ///< the extrusion's Boolean
  bool hole = false;        ///< a hole of its sketch (else the sketch's outer loop)
  double radius = 0;
  Vec2d center{0, 0};
  int extrusion = 0;
};
std::vector<Round> rounds(const ParametricModel& m) {
  std::vector<Round> out;
  for (size_t e = 0; e < m.extrusions.size(); ++e) {
    const ModelExtrusion& x = m.extrusions[e];
    for (const ModelSketch& s : x.sketches) {
      const Profile p = s.placed_profile();
      for (size_t i = 0; i < p.loops.size(); ++i)
        if (is_circle(p.loops[i]))
          out.push_back({m.orientation.src[size_t(int(x.axis))], x.op, i > 0, p.loops[i][0].radius, p.loops[i][0].center, int(e)});
    }
  }
  return out;
}

TEST(SampleDesigns, TheBracketIsAPlateWithTwoRoundHolesAndABoredBoss) {
  const ReconstructResult r = reconstruct_sample("samples/bracket.npy");
  ASSERT_TRUE(r.valid);
  EXPECT_GT(r.model_iou, 0.95);
  const char id = recipe_at(r.model.recipe).id;
  EXPECT_TRUE(id == 'B' || id == 'D' || id == 'H') << "recipe " << id;  // B; D and H build the same boss
  const std::vector<Round> c = rounds(r.model);
  // The plate: the base, with at least two round holes besides the one under the bore.
  int plate_holes = 0;
  for (const Round& x : c) plate_holes += x.extrusion == 0 && x.hole;
  EXPECT_GE(plate_holes, 2);
  // The boss: a joined round outer loop on the plate's axis, bored by a round hole of its own sketch
  // (B, D) or a round cut (H), concentric with it and smaller.
  bool bored_boss = false;
  for (const Round& boss : c) {
    if (boss.op != BoolOp::Join || boss.hole || boss.input_axis != r.model.orientation.src[size_t(int(r.model.extrusions[0].axis))]) continue;
    for (const Round& bore : c) {
      const bool bores = (bore.extrusion == boss.extrusion && bore.hole) || (bore.op == BoolOp::Cut && !bore.hole);
      const double off = std::hypot(bore.center.x - boss.center.x, bore.center.y - boss.center.y);
      bored_boss = bored_boss || (bores && bore.input_axis == boss.input_axis && bore.radius < boss.radius && off < 1.0);
    }
  }
  EXPECT_TRUE(bored_boss);
}

TEST(SampleDesigns, TheAngleIsTwoOrthogonalPlatesWithARoundHoleInEach) {
  const ReconstructResult r = reconstruct_sample("samples/angle.npy");
  ASSERT_TRUE(r.valid);
  EXPECT_GT(r.model_iou, 0.97);
  const char id = recipe_at(r.model.recipe).id;
  EXPECT_TRUE(id == 'F' || id == 'J' || id == 'N') << "recipe " << id;
  // A round hole (a hole of a sketch, or a round cut) along each of two input axes.
  std::set<int> axes;
  for (const Round& x : rounds(r.model))
    if (x.hole || x.op == BoolOp::Cut) axes.insert(x.input_axis);
  EXPECT_EQ(axes.size(), 2u);
  // The fine refinement once put the cut's far edge and the base's face each on the input's zero
  // level set on its own, 0.09 voxel apart: a wall that thin lies between the fine cells' centres, so
  // the fine IoU did not see it, but the 64³ voxel centres did (model IoU 0.998 -> 0.937). The 64³
  // guard (FineRefineOptions::max_iou64_drop) undoes such changes.
  ASSERT_GT(r.refine.fine.n, 0);
  EXPECT_GE(r.refine.fine.iou64_after, r.refine.fine.iou64_before - ReconstructOptions().fine_refine.max_iou64_drop);
}

}  // namespace
}  // namespace prismcad
