#include "core/common/atomic_file.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace prismcad {
namespace fs = std::filesystem;

std::string temporary_path_for(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  fs::path p(path);
  std::string ext = p.extension().string();
  std::string stem = p.stem().string();
  std::ostringstream name;
  name << "." << stem << ".tmp" << ::getpid() << "_" << counter.fetch_add(1) << ext;
  return (p.parent_path() / name.str()).string();
}

size_t remove_stale_temporaries(const std::string& path) {
  fs::path p(path);
  const std::string prefix = "." + p.stem().string() + ".tmp";
  const std::string ext = p.extension().string();
  fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  size_t removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() + ext.size() || name.compare(0, prefix.size(), prefix) != 0 ||
        name.compare(name.size() - ext.size(), ext.size(), ext) != 0)
      continue;
    // The middle must be exactly "<pid>_<n>".
    const std::string mid = name.substr(prefix.size(), name.size() - prefix.size() - ext.size());
    const size_t us = mid.find('_');
    if (us == 0 || us == std::string::npos || us + 1 == mid.size() || us > 9 ||
        mid.find_first_not_of("0123456789_") != std::string::npos || mid.find('_', us + 1) != std::string::npos)
      continue;
    const pid_t pid = pid_t(std::stol(mid.substr(0, us)));
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(pid, 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to probe): keep
    std::error_code rec;
    if (fs::remove(it->path(), rec)) ++removed;
  }
  return removed;
}

static Status finish(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return Error(ErrorKind::Io, path + ": cannot move the written file into place: " + ec.message());
  }
  remove_stale_temporaries(path);
  return {};
}

Status write_file_atomic_via_path(const std::string& path,
                                  const std::function<Status(const std::string&)>& write) {
  fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent)) {
    return Error(ErrorKind::Io, path + ": directory " + parent.string() + " does not exist");
  }
  const std::string tmp = temporary_path_for(path);
  Status st = write(tmp);
  if (!st) {
    std::error_code ec;
    fs::remove(tmp, ec);
    return st;
  }
  if (!fs::exists(tmp)) return Error(ErrorKind::Io, path + ": writer produced no file");
  return finish(tmp, path);
}

Status write_file_atomic(const std::string& path, const std::function<Status(std::ostream&)>& write) {
  return write_file_atomic_via_path(path, [&](const std::string& tmp) -> Status {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return Error(ErrorKind::Io, path + ": cannot open for writing: " + std::strerror(errno));
    Status st = write(out);
    if (!st) return st;
    out.flush();
    if (!out) return Error(ErrorKind::Io, path + ": write failed (disk full?)");
    out.close();
    if (out.fail()) return Error(ErrorKind::Io, path + ": closing the file failed");
    return {};
  });
}

Status write_file_atomic(const std::string& path, const std::string& bytes) {
  return write_file_atomic(path, [&](std::ostream& out) -> Status {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return {};
  });
}

Expected<std::string> read_file_bytes(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return Error(ErrorKind::Io, path + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error(ErrorKind::Io, path + ": cannot open: " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Error(ErrorKind::Io, path + ": read failed");
  return ss.str();
}

}  // namespace prismcad
