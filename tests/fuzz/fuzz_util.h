#pragma once
// Helpers shared by the libFuzzer targets of tests/fuzz/: readers that take a path get the fuzzer's
// bytes through a temporary file (one per process, rewritten each run, removed at exit).
//
// A target returns 0 for every input. A crash, a sanitizer report, an exception that escapes the
// reader, a leak or a run over libFuzzer's -timeout is a finding; an error returned by the reader is
// the expected outcome for bad input and is not.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace prismcad::fuzz {

/// The per-process temporary file with extension `ext` (".npy", ".step"): written with `data` on each call.
inline const std::string& write_temp(const uint8_t* data, size_t size, const char* ext) {
  static const std::string path = [ext] {
    const char* dir = std::getenv("TMPDIR");
    std::string p = std::string(dir && *dir ? dir : "/tmp") + "/prismcad_fuzz_" +
                    std::to_string(::getpid()) + ext;
    static std::string remove_at_exit;
    remove_at_exit = p;
    std::atexit([] { std::remove(remove_at_exit.c_str()); });
    return p;
  }();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();  // the harness itself is broken, not the reader
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

inline std::string as_string(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace prismcad::fuzz
