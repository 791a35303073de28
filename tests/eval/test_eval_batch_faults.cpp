// Batch fault injection with inputs whose CAD build fails inside OpenCASCADE (core/eval/eval_inputs.h:
// DeepCAD JSON is built with core/cad/sequence_build.h before anything is voxelized): a cut that
// removes the whole body and an intersect with a disjoint tool (BRepAlgoAPI_Cut / _Common give no
// solid), next to a zero-length extrusion the parser refuses, a good DeepCAD JSON, good synthetic
// samples and the broken files of the CLI test (truncated .npy, NaN grid, empty JSON, STEP without a
// solid). The batch (run_batch with the shipped Reconstructor, as `prismcad eval` runs it) records each
// failure with its reason and processes every good input; a run killed with SIGKILL midway (a child
// process) resumes without redoing or duplicating a line and keeps the finished lines as they were.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "core/common/atomic_file.h"
#include "core/eval/eval_batch.h"
#include "core/eval/eval_inputs.h"
#include "core/eval/eval_job.h"
#include "core/eval/results_file.h"
#include "tests/eval/eval_test_util.h"

namespace prismcad {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kAssets = std::string(PRISMCAD_ASSETS_DIR) + "/";

bool have_assets() {
  for (const char* f : {"weights/extrusion_net.pt", "weights/profile_ae.pt", "templates/retrieval_index.bin"})
    if (!fs::exists(kAssets + f)) return false;
  return true;
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag) {
    path = fs::temp_directory_path() / ("prismcad_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// --- DeepCAD JSON (metres): one sketch on the xy plane with circle profiles, then extrude features ----

json circle_profile(const std::string& curve, double r, double cx) {
  return {{"loops",
           {{{"is_outer", true},
             {"profile_curves",
              {{{"type", "Circle3D"},
                {"curve", curve},
                {"radius", r},
                {"center_point", {{"x", cx}, {"y", 0.0}, {"z", 0.0}}},
                {"normal", {{"x", 0.0}, {"y", 0.0}, {"z", 1.0}}}}}}}}},
          {"properties", json::object()}};
}

json distance(const char* role, double v) {
  return {{"type", "ModelParameter"}, {"role", role}, {"name", "none"}, {"value", v}};
}

json extrude(const std::string& name, const std::string& profile, double d, const std::string& op,
             const std::string& extent = "OneSideFeatureExtentType") {
  return {{"type", "ExtrudeFeature"},
          {"name", name},
          {"profiles", {{{"profile", profile}, {"sketch", "S"}}}},
          {"extent_one", {{"type", "DistanceExtentDefinition"}, {"distance", distance("AlongDistance", d)},
                          {"taper_angle", distance("TaperAngle", 0.0)}}},
          {"extent_two", {{"type", "DistanceExtentDefinition"}, {"distance", distance("AgainstDistance", 0.0)},
                          {"taper_angle", distance("Side2TaperAngle", 0.0)}}},
          {"extent_type", extent},
          {"operation", op},
          {"start_extent", {{"type", "ProfilePlaneStartDefinition"}}}};
}

/// A DeepCAD file: profiles A (r 11.5 mm at the origin), B (r 19 mm, around A) and C (r 10 mm at
/// x = 100 mm, away from A), and the given extrudes in order.
std::string deepcad(const std::vector<std::pair<std::string, json>>& extrudes) {
  json ents;
  ents["S"] = {{"type", "Sketch"},
               {"name", "Sketch 1"},
               {"reference_plane", json::object()},
               {"profiles", {{"A", circle_profile("c1", 0.0115, 0)}, {"B", circle_profile("c2", 0.019, 0)},
                             {"C", circle_profile("c3", 0.01, 0.1)}}},
               {"transform", {{"origin", {{"x", 0.0}, {"y", 0.0}, {"z", 0.0}}},
                              {"x_axis", {{"x", 1.0}, {"y", 0.0}, {"z", 0.0}}},
                              {"y_axis", {{"x", 0.0}, {"y", 1.0}, {"z", 0.0}}},
                              {"z_axis", {{"x", 0.0}, {"y", 0.0}, {"z", 1.0}}}}}};
  json seq = json::array({{{"index", 0}, {"type", "Sketch"}, {"entity", "S"}}});
  for (const auto& [id, e] : extrudes) {
    ents[id] = e;
    seq.push_back({{"index", int(seq.size())}, {"type", "ExtrudeFeature"}, {"entity", id}});
  }
  return json{{"entities", ents}, {"sequence", seq}}.dump();
}

const json kBody = extrude("Cylinder", "A", 0.025, "NewBodyFeatureOperation");

std::string cut_everything_json() {  // a symmetric cut of the wider circle swallows the whole body
  return deepcad({{"E1", kBody}, {"E2", extrude("Cut all", "B", 0.1, "CutFeatureOperation", "SymmetricFeatureExtentType")}});
}
std::string intersect_disjoint_json() {  // the common part of two disjoint cylinders is empty
  return deepcad({{"E1", kBody}, {"E2", extrude("Disjoint", "C", 0.025, "IntersectFeatureOperation")}});
}
std::string zero_length_json() { return deepcad({{"E1", extrude("Flat", "A", 0.0, "NewBodyFeatureOperation")}}); }
std::string good_json() { return deepcad({{"E1", kBody}}); }

void write_text(const fs::path& p, const std::string& text) { ASSERT_TRUE(write_file_atomic(p.string(), text)); }

/// The broken files of the CLI fault-injection test, made from a good sample's input.npy.
void write_broken_files(const fs::path& dir, const fs::path& good_npy) {
  auto bytes = read_file_bytes(good_npy.string());
  ASSERT_TRUE(bytes);
  write_text(dir / "truncated.npy", bytes->substr(0, 5000));
  std::string nan = *bytes;
  const unsigned char qnan[4] = {0x00, 0x00, 0xc0, 0x7f};
  for (int i = 0; i < 4; ++i) nan[nan.size() - 4000 + size_t(i)] = char(qnan[i]);
  write_text(dir / "nan.npy", nan);
  write_text(dir / "empty.json", "");
  write_text(dir / "nosolid.step",
             "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\nFILE_NAME('','',(''),(''),'','','');\n"
             "FILE_SCHEMA(('AUTOMOTIVE_DESIGN'));\nENDSEC;\nDATA;\n#1=CARTESIAN_POINT('',(0.,0.,0.));\nENDSEC;\n"
             "END-ISO-10303-21;\n");
}

EvalJobOptions job_options() {
  EvalJobOptions o;
  o.reconstruct.orientations = OrientationSet::Paper3;  // half the network time of the default; same path
  return o;
}

EvaluatorFactory factory() {
  return []() -> Expected<JobEvaluator> {
    auto r = Reconstructor::load({kAssets + "weights/extrusion_net.pt", kAssets + "weights/profile_ae.pt",
                                  kAssets + "templates/retrieval_index.bin", kAssets + "templates"});
    if (!r) return r.error();
    auto rec = std::make_shared<Reconstructor>(std::move(*r));
    const EvalJobOptions opt = job_options();
    return JobEvaluator([rec, opt](const EvalJob& j) { return evaluate_job(*rec, j, opt); });
  };
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

size_t complete_lines(const std::string& path) {
  auto b = read_file_bytes(path);
  return b ? size_t(std::count(b->begin(), b->end(), '\n')) : 0;
}

}  // namespace

// First in the file: it forks, and the child must not inherit the network's threads from an earlier test
// of this process.
TEST(EvalBooleanFaults, BatchRecordsEachFailureProcessesEveryGoodInputAndResumesAfterAKill) {
  if (!have_assets()) GTEST_SKIP() << "no reconstruction assets";
  TempDir dir("eval_batch_faults");
  const fs::path mix = dir.path / "mix";
  // Good inputs first and last (so the kill lands between them), broken ones in between.
  test::write_box_sample((mix / "a_sample").string(), 0.0);
  test::write_box_sample((mix / "z_sample").string(), 1.5);
  write_text(mix / "good_cylinder.json", good_json());
  write_text(mix / "cut_everything.json", cut_everything_json());
  write_text(mix / "intersect_disjoint.json", intersect_disjoint_json());
  write_text(mix / "zero_length.json", zero_length_json());
  write_broken_files(mix, mix / "a_sample" / "input.npy");
  if (HasFatalFailure()) return;

  auto inputs = expand_inputs({mix.string()});
  ASSERT_TRUE(inputs);
  ASSERT_EQ(inputs->size(), 10u);
  const std::vector<EvalJob> jobs = make_jobs(*inputs, {});
  const std::string results = (dir.path / "results.jsonl").string();

  // A child runs the batch and is killed once it has written a line; it cannot have done them all
  // (each of the three good inputs takes seconds).
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto rep = run_batch(jobs, results, factory());
    ::_exit(rep ? 0 : 3);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  int status = 0;
  bool exited = false;
  while (complete_lines(results) < 1 && std::chrono::steady_clock::now() < deadline) {
    if (::waitpid(child, &status, WNOHANG) == child) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!exited) {
    ::kill(child, SIGKILL);
    ::waitpid(child, &status, 0);
  }
  ASSERT_FALSE(exited) << "the batch child exited on its own, status " << status;
  ASSERT_TRUE(WIFSIGNALED(status)) << "the child finished before it was killed";
  const size_t before = complete_lines(results);
  ASSERT_GE(before, 1u);
  ASSERT_LT(before, jobs.size());
  std::printf("killed after %zu of %zu lines\n", before, jobs.size());
  std::vector<std::string> kept = lines_of(results);
  kept.resize(before);
  {  // as if the kill had come in the middle of a line
    std::ofstream out(results, std::ios::app);
    out << "{\"input\":\"" << (mix / "z_sample").string() << "\",\"rou";
  }

  auto rep = run_batch(jobs, results, factory());
  ASSERT_TRUE(rep) << rep.error().message;
  EXPECT_TRUE(rep->dropped_partial_line);
  EXPECT_EQ(rep->skipped, before);
  EXPECT_EQ(rep->evaluated, jobs.size() - before);
  EXPECT_FALSE(rep->cancelled);

  const std::vector<std::string> after = lines_of(results);
  ASSERT_EQ(after.size(), jobs.size()) << "one line per input";
  for (size_t i = 0; i < before; ++i) EXPECT_EQ(after[i], kept[i]) << "finished line " << i << " changed";
  auto file = read_results(results);
  ASSERT_TRUE(file);
  EXPECT_FALSE(file->partial_tail);
  EXPECT_EQ(file->malformed_lines, 0u);
  std::map<std::string, EvalRecord> by_name;
  for (const EvalRecord& r : file->records) {
    EXPECT_TRUE(by_name.emplace(fs::path(r.input).filename().string(), r).second) << "duplicate line for " << r.input;
  }
  ASSERT_EQ(by_name.size(), jobs.size());

  // Every good input was reconstructed and scored (a valid solid or not, never an input failure).
  for (const char* good : {"a_sample", "z_sample", "good_cylinder.json"}) {
    const EvalRecord& r = by_name.at(good);
    EXPECT_NE(r.stage, "input") << good << ": " << r.error;
    // The network's voxel IoU exists for a pair it decoded; a pair synthesised from the input (the
    // default ranking) has no decoded model, and then the CAD IoU is the score.
    EXPECT_TRUE(r.voxel_iou || r.cad_iou) << good << ": " << r.error;
    EXPECT_FALSE(r.recipe.empty()) << good;
    if (r.valid) {
      EXPECT_TRUE(r.cad_iou) << good;
    } else {
      EXPECT_EQ(r.stage, "reconstruct") << good << ": " << r.error;
    }
  }
  EXPECT_EQ(by_name.at("good_cylinder.json").source, "deepcad");
  EXPECT_EQ(by_name.at("a_sample").source, "synthetic");
  // Every broken input failed at the input stage with its reason.
  const std::map<std::string, std::string> reasons = {
      {"cut_everything.json", ": the result has no solid (the Booleans removed everything)"},
      {"intersect_disjoint.json", ": the result has no solid (the Booleans removed everything)"},
      {"zero_length.json", ": extrude 'Flat' (E1) has zero length"},
      {"truncated.npy", "truncated.npy: truncated data"},
      {"nan.npy", "NaN"},
      {"empty.json", "not JSON"},
      {"nosolid.step", "no shape"}};
  for (const auto& [name, reason] : reasons) {
    const EvalRecord& r = by_name.at(name);
    EXPECT_EQ(r.stage, "input") << name;
    EXPECT_FALSE(r.valid) << name;
    EXPECT_NE(r.error.find(reason), std::string::npos) << name << ": " << r.error;
    EXPECT_NE(r.error.find(name), std::string::npos) << "the error names the file: " << r.error;
  }

  // A rerun has nothing to do and adds nothing.
  auto again = run_batch(jobs, results, factory());
  ASSERT_TRUE(again);
  EXPECT_EQ(again->skipped, jobs.size());
  EXPECT_EQ(again->evaluated, 0u);
  EXPECT_EQ(lines_of(results).size(), jobs.size());
}

TEST(EvalBooleanFaults, CadJsonWhoseBooleansLeaveNoSolidIsAnInputFailureWithItsReason) {
  TempDir dir("eval_boolean");
  const fs::path cut = dir.path / "cut_everything.json", common = dir.path / "intersect_disjoint.json",
                 flat = dir.path / "zero_length.json", good = dir.path / "good.json";
  write_text(cut, cut_everything_json());
  write_text(common, intersect_disjoint_json());
  write_text(flat, zero_length_json());
  write_text(good, good_json());

  // The Booleans run (OCCT) and leave nothing: the error names the file and says so.
  for (const fs::path& p : {cut, common}) {
    auto in = load_eval_input(EvalJob{p.string(), 0, false});
    ASSERT_FALSE(in) << p;
    EXPECT_EQ(in.error().kind, ErrorKind::Geometry) << in.error().message;
    EXPECT_EQ(in.error().message, p.string() + ": the result has no solid (the Booleans removed everything)");
  }
  // A zero-length extrusion is refused before OCCT, naming the feature.
  auto z = load_eval_input(EvalJob{flat.string(), 0, false});
  ASSERT_FALSE(z);
  EXPECT_NE(z.error().message.find(flat.string() + ": extrude 'Flat' (E1) has zero length"), std::string::npos)
      << z.error().message;
  // The same sketch with only its first extrude is a good part: a 23 x 23 x 25 mm cylinder.
  auto g = load_eval_input(EvalJob{good.string(), 0, false});
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_EQ(g->source, "deepcad");
  EXPECT_EQ(g->gt_extrusions, 1);
  EXPECT_GT(inside_fraction(g->input_sdf), 0.0);

  // Without a Reconstructor: evaluate_job records the input failure with the reason (no network runs).
  if (!have_assets()) GTEST_SKIP() << "no reconstruction assets";
  auto rec = Reconstructor::load({kAssets + "weights/extrusion_net.pt", kAssets + "weights/profile_ae.pt",
                                  kAssets + "templates/retrieval_index.bin", kAssets + "templates"});
  ASSERT_TRUE(rec) << rec.error().message;
  const EvalRecord r = evaluate_job(*rec, EvalJob{cut.string(), 0, false}, job_options());
  EXPECT_EQ(r.stage, "input");
  EXPECT_EQ(r.source, "deepcad");  // labelled from its content, though it did not load
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.error, cut.string() + ": the result has no solid (the Booleans removed everything)");
  EXPECT_FALSE(r.voxel_iou);
}

}  // namespace prismcad
