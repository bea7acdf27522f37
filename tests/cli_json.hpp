#pragma once
// The CLI's outputs as the tests read them: `bsgen info --json`, and the files of an output folder.

#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace bsgen::test {

/// The JSON that `bsgen info --json` prints for `mesh` (expects exit code 0).
inline nlohmann::json info_json(const std::string& mesh) {
  std::string out;
  int rc = run_command(cli_path() + " info --json '" + mesh + "' 2>/dev/null", &out);
  EXPECT_EQ(rc, 0) << out;
  return nlohmann::json::parse(out);
}

/// Every file under `dir` (relative path → contents); report.json with its timings removed.
inline std::map<std::string, std::string> output_files(const std::filesystem::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = std::filesystem::relative(e.path(), dir).generic_string();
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

} // namespace bsgen::test
