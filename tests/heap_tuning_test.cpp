// core/heap_tuning: the tunables string, and that the re-executed CLI gives the same files and exit codes.

#include <gtest/gtest.h>

#include <filesystem>

#include "bsgen/core/heap_tuning.hpp"
#include "test_support.hpp"

namespace {

using bsgen::test::cli_path;
using bsgen::test::run_command;

TEST(HeapTuning, AddsHugePagesAndKeepsTheUsersTunables) {
  EXPECT_EQ(bsgen::huge_page_tunables(nullptr), "glibc.malloc.hugetlb=1");
  EXPECT_EQ(bsgen::huge_page_tunables(""), "glibc.malloc.hugetlb=1");
  EXPECT_EQ(bsgen::huge_page_tunables("glibc.malloc.check=3"), "glibc.malloc.check=3:glibc.malloc.hugetlb=1");
  // Present already (the re-executed process, or the user's choice): nothing to do, so no second exec.
  EXPECT_EQ(bsgen::huge_page_tunables("glibc.malloc.hugetlb=1"), std::nullopt);
  EXPECT_EQ(bsgen::huge_page_tunables("glibc.malloc.tcache_count=0:glibc.malloc.hugetlb=0"), std::nullopt);
}

std::string read_bytes(const std::filesystem::path& p) { return bsgen::test::read_text_file(p); }

TEST(HeapTuning, ReexecutedRunWritesTheSameFilesAndExitCodes) {
  bsgen::test::TempDir dir;
  std::string out;
  const std::string mesh = (dir / "a.14").string();
  ASSERT_EQ(run_command(cli_path() + " -q example archipelago -o " + mesh, &out), 0) << out;
  const std::string args = " -q generate " + mesh + " --blocks 40 --block-elements 32 -o ";
  ASSERT_EQ(run_command(cli_path() + args + (dir / "tuned").string(), &out), 0) << out;
  ASSERT_EQ(run_command("BSGEN_NO_REEXEC=1 " + cli_path() + args + (dir / "plain").string(), &out), 0) << out;
  ASSERT_EQ(run_command("GLIBC_TUNABLES=glibc.malloc.hugetlb=0 " + cli_path() + args + (dir / "user").string(), &out),
            0)
      << out;
  for (const char* f : {"grid.14", "grid.vtu", "exastencils/a.bsg"}) {
    EXPECT_EQ(read_bytes(dir / "tuned" / f), read_bytes(dir / "plain" / f)) << f;
    EXPECT_EQ(read_bytes(dir / "tuned" / f), read_bytes(dir / "user" / f)) << f;
  }
  bsgen::test::write_file(dir / "bad.14", "grid\n1 3\n1 0 0 1\n");
  EXPECT_EQ(
      run_command(cli_path() + " -q generate " + (dir / "bad.14").string() + " -b 4 -U 8 -o " + (dir / "x").string(),
                  &out),
      2)
      << out;
  EXPECT_NE(out.find("bad.14"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir / "x" / "grid.14"));
}

} // namespace
