#include "core/common/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace prismcad;
namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("prismcad_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
size_t count_files(const fs::path& d) {
  size_t n = 0;
  for (auto& e : fs::directory_iterator(d)) { (void)e; ++n; }
  return n;
}
}  // namespace

TEST(AtomicFile, WritesAndReadsBack) {
  auto d = fresh_dir("atomic_ok");
  auto p = (d / "out.txt").string();
  ASSERT_TRUE(write_file_atomic(p, std::string("hello")));
  auto bytes = read_file_bytes(p);
  ASSERT_TRUE(bytes);
  EXPECT_EQ(*bytes, "hello");
  EXPECT_EQ(count_files(d), 1u);
}

TEST(AtomicFile, FailedWriteKeepsOldFileAndLeavesNoTemporary) {
  auto d = fresh_dir("atomic_fail");
  auto p = (d / "out.txt").string();
  ASSERT_TRUE(write_file_atomic(p, std::string("old")));
  Status st = write_file_atomic(p, [](std::ostream& out) -> Status {
    out << "partial";
    return Error(ErrorKind::Generic, "writer gave up");
  });
  EXPECT_FALSE(st);
  EXPECT_EQ(*read_file_bytes(p), "old");
  EXPECT_EQ(count_files(d), 1u);
}

TEST(AtomicFile, MissingDirectoryIsAnErrorNamingThePath) {
  auto st = write_file_atomic("/nonexistent_dir_prismcad/x.txt", std::string("x"));
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("/nonexistent_dir_prismcad/x.txt"), std::string::npos);
}

TEST(AtomicFile, TemporaryKeepsExtension) {
  auto t = temporary_path_for("/a/b/model.step");
  EXPECT_EQ(fs::path(t).extension(), ".step");
  EXPECT_EQ(fs::path(t).parent_path(), fs::path("/a/b"));
}

TEST(AtomicFile, ReadMissingFileNamesIt) {
  auto r = read_file_bytes("/no/such/file.npy");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("/no/such/file.npy"), std::string::npos);
}
