// Determinism of `bsgen generate`: the same input and options give byte-identical files whatever the thread count.
// Only report.json's `timings_s` (wall-clock seconds) may differ, and config.toml's `threads=` line: the effective
// configuration records the --threads option given (it does not change the grid). On the built-in inlet example with
// its fort.15 (the shared meshes, in a Slow suite: e2e_pipeline_test.cpp; the in-process
// Generate.IsDeterministicForAnyThreadCount compares the grid itself).

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include "cli_json.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

/// The files (report.json without its timings) `bsgen generate` writes for `mesh` with `threads` threads, 24 blocks
/// of U = 32 on 4 ranks and the stage pictures, into a new folder `out`.
std::map<std::string, std::string> generated_files(const std::string& mesh, int threads,
                                                   const std::filesystem::path& out) {
  std::string log;
  EXPECT_EQ(test::run_command(test::cli_path() + " -q --threads " + std::to_string(threads) + " generate " + mesh +
                                  " --blocks 24 --block-elements 32 --ranks 4 --stages -o " + out.string(),
                              &log),
            0)
      << log;
  return test::output_files(out);
}

TEST(Determinism, InletGenerateWritesIdenticalFilesForOneAndTwoThreads) {
  test::TempDir dir;
  const std::string mesh = (dir / "inlet.14").string();
  std::string log;
  ASSERT_EQ(test::run_command(test::cli_path() + " -q example inlet --size 100 -o " + mesh, &log), 0) << log;
  ASSERT_TRUE(std::filesystem::exists(dir / "inlet.15")) << "the example writes its forcing beside the mesh";
  const auto one = generated_files(mesh, 1, dir / "one"), two = generated_files(mesh, 2, dir / "two");
  // The inlet's fort.15 forcing reaches grid.15 and the ExaStencils tide tables: every kind of output is compared.
  for (const char* f : {"grid.vtu", "grid.14", "grid.15", "grid.nc", "report.json", "stages.png", "cfl.png",
                        "exastencils/inlet.bsg", "exastencils/emo_0_b3_5.txt", "exastencils/maskUpper_b0_5.txt"})
    EXPECT_EQ(one.count(f), 1u) << f;
  ASSERT_EQ(one.size(), two.size());
  for (const auto& [name, bytes] : one) {
    const auto other = two.find(name);
    ASSERT_NE(other, two.end()) << name << " is missing with two threads";
    EXPECT_TRUE(bytes == other->second) << name << " differs between one and two threads: " << bytes.size() << " vs "
                                        << other->second.size() << " bytes";
  }
}

} // namespace
} // namespace bsgen
