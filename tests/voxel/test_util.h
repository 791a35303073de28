#pragma once
// Helpers shared by the voxel tests: a scratch directory and the checked-in data folder.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>

namespace prismcad::test {

/// tests/data/voxel/NAME in the source tree.
inline std::string voxel_data(const std::string& name) {
  return std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/voxel/" + name;
}

/// A fresh directory removed when the object dies.
class ScratchDir {
 public:
  ScratchDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("prismcad_voxel_test_" + std::to_string(rd()) + "_" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  /// Number of entries in the directory (to check that a failed write left nothing).
  size_t count() const {
    size_t n = 0;
    for (auto it = std::filesystem::directory_iterator(path_); it != std::filesystem::directory_iterator(); ++it) ++n;
    return n;
  }

 private:
  std::filesystem::path path_;
};

/// True if `message` names `file` and contains `problem`.
inline ::testing::AssertionResult names_file_and_problem(const std::string& message, const std::string& file,
                                                         const std::string& problem) {
  if (message.find(file) == std::string::npos)
    return ::testing::AssertionFailure() << "message \"" << message << "\" does not name " << file;
  if (message.find(problem) == std::string::npos)
    return ::testing::AssertionFailure() << "message \"" << message << "\" does not say \"" << problem << "\"";
  return ::testing::AssertionSuccess();
}

}  // namespace prismcad::test
