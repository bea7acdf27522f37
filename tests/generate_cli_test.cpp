// `bsgen generate` from the command line: the files it writes, the report's documented keys, its refusals.

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace {

using bsgen::test::cli_path;
using bsgen::test::run_command;

TEST(GenerateCli, ArchipelagoWritesGridAndReport) {
  bsgen::test::TempDir dir;
  std::string out;
  const std::string mesh = (dir / "a.14").string(), folder = (dir / "out").string();
  ASSERT_EQ(run_command(cli_path() + " -q example archipelago -o " + mesh, &out), 0) << out;
  ASSERT_EQ(
      run_command(cli_path() + " generate " + mesh + " --blocks 40 --block-elements 32 --ranks 4 -o " + folder, &out),
      0)
      << out;
  EXPECT_NE(out.find("wrote"), std::string::npos) << out;
  const auto j = nlohmann::json::parse(bsgen::test::read_text_file(dir / "out" / "report.json"));
  for (const char* key : {"blocks", "elements_per_block", "nodes_per_block_edge", "triangles", "active_triangles",
                          "masked_fraction", "quality", "cfl", "input", "timings_s", "fidelity", "boundary"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["blocks"], 40);
  EXPECT_EQ(j["elements_per_block"], 32);
  EXPECT_EQ(j["nodes_per_block_edge"], 5);
  EXPECT_EQ(j["triangles"], 40 * 32);
  const double mu = j["masked_fraction"];
  EXPECT_NEAR(mu, 1.0 - j["active_triangles"].get<double>() / 1280.0, 1e-12);
  EXPECT_EQ(j["quality"]["histogram"].size(), 10u);
  EXPECT_GE(j["quality"]["min"].get<double>(), 0.3);
  EXPECT_EQ(j["quality"]["inverted_all"], 0);
  EXPECT_TRUE(j["timings_s"].contains("total"));
  EXPECT_TRUE(j["fidelity"].contains("hausdorff_m"));
  EXPECT_EQ(j["ranks"], 4);
  EXPECT_EQ(j["fragments_per_rank"], (std::vector<int>{10, 10, 10, 10}));
  EXPECT_LT(j["rank_shared_sides"].get<int>(), j["index_order"]["rank_shared_sides"].get<int>());
  long long per_rank = 0;
  for (const auto& a : j["active_triangles_per_rank"])
    per_rank += a.get<long long>();
  EXPECT_EQ(per_rank, j["active_triangles"].get<long long>());

  // Every documented file is there; grid.14 is a valid mesh of the active triangles.
  for (const char* f : {"grid.vtu", "grid.14", "grid.nc", "overview.png", "exastencils/a.bsg", "exastencils/b0_5.block",
                        "exastencils/maskLower_b3_5.txt"})
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
  if (std::filesystem::exists("/usr/bin/ncdump")) {
    ASSERT_EQ(run_command("/usr/bin/ncdump -h " + (dir / "out" / "grid.nc").string(), &out), 0) << out;
    EXPECT_NE(out.find("cf_role = \"mesh_topology\""), std::string::npos) << out;
    EXPECT_NE(out.find("UGRID-1.0"), std::string::npos) << out;
  }
  // A non-empty output folder needs --force.
  const std::string again = cli_path() + " -q generate " + mesh + " --blocks 40 --block-elements 32 -o " + folder;
  EXPECT_EQ(run_command(again, &out), 2);
  EXPECT_NE(out.find("--force"), std::string::npos) << out;
  EXPECT_EQ(run_command(again + " --force", &out), 0) << out;
  ASSERT_EQ(run_command(cli_path() + " info --json " + (dir / "out" / "grid.14").string(), &out), 0) << out;
  const auto info = nlohmann::json::parse(out);
  EXPECT_EQ(info["triangles"], j["active_triangles"]);
  EXPECT_GE(info["islands"].get<int>(), 1); // the large island at least (small ones depend on the resolution)

  // grid.vtu: every triangle with the documented arrays.
  const std::string vtu = bsgen::test::read_text_file(dir / "out" / "grid.vtu");
  EXPECT_NE(vtu.find("NumberOfCells=\"1280\""), std::string::npos);
  for (const char* name : {"\"block\"", "\"mask\"", "\"quality\"", "\"cfl\"", "\"depth\""})
    EXPECT_NE(vtu.find(std::string("Name=") + name), std::string::npos) << name;
}

TEST(GenerateCli, RefusesImpossibleOptionsWithCode2) {
  bsgen::test::TempDir dir;
  std::string out;
  const std::string mesh = (dir / "a.14").string();
  ASSERT_EQ(run_command(cli_path() + " -q example harbour -o " + mesh, &out), 0) << out;
  EXPECT_EQ(run_command(cli_path() + " generate " + mesh + " --blocks 10 -U 100 -o " + (dir / "o").string(), &out), 2);
  EXPECT_NE(out.find("2·(n−1)²"), std::string::npos) << out;
  EXPECT_NE(out.find("98 or 128"), std::string::npos) << out;
  EXPECT_EQ(run_command(cli_path() + " generate " + mesh + " --blocks 0 -o " + (dir / "o").string(), &out), 2);
  EXPECT_EQ(run_command(cli_path() + " generate " + mesh + " --blocks 40 --ranks 3 -o " + (dir / "o").string(), &out),
            2);
  EXPECT_NE(out.find("nearest valid: --blocks 39"), std::string::npos) << out;
  EXPECT_EQ(run_command(cli_path() + " generate " + (dir / "none.14").string() + " --blocks 5", &out), 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "o" / "report.json"));
}

} // namespace
