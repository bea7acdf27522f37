// Determinism of `bsgen generate`: the same input and options give byte-identical files whatever the
// thread count and from one run to the next. Only report.json's `timings_s` (wall-clock seconds) may differ, and
// config.toml's `threads=` line: the effective configuration records the --threads option given (it does not change
// the grid). Three real-mesh runs (~6 s each in Release): a Slow suite, so the sanitizer pass skips it (the
// in-process Generate.IsDeterministicForAnyThreadCount runs there).

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using bsgen::test::cli_path;
using bsgen::test::read_text_file;
using bsgen::test::run_command;

/// Every file under `dir` (relative path → contents); report.json with its timings removed.
std::map<std::string, std::string> output_files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), dir).generic_string();
    std::string text = read_text_file(e.path());
    if (rel == "report.json") {
      auto j = nlohmann::json::parse(text);
      EXPECT_TRUE(j.contains("timings_s")) << "the report's timings are the one documented exception";
      j.erase("timings_s");
      text = j.dump(1);
    } else if (rel == "config.toml") {
      std::string kept;
      for (const auto& l : bsgen::test::split_lines(text))
        if (l.rfind("threads=", 0) != 0) kept += l + "\n";
      text = kept;
    }
    files.emplace(rel, std::move(text));
  }
  return files;
}

TEST(DeterminismSlow, GenerateWritesIdenticalFilesForOneAndTwoThreadsAndTwoRuns) {
  BSGEN_REQUIRE_MESH(mesh, "bahamas.14");
  bsgen::test::TempDir dir;
  std::map<std::string, std::string> first;
  int run_index = 0;
  for (const int threads : {1, 2, 2}) {
    const fs::path out = dir / ("run" + std::to_string(run_index++));
    std::string log;
    ASSERT_EQ(run_command(cli_path() + " -q --threads " + std::to_string(threads) + " generate " + mesh.string() +
                              " --blocks 84 --block-elements 32 --ranks 4 --stages -o " + out.string(),
                          &log),
              0)
        << log;
    const auto files = output_files(out);
    if (first.empty()) {
      // The run wrote every kind of output, so the comparison below covers them all.
      for (const char* f : {"grid.vtu", "grid.14", "grid.15", "grid.nc", "report.json", "overview.png", "quality.png",
                            "stages.png", "cfl.png", "exastencils/bahamas.bsg", "exastencils/b3_5.block",
                            "exastencils/bath_b0_5.txt", "exastencils/maskLower_b2_5.txt"})
        EXPECT_TRUE(files.count(f)) << f;
      first = files;
      continue;
    }
    std::vector<std::string> names_a, names_b;
    for (const auto& [k, v] : first)
      names_a.push_back(k);
    for (const auto& [k, v] : files)
      names_b.push_back(k);
    ASSERT_EQ(names_a, names_b) << "run " << run_index - 1 << " (" << threads << " threads) wrote other files";
    for (const auto& [name, bytes] : first) {
      const std::string& other = files.at(name);
      EXPECT_TRUE(bytes == other) << name << " differs between run 0 (1 thread) and run " << run_index - 1 << " ("
                                  << threads << " threads): " << bytes.size() << " vs " << other.size() << " bytes";
    }
  }
}

} // namespace
