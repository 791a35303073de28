// Scoring a reconstruction (core/eval/eval_job.h): a solid in the target's frame scores IoU ~1 and
// Chamfer ~0 against its own voxelization; the same solid against a shifted target scores what the
// shift predicts; a result without a valid solid is recorded as such.
#include <gtest/gtest.h>

#include "core/cad/cad_export.h"
#include "core/cad/cad_solid.h"
#include "core/eval/eval_job.h"
#include "core/voxel/occupancy.h"
#include "tests/model/model_fixtures.h"

namespace prismcad {
namespace {

// The target of a solid: its tessellation voxelized on the 64³ voxel-unit grid, shifted by `dx` voxels.
EvalInput target_of(const CadSolid& solid, int dx) {
  auto mesh = tessellate(solid);
  EXPECT_TRUE(mesh);
  for (Vec3d& v : mesh->vertices) v.x += dx;
  VoxelFrame f;
  auto v = voxelize(*mesh, f);
  EXPECT_TRUE(v) << v.error().message;
  EvalInput in;
  in.source = "test";
  in.target_sdf = v->sdf;
  in.input_sdf = v->sdf;
  in.target = occupancy_from_sdf(v->sdf);
  return in;
}

TEST(ScoreReconstruction, SolidInTheTargetFrameScoresOne) {
  auto solid = build_solid(fixtures::plate_with_hole());
  ASSERT_TRUE(solid) << solid.error().message;
  ReconstructResult r;
  r.solid = *solid;
  r.valid = true;
  EvalRecord rec;
  score_reconstruction(r, target_of(*solid, 0), EvalJobOptions{}, rec);
  EXPECT_TRUE(rec.valid);
  EXPECT_TRUE(rec.error.empty()) << rec.error;
  ASSERT_TRUE(rec.cad_iou);
  EXPECT_DOUBLE_EQ(*rec.cad_iou, 1.0);
  ASSERT_TRUE(rec.chamfer);
  EXPECT_LT(*rec.chamfer, 0.005);  // the target's surface is marching cubes of a 64³ grid
  EXPECT_FALSE(rec.voxel_iou);     // no ranked pair in this result
}

TEST(ScoreReconstruction, ShiftedTargetLowersIouAndRaisesChamfer) {
  auto solid = build_solid(fixtures::plate_with_hole());
  ASSERT_TRUE(solid);
  ReconstructResult r;
  r.solid = *solid;
  r.valid = true;
  EvalRecord same, shifted;
  const EvalInput t0 = target_of(*solid, 0), t4 = target_of(*solid, 4);
  score_reconstruction(r, t0, EvalJobOptions{}, same);
  score_reconstruction(r, t4, EvalJobOptions{}, shifted);
  ASSERT_TRUE(shifted.cad_iou && shifted.chamfer);
  // The solid is voxelized at the target's voxel centres, so its IoU is that of the two targets.
  auto want = voxel_iou(t0.target, t4.target);
  ASSERT_TRUE(want);
  EXPECT_LT(*want, 0.9);
  EXPECT_DOUBLE_EQ(*shifted.cad_iou, *want);
  EXPECT_GT(*shifted.chamfer, *same.chamfer + 0.005);
}

TEST(ScoreReconstruction, NoValidSolidIsRecordedWithTheLastRepair) {
  ReconstructResult r;
  r.valid = false;
  r.repairs = {"pair A/o0: extrusion 0 decodes no loop"};
  Grid3f g(64, 64, 64, 1.0f);
  EvalInput in;
  in.target_sdf = g;
  in.target = occupancy_from_sdf(g);
  EvalRecord rec;
  score_reconstruction(r, in, EvalJobOptions{}, rec);
  EXPECT_FALSE(rec.valid);
  EXPECT_EQ(rec.stage, "reconstruct");
  EXPECT_EQ(rec.error, "no valid solid: pair A/o0: extrusion 0 decodes no loop");
  EXPECT_FALSE(rec.cad_iou);
}

}  // namespace
}  // namespace prismcad
