#pragma once
// A batch evaluation run: jobs (eval_inputs.h) evaluated on worker threads, each result appended to the
// JSONL results file as soon as it is known (results_file.h), resumable.
//
// Resume: jobs whose (input, round) is already in the results file are skipped, whatever the line
// says (a failed input is not retried: delete its line to retry it); a partial last line left by a
// killed run is dropped first. So rerunning the same command after a kill finishes the work without
// redoing or duplicating a line.
// Threads: `jobs` workers; each first builds its own evaluator with the factory (a Reconstructor is
// not thread-safe, so every worker owns one), then takes jobs in list order from a shared counter.
// Lines are written in completion order; tables sort them (summary_table.h). A job that throws is
// recorded as a failed line (stage "internal"), and the run goes on.
// Cancellation: when `progress` is cancelled, workers finish their current job and stop; the result
// then says cancelled and the file holds every finished line.

#include <functional>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/common/progress.h"
#include "core/eval/eval_inputs.h"
#include "core/eval/eval_record.h"

namespace prismcad {

/// Evaluates one job; never fails (a failure is a record with stage and error).
using JobEvaluator = std::function<EvalRecord(const EvalJob&)>;
/// Makes one worker's evaluator (called once on each worker thread). An error stops the run.
using EvaluatorFactory = std::function<Expected<JobEvaluator>()>;

struct BatchOptions {
  int jobs = 1;                     ///< worker threads
  const Progress* progress = nullptr;  ///< reports per job; cancels between jobs; may be null
  /// Called after each line is written (under a lock: calls do not overlap), e.g. to print it.
  std::function<void(const EvalRecord&, size_t done, size_t total)> on_record;
};

struct BatchReport {
  size_t jobs = 0;              ///< jobs given
  size_t skipped = 0;           ///< already in the results file
  size_t evaluated = 0;         ///< lines written by this run
  size_t failed = 0;            ///< of those, lines with an error
  bool dropped_partial_line = false;  ///< the file ended in a partial line, which was dropped
  size_t malformed_lines = 0;   ///< complete lines of the file that did not parse (kept, ignored)
  bool cancelled = false;
};

/// Runs the jobs not yet in `results_path` (see above). Errors: the results file cannot be read or
/// written, or an evaluator cannot be made.
Expected<BatchReport> run_batch(const std::vector<EvalJob>& jobs, const std::string& results_path,
                                const EvaluatorFactory& factory, const BatchOptions& opt = {});

}  // namespace prismcad
