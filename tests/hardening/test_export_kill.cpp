// Exports killed mid-write (issue 9): a child process (prismcad-export-kill-child) writes a STEP file,
// a binary STL or a 16 MiB stream over and over through the atomic writers and is killed with SIGKILL
// at a random moment. Afterwards the target must hold the old file or one complete new file, never a
// partial one, and the temporaries the killed writers leave must not pile up: each successful write
// removes those of dead writers (core/common/atomic_file.h), so after a kill at most the temporaries of
// the writers killed since the last complete write remain, and a clean write leaves none.
#include <gtest/gtest.h>

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <string>
#include <thread>

#include "core/cad/step_read.h"
#include "core/common/atomic_file.h"
#include "core/mesh/mesh_io.h"
#include "tests/hardening/kill_bytes.h"

using namespace prismcad;
namespace fs = std::filesystem;

namespace {

const std::string kOld = "the old file, complete\n";

struct Child {
  pid_t pid = -1;
  int out = -1;  ///< read end of the child's stdout
  std::string seen;
};

Child spawn(const std::string& mode, const std::string& target, bool once = false) {
  int fds[2];
  if (::pipe(fds) != 0) return {};
  Child c;
  c.pid = ::fork();
  if (c.pid == 0) {
    ::dup2(fds[1], 1);
    ::close(fds[0]);
    ::close(fds[1]);
    if (once) ::execl(PRISMCAD_KILL_CHILD, PRISMCAD_KILL_CHILD, mode.c_str(), target.c_str(), "--once", (char*)nullptr);
    else ::execl(PRISMCAD_KILL_CHILD, PRISMCAD_KILL_CHILD, mode.c_str(), target.c_str(), (char*)nullptr);
    ::_exit(127);
  }
  ::close(fds[1]);
  c.out = fds[0];
  return c;
}

/// Reads the child's output until `what` appears or `timeout_ms` pass; false on timeout or EOF.
bool read_until(Child& c, const std::string& what, int timeout_ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (c.seen.find(what) == std::string::npos) {
    const int left = int(std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now()).count());
    if (left <= 0) return false;
    pollfd p{c.out, POLLIN, 0};
    if (::poll(&p, 1, left) <= 0) continue;
    char buf[256];
    const ssize_t n = ::read(c.out, buf, sizeof buf);
    if (n <= 0) return false;
    c.seen.append(buf, size_t(n));
  }
  return true;
}

/// Drains what the child wrote before it died.
void drain(Child& c) {
  char buf[256];
  ssize_t n;
  while ((n = ::read(c.out, buf, sizeof buf)) > 0) c.seen.append(buf, size_t(n));
  ::close(c.out);
}

size_t count_temporaries(const fs::path& dir, const std::string& stem) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind("." + stem + ".tmp", 0) == 0) ++n;
  return n;
}

bool is_complete(const std::string& mode, const std::string& path, const std::string& bytes) {
  if (mode == "bytes") return test::is_complete_kill_bytes(bytes);
  if (mode == "stl") {
    Expected<TriMesh> m = parse_stl(bytes, path);
    return m && bytes.size() == 84 + 50 * m->triangles.size() && m->triangles.size() > 1000;
  }
  const std::string tail = "END-ISO-10303-21;";
  if (bytes.find(tail) == std::string::npos) return false;
  StepReadOptions o;
  o.parallel = false;
  Expected<StepModel> s = read_step(path, o);
  return s && s->solid_count == 1;
}

void kill_during_writes(const std::string& mode, const std::string& ext, int trials, int max_delay_ms) {
  const fs::path dir = fs::temp_directory_path() / ("prismcad_kill_" + mode + "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string target = (dir / ("part" + ext)).string();
  ASSERT_TRUE(write_file_atomic(target, kOld));
  std::mt19937 rng(9 + uint32_t(mode.size()));
  int old_seen = 0, new_seen = 0, killed_mid_write = 0;
  size_t temps_before = 0;  // temporaries in the directory before this trial
  // At least `trials` kills; more (up to 20x) until one lands inside a write, since a fast machine
  // finishes a write in a few milliseconds: the STL child spends most of each round building the
  // file's bytes, so a kill at a random moment lands in the write's window only now and then (none
  // in 40 kills happened under a full test run's load).
  for (int t = 0; t < trials || (killed_mid_write == 0 && t < 20 * trials); ++t) {
    SCOPED_TRACE(mode + " trial " + std::to_string(t));
    Child c = spawn(mode, target);
    ASSERT_GT(c.pid, 0);
    ASSERT_TRUE(read_until(c, "ready", 120000)) << "child did not start: " << c.seen;
    std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<int>(0, max_delay_ms)(rng)));
    ::kill(c.pid, SIGKILL);
    int status = 0;
    ::waitpid(c.pid, &status, 0);
    drain(c);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the child ended on its own: " << c.seen;

    Expected<std::string> bytes = read_file_bytes(target);
    ASSERT_TRUE(bytes) << "the target vanished: " << bytes.error().message;
    if (*bytes == kOld) {
      ++old_seen;
    } else {
      ASSERT_TRUE(is_complete(mode, target, *bytes)) << "partial file of " << bytes->size() << " bytes";
      ++new_seen;
    }
    // A child that completed a write removed the temporaries of the writers killed before it; only
    // its own can remain. One that completed none adds at most its own.
    const bool completed_one = c.seen.find("wrote") != std::string::npos;
    const size_t temps = count_temporaries(dir, "part");
    EXPECT_LE(temps, completed_one ? size_t(1) : temps_before + 1) << "temporaries pile up";
    if (temps == (completed_one ? size_t(1) : temps_before + 1)) ++killed_mid_write;
    temps_before = temps;
  }
  // A clean, complete write removes every temporary the killed writers left.
  Child last = spawn(mode, target, /*once=*/true);
  int status = 0;
  ::waitpid(last.pid, &status, 0);
  drain(last);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << last.seen;
  EXPECT_EQ(count_temporaries(dir, "part"), 0u);
  Expected<std::string> bytes = read_file_bytes(target);
  ASSERT_TRUE(bytes);
  EXPECT_TRUE(is_complete(mode, target, *bytes));
  EXPECT_EQ(fs::remove_all(dir) > 0, true);
  std::printf("%s: %d kills, target old %d / complete new %d, a temporary left (killed mid-write) %d\n",
              mode.c_str(), old_seen + new_seen, old_seen, new_seen, killed_mid_write);
  EXPECT_GT(killed_mid_write, 0) << "no kill landed inside a write: the test did not exercise the window";
}

}  // namespace

TEST(ExportKill, StreamedBytesAreOldOrCompleteNeverPartial) { kill_during_writes("bytes", ".bin", 10, 400); }
TEST(ExportKill, StepExportIsOldOrCompleteNeverPartial) { kill_during_writes("step", ".step", 8, 400); }
TEST(ExportKill, StlExportIsOldOrCompleteNeverPartial) { kill_during_writes("stl", ".stl", 8, 300); }

TEST(ExportKill, StaleTemporariesOfDeadWritersOnlyAreRemoved) {
  const fs::path dir = fs::temp_directory_path() / ("prismcad_stale_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string target = (dir / "m.json").string();
  // A dead pid: a child that has exited and been reaped.
  pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  auto touch = [&](const std::string& name) { ASSERT_TRUE(write_file_atomic((dir / name).string(), "x")); };
  touch(".m.tmp" + std::to_string(dead) + "_3.json");           // stale: removed
  touch(".m.tmp" + std::to_string(::getpid()) + "_7.json");      // this process: kept
  touch(".m.tmp" + std::to_string(::getppid()) + "_1.json");     // a live process: kept
  touch(".other.tmp" + std::to_string(dead) + "_3.json");       // another target: kept
  touch(".m.tmpabc_3.json");                                      // not a temporary name: kept
  EXPECT_EQ(remove_stale_temporaries(target), 1u);
  EXPECT_FALSE(fs::exists(dir / (".m.tmp" + std::to_string(dead) + "_3.json")));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 4);
  fs::remove_all(dir);
}
