// Cancellation: Ctrl-C during a run leaves no temporary and no half-written file.

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bsgen/core/cancellation.hpp"
#include "bsgen/io/atomic_file.hpp"
#include "test_support.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;

/// Files under `dir` (recursively; none when it is absent).
std::vector<std::string> files_under(const fs::path& dir) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.push_back(e.path().filename().string());
  return out;
}

/// Whether process `pid` has a SIGINT handler installed (Linux /proc; false when unreadable).
bool catches_sigint(pid_t pid) {
  for (const auto& l :
       bsgen::test::split_lines(bsgen::test::read_text_file("/proc/" + std::to_string(pid) + "/status")))
    if (l.rfind("SigCgt:", 0) == 0) return (std::stoull(l.substr(7), nullptr, 16) >> (SIGINT - 1)) & 1u;
  return false;
}

/// Clears the process-wide request however the test ends.
struct ClearOnExit {
  ~ClearOnExit() { bsgen::clear_cancellation(); }
};

TEST(Cancellation, AtomicFileRemovesItsTemporaryFileWhenCancelled) {
  bsgen::test::TempDir dir;
  ClearOnExit clear;
  {
    // Requested while the file is being written: commit refuses to rename, the destructor removes the temporary.
    bsgen::io::AtomicFile f(dir / "a.txt");
    f.write("half of it");
    EXPECT_EQ(files_under(dir.path()).size(), 1u) << "the temporary file exists while writing";
    bsgen::request_cancellation(SIGINT);
    EXPECT_THROW(f.write("more"), bsgen::Cancelled);
    try {
      f.commit();
      ADD_FAILURE() << "commit after cancellation must throw";
    } catch (const bsgen::Cancelled& e) {
      EXPECT_EQ(e.signal_number(), SIGINT);
      EXPECT_NE(std::string(e.what()).find("SIGINT"), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(files_under(dir.path()).empty());
  // No new file is started after the request.
  EXPECT_THROW(bsgen::io::write_text_atomically(dir / "b.txt", "x"), bsgen::Cancelled);
  EXPECT_TRUE(files_under(dir.path()).empty());
  bsgen::clear_cancellation();
  EXPECT_EQ(bsgen::cancellation_signal(), 0);
  EXPECT_NO_THROW(bsgen::io::write_text_atomically(dir / "c.txt", "x"));
  EXPECT_EQ(files_under(dir.path()), std::vector<std::string>{"c.txt"});
}

TEST(Cancellation, SigintDuringGenerateExits130AndLeavesNoPartialOutput) {
  bsgen::test::TempDir dir;
  const std::string mesh = (dir / "a.14").string();
  std::string log;
  ASSERT_EQ(bsgen::test::run_command(bsgen::test::cli_path() + " -q example archipelago -o " + mesh, &log), 0) << log;
  const fs::path out = dir / "out";
  // A few seconds of work (longer under the sanitizers), interrupted after 0.5 s.
  std::vector<std::string> args = {bsgen::test::cli_path(), "-q",  "generate", mesh, "--blocks", "400",
                                   "--block-elements",      "128", "--ranks",  "4",  "-o",       out.string()};
  std::vector<char*> argv;
  for (auto& a : args)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, (dir / "stderr.txt").c_str(), O_WRONLY | O_CREAT, 0644);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  // Wait until the handler is installed (SigCgt of /proc/PID/status), so that a slow start (sanitizers, a loaded
  // machine) cannot turn the test into a kill by the default action; then let it work for 0.5 s.
  for (int i = 0; i < 200 && !catches_sigint(pid); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  const double reaction = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string err = bsgen::test::read_text_file(dir / "stderr.txt");
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of unwinding; stderr: " << err;
  EXPECT_EQ(WEXITSTATUS(status), 130) << err;
  EXPECT_NE(err.find("interrupted by SIGINT"), std::string::npos) << err;
  // Interrupted long before the writers ran: the output folder is absent or empty, no temporary file anywhere.
  EXPECT_TRUE(files_under(out).empty());
  for (const auto& f : files_under(dir.path()))
    EXPECT_EQ(f.find(".tmp-"), std::string::npos) << f;
  std::printf("[cancellation] generate stopped %.2f s after SIGINT\n", reaction);
}

} // namespace
