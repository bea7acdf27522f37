// The command line as a user meets it: --version, common options anywhere, one-line reasons with exit code 2 for bad
// input, ranges in words, suggestions for typos, TOML key errors, -o required, --force replacing a whole folder,
// what is skipped or moved said on the console.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <regex>

#include <nlohmann/json.hpp>

#include "bsgen/core/version.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

namespace fs = std::filesystem;
using test::cli_path;
using test::read_text_file;
using test::run_command;
using test::TempDir;
using test::write_file;

/// Lines of `out` that report an error ("error: …").
std::vector<std::string> error_lines(const std::string& out) {
  std::vector<std::string> lines;
  for (const auto& l : test::split_lines(out))
    if (l.find("error") != std::string::npos) lines.push_back(l);
  return lines;
}

/// A fresh folder with the archipelago example as `mesh_`.
class Cli : public test::ArchipelagoMeshTest {};

TEST(CliVersion, VersionFromTheProjectEverywhere) {
  std::string out;
  ASSERT_EQ(run_command(cli_path() + " --version", &out), 0) << out;
  EXPECT_EQ(out, "bsgen " + std::string(version()) + "\n");
  EXPECT_TRUE(std::regex_match(std::string(version()), std::regex(R"(\d+\.\d+\.\d+)"))) << version();
}

TEST_F(Cli, CommonOptionsAreAcceptedAfterTheCommand) {
  std::string out;
  const std::string g = (dir_ / "g").string();
  ASSERT_EQ(run_command(cli_path() + " generate " + mesh_ + " -b 20 -U 32 -o " + g + " --threads 1 -q", &out), 0)
      << out;
  // -q after the command silences the run: no stage lines, no summary (sanitizer builds may add their own lines).
  EXPECT_EQ(out.find("wrote"), std::string::npos) << out;
  EXPECT_EQ(out.find("adapt "), std::string::npos) << out;
  const auto j = nlohmann::json::parse(read_text_file(dir_ / "g" / "report.json"));
  EXPECT_EQ(j["bsgen_version"], std::string(version()));
  ASSERT_EQ(run_command(cli_path() + " info " + mesh_ + " -v", &out), 0) << out;
  ASSERT_EQ(run_command(cli_path() + " blocks " + mesh_ + " -b 20 -q --threads 2 -o " + (dir_ / "b").string(), &out), 0)
      << out;
  EXPECT_EQ(nlohmann::json::parse(read_text_file(dir_ / "b" / "blocks.json"))["bsgen_version"], std::string(version()));
}

TEST_F(Cli, UnreadableInputGivesOneLineAndCode2) {
  std::string out;
  // A folder as the mesh (was: std::bad_alloc, exit 1).
  EXPECT_EQ(run_command(cli_path() + " generate " + dir_.path().string() + " -b 20 -o " + (dir_ / "o").string(), &out),
            2);
  ASSERT_EQ(error_lines(out).size(), 1u) << out;
  EXPECT_NE(out.find("is a folder, not a mesh file"), std::string::npos) << out;
  EXPECT_EQ(run_command(cli_path() + " info " + dir_.path().string(), &out), 2);
  EXPECT_NE(out.find("is a folder"), std::string::npos) << out;
  // A missing file, and a link to nothing.
  fs::create_symlink(dir_ / "nowhere.14", dir_ / "link.14");
  EXPECT_EQ(run_command(cli_path() + " info " + (dir_ / "link.14").string(), &out), 2);
  ASSERT_EQ(error_lines(out).size(), 1u) << out;
  EXPECT_NE(out.find("link.14: mesh not found"), std::string::npos) << out;
  EXPECT_EQ(
      run_command(cli_path() + " convert " + (dir_ / "none.14").string() + " -o " + (dir_ / "x.vtu").string(), &out),
      2);
  EXPECT_NE(out.find("none.14"), std::string::npos) << out;
  // A missing forcing file.
  EXPECT_EQ(run_command(cli_path() + " info " + mesh_ + " --forcing " + (dir_ / "no.15").string(), &out), 2);
  EXPECT_NE(out.find("no.15: forcing not found"), std::string::npos) << out;
  // A file without read permission (root reads everything: then only the other cases apply).
  if (::geteuid() != 0) {
    write_file(dir_ / "secret.14", read_text_file(mesh_));
    fs::permissions(dir_ / "secret.14", fs::perms::none);
    EXPECT_EQ(run_command(cli_path() + " info " + (dir_ / "secret.14").string(), &out), 2);
    EXPECT_NE(out.find("cannot be read"), std::string::npos) << out;
  }
  EXPECT_FALSE(fs::exists(dir_ / "o"));
}

TEST_F(Cli, RangesInWordsAndSuggestions) {
  std::string out;
  const std::string o = " -o " + (dir_ / "o").string();
  EXPECT_EQ(run_command(cli_path() + " generate " + mesh_ + " --blocks 0" + o, &out), 2);
  EXPECT_NE(out.find("--blocks: must be at least 1 (got 0)"), std::string::npos) << out;
  EXPECT_EQ(out.find("e+308"), std::string::npos) << out;
  EXPECT_LT(out.size(), 200u) << out;
  EXPECT_EQ(run_command(cli_path() + " generate " + mesh_ + " -b 20 --q-hat 1.5" + o, &out), 2);
  EXPECT_NE(out.find("--q-hat: must be between 0 and 1 (got 1.5)"), std::string::npos) << out;
  EXPECT_EQ(run_command(cli_path() + " simulate " + mesh_ + " --days -1" + o, &out), 2);
  EXPECT_NE(out.find("--days: must be greater than 0 (got -1)"), std::string::npos) << out;
  // A mistyped option, and a mistyped command.
  EXPECT_EQ(run_command(cli_path() + " generate " + mesh_ + " --blokcs 20" + o, &out), 2);
  EXPECT_NE(out.find("unknown option --blokcs for generate (did you mean --blocks?)"), std::string::npos) << out;
  EXPECT_EQ(run_command(cli_path() + " generate " + mesh_ + " -b 20 --stage" + o, &out), 2);
  EXPECT_NE(out.find("did you mean --stages?"), std::string::npos) << out;
  EXPECT_EQ(run_command(cli_path() + " genrate " + mesh_ + " -b 20" + o, &out), 2);
  EXPECT_NE(out.find("unknown command 'genrate' (did you mean 'generate'?)"), std::string::npos) << out;
  EXPECT_EQ(run_command(cli_path(), &out), 2);
  EXPECT_NE(out.find("a command is required"), std::string::npos) << out;
  EXPECT_EQ(error_lines(out).size(), 1u) << out;
}

TEST_F(Cli, ConfigKeyErrorsNameTheNearestKey) {
  std::string out;
  const std::string bad = (dir_ / "bad.toml").string();
  write_file(bad, "[generate]\nblocks = 24\nblock-element = 32\n");
  EXPECT_EQ(run_command(cli_path() + " --config " + bad + " generate " + mesh_ + " -o " + (dir_ / "x").string(), &out),
            2);
  EXPECT_NE(out.find(bad + ":3: unknown key 'block-element' in [generate] (did you mean 'block-elements'?)"),
            std::string::npos)
      << out;
  EXPECT_EQ(out.find("INI"), std::string::npos) << out;
  write_file(bad, "thread = 2\n[generate]\nblocks = 24\n");
  EXPECT_EQ(run_command(cli_path() + " --config " + bad + " generate " + mesh_ + " -o " + (dir_ / "x").string(), &out),
            2);
  EXPECT_NE(out.find(bad + ":1: unknown key 'thread' at the top level (did you mean 'threads'?)"), std::string::npos)
      << out;
  write_file(bad, "[generat]\nblocks = 24\n");
  EXPECT_EQ(run_command(cli_path() + " --config " + bad + " generate " + mesh_ + " -o " + (dir_ / "x").string(), &out),
            2);
  EXPECT_NE(out.find("unknown section [generat] (did you mean 'generate'?)"), std::string::npos) << out;
}

TEST_F(Cli, OutputIsRequiredForCommandsThatWrite) {
  std::string out;
  for (const std::string& cmd : {std::string(" generate ") + mesh_ + " -b 20", " blocks " + mesh_ + " -b 20",
                                 " simulate " + mesh_ + " --days 0.1", " convert " + mesh_}) {
    EXPECT_EQ(run_command("cd " + dir_.path().string() + " && " + cli_path() + cmd, &out), 2) << cmd;
    EXPECT_NE(out.find("--output is required"), std::string::npos) << cmd << ": " << out;
  }
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  EXPECT_FALSE(fs::exists(dir_ / "sim"));
}

TEST_F(Cli, ForceReplacesAnEarlierOutputAsAWhole) {
  std::string out;
  const std::string g = (dir_ / "g").string();
  const std::string run = cli_path() + " -q generate " + mesh_ + " -b 20 -U 32 -o " + g;
  ASSERT_EQ(run_command(run + " --stages", &out), 0) << out;
  ASSERT_TRUE(fs::exists(dir_ / "g" / "stages.png"));
  ASSERT_TRUE(fs::exists(dir_ / "g" / "exastencils"));
  EXPECT_EQ(run_command(run, &out), 2);
  EXPECT_NE(out.find("use --force"), std::string::npos) << out;
  // -U 72: no ExaStencils files, no stages: neither may be left from the first run.
  ASSERT_EQ(run_command(cli_path() + " generate " + mesh_ + " -b 20 -U 72 --force -o " + g, &out), 0) << out;
  EXPECT_FALSE(fs::exists(dir_ / "g" / "stages.png"));
  EXPECT_FALSE(fs::exists(dir_ / "g" / "cfl.png"));
  EXPECT_FALSE(fs::exists(dir_ / "g" / "exastencils"));
  // The skipped ExaStencils files are said on the console, not only in report.json.
  EXPECT_NE(out.find("warning: exastencils/ not written: n = 7"), std::string::npos) << out;
  const auto j = nlohmann::json::parse(read_text_file(dir_ / "g" / "report.json"));
  EXPECT_EQ(j["elements_per_block"], 72);
  // No staging folder is left beside it.
  for (const auto& e : fs::directory_iterator(dir_.path()))
    EXPECT_EQ(e.path().filename().string().find(".bsgen-"), std::string::npos) << e.path();

  // A folder that bsgen did not write is refused even with --force, and left alone.
  fs::create_directories(dir_ / "mine");
  write_file(dir_ / "mine" / "thesis.tex", "years of work");
  EXPECT_EQ(
      run_command(cli_path() + " generate " + mesh_ + " -b 20 -U 32 --force -o " + (dir_ / "mine").string(), &out), 2);
  EXPECT_NE(out.find("not written by bsgen"), std::string::npos) << out;
  EXPECT_EQ(read_text_file(dir_ / "mine" / "thesis.tex"), "years of work");
  // Nor is a bsgen folder the user added a file to.
  write_file(dir_ / "g" / "notes.txt", "mine");
  EXPECT_EQ(run_command(run + " --force", &out), 2);
  EXPECT_NE(out.find("notes.txt"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir_ / "g" / "notes.txt"));
}

TEST_F(Cli, InterruptedForceLeavesTheEarlierRun) {
  std::string out;
  const std::string g = (dir_ / "g").string();
  ASSERT_EQ(run_command(cli_path() + " -q generate " + mesh_ + " -b 20 -U 32 -o " + g, &out), 0) << out;
  const std::string before = read_text_file(dir_ / "g" / "grid.14");
  // A run that takes a few seconds, interrupted after one.
  const int rc = run_command("timeout --preserve-status -s INT 1 " + cli_path() + " -q generate " + mesh_ +
                                 " -b 200 -U 512 --force -o " + g,
                             &out);
  EXPECT_EQ(rc, 130) << out;
  EXPECT_EQ(read_text_file(dir_ / "g" / "grid.14"), before);
  const auto j = nlohmann::json::parse(read_text_file(dir_ / "g" / "report.json"));
  EXPECT_EQ(j["blocks"], 20);
  for (const auto& e : fs::directory_iterator(dir_.path()))
    EXPECT_EQ(e.path().filename().string().find(".bsgen-"), std::string::npos) << e.path();
}

} // namespace
} // namespace bsgen
