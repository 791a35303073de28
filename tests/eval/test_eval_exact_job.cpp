// Scoring against a solid ground truth (core/eval/eval_job.h): the canonical-frame solid moved by the
// input's to_source onto a ground truth kept in another frame scores exact IoU 1 and CD at the
// sampling floor, a wrong map scores less; failures get their cause (network, fit, cad, timeout); and,
// with the shipped assets, a DeepCAD cylinder evaluated end to end gets an exact IoU that agrees with
// its voxel CAD IoU.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "core/cad/cad_export.h"
#include "core/cad/cad_solid.h"
#include "core/common/atomic_file.h"
#include "core/eval/eval_job.h"
#include "core/voxel/occupancy.h"
#include "tests/eval/deepcad_json_fixture.h"
#include "tests/eval/eval_test_util.h"
#include "tests/model/model_fixtures.h"

namespace fs = std::filesystem;

namespace prismcad {
namespace {

const std::string kAssets = std::string(PRISMCAD_ASSETS_DIR) + "/";

bool have_assets() {
  for (const char* f : {"weights/extrusion_net.pt", "weights/profile_ae.pt", "templates/retrieval_index.bin"})
    if (!fs::exists(kAssets + f)) return false;
  return true;
}

// An input whose ground truth is `solid` (canonical voxel units) moved by `t` into a "source" frame.
EvalInput solid_input(const CadSolid& solid, const CanonicalTransform& t) {
  EvalInput in;
  in.source = "deepcad";
  auto mesh = tessellate(solid);
  EXPECT_TRUE(mesh);
  auto v = voxelize(*mesh, VoxelFrame{});
  EXPECT_TRUE(v);
  in.target_sdf = v->sdf;
  in.input_sdf = v->sdf;
  in.target = occupancy_from_sdf(v->sdf);
  auto ref = reference_solid(solid, t);
  EXPECT_TRUE(ref);
  in.gt_solid = *ref;
  in.gt_surface = *mesh;
  for (Vec3d& p : in.gt_surface.vertices) p = t.to_world(p);
  in.ground_truth = "solid";
  in.to_source = t;
  return in;
}

TEST(ExactScore, SolidMovedOntoTheGroundTruthFrameScoresOne) {
  auto solid = build_solid(fixtures::boss_on_base());
  ASSERT_TRUE(solid) << solid.error().message;
  ReconstructResult r;
  r.solid = *solid;
  r.valid = true;
  const CanonicalTransform t{{-12.5, 40.0, 3.0}, 0.6};
  EvalRecord rec;
  score_reconstruction(r, solid_input(*solid, t), EvalJobOptions{}, rec);
  EXPECT_TRUE(rec.error.empty()) << rec.error;
  EXPECT_TRUE(rec.exact_error.empty()) << rec.exact_error;
  ASSERT_TRUE(rec.exact_iou);
  EXPECT_NEAR(*rec.exact_iou, 1.0, 1e-6);
  ASSERT_TRUE(rec.cd);
  EXPECT_LT(*rec.cd, 1e-3);
  EXPECT_EQ(rec.cd_reference, "solid");
  EXPECT_EQ(rec.ground_truth, "solid");
  EXPECT_TRUE(rec.failure.empty());

  // The same ground truth with a map that is off by 5 % in scale: the solid lands beside it.
  EvalInput wrong = solid_input(*solid, t);
  wrong.to_source.scale = 0.63;
  EvalRecord off;
  score_reconstruction(r, wrong, EvalJobOptions{}, off);
  ASSERT_TRUE(off.exact_iou && off.cd);
  EXPECT_LT(*off.exact_iou, 0.95);
  EXPECT_GT(*off.cd, 2 * *rec.cd);
  EXPECT_DOUBLE_EQ(*off.cad_iou, *rec.cad_iou);  // the voxel metric cannot see the frame at all
}

TEST(ExactScore, GridGroundTruthHasNoExactIouAndCdAgainstMarchingCubes) {
  auto solid = build_solid(fixtures::plate_with_hole());
  ASSERT_TRUE(solid);
  EvalInput in = solid_input(*solid, CanonicalTransform{});
  in.source = "voxel";
  in.ground_truth = "grid";
  in.gt_solid = ReferenceSolid();
  in.gt_surface = TriMesh();
  ReconstructResult r;
  r.solid = *solid;
  r.valid = true;
  EvalRecord rec;
  score_reconstruction(r, in, EvalJobOptions{}, rec);
  EXPECT_FALSE(rec.exact_iou);
  EXPECT_TRUE(rec.exact_error.empty());
  ASSERT_TRUE(rec.cd);
  EXPECT_EQ(rec.cd_reference, "marching_cubes");
  EXPECT_EQ(rec.ground_truth, "grid");
}

TEST(ExactScore, FailuresGetTheirCause) {
  Grid3f g(64, 64, 64, 1.0f);
  EvalInput in;
  in.target_sdf = g;
  in.target = occupancy_from_sdf(g);
  auto cause = [&](const ReconstructResult& r) {
    EvalRecord rec;
    score_reconstruction(r, in, EvalJobOptions{}, rec);
    EXPECT_FALSE(rec.valid);
    EXPECT_EQ(failure_cause(rec), rec.failure);
    return rec.failure;
  };
  ReconstructResult none;
  none.repairs = {"pair A/o0: extrusion 0 decodes no loop", "no pair decodes a loop in every extrusion"};
  EXPECT_EQ(cause(none), "network");
  ReconstructResult unfit = none;
  unfit.repairs.insert(unfit.repairs.begin(), "pair B/o1: extrusion 1: no retrieved template fits a loop");
  EXPECT_EQ(cause(unfit), "fit");
  ReconstructResult invalid;
  invalid.model = fixtures::plate_with_hole();
  invalid.repairs = {"pair A/o0: booleans: extrusion 0 (new): BRepAlgoAPI_Fuse failed"};
  EXPECT_EQ(cause(invalid), "cad");
}

TEST(ExactScore, EndToEndDeepCadCylinderAndTimeout) {
  if (!have_assets()) GTEST_SKIP() << "no reconstruction assets";
  auto rec = Reconstructor::load({kAssets + "weights/extrusion_net.pt", kAssets + "weights/profile_ae.pt",
                                  kAssets + "templates/retrieval_index.bin", kAssets + "templates"});
  ASSERT_TRUE(rec) << rec.error().message;
  const fs::path d = fs::temp_directory_path() / ("pc_evalexact_" + std::to_string(::getpid()));
  fs::create_directories(d);
  const std::string file = (d / "cylinder.json").string();
  ASSERT_TRUE(write_file_atomic(file, test::deepcad_cylinder_json(0.0115, 0.025)));
  EvalJobOptions opt;
  const EvalRecord line = evaluate_job(*rec, {file, 0, true}, opt);
  EXPECT_TRUE(line.valid) << line.error;
  ASSERT_TRUE(line.exact_iou) << line.exact_error;
  ASSERT_TRUE(line.cad_iou);
  // A cylinder is one extrusion of a circle: the reconstruction is close, and the exact IoU (mm, the
  // B-rep) and the voxel CAD IoU (64³ centres) tell the same story.
  EXPECT_GT(*line.exact_iou, 0.9);
  EXPECT_NEAR(*line.exact_iou, *line.cad_iou, 0.05);
  ASSERT_TRUE(line.cd);
  EXPECT_LT(*line.cd, 2e-3);
  EXPECT_EQ(line.cd_reference, "solid");

  EvalJobOptions hurry = opt;
  hurry.timeout_s = 1e-4;
  const EvalRecord late = evaluate_job(*rec, {file, 0, true}, hurry);
  EXPECT_FALSE(late.valid);
  EXPECT_EQ(late.stage, "reconstruct");
  EXPECT_EQ(late.failure, "timeout");
  EXPECT_NE(late.error.find("timed out"), std::string::npos) << late.error;

  // A 2 mm plate rounded away at 3.7 voxels: a failure of its own cause that stays in the subset.
  const std::string plate = (d / "plate.json").string();
  ASSERT_TRUE(write_file_atomic(plate, test::deepcad_cylinder_json(0.0115, 0.002)));
  const EvalRecord gone = evaluate_job(*rec, {plate, 3.7, true}, opt);
  EXPECT_FALSE(gone.valid);
  EXPECT_EQ(gone.stage, "input");
  EXPECT_EQ(gone.failure, "rounded_away");
  EXPECT_EQ(gone.source, "deepcad");
  EXPECT_EQ(gone.ground_truth, "solid");
  EXPECT_TRUE(gone.subset);
  EXPECT_EQ(gone.gt_extrusions, 1);
  fs::remove_all(d);
}

}  // namespace
}  // namespace prismcad
