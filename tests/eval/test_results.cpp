// JSONL records, the results file (partial lines, resume, merge), summary tables and the batch driver.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/eval/eval_batch.h"
#include "core/eval/results_file.h"
#include "core/eval/summary_table.h"

namespace fs = std::filesystem;

namespace prismcad {
namespace {

std::string temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("pc_eval_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

EvalRecord rec(const std::string& input, double round, double iou, bool valid = true) {
  EvalRecord r;
  r.input = input;
  r.round = round;
  r.source = "synthetic";
  r.valid = valid;
  if (valid) {
    r.cad_iou = iou;
    r.chamfer = 1 - iou;
  }
  r.voxel_iou = iou * 0.9;
  r.seconds = 1.5;
  r.timings_ms = {{"network", 300}, {"fit", 900}};
  r.subset = true;
  return r;
}

TEST(EvalRecord, RoundTripsThroughOneLine) {
  EvalRecord r = rec("dir/sample_000001", 3.7, 0.8125);
  r.recipe = "B";
  r.orientation = 4;
  r.gt_recipe = "C";
  r.gt_extrusions = 2;
  r.gt_axis_aligned = true;
  const std::string line = record_to_json_line(r);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  auto back = record_from_json_line(line);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->input, r.input);
  EXPECT_DOUBLE_EQ(back->round, 3.7);
  EXPECT_TRUE(back->valid);
  EXPECT_DOUBLE_EQ(*back->cad_iou, 0.8125);
  EXPECT_DOUBLE_EQ(back->timings_ms.at("fit"), 900);
  EXPECT_EQ(back->recipe, "B");
  EXPECT_EQ(back->orientation, 4);
  EXPECT_EQ(*back->gt_extrusions, 2);
  EXPECT_TRUE(back->subset);
  EXPECT_EQ(record_key(*back), record_key(r));
}

TEST(EvalRecord, FailedLineKeepsItsErrorAndNulls) {
  EvalRecord r;
  r.input = "bad.npy";
  r.stage = "input";
  r.error = "bad.npy: truncated";
  const std::string line = record_to_json_line(r);
  EXPECT_NE(line.find("\"cad_iou\":null"), std::string::npos);
  auto back = record_from_json_line(line);
  ASSERT_TRUE(back);
  EXPECT_FALSE(back->cad_iou);
  EXPECT_TRUE(back->input_failed());
  EXPECT_EQ(back->error, "bad.npy: truncated");
}

TEST(EvalRecord, RejectsLinesWithoutKey) {
  EXPECT_FALSE(record_from_json_line("{\"input\": \"a\"}"));
  EXPECT_FALSE(record_from_json_line("{\"input\": \"a\", \"round\": 0, \"source\": 3}"));
  EXPECT_FALSE(record_from_json_line("{\"input\": \"a\", \"rou"));
  EXPECT_EQ(record_key("a", 1.6), record_key("a", 1.6000000001));
  EXPECT_NE(record_key("a", 1.6), record_key("a", 1.7));
}

TEST(ResultsFile, PartialLastLineIsDroppedAndTruncatedBeforeAppending) {
  const std::string d = temp_dir("partial"), p = d + "/r.jsonl";
  {
    std::ofstream o(p);
    o << record_to_json_line(rec("a", 0, 0.5)) << "\n" << "not json\n" << record_to_json_line(rec("b", 0, 0.6)).substr(0, 30);
  }
  auto f = read_results(p);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->records.size(), 1u);
  EXPECT_EQ(f->malformed_lines, 1u);
  EXPECT_TRUE(f->partial_tail);
  auto w = ResultsWriter::open(p);
  ASSERT_TRUE(w) << w.error().message;
  ASSERT_TRUE(w->append(rec("c", 0, 0.7)));
  auto g = read_results(p);
  ASSERT_TRUE(g);
  EXPECT_FALSE(g->partial_tail);
  ASSERT_EQ(g->records.size(), 2u);
  EXPECT_EQ(g->records[1].input, "c");
  EXPECT_EQ(slurp(p).back(), '\n');
  fs::remove_all(d);
}

TEST(ResultsFile, MissingFileIsEmpty) {
  auto f = read_results("/nonexistent/dir/r.jsonl");
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->records.empty());
  EXPECT_FALSE(merge_results({"/nonexistent/dir/r.jsonl"}));
}

TEST(SampleStats, MeanSdMedian) {
  auto s = sample_stats({4, 1, 3, 2});
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_NEAR(s.sd, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(sample_stats({5, 1, 9}).median, 5);
  EXPECT_EQ(sample_stats({}).n, 0u);
}

TEST(SummaryTable, CountsValidRatioOverReconstructedLinesAndGroupsByRadius) {
  std::vector<EvalRecord> rs = {rec("a", 0, 0.9), rec("b", 0, 0.7), rec("c", 0, 0.0, false), rec("a", 3.7, 0.5)};
  EvalRecord bad;
  bad.input = "d";
  bad.source = "synthetic";
  bad.stage = "input";
  bad.error = "d: truncated";
  rs.push_back(bad);
  const std::string t = summary_markdown(rs);
  // all: 5 inputs, 1 input error, 3 of 4 reconstructed are valid; CAD IoU over the valid ones.
  EXPECT_NE(t.find("| all | 5 | 1 | 75.0% (3) | 0.700 ± 0.200 | 0.700 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| round 0 | 4 | 1 | 66.7% (2) | 0.800 ± 0.141 | 0.800 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| round 3.7 | 1 | 0 | 100.0% (1) | 0.500 ± 0.000 | 0.500 |"), std::string::npos) << t;
  EXPECT_NE(t.find("Failures by stage: input 1"), std::string::npos) << t;
  EXPECT_NE(t.find(kTimingHeading), std::string::npos);
}

TEST(Merge, ShardsWithDuplicatesGiveTheSameTableAsOneFile) {
  const std::string d = temp_dir("merge");
  std::vector<EvalRecord> all;
  for (int i = 0; i < 9; ++i) all.push_back(rec("in" + std::to_string(i), i % 2 ? 1.6 : 0.0, 0.1 * i, i != 4));
  auto write = [&](const std::string& p, const std::vector<int>& idx) {
    std::ofstream o(p);
    for (int i : idx) o << record_to_json_line(all[size_t(i)]) << "\n";
  };
  write(d + "/one.jsonl", {0, 1, 2, 3, 4, 5, 6, 7, 8});
  write(d + "/s0.jsonl", {6, 3, 0});
  write(d + "/s1.jsonl", {1, 4, 7, 3});  // 3 again: a duplicate across shards
  write(d + "/s2.jsonl", {8, 5, 2, 2});
  auto one = merge_results({d + "/one.jsonl"});
  auto shards = merge_results({d + "/s2.jsonl", d + "/s0.jsonl", d + "/s1.jsonl"});
  ASSERT_TRUE(one && shards);
  EXPECT_EQ(shards->size(), 9u);
  EXPECT_EQ(summary_markdown(*one), summary_markdown(*shards));
  fs::remove_all(d);
}

// The batch driver with an evaluator that scores each job by a fixed rule (the driver's behaviour,
// not the metric, is under test here; the end-to-end runs are in tests/app/test_eval_cli.sh).
JobEvaluator rule_evaluator(std::atomic<int>* calls) {
  return [calls](const EvalJob& j) {
    ++*calls;
    if (j.input == "bad") throw std::runtime_error("cannot read");
    return rec(j.input, j.round, double(j.input.size()) / 10.0);
  };
}

TEST(Batch, ResumesAfterCancelWithoutRedoingOrDuplicating) {
  const std::string d = temp_dir("batch"), p = d + "/r.jsonl";
  std::vector<EvalJob> jobs;
  for (const char* in : {"a", "bb", "bad", "dddd", "eeeee"})
    for (double r : {0.0, 1.6}) jobs.push_back({in, r, true});
  std::atomic<int> calls{0};
  Progress progress;
  BatchOptions opt;
  opt.progress = &progress;
  opt.on_record = [&](const EvalRecord&, size_t done, size_t) {
    if (done == 4) progress.cancel();
  };
  auto first = run_batch(jobs, p, [&]() -> Expected<JobEvaluator> { return rule_evaluator(&calls); }, opt);
  ASSERT_TRUE(first) << first.error().message;
  EXPECT_TRUE(first->cancelled);
  EXPECT_EQ(first->evaluated, 4u);
  // A kill in the middle of a line: the next run drops it and redoes only that job.
  { std::ofstream(p, std::ios::app) << "{\"input\": \"dddd\", \"ro"; }
  BatchOptions opt2;
  opt2.jobs = 2;
  auto second = run_batch(jobs, p, [&]() -> Expected<JobEvaluator> { return rule_evaluator(&calls); }, opt2);
  ASSERT_TRUE(second) << second.error().message;
  EXPECT_TRUE(second->dropped_partial_line);
  EXPECT_EQ(second->skipped, 4u);
  EXPECT_EQ(second->evaluated, 6u);
  EXPECT_EQ(second->failed, 2u);  // "bad" at both radii, recorded, not fatal
  EXPECT_EQ(calls.load(), 10);
  auto f = read_results(p);
  ASSERT_TRUE(f);
  EXPECT_FALSE(f->partial_tail);
  EXPECT_EQ(f->malformed_lines, 0u);
  std::set<std::string> keys;
  for (const auto& r : f->records) keys.insert(record_key(r));
  EXPECT_EQ(f->records.size(), 10u);
  EXPECT_EQ(keys.size(), 10u);
  // A third run has nothing left to do.
  auto third = run_batch(jobs, p, [&]() -> Expected<JobEvaluator> { return rule_evaluator(&calls); });
  ASSERT_TRUE(third);
  EXPECT_EQ(third->evaluated, 0u);
  EXPECT_EQ(calls.load(), 10);
  fs::remove_all(d);
}

TEST(Batch, FactoryErrorStopsTheRun) {
  const std::string d = temp_dir("factory"), p = d + "/r.jsonl";
  auto r = run_batch({{"a", 0, true}}, p, []() -> Expected<JobEvaluator> { return Error(ErrorKind::Io, "w.pt: missing"); });
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "w.pt: missing");
  fs::remove_all(d);
}

}  // namespace
}  // namespace prismcad
