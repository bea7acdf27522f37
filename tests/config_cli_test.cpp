// `--config FILE`: every generate option settable in TOML, the effective config written to OUT repeats the run, and
// bad files are refused with their file and line.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace {

using bsgen::test::cli_path;
using bsgen::test::read_text_file;
using bsgen::test::run_command;
using bsgen::test::TempDir;
using bsgen::test::write_file;

/// A fresh folder with the archipelago example as `mesh_`.
class ConfigCli : public bsgen::test::ArchipelagoMeshTest {};

TEST_F(ConfigCli, EffectiveConfigRepeatsTheRunAndCommandLineOverrides) {
  std::string out;
  const std::string first = (dir_ / "g1").string(), again = (dir_ / "g2").string(), other = (dir_ / "g3").string();
  ASSERT_EQ(run_command(cli_path() + " -q generate " + mesh_ + " -b 24 -U 32 -P 4 --q-hat 0.3 -o " + first, &out), 0)
      << out;
  const std::string config = read_text_file(dir_ / "g1" / "config.toml");
  EXPECT_NE(config.find("generate.blocks=24"), std::string::npos) << config;
  EXPECT_NE(config.find("generate.ranks=4"), std::string::npos) << config;
  EXPECT_NE(config.find("generate.q-hat=0.3"), std::string::npos) << config;
  EXPECT_NE(config.find("generate.outside-size-factor=16"), std::string::npos) << config; // defaults are written too
  EXPECT_EQ(config.find("output"), std::string::npos) << config; // where the run went is not part of it

  // `generate --config` and `--config … generate` are the same; the rerun gives the same bytes.
  ASSERT_EQ(run_command(cli_path() + " -q generate --config " + (dir_ / "g1" / "config.toml").string() + " -o " + again,
                        &out),
            0)
      << out;
  for (const char* f : {"grid.14", "grid.vtu", "config.toml"})
    EXPECT_EQ(read_text_file(dir_ / "g1" / f), read_text_file(dir_ / "g2" / f)) << f;
  const auto j = nlohmann::json::parse(read_text_file(dir_ / "g1" / "report.json"));
  EXPECT_NE(std::find(j["files"].begin(), j["files"].end(), "config.toml"), j["files"].end());

  // A hand-written file in sections; the command line wins over it.
  write_file(dir_ / "run.toml",
             "threads = 1\n[generate]\nmesh = \"" + mesh_ + "\"\nblocks = 24\nblock-elements = 32\n");
  ASSERT_EQ(
      run_command(cli_path() + " -q --config " + (dir_ / "run.toml").string() + " generate -b 28 -o " + other, &out), 0)
      << out;
  const auto k = nlohmann::json::parse(read_text_file(dir_ / "g3" / "report.json"));
  EXPECT_EQ(k["blocks"], 28);
  EXPECT_EQ(k["triangles"], 28 * 32);
}

// What turns something off is repeated as given: the flag --no-cfl-raise (CLI11's negated flags printed their bound
// value instead) and an option set to false (left out before, so a rerun from config.toml undid both).
TEST_F(ConfigCli, OffSettingsAreRepeated) {
  std::string out;
  for (const bool off : {true, false}) {
    const std::string dir = (dir_ / (off ? "off" : "on")).string();
    ASSERT_EQ(run_command(cli_path() + " -q generate " + mesh_ + " -b 12 -U 32" +
                              (off ? " --no-cfl-raise --keep-land-closed false" : "") + " -o " + dir,
                          &out),
              0)
        << out;
    const std::string config = read_text_file(std::filesystem::path(dir) / "config.toml");
    EXPECT_EQ(config.find("generate.no-cfl-raise=true") != std::string::npos, off) << config;
    EXPECT_EQ(config.find("no-cfl-raise=false"), std::string::npos) << config;
    EXPECT_NE(config.find(off ? "generate.keep-land-closed=false" : "generate.keep-land-closed=1"), std::string::npos)
        << config;
  }
}

TEST_F(ConfigCli, BadFilesNameFileAndLine) {
  std::string out;
  const std::string bad1 = (dir_ / "bad1.toml").string(), bad2 = (dir_ / "bad2.toml").string();
  write_file(bad1, "[generate]\nblocks = 24\nbogus = 1\n");
  EXPECT_EQ(run_command(cli_path() + " generate " + mesh_ + " --config " + bad1 + " -o " + (dir_ / "x").string(), &out),
            2);
  EXPECT_NE(out.find(bad1 + ":3:"), std::string::npos) << out;
  write_file(bad2, "[generate]\nblocks = 24\n\nq-hat = abc\n");
  EXPECT_EQ(run_command(cli_path() + " generate " + mesh_ + " --config " + bad2 + " -o " + (dir_ / "x").string(), &out),
            2);
  EXPECT_NE(out.find(bad2 + ":4:"), std::string::npos) << out;
  EXPECT_EQ(run_command(cli_path() + " generate " + mesh_ + " --config " + (dir_ / "missing.toml").string(), &out), 2);
  EXPECT_NE(out.find("missing.toml"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "x"));
}

TEST(HelpCli, HelpShowsExamplesAndAdvancedOptions) {
  std::string out;
  ASSERT_EQ(run_command(cli_path() + " --help", &out), 0);
  EXPECT_NE(out.find("Examples:"), std::string::npos) << out;
  EXPECT_NE(out.find("--config"), std::string::npos) << out;
  ASSERT_EQ(run_command(cli_path() + " generate --help", &out), 0);
  EXPECT_NE(out.find("Examples:"), std::string::npos) << out;
  EXPECT_NE(out.find("--q-hat"), std::string::npos) << out;
  EXPECT_NE(out.find("Advanced"), std::string::npos) << out;
}

} // namespace
