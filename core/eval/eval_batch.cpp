// Batch evaluation with resume: see eval_batch.h.
#include "core/eval/eval_batch.h"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "core/eval/results_file.h"

namespace prismcad {

Expected<BatchReport> run_batch(const std::vector<EvalJob>& jobs, const std::string& results_path,
                                const EvaluatorFactory& factory, const BatchOptions& opt) {
  BatchReport report;
  report.jobs = jobs.size();
  auto existing = read_results(results_path);
  if (!existing) return existing.error();
  report.dropped_partial_line = existing->partial_tail;
  report.malformed_lines = existing->malformed_lines;
  std::set<std::string> done;
  for (const EvalRecord& r : existing->records) done.insert(record_key(r));

  std::vector<const EvalJob*> todo;
  std::set<std::string> queued;  // the same (input, round) named twice on the command line runs once
  for (const EvalJob& j : jobs) {
    const std::string k = record_key(j.input, j.round, j.rotate);
    if (done.count(k)) {
      ++report.skipped;
      continue;
    }
    if (queued.insert(k).second) todo.push_back(&j);
  }
  auto writer = ResultsWriter::open(results_path);  // drops a partial last line
  if (!writer) return writer.error();
  if (todo.empty()) return report;

  std::atomic<size_t> next{0};
  std::mutex mutex;  // guards report, first_error and on_record
  std::optional<Error> first_error;
  auto worker = [&] {
    auto eval = factory();
    if (!eval) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!first_error) first_error = eval.error();
      return;
    }
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (first_error) return;
      }
      if (opt.progress && opt.progress->cancelled()) return;
      const size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      const EvalJob& job = *todo[k];
      EvalRecord rec;
      try {
        rec = (*eval)(job);
      } catch (const std::exception& e) {
        rec = EvalRecord{};
        rec.stage = "internal";
        rec.error = job.input + ": " + e.what();
      }
      rec.input = job.input;  // the key is the job's, whatever the evaluator wrote
      rec.round = job.round;
      Status st = writer->append(rec);
      std::lock_guard<std::mutex> lock(mutex);
      if (!st) {
        if (!first_error) first_error = st.error();
        return;
      }
      ++report.evaluated;
      report.failed += !rec.error.empty();
      if (opt.progress) opt.progress->report(double(report.evaluated) / double(todo.size()), job.input);
      if (opt.on_record) opt.on_record(rec, report.evaluated, todo.size());
    }
  };
  const int n = std::max(1, std::min<int>(opt.jobs, int(todo.size())));
  std::vector<std::thread> threads;
  for (int i = 1; i < n; ++i) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (first_error) return *first_error;
  report.cancelled = opt.progress && opt.progress->cancelled() && report.evaluated < todo.size();
  return report;
}

}  // namespace prismcad
