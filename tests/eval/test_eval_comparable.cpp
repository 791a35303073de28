// The metrics the field compares with (core/eval): CD as CAD-Recode defines it (point_chamfer_distance)
// on shapes with known answers; the JSONL fields exact_iou, cd and failure, and lines of older files;
// the IR and failure-cause tables (rounded away apart from genuine failures, exact IoU with failures
// as 0, "no solid ground truth"); the loader's messages for a part that vanishes at voxelization and
// for one the rounding removes; content-based labels of DeepCAD files that fail to load; the ground
// truth kept in the source's frame with the map from the canonical frame.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "core/common/atomic_file.h"
#include "core/eval/eval_inputs.h"
#include "core/eval/eval_record.h"
#include "core/eval/metrics.h"
#include "core/eval/summary_table.h"
#include "tests/eval/deepcad_json_fixture.h"
#include "tests/eval/eval_test_util.h"

namespace fs = std::filesystem;

namespace prismcad {
namespace {

std::string temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("pc_evalcmp_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

TriMesh scaled(TriMesh m, double s, const Vec3d& t = {0, 0, 0}) {
  for (Vec3d& v : m.vertices) v = v * s + t;
  return m;
}

// --- CD ---------------------------------------------------------------------------------------------

TEST(PointChamfer, NearestNeighbourOfASetInItselfIsZero) {
  const std::vector<Vec3d> p = sample_surface(test::box_mesh({0, 0, 0}, {1, 2, 3}), 500, 7);
  EXPECT_EQ(mean_squared_nearest(p, p), 0.0);
  const std::vector<Vec3d> one{{0, 0, 0}}, two{{3, 4, 0}, {6, 8, 0}};
  EXPECT_DOUBLE_EQ(mean_squared_nearest(one, two), 25.0);
  EXPECT_DOUBLE_EQ(mean_squared_nearest(two, one), (25.0 + 100.0) / 2);
}

TEST(PointChamfer, IdenticalShapesGiveOnlyTheSamplingFloor) {
  const TriMesh b = test::box_mesh({0, 0, 0}, {10, 10, 10});
  auto r = point_chamfer_distance(b, b);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->extent, 10.0);
  // Two independent 8,192-point samplings of the unit cube's surface (area 6): nearest neighbours are
  // about sqrt(6 / 8192) / 2 apart, so each direction is a few 1e-4 and nothing like a real deviation.
  EXPECT_GT(r->cd, 0.0);
  EXPECT_LT(r->cd, 1e-3);
  EXPECT_NEAR(r->a_to_b, r->b_to_a, 1e-4);
}

TEST(PointChamfer, TranslatedBoxGivesTheDistanceItPredicts) {
  // The ground truth is the 10 mm cube; the result the same moved 1 mm in x (0.1 after normalising by
  // the 10 mm extent). For dense samples each point's squared distance to the other surface is t² on
  // the face that moved out, at most t² on the face that moved in, (x - 1)² over the strips of the four
  // side faces that stick out, 0 elsewhere: per direction (2 t² + 4 t³ / 3) / 6 at most and t² / 6 at
  // least (the outer face alone). Nearest sample points are never closer than the surface.
  const double t = 0.1;
  const TriMesh gt = test::box_mesh({0, 0, 0}, {10, 10, 10}), moved = test::box_mesh({1, 0, 0}, {11, 10, 10});
  auto r = point_chamfer_distance(moved, gt);
  ASSERT_TRUE(r) << r.error().message;
  const double upper = 2 * (2 * t * t + 4 * t * t * t / 3) / 6, lower = 2 * t * t / 6;
  EXPECT_GT(r->cd, 0.95 * lower);
  EXPECT_LT(r->cd, upper + 1e-3);  // + the sampling floor of the test above
  EXPECT_GT(r->cd, 10 * point_chamfer_distance(gt, gt)->cd);
  // Normalised by the ground truth: the same pair at another scale and place gives the same CD.
  auto big = point_chamfer_distance(scaled(moved, 7.5, {100, -40, 3}), scaled(gt, 7.5, {100, -40, 3}));
  ASSERT_TRUE(big);
  EXPECT_NEAR(big->cd, r->cd, 1e-9);
  // Deterministic for a seed.
  EXPECT_EQ(point_chamfer_distance(moved, gt)->cd, r->cd);
}

TEST(PointChamfer, EmptyOrFlatMeshesAreErrors) {
  EXPECT_FALSE(point_chamfer_distance(TriMesh{}, test::box_mesh({0, 0, 0}, {1, 1, 1})));
  EXPECT_FALSE(point_chamfer_distance(test::box_mesh({0, 0, 0}, {1, 1, 1}), TriMesh{}));
}

// --- records ---------------------------------------------------------------------------------------------

TEST(ComparableRecords, NewFieldsRoundTripAndOldLinesStillLoad) {
  EvalRecord r;
  r.input = "a.json";
  r.round = 1.6;
  r.source = "deepcad";
  r.valid = true;
  r.ground_truth = "solid";
  r.exact_iou = 0.8125;
  r.cd = 0.00042;
  r.cd_reference = "solid";
  auto back = record_from_json_line(record_to_json_line(r));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->exact_iou, r.exact_iou);
  EXPECT_EQ(back->cd, r.cd);
  EXPECT_EQ(back->cd_reference, "solid");
  EXPECT_EQ(back->ground_truth, "solid");
  EXPECT_EQ(failure_cause(*back), "");

  EvalRecord f;
  f.input = "b.json";
  f.stage = "input";
  f.error = "b.json: rounding by 3.7 voxels leaves nothing inside (the part is thinner than twice the radius)";
  f.failure = "rounded_away";
  auto fb = record_from_json_line(record_to_json_line(f));
  ASSERT_TRUE(fb);
  EXPECT_EQ(fb->failure, "rounded_away");
  EXPECT_FALSE(fb->exact_iou);

  // A line written before these fields existed: no exact_iou, cd or failure; the cause is derived.
  const char* old_lines[][2] = {
      {R"J({"input":"x.json","round":3.7,"source":"deepcad","valid":false,"stage":"input","error":"x.json: rounding by 3.7 voxels leaves nothing inside (the part is thinner than twice the radius)"})J", "rounded_away"},
      {R"J({"input":"x.json","round":0,"source":"deepcad","valid":false,"stage":"input","error":"x.json: rounding by 0 voxels leaves nothing inside (the part is thinner than twice the radius)"})J", "voxelization"},
      {R"J({"input":"y.json","round":0,"source":"json","valid":false,"stage":"input","error":"y.json: not JSON: parse error"})J", "load"},
      {R"J({"input":"z","round":0,"source":"synthetic","valid":false,"stage":"reconstruct","error":"no valid solid: no pair decodes a loop in every extrusion"})J", "network"},
      {R"J({"input":"z","round":1,"source":"synthetic","valid":false,"stage":"reconstruct","error":"no valid solid: pair A/o0: booleans: extrusion 1 (cut): BRepAlgoAPI_Cut failed"})J", "cad"},
      {R"J({"input":"z","round":2,"source":"synthetic","valid":false,"stage":"internal","error":"z: bad_alloc"})J", "internal"},
      {R"J({"input":"z","round":3,"source":"synthetic","valid":true,"cad_iou":0.9})J", ""}};
  for (const auto& [line, cause] : old_lines) {
    auto o = record_from_json_line(line);
    ASSERT_TRUE(o) << line;
    EXPECT_FALSE(o->exact_iou) << line;
    EXPECT_FALSE(o->cd) << line;
    EXPECT_EQ(failure_cause(*o), cause) << line;
  }
}

// --- tables ----------------------------------------------------------------------------------------------

EvalRecord line(const std::string& input, double round, const std::string& source, bool valid,
                std::optional<double> exact, const std::string& failure = "") {
  EvalRecord r;
  r.input = input;
  r.round = round;
  r.source = source;
  r.ground_truth = ground_truth_of_source(source);
  r.valid = valid;
  r.exact_iou = exact;
  if (valid) {
    r.cad_iou = exact ? *exact + 0.05 : 0.9;
    r.cd = 0.002;
    r.cd_reference = r.ground_truth == "solid" ? "solid" : "marching_cubes";
  } else {
    r.failure = failure;
    r.stage = failure == "load" || failure == "rounded_away" || failure == "voxelization" ? "input" : "reconstruct";
    r.error = "failed: " + failure;
  }
  return r;
}

TEST(ComparableTables, InvalidRatioCountsEveryFailureAndRoundedAwayHasItsOwnColumn) {
  const std::vector<EvalRecord> rs = {
      line("a.json", 0, "deepcad", true, 0.9),
      line("b.json", 0, "deepcad", true, 0.5),
      line("c.json", 0, "deepcad", false, std::nullopt, "load"),
      line("d.json", 0, "deepcad", false, std::nullopt, "voxelization"),
      line("a.json", 3.7, "deepcad", false, std::nullopt, "rounded_away"),
      line("b.json", 3.7, "deepcad", false, std::nullopt, "network"),
      line("e.json", 3.7, "deepcad", true, 0.7),
      line("f.json", 3.7, "json", false, std::nullopt, "load"),
  };
  const std::string t = summary_markdown(rs);
  // all: 8 lines, 3 valid: IR 5/8; without the rounded-away line 4/7. Exact IoU over valid: 0.9, 0.5,
  // 0.7 (mean 0.700, median 0.700); with the 5 failures as 0: 2.1 / 8.
  EXPECT_NE(t.find("| all | 8 | 3 | 62.5% | 57.1% | 0.700 ± 0.200 | 0.700 | 0.263 ± "), std::string::npos) << t;
  EXPECT_NE(t.find("| round 0 | 4 | 2 | 50.0% | 50.0% | 0.700 ± 0.283 | 0.700 | 0.350 ± "), std::string::npos) << t;
  EXPECT_NE(t.find("| round 3.7 | 4 | 1 | 75.0% | 66.7% | 0.700 ± 0.000 | 0.700 | 0.175 ± "), std::string::npos) << t;
  // CD x 10³ of the valid lines, and what it was measured against.
  EXPECT_NE(t.find("| 2.000 | 2.000 | solid |"), std::string::npos) << t;
  // Causes: load 2 (one a DeepCAD file labelled "json"), vanishes 1, rounded away 1, network 1.
  EXPECT_NE(t.find("| all | 5 | 2 | 1 | 1 | 1 | 0 | 0 | 0 | 0 | 0 | 0 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| round 3.7 | 3 | 1 | 0 | 1 | 1 | 0 | 0 | 0 | 0 | 0 | 0 |"), std::string::npos) << t;
  // The shard-merge property: the text depends on the lines as a set.
  std::vector<EvalRecord> reversed(rs.rbegin(), rs.rend());
  EXPECT_EQ(summary_markdown(reversed), t);
}

TEST(ComparableTables, GridInputsSayThereIsNoSolidGroundTruth) {
  const std::vector<EvalRecord> rs = {line("s1", 0, "synthetic", true, std::nullopt),
                                      line("s2", 0, "synthetic", false, std::nullopt, "cad")};
  const std::string t = summary_markdown(rs);
  EXPECT_NE(t.find("| all | 2 | 1 | 50.0% | 50.0% | no solid ground truth | no solid ground truth | no solid ground truth | "
                   "2.000 | 2.000 | marching cubes of the target |"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("| all | 1 | 0 | 0 | 0 | 0 | 0 | 1 | 0 | 0 | 0 | 0 |"), std::string::npos) << t;
}

// --- loading ---------------------------------------------------------------------------------------------

TEST(ComparableInputs, ThinPartRunsWithItsFineInputAndIsRoundedAwayAtARadius) {
  // tests/data/cad_json/deepcad_thin_plate.json: 60 x 40 mm, 0.6 mm (0.6 voxels) thick, a round hole.
  const std::string plate = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/cad_json/deepcad_thin_plate.json";
  auto in = load_eval_input({plate, 0, true});
  ASSERT_TRUE(in) << in.error().message;
  EXPECT_TRUE(in->thin);
  ASSERT_TRUE(in->fine);
  EXPECT_EQ(in->fine->n, 256);
  EXPECT_EQ(in->ground_truth, "solid");
  long inside = 0;
  for (uint8_t v : in->target.values()) inside += v;
  EXPECT_GT(inside, 50L * 30);  // the plate less its hole, at least a voxel thick
  // The fine input holds the plate's volume: (60 x 40 - pi 8²) x 0.6 mm³ in canonical voxels (1 mm).
  const double s = in->to_source.scale, cell = in->fine->cell();
  const double volume = double(in->fine->count()) * cell * cell * cell * s * s * s;
  EXPECT_NEAR(volume, (2400 - 3.14159265 * 64) * 0.6, 0.25 * 1320);  // 2 or 3 cells of 0.25 voxel for 0.6
  bool said = false;
  for (const auto& w : in->warnings) said = said || w.find("thin part") != std::string::npos;
  EXPECT_TRUE(said);
  // At a radius the input is the paper's rounded 64³ grid: the plate is rounded away, not a failure.
  auto rounded = load_eval_input({plate, 1.6, true});
  ASSERT_FALSE(rounded);
  EXPECT_EQ(load_failure_cause(rounded.error().message), "rounded_away") << rounded.error().message;
  EXPECT_NE(rounded.error().message.find("thinner than a voxel"), std::string::npos) << rounded.error().message;
  // Without a fine input it vanishes at voxelization, as before.
  EvalInputOptions no_fine;
  no_fine.fine_resolution = 0;
  auto before = load_eval_input({plate, 0, true}, no_fine);
  ASSERT_FALSE(before);
  EXPECT_EQ(load_failure_cause(before.error().message), "voxelization");
  // A part that is not thin keeps its grid, with the fine input beside it; at a radius the fine input
  // is the trilinear inside of the rounded grid.
  const std::string lug = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/cad_json/deepcad_lug.json";
  auto a = load_eval_input({lug, 0, true}), b = load_eval_input({lug, 0, true}, no_fine);
  ASSERT_TRUE(a && b);
  EXPECT_FALSE(a->thin);
  ASSERT_TRUE(a->fine);
  EXPECT_FALSE(b->fine);
  EXPECT_EQ(a->input_sdf.values(), b->input_sdf.values());
  auto r = load_eval_input({lug, 1.6, true});
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_TRUE(r->fine);
  auto expected = fine_from_sdf(r->input_sdf, 256);
  ASSERT_TRUE(expected);
  EXPECT_EQ(r->fine->bits, expected->bits);
}

TEST(ComparableInputs, VanishingAtVoxelizationIsNotCalledRounding) {
  const std::string d = temp_dir("thin");
  // A 23 mm disc 0.05 mm thick: a voxel of the 64³ frame is 23 / 60 mm, so nothing of it is inside.
  // Without a fine input (as before it) that is the part vanishing at voxelization, at every radius.
  ASSERT_TRUE(write_file_atomic(d + "/thin.json", test::deepcad_cylinder_json(0.0115, 0.00005)));
  EvalInputOptions no_fine;
  no_fine.fine_resolution = 0;
  for (double r : {0.0, 1.6}) {
    auto thin = load_eval_input({d + "/thin.json", r, true}, no_fine);
    ASSERT_FALSE(thin);
    EXPECT_NE(thin.error().message.find("thinner than a voxel at 64³"), std::string::npos) << thin.error().message;
    EXPECT_EQ(thin.error().message.find("rounding by"), std::string::npos) << thin.error().message;
    EXPECT_EQ(load_failure_cause(thin.error().message), "voxelization");
  }
  // A 23 mm disc 2 mm thick (about 5 voxels): it voxelizes, and rounding by 3.7 voxels removes it.
  ASSERT_TRUE(write_file_atomic(d + "/plate.json", test::deepcad_cylinder_json(0.0115, 0.002)));
  auto plate = load_eval_input({d + "/plate.json", 0, true});
  ASSERT_TRUE(plate) << plate.error().message;
  auto gone = load_eval_input({d + "/plate.json", 3.7, true});
  ASSERT_FALSE(gone);
  EXPECT_NE(gone.error().message.find("rounding by 3.7 voxels leaves nothing inside"), std::string::npos) << gone.error().message;
  EXPECT_EQ(load_failure_cause(gone.error().message), "rounded_away");
  EXPECT_EQ(load_failure_cause("x.npy: truncated data"), "load");
  // Its ground truth is still known without building it: one extrusion on an axis-aligned plane.
  std::optional<int> ext;
  std::optional<bool> aligned;
  ASSERT_TRUE(cad_json_ground_truth(d + "/plate.json", &ext, &aligned));
  EXPECT_EQ(ext, 1);
  EXPECT_EQ(aligned, true);
  ASSERT_TRUE(write_file_atomic(d + "/other.json", R"({"parts": []})"));
  EXPECT_FALSE(cad_json_ground_truth(d + "/other.json", &ext, &aligned));
  fs::remove_all(d);
}

TEST(ComparableInputs, FailedCadJsonIsLabelledFromItsContent) {
  const std::string d = temp_dir("label");
  ASSERT_TRUE(write_file_atomic(d + "/cut.json", test::deepcad_cylinder_json(0.0115, 0.025, true)));
  ASSERT_FALSE(load_eval_input({d + "/cut.json", 0, true}));  // the cut leaves no solid
  EXPECT_EQ(input_source_guess(d + "/cut.json"), "deepcad");
  ASSERT_TRUE(write_file_atomic(d + "/fusion.json", R"({"timeline": [], "entities": {}, "sequence": []})"));
  EXPECT_EQ(input_source_guess(d + "/fusion.json"), "fusion");
  ASSERT_TRUE(write_file_atomic(d + "/broken.json", R"({"entities": {}, "sequence": [ {"index": 0, )"));  // cut off
  EXPECT_EQ(input_source_guess(d + "/broken.json"), "deepcad");
  ASSERT_TRUE(write_file_atomic(d + "/other.json", R"({"parts": []})"));
  EXPECT_EQ(input_source_guess(d + "/other.json"), "json");
  EXPECT_EQ(ground_truth_of_source("deepcad"), "solid");
  EXPECT_EQ(ground_truth_of_source("voxel"), "grid");
  fs::remove_all(d);
}

TEST(ComparableInputs, GroundTruthSolidStaysInTheSourceFrameWithTheMapFromTheCanonicalFrame) {
  const std::string d = temp_dir("frame");
  ASSERT_TRUE(write_file_atomic(d + "/cyl.json", test::deepcad_cylinder_json(0.0115, 0.025)));
  auto in = load_eval_input({d + "/cyl.json", 0, true});
  ASSERT_TRUE(in) << in.error().message;
  EXPECT_EQ(in->ground_truth, "solid");
  ASSERT_FALSE(in->gt_solid.empty());
  // Millimetres: a cylinder of radius 11.5 and height 25.
  EXPECT_NEAR(in->gt_solid.volume(), M_PI * 11.5 * 11.5 * 25, 1e-6 * in->gt_solid.volume());
  // The ground truth's surface taken to the canonical frame voxelizes onto the target.
  TriMesh canonical = in->gt_surface;
  const CanonicalTransform back = in->to_source.inverse();
  for (Vec3d& v : canonical.vertices) v = back.to_world(v);
  auto occ = mesh_occupancy(canonical, frame_of(in->target));
  ASSERT_TRUE(occ) << occ.error().message;
  auto iou = voxel_iou(*occ, in->target);
  ASSERT_TRUE(iou);
  EXPECT_GT(*iou, 0.999);
  // Grids have no solid and the identity map.
  test::write_box_sample(d + "/s");
  auto s = load_eval_input({d + "/s", 0, false});
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->ground_truth, "grid");
  EXPECT_TRUE(s->gt_solid.empty());
  EXPECT_EQ(s->to_source.scale, 1.0);
  fs::remove_all(d);
}

TEST(ComparableInputs, StepSolidIsTheGroundTruthInTheStepFrame) {
  const std::string file = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/step/plate_holes.step";
  auto in = load_eval_input({file, 0, true});
  ASSERT_TRUE(in) << in.error().message;
  EXPECT_EQ(in->ground_truth, "solid");
  ASSERT_FALSE(in->gt_solid.empty());
  EXPECT_GT(in->gt_solid.volume(), 0);
  TriMesh canonical = in->gt_surface;
  const CanonicalTransform back = in->to_source.inverse();
  for (Vec3d& v : canonical.vertices) v = back.to_world(v);
  auto occ = mesh_occupancy(canonical, frame_of(in->target));
  ASSERT_TRUE(occ) << occ.error().message;
  auto iou = voxel_iou(*occ, in->target);
  ASSERT_TRUE(iou);
  EXPECT_GT(*iou, 0.99);
}

}  // namespace
}  // namespace prismcad
