// End-to-end tests of `bsgen simulate` and the solver on ../shared/meshes, each skipped with a message where absent.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <initializer_list>

#include <nlohmann/json.hpp>

#include "bsgen/io/load_mesh.hpp"
#include "bsgen/solve/shallow_water.hpp"
#include "bsgen/solve/sw_mesh.hpp"
#include "bsgen/solve/tidal_forcing.hpp"
#include "solve_checks.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace bsgen::test::e2e_solver {

// ---- A generated grid's ADCIRC/UTBEST files on their own (unit tests: adcirc_set_cli_test.cpp)

TEST(GridFilesCliSlow, BahamasGrid14AloneSimulatesLikeTheFolder) {
  BSGEN_REQUIRE_MESH(mesh, "bahamas.14");
  test::TempDir dir;
  std::string out;
  const std::string grid = (dir / "grid").string();
  ASSERT_EQ(run_command(cli_path() + " -q generate " + mesh.string() + " -b 84 -U 32 -P 4 -o " + grid, &out), 0) << out;
  ASSERT_TRUE(fs::exists(dir / "grid" / "grid.17")) << "the input's forcing is a fort.17: the grid gets one";
  const std::string days = " --days 1.5 --interval 600";
  ASSERT_EQ(run_command(cli_path() + " simulate " + grid + days + " -o " + (dir / "folder").string(), &out), 0) << out;
  ASSERT_EQ(run_command(cli_path() + " simulate " + (dir / "grid" / "grid.14").string() + days + " -o " +
                            (dir / "files").string(),
                        &out),
            0)
      << out;
  EXPECT_EQ(out.find("held at"), std::string::npos) << "the open boundary is forced: " << out;
  const auto sim = nlohmann::json::parse(test::read_text_file(dir / "files" / "simulate.json"));
  EXPECT_EQ(sim["tide_source"], "fort.17");
  ASSERT_EQ(run_command(cli_path() + " compare " + (dir / "folder" / "stations.csv").string() + " " +
                            (dir / "files" / "stations.csv").string() + " --skip-hours 12 --json",
                        &out),
            0)
      << out;
  const auto c = nlohmann::json::parse(out);
  ASSERT_GE(c["stations"].size(), 4u) << out;
  for (const auto& s : c["stations"]) {
    std::printf("[grid files] %s: rms %.3f %% of the range, max %.3f %%\n", s["name"].get<std::string>().c_str(),
                100 * s["rms_rel"].get<double>(), 100 * s["max_rel"].get<double>());
    EXPECT_LT(s["rms_rel"].get<double>(), 0.02) << s.dump();
  }
}

TEST(GridFilesCli, ForcingWithoutTideIsRefusedUnlessAllowed) {
  BSGEN_REQUIRE_MESH(mesh, "bahamas.14");
  test::TempDir dir;
  // The Bahamas fort.15 keeps its tide in the fort.17: without it nothing forces the open boundary.
  fs::copy_file(mesh, dir / "b.14");
  fs::copy_file(mesh.parent_path() / "bahamas.15", dir / "b.15");
  std::string out;
  const std::string run = cli_path() + " simulate " + (dir / "b.14").string() + " --days 0.05 -o ";
  EXPECT_EQ(run_command(run + (dir / "x").string(), &out), 2) << out;
  EXPECT_NE(out.find("no tide at any of the"), std::string::npos) << out;
  EXPECT_NE(out.find("--allow-no-tide"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "x"));
  EXPECT_EQ(run_command(run + (dir / "y").string() + " --allow-no-tide", &out), 0) << out;
  EXPECT_TRUE(fs::exists(dir / "y" / "stations.csv"));
  // A grid of it has no tidal values either (no tables, no fort.17, so none in grid.vtu): its folder is treated as
  // the mesh is, refused with the reason, run when allowed (it was refused for missing arrays even then).
  ASSERT_EQ(
      run_command(cli_path() + " -q generate " + (dir / "b.14").string() + " -b 40 -U 32 -o " + (dir / "grid").string(),
                  &out),
      0)
      << out;
  const std::string grid_run = cli_path() + " simulate " + (dir / "grid").string() + " --days 0.02 -o ";
  EXPECT_EQ(run_command(grid_run + (dir / "gx").string(), &out), 2) << out;
  EXPECT_NE(out.find("no EMO/EFA tables and no fort.17"), std::string::npos) << out;
  EXPECT_EQ(run_command(grid_run + (dir / "gy").string() + " --allow-no-tide", &out), 0) << out;
  EXPECT_TRUE(fs::exists(dir / "gy" / "stations.csv"));
}

// ---- The lake at rest over real bathymetry (unit tests: solve_shallow_water_test.cpp)

// The shared meshes' own bathymetry (dry land included), their open boundaries held at η = 0, quadratic friction and
// Coriolis: `steps` steps of both orders stay at rest to 1e-12 m (η, and the velocity, since q's round-off grows with
// g h², the pressure). Returns how many of the meshes were found.
int expect_shared_meshes_at_rest(std::initializer_list<const char*> names, int steps) {
  int tested = 0;
  for (const char* name : names) {
    const auto path = test::shared_mesh(name);
    if (path.empty()) continue;
    Diagnostics diag;
    io::LoadOptions lo;
    lo.auto_forcing = false;
    const io::LoadedMesh lm = io::load_mesh(path.string(), lo, diag);
    const SwMesh sw = build_sw_mesh(lm.metric);
    const EdgeTide tide(sw, uniform_tide(sw, {"M2", 2.0 * M_PI / kM2Period, 1.0, 0.0}, 0.0, 0.0), 0.0, 0.0, 0.0);
    for (int order : {1, 2}) {
      SolverOptions o;
      o.order = order;
      o.friction = FrictionLaw::Quadratic;
      o.coriolis = 7e-5;
      ShallowWaterSolver s(sw, tide, o);
      const double dt = s.stable_dt();
      for (int k = 0; k < steps; ++k)
        s.step(dt);
      const auto [max_eta, max_q] = rest_error(s, sw);
      double max_u = 0.0;
      for (std::size_t c = 0; c < sw.num_cells(); ++c)
        if (const double h = s.column(static_cast<int>(c)); h > 0.0)
          max_u = std::max(max_u, std::hypot(s.state().qx[c], s.state().qy[c]) / h);
      std::printf("%s order %d: %zu cells, max |eta - rest| %.2e m, max |u| %.2e m/s\n", name, order, sw.num_cells(),
                  max_eta, max_u);
      EXPECT_LT(max_eta, 1e-12) << name << " order " << order;
      EXPECT_LT(max_u, 1e-12) << name << " order " << order;
    }
    ++tested;
  }
  return tested;
}

TEST(SolveLakeAtRest, SharedMeshesStayAtRestAtBothOrders) {
  if (expect_shared_meshes_at_rest({"bahamas.14", "galveston_utm.14", "gulf_of_mexico_3k.14", "wnat_east_3k.14"}, 40) ==
      0)
    GTEST_SKIP() << "no shared mesh found in " << test::mesh_dir();
}

// The large shared meshes (the Mediterranean's 134 000 cells among them): as above, 20 steps.
TEST(SlowSolveLakeAtRest, LargeSharedMeshesStayAtRestAtBothOrders) {
  if (expect_shared_meshes_at_rest({"gulf_of_mexico.14", "wnat_east.14", "mediterranean.14"}, 20) == 0)
    GTEST_SKIP() << "no shared mesh found in " << test::mesh_dir();
}

} // namespace bsgen::test::e2e_solver
