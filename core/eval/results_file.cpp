// Reading, merging and appending JSONL results: see results_file.h.
#include "core/eval/results_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace prismcad {

Expected<ResultsFile> read_results(const std::string& path) {
  ResultsFile out;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return out;
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error(ErrorKind::Io, path + ": cannot open the results file");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Error(ErrorKind::Io, path + ": cannot read the results file");
  const std::string text = ss.str();
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) {  // a line cut short by a killed writer
      out.partial_tail = true;
      break;
    }
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    out.complete_bytes = pos;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto r = record_from_json_line(line);
    if (r)
      out.records.push_back(std::move(*r));
    else
      ++out.malformed_lines;
  }
  return out;
}

std::vector<EvalRecord> dedup_sorted(std::vector<EvalRecord> records) {
  std::vector<std::pair<std::string, size_t>> keyed;
  keyed.reserve(records.size());
  std::set<std::string> seen;
  for (size_t i = 0; i < records.size(); ++i) {
    std::string k = record_key(records[i]);
    if (seen.insert(k).second) keyed.emplace_back(std::move(k), i);
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<EvalRecord> out;
  out.reserve(keyed.size());
  for (const auto& [k, i] : keyed) out.push_back(std::move(records[i]));
  return out;
}

Expected<std::vector<EvalRecord>> merge_results(const std::vector<std::string>& paths) {
  std::vector<EvalRecord> all;
  for (const auto& p : paths) {
    std::error_code ec;
    if (!std::filesystem::exists(p, ec)) return Error(ErrorKind::Io, p + ": no such results file");
    auto f = read_results(p);
    if (!f) return f.error();
    for (auto& r : f->records) all.push_back(std::move(r));
  }
  return dedup_sorted(std::move(all));
}

Expected<ResultsWriter> ResultsWriter::open(const std::string& path) {
  auto existing = read_results(path);
  if (!existing) return existing.error();
  if (existing->partial_tail) {
    std::error_code ec;
    std::filesystem::resize_file(path, existing->complete_bytes, ec);
    if (ec) return Error(ErrorKind::Io, path + ": cannot drop the partial last line: " + ec.message());
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return Error(ErrorKind::Io, path + ": cannot open for appending: " + std::strerror(errno));
  return ResultsWriter(path, fd);
}

ResultsWriter::ResultsWriter(ResultsWriter&& o) noexcept
    : path_(std::move(o.path_)), fd_(o.fd_), mutex_(std::move(o.mutex_)) {
  o.fd_ = -1;
}

ResultsWriter::~ResultsWriter() {
  if (fd_ >= 0) ::close(fd_);
}

Status ResultsWriter::append(const EvalRecord& r) {
  const std::string line = record_to_json_line(r) + "\n";
  std::lock_guard<std::mutex> lock(*mutex_);
  size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return Error(ErrorKind::Io, path_ + ": cannot append a result line: " + std::strerror(errno));
    }
    done += size_t(n);
  }
  return {};
}

}  // namespace prismcad
