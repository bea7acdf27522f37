// Tests of `bsgen info`, `bsgen example` and `bsgen convert` through the CLI on built-in and hand-made meshes (the
// shared meshes: e2e_readers_test.cpp).

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

#include "bsgen/io/fort14.hpp"
#include "cli_json.hpp"
#include "test_support.hpp"

using bsgen::test::cli_path;
using bsgen::test::info_json;
using bsgen::test::run_command;

TEST(InfoCli, ExampleThenInfoThenConvert) {
  bsgen::test::TempDir dir;
  std::string out;
  ASSERT_EQ(run_command(cli_path() + " example archipelago --seed 3 -o " + (dir / "a.14").string(), &out), 0) << out;
  auto j = info_json((dir / "a.14").string());
  EXPECT_EQ(j["islands"], 7);
  EXPECT_GE(j["quality"]["min"].get<double>(), 0.5);
  EXPECT_EQ(j["open_boundaries"]["segments"], 1);
  // convert to .msh and back to .14 keeps the mesh.
  ASSERT_EQ(run_command(cli_path() + " convert " + (dir / "a.14").string() + " -o " + (dir / "a.msh").string(), &out),
            0)
      << out;
  ASSERT_EQ(run_command(cli_path() + " convert " + (dir / "a.msh").string() + " -o " + (dir / "b.14").string(), &out),
            0)
      << out;
  auto k = info_json((dir / "b.14").string());
  EXPECT_EQ(k["triangles"], j["triangles"]);
  EXPECT_EQ(k["islands"], 7);
  EXPECT_EQ(k["boundary"]["open_sea"]["edges"], j["boundary"]["open_sea"]["edges"]);
  ASSERT_EQ(run_command(cli_path() + " convert " + (dir / "a.14").string() + " -o " + (dir / "a.vtu").string(), &out),
            0)
      << out;
  EXPECT_TRUE(std::filesystem::file_size(dir / "a.vtu") > 1000);
}

TEST(InfoCli, BadInputExitsWithCode2AndNamesFileAndLine) {
  bsgen::test::TempDir dir;
  bsgen::test::write_file(dir / "bad.14", "title\n2 4\n1 0 0 1\n2 1 0 1\n3 0 1 1\n4 1 1 nan\n1 3 1 2 3\n2 3 2 4 3\n");
  std::string out;
  EXPECT_EQ(run_command(cli_path() + " info " + (dir / "bad.14").string(), &out), 2);
  EXPECT_NE(out.find("bad.14:6:"), std::string::npos) << out;
  EXPECT_EQ(run_command(cli_path() + " info " + (dir / "missing.14").string(), &out), 2);
  EXPECT_NE(out.find("missing.14: mesh not found"), std::string::npos) << out;
  EXPECT_EQ(run_command(cli_path() + " example nowhere -o " + (dir / "x.14").string(), &out), 2);
  EXPECT_EQ(run_command(cli_path() + " example harbour --size -3 -o " + (dir / "x.14").string(), &out), 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.14"));
  // A failed write leaves no partial file behind.
  EXPECT_EQ(run_command(cli_path() + " convert " + (dir / "bad.14").string() + " -o " + (dir / "y.14").string(), &out),
            2);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()) || !std::filesystem::exists(dir / "y.14"));
}

TEST(InfoCli, SquareCountsItsBoundaryKindsLengthsAndQuality) {
  // 4 × 4 cells of 1 km, each split into two right isosceles triangles (mean ratio √3/2): the south side an open
  // segment, the other three sides one land segment; then the same without the land list.
  bsgen::OceanMesh m = bsgen::test::grid_mesh(4, 4, 1000.0);
  m.segments.push_back(bsgen::test::open_segment({0, 1, 2, 3, 4}));
  bsgen::BoundarySegment land;
  land.nodes = {4, 9, 14, 19, 24, 23, 22, 21, 20, 15, 10, 5, 0};
  m.segments.push_back(land);
  bsgen::test::TempDir dir;
  bsgen::io::write_fort14(m, (dir / "square.14").string());
  auto j = info_json((dir / "square.14").string());
  EXPECT_EQ(j["nodes"], 25);
  EXPECT_EQ(j["triangles"], 32);
  EXPECT_EQ(j["open_boundaries"]["segments"], 1);
  EXPECT_EQ(j["open_boundaries"]["nodes"], 5);
  EXPECT_EQ(j["boundary"]["open_sea"]["edges"], 4);
  EXPECT_DOUBLE_EQ(j["boundary"]["open_sea"]["length_m"].get<double>(), 4000.0);
  EXPECT_EQ(j["boundary"]["land"]["edges"], 12);
  EXPECT_EQ(j["boundary"]["land"]["segments"], 1);
  EXPECT_DOUBLE_EQ(j["boundary"]["land"]["length_m"].get<double>(), 12000.0);
  EXPECT_EQ(j["boundary"]["island"]["edges"], 0);
  EXPECT_EQ(j["unlisted_boundary_edges"], 0);
  EXPECT_EQ(j["islands"], 0);
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["coordinates"]["system"], "cartesian");
  EXPECT_EQ(j["quality"]["inverted"], 0);
  EXPECT_NEAR(j["quality"]["min"].get<double>(), std::sqrt(3.0) / 2, 1e-12);
  EXPECT_NEAR(j["quality"]["mean"].get<double>(), std::sqrt(3.0) / 2, 1e-12);
  // Without the land list its edges are still land, now unlisted.
  m.segments.pop_back();
  bsgen::io::write_fort14(m, (dir / "open_only.14").string());
  j = info_json((dir / "open_only.14").string());
  EXPECT_EQ(j["unlisted_boundary_edges"], 12);
  EXPECT_EQ(j["boundary"]["land"]["edges"], 12);
  EXPECT_EQ(j["boundary"]["land"]["segments"], 0);
  EXPECT_EQ(j["boundary"]["open_sea"]["edges"], 4);
}
