// OutputFolder: an output folder replaced as a whole, never mixed, never one bsgen did not write.

#include "bsgen/output/output_folder.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "bsgen/core/cancellation.hpp"
#include "bsgen/core/error.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

namespace fs = std::filesystem;

output::OutputFolderRules rules() { return {{"report.json"}, {"grid.vtu", "stages.png", "exastencils"}}; }

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir))
    ++n;
  return n;
}

TEST(OutputFolder, NewFolderAppearsOnlyOnCommit) {
  test::TempDir dir;
  const fs::path out = dir / "out";
  {
    output::OutputFolder f(out, false, rules());
    EXPECT_FALSE(f.replaces());
    test::write_file(f.staging() / "grid.vtu", "new");
    EXPECT_FALSE(fs::exists(out)) << "nothing at the final path before commit";
    EXPECT_EQ(f.staging().parent_path(), dir.path());
    f.commit();
  }
  EXPECT_EQ(test::read_text_file(out / "grid.vtu"), "new");
  EXPECT_EQ(entries(dir.path()), 1u) << "no staging folder left";
  // Without commit (a failed or interrupted run) the staging folder goes and nothing appears.
  {
    output::OutputFolder f(dir / "other", false, rules());
    test::write_file(f.staging() / "grid.vtu", "x");
  }
  EXPECT_FALSE(fs::exists(dir / "other"));
  EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(OutputFolder, ReplacesAnEarlierOutputAsAWhole) {
  test::TempDir dir;
  const fs::path out = dir / "out";
  fs::create_directories(out / "exastencils");
  test::write_file(out / "report.json", "{}");
  test::write_file(out / "stages.png", "old picture");
  test::write_file(out / "exastencils" / "a.bsg", "old");
  EXPECT_THROW(output::OutputFolder(out, false, rules()), OptionError) << "a non-empty folder needs --force";
  {
    output::OutputFolder f(out, true, rules());
    EXPECT_TRUE(f.replaces());
    test::write_file(f.staging() / "report.json", "{\"new\": 1}");
    test::write_file(f.staging() / "grid.vtu", "new");
    EXPECT_EQ(test::read_text_file(out / "stages.png"), "old picture") << "the earlier run stays until commit";
    f.commit();
  }
  EXPECT_EQ(test::read_text_file(out / "report.json"), "{\"new\": 1}");
  EXPECT_FALSE(fs::exists(out / "stages.png")) << "files of the earlier run do not survive";
  EXPECT_FALSE(fs::exists(out / "exastencils"));
  EXPECT_EQ(entries(dir.path()), 1u);
  // An interrupted replacement leaves the earlier run as it was.
  {
    output::OutputFolder f(out, true, rules());
    test::write_file(f.staging() / "report.json", "{\"newer\": 1}");
    request_cancellation(2);
    EXPECT_THROW(f.commit(), Cancelled);
    clear_cancellation();
  }
  EXPECT_EQ(test::read_text_file(out / "report.json"), "{\"new\": 1}");
  EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(OutputFolder, RefusesWhatBsgenDidNotWrite) {
  test::TempDir dir;
  const fs::path out = dir / "mine";
  fs::create_directories(out);
  test::write_file(out / "notes.txt", "the user's");
  try {
    output::OutputFolder f(out, true, rules());
    ADD_FAILURE() << "a folder without a bsgen report was accepted";
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("not written by bsgen"), std::string::npos) << e.what();
  }
  // A bsgen output with a file of the user's in it: refused too, naming it.
  test::write_file(out / "report.json", "{}");
  try {
    output::OutputFolder f(out, true, rules());
    ADD_FAILURE() << "a folder with a foreign file was accepted";
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("notes.txt"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::read_text_file(out / "notes.txt"), "the user's");
  // A file where the folder should be.
  test::write_file(dir / "plain", "x");
  EXPECT_THROW(output::OutputFolder(dir / "plain", true, rules()), OptionError);
  // An empty folder is fine without --force.
  fs::create_directories(dir / "empty");
  output::OutputFolder f(dir / "empty", false, rules());
  test::write_file(f.staging() / "grid.vtu", "v");
  f.commit();
  EXPECT_EQ(test::read_text_file(dir / "empty" / "grid.vtu"), "v");
}

} // namespace
} // namespace bsgen
