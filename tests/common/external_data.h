#pragma once
// Optional tests of third-party sample files (real DeepCAD, Fusion 360 Gallery and STEP files that the
// repository does not ship). They run only when the environment variable PRISMCAD_EXTERNAL_DATA names a
// folder holding them (deepcad/, fusion360/, step/, ...); otherwise they skip and say which folder is
// missing. Every required test uses the fixtures under tests/data/.
//
//   const std::string p = external_data_file("step/plate.stp");
//   if (p.empty()) GTEST_SKIP() << external_data_missing("step/plate.stp");

#include <cstdlib>
#include <filesystem>
#include <string>

namespace prismcad::testing {

/// The folder named by PRISMCAD_EXTERNAL_DATA, or "" when the variable is unset or empty.
inline std::string external_data_dir() {
  const char* e = std::getenv("PRISMCAD_EXTERNAL_DATA");
  return e ? std::string(e) : std::string();
}

/// The path of `rel` under the external folder when that file exists, else "".
inline std::string external_data_file(const std::string& rel) {
  const std::string dir = external_data_dir();
  if (dir.empty()) return "";
  const std::string p = dir + "/" + rel;
  std::error_code ec;
  return std::filesystem::exists(p, ec) ? p : "";
}

/// Why an optional test skips: the variable is unset, or the file is missing from the folder it names.
inline std::string external_data_missing(const std::string& rel) {
  const std::string dir = external_data_dir();
  if (dir.empty())
    return "optional test: set PRISMCAD_EXTERNAL_DATA to a folder holding " + rel + " to run it";
  return "optional test: " + dir + "/" + rel + " is missing";
}

}  // namespace prismcad::testing
