#pragma once
// The JSONL results file of an evaluation run (one EvalRecord per line, eval_record.h): reading it
// back for resume and merge, and appending to it so that a killed run loses at most the line being
// written.
//
// Appends: each record is one write(2) of the whole line and its newline on a descriptor opened with
// O_APPEND, so lines from one process never interleave and a kill leaves at most a partial last line
// (no newline). Reading drops such a tail (and reports it); ResultsWriter::open truncates it before the
// first append, so the next line starts at a line boundary. A malformed line elsewhere (a file edited
// by hand) is skipped and counted, never fatal.
// Merge: records of several files, deduplicated by (input, round) (the first occurrence wins) and
// sorted by that key, so the result does not depend on the order of the files or of the lines.

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/eval/eval_record.h"

namespace prismcad {

struct ResultsFile {
  std::vector<EvalRecord> records;  ///< in file order
  size_t malformed_lines = 0;       ///< complete lines that did not parse (skipped)
  bool partial_tail = false;        ///< the file ended with a line without newline (dropped)
  uint64_t complete_bytes = 0;      ///< bytes up to and including the last newline
};

/// Reads a results file. A missing file is an empty result, not an error; an unreadable one is (Io).
Expected<ResultsFile> read_results(const std::string& path);

/// Records of several files, deduplicated by record_key and sorted by it. Errors name the file.
Expected<std::vector<EvalRecord>> merge_results(const std::vector<std::string>& paths);

/// Deduplicates (first occurrence of each key wins) and sorts by key.
std::vector<EvalRecord> dedup_sorted(std::vector<EvalRecord> records);

/// Appends records to a results file, one line each; append() may be called from several threads.
class ResultsWriter {
 public:
  /// Opens (creating) `path` for appending; first truncates a partial last line if there is one.
  static Expected<ResultsWriter> open(const std::string& path);
  ResultsWriter(ResultsWriter&& o) noexcept;
  ResultsWriter& operator=(ResultsWriter&&) = delete;
  ResultsWriter(const ResultsWriter&) = delete;
  ~ResultsWriter();
  /// Writes one line (record_to_json_line + '\n') in one write(2). Error (Io) names the file.
  Status append(const EvalRecord& r);
  const std::string& path() const { return path_; }

 private:
  ResultsWriter(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  std::string path_;
  int fd_ = -1;
  std::unique_ptr<std::mutex> mutex_ = std::make_unique<std::mutex>();
};

}  // namespace prismcad
