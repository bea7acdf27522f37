// The grid's ADCIRC/UTBEST files on their own: `bsgen simulate OUT/grid.14` (grid.15 beside it, as a UTBEST-style run
// of the grid's files sees them) gives the station series of `bsgen simulate OUT`; forcing that gives no tide is
// refused unless --allow-no-tide. On the built-in inlet example with its fort.15 (the shared Bahamas mesh with its
// fort.17: e2e_solver_test.cpp).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace bsgen {
namespace {

namespace fs = std::filesystem;
using test::cli_path;
using test::run_command;

/// Writes the inlet example (`inlet.14` and its forcing `inlet.15`) into `dir`; returns the mesh's path.
std::string write_inlet(const test::TempDir& dir) {
  const std::string mesh = (dir / "inlet.14").string();
  std::string out;
  EXPECT_EQ(run_command(cli_path() + " -q example inlet --size 100 -o " + mesh, &out), 0) << out;
  EXPECT_TRUE(fs::exists(dir / "inlet.15")) << out;
  return mesh;
}

/// The station elevations of OUT/stations.csv, a row per time (the time column left out).
std::vector<std::vector<double>> station_rows(const fs::path& out) {
  std::vector<std::vector<double>> rows;
  const auto lines = test::split_lines(test::read_text_file(out / "stations.csv"));
  for (std::size_t k = 1; k < lines.size(); ++k) {
    std::istringstream line(lines[k]);
    std::string value;
    std::getline(line, value, ','); // the time
    rows.emplace_back();
    while (std::getline(line, value, ','))
      rows.back().push_back(std::stod(value));
  }
  return rows;
}

TEST(GridFilesCli, InletGrid14AloneSimulatesLikeTheFolder) {
  test::TempDir dir;
  std::string log;
  const fs::path grid = dir / "grid";
  ASSERT_EQ(
      run_command(cli_path() + " -q generate " + write_inlet(dir) + " -b 24 -U 32 -P 2 -o " + grid.string(), &log), 0)
      << log;
  ASSERT_TRUE(fs::exists(grid / "grid.15")) << "the input's forcing is a fort.15: the grid gets one";
  // The folder, then its grid.14 alone (grid.15 found beside it): the same cells, the same forcing.
  const auto simulate = [&](const fs::path& input, const fs::path& out) {
    EXPECT_EQ(run_command(cli_path() + " simulate " + input.string() + " --days 0.05 --interval 600 -o " + out.string(),
                          &log),
              0)
        << log;
    return nlohmann::json::parse(test::read_text_file(out / "simulate.json"));
  };
  const auto folder = simulate(grid, dir / "folder");
  const auto files = simulate(grid / "grid.14", dir / "files");
  EXPECT_EQ(log.find("held at"), std::string::npos) << "the open boundary is forced: " << log;
  EXPECT_EQ(files["tide_source"], "fort.15 tables"); // grid.15's tables, rewritten for the grid's open nodes
  EXPECT_EQ(files["cells"], folder["cells"]);
  const auto a = station_rows(dir / "folder"), b = station_rows(dir / "files");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 2u);
  double range = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].size(), 8u) << "the inlet's eight stations, all inside the grid";
    ASSERT_EQ(b[k].size(), a[k].size());
    for (std::size_t s = 0; s < a[k].size(); ++s) {
      EXPECT_NEAR(b[k][s], a[k][s], 1e-9) << "time " << k << ", station " << s;
      range = std::max(range, std::abs(a[k][s]));
    }
  }
  EXPECT_GT(range, 1e-3) << "the tide reaches the stations";
}

TEST(GridFilesCli, ForcingWithoutConstituentsIsRefusedUnlessAllowed) {
  test::TempDir dir;
  const std::string mesh = write_inlet(dir);
  // NBFR 0: the constituent lines and EMO/EFA tables between NBFR and ANGINN left out, so nothing forces the open
  // boundary.
  std::vector<std::string> kept;
  bool in_forcing = false;
  for (const auto& l : test::split_lines(test::read_text_file(dir / "inlet.15"))) {
    if (l.find("! ANGINN") != std::string::npos) in_forcing = false;
    if (l.find("! NBFR") != std::string::npos) {
      kept.push_back("0 ! NBFR");
      in_forcing = true;
    } else if (!in_forcing) {
      kept.push_back(l);
    }
  }
  test::write_file(dir / "inlet.15", test::join_lines(kept));
  std::string out;
  const std::string run = cli_path() + " simulate " + mesh + " --days 0.02 -o ";
  EXPECT_EQ(run_command(run + (dir / "x").string(), &out), 2) << out;
  EXPECT_NE(out.find("no tide at any of the"), std::string::npos) << out;
  EXPECT_NE(out.find("(NBFR = 0)"), std::string::npos) << out;
  EXPECT_NE(out.find("--allow-no-tide"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "x"));
  EXPECT_EQ(run_command(run + (dir / "y").string() + " --allow-no-tide", &out), 0) << out;
  // The open boundary held at η = 0 over a lake at rest: every station stays at rest.
  const auto rows = station_rows(dir / "y");
  ASSERT_GT(rows.size(), 1u);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].size(), 8u);
    for (const double eta : rows[k])
      EXPECT_LT(std::abs(eta), 1e-12) << "time " << k;
  }
}

} // namespace
} // namespace bsgen
