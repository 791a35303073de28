#include "core/common/atomic_file.h"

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

static Status finish(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return Error(ErrorKind::Io, path + ": cannot move the written file into place: " + ec.message());
  }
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
