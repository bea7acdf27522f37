// `bsgen simulate` end to end: the harbour as a fort.14 with a plain fort.15 (linear, NOLIBF 0, EMO/EFA tables) and
// as a grid folder from `bsgen generate`; `mpirun -np 2` must give the same station series as one process; the
// fort.15 settings the solver honours and the warnings for those it does not; the built-in inlet example with its
// fort.15, on one and three processes.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include <fstream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "bsgen/io/fort14.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

using test::run_command;

/// mpirun as root in a container: --allow-run-as-root, and --oversubscribe since CI machines may have fewer cores.
std::string mpirun(int np) { return fmt::format("mpirun --allow-run-as-root --oversubscribe -np {} ", np); }

/// A plain ADCIRC fort.15 for the harbour: linear (NOLIFA = NOLICA = 0), linear friction τ = 1e-4, M2 0.3048 m on
/// every open node, ramp 0.15 days, two stations.
std::string harbour_fort15(std::size_t neta) {
  test::PlainFort15 f;
  f.rundes = "harbour";
  f.runid = "h01";
  f.nscreen = 0;
  f.ics = 1;
  f.nolibf = f.nolifa = f.nolica = f.nolicat = 0;
  f.nodal_attributes = {};
  f.ncor = f.ntip = 0;
  f.dtdp = "10.0";
  f.rnday = "1.0";
  f.dramp = "0.15";
  f.h0 = "0.1 0 0 0.01";
  f.slam0_sfea0 = "0.0 0.0";
  f.friction = {"TAU", "0.0001"};
  f.eslm = "0.0";
  f.tidal_potential = {};
  f.boundary_forcing = {{"M2", "0.000140525700000 1.0 0.0"}};
  f.forcing_tables = {{"M2", std::vector<std::string>(neta, "0.3048 0.0")}};
  f.anginn = "90.0";
  f.elevation_stations = {{"inner", "70000.0 20000.0"}, {"middle", "100000.0 100000.0"}};
  f.noutge = 0;
  return f.text();
}

struct Harbour {
  test::TempDir dir;
  std::string mesh;
  Harbour() {
    mesh = (dir / "harbour.14").string();
    std::string out;
    EXPECT_EQ(run_command(test::cli_path() + " example harbour --size 10000 -o " + mesh, &out), 0) << out;
    Diagnostics d;
    const OceanMesh m = io::read_fort14(mesh, d);
    std::size_t neta = 0;
    for (const auto& s : m.segments)
      if (s.source == SegmentSource::OpenList) neta += s.nodes.size();
    test::write_file(dir / "harbour.15", harbour_fort15(neta));
  }
};

std::vector<std::string> csv_lines(const std::filesystem::path& p) {
  return test::split_lines(test::read_text_file(p));
}

TEST(SolveCli, HarbourMeshOneAndTwoProcessesAgree) {
  Harbour h;
  const std::string cli = test::cli_path();
  std::string out;
  ASSERT_EQ(run_command(cli + " simulate " + h.mesh + " --days 0.5 --interval 600 -o " + (h.dir / "p1").string(), &out),
            0)
      << out;
  ASSERT_EQ(
      run_command(mpirun(2) + cli + " simulate " + h.mesh + " --days 0.5 --interval 600 -o " + (h.dir / "p2").string(),
                  &out),
      0)
      << out;
  const auto a = csv_lines(h.dir / "p1" / "stations.csv"), b = csv_lines(h.dir / "p2" / "stations.csv");
  ASSERT_EQ(a.size(), 1u + 72u + 1u); // header, t = 0 … 43200 s every 600 s
  EXPECT_EQ(a[0], "time_s,inner,middle");
  EXPECT_EQ(a, b); // %.17g: bitwise identical series
  const auto j1 = nlohmann::json::parse(test::read_text_file(h.dir / "p1" / "simulate.json"));
  const auto j2 = nlohmann::json::parse(test::read_text_file(h.dir / "p2" / "simulate.json"));
  EXPECT_EQ(j1["partition"], "serial");
  EXPECT_EQ(j2["partition"], "metis");
  ASSERT_EQ(j2["ranks"].size(), 2u);
  EXPECT_EQ(j2["ranks"][0]["cells"].get<long>() + j2["ranks"][1]["cells"].get<long>(), j1["cells"].get<long>());
  EXPECT_GT(j2["ranks"][0]["halo_cells"].get<long>(), 0);
  EXPECT_TRUE(j1["solver"]["linear"].get<bool>()); // NOLIFA = NOLICA = 0
  EXPECT_EQ(j1["tide_source"], "fort.15 tables");
  // The tide has arrived: the middle station moves by tens of centimetres in the second half of the run.
  double lo = 1e9, hi = -1e9;
  for (std::size_t i = 37; i < a.size(); ++i) {
    const double v = std::stod(a[i].substr(a[i].rfind(',') + 1));
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_GT(hi - lo, 0.3);
  EXPECT_LT(hi - lo, 1.2);
}

TEST(SolveCli, HarbourGridFolderUsesItsRankPartition) {
  Harbour h;
  const std::string cli = test::cli_path();
  std::string out;
  const std::string grid = (h.dir / "grid").string();
  ASSERT_EQ(run_command(cli + " -q generate " + h.mesh + " --blocks 12 --block-elements 32 --ranks 2 -o " + grid, &out),
            0)
      << out;
  ASSERT_EQ(run_command(cli + " simulate " + grid + " --days 0.25 -o " + (h.dir / "g1").string(), &out), 0) << out;
  ASSERT_EQ(run_command(mpirun(2) + cli + " simulate " + grid + " --days 0.25 -o " + (h.dir / "g2").string(), &out), 0)
      << out;
  EXPECT_EQ(csv_lines(h.dir / "g1" / "stations.csv"), csv_lines(h.dir / "g2" / "stations.csv"));
  const auto j = nlohmann::json::parse(test::read_text_file(h.dir / "g2" / "simulate.json"));
  EXPECT_EQ(j["partition"], "grid");
  EXPECT_EQ(j["kernel"], "lattice"); // the default on a grid folder
  // The general kernel on the same grid: the same series to round-off.
  ASSERT_EQ(
      run_command(cli + " simulate " + grid + " --days 0.25 --kernel general -o " + (h.dir / "gg").string(), &out), 0)
      << out;
  const auto a = csv_lines(h.dir / "g1" / "stations.csv"), b = csv_lines(h.dir / "gg" / "stations.csv");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 1; k < a.size(); ++k) {
    std::istringstream sa(a[k]), sb(b[k]);
    std::string x, y;
    while (std::getline(sa, x, ',') && std::getline(sb, y, ','))
      EXPECT_NEAR(std::stod(x), std::stod(y), 1e-9) << "line " << k;
  }
  EXPECT_EQ(j["tide_source"], "fort.15 tables"); // grid.15's rewritten tables
  const auto report = nlohmann::json::parse(test::read_text_file(h.dir / "grid" / "report.json"));
  EXPECT_EQ(j["cells"], report["active_triangles"]);
  EXPECT_EQ(j["ranks"][0]["cells"], report["active_triangles_per_rank"][0]);
}

/// `text` with the first line that starts with `from` (after blanks) replaced by `to`.
std::string replace_line(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return text;
  const auto end = text.find('\n', at);
  return text.replace(at, end - at, to);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
    ++n;
  return n;
}

TEST(SolveCli, Fort15SettingsAreHonouredOrWarnedAboutOnce) {
  Harbour h;
  const std::string cli = test::cli_path();
  std::size_t neta = 0;
  {
    Diagnostics d;
    for (const auto& seg : io::read_fort14(h.mesh, d).segments)
      if (seg.source == SegmentSource::OpenList) neta += seg.nodes.size();
  }
  // Nonlinear with wetting and drying (NOLIFA 2, H0 0.2 and ADCIRC's persistence counts), nodal attributes, the tidal
  // potential with self-attraction (NTIP 2, one M2 term), Smagorinsky viscosity (ESLM < 0).
  std::string f = harbour_fort15(neta);
  f = replace_line(f, "0                                ! NOLIFA", "2 ! NOLIFA");
  f = replace_line(f, "0                                ! NOLICA", "1 ! NOLICA");
  f = replace_line(f, "0                                ! NWP", "1 ! NWP\nmannings_n_at_sea_floor");
  f = replace_line(f, "0                                ! NTIP", "2 ! NTIP");
  f = replace_line(f, "0.1 0 0 0.01", "0.2 3 2 0.01 ! H0 NODEDRYMIN NODEWETMIN VELMIN");
  f = replace_line(f, "0.0                              ! ESLM", "-0.2 ! ESLM");
  f = replace_line(f, "0                                ! NTIF",
                   "1 ! NTIF\nM2\n0.242334 0.000140518902509 0.69 1.0 0.0");
  test::write_file(h.dir / "harbour.15", f);
  std::string out;
  ASSERT_EQ(run_command(cli + " simulate " + h.mesh + " --days 0.05 --interval 600 -o " + (h.dir / "w").string(), &out),
            0)
      << out;
  for (const char* w : {"NTIP = 2", "NWP = 1", "NODEDRYMIN = 3", "NODEWETMIN = 2", "VELMIN = 0.01", "ESLM = -0.2"})
    EXPECT_EQ(count(out, w), 1u) << w << "\n" << out;
  const auto j = nlohmann::json::parse(test::read_text_file(h.dir / "w" / "simulate.json"));
  EXPECT_EQ(j["fort15_ignored"], nlohmann::json({"NWP", "NTIP", "ESLM", "NODEDRYMIN", "NODEWETMIN", "VELMIN"}));
  EXPECT_FALSE(j["solver"]["linear"].get<bool>());
  EXPECT_DOUBLE_EQ(j["solver"]["dry_depth"].get<double>(), 0.2); // H0 is the wet/dry threshold under NOLIFA 2
  EXPECT_DOUBLE_EQ(j["solver"]["min_depth"].get<double>(), 0.2);
  EXPECT_FALSE(j["solver"]["floor_depth"].get<bool>());
  EXPECT_EQ(j["solver"]["tidal_potential_constituents"].get<int>(), 1);
  EXPECT_DOUBLE_EQ(j["solver"]["viscosity"].get<double>(), 0.0);
  EXPECT_EQ(j["days"].get<double>(), 0.05);
  // NOLIFA 1: no wetting and drying in ADCIRC, depths raised to H0; ESLM > 0 is used; --days defaults to RNDAY.
  f = replace_line(f, "2 ! NOLIFA", "1 ! NOLIFA");
  f = replace_line(f, "-0.2 ! ESLM", "5.0 ! ESLM");
  f = replace_line(f, "1.0                              ! RNDAY", "0.02 ! RNDAY");
  test::write_file(h.dir / "harbour.15", f);
  ASSERT_EQ(run_command(cli + " simulate " + h.mesh + " --interval 600 -o " + (h.dir / "w1").string(), &out), 0) << out;
  EXPECT_EQ(out.find("NODEDRYMIN"), std::string::npos) << out; // only read with NOLIFA = 2
  EXPECT_EQ(out.find("ESLM"), std::string::npos) << out;
  const auto j1 = nlohmann::json::parse(test::read_text_file(h.dir / "w1" / "simulate.json"));
  EXPECT_TRUE(j1["solver"]["floor_depth"].get<bool>());
  EXPECT_DOUBLE_EQ(j1["solver"]["viscosity"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(j1["days"].get<double>(), 0.02);
}

TEST(SolveCli, OrderLimiterAndSchemeOptions) {
  Harbour h;
  const std::string cli = test::cli_path();
  std::string out;
  const auto run = [&](const std::string& opts, const std::string& dir) {
    return run_command(
        cli + " simulate " + h.mesh + " --days 0.25 --interval 1800 " + opts + " -o " + (h.dir / dir).string(), &out);
  };
  ASSERT_EQ(run("", "o2"), 0) << out;
  ASSERT_EQ(run("--order 1", "o1"), 0) << out;
  ASSERT_EQ(run("--limiter minmod --scheme rk3", "m3"), 0) << out;
  const auto j2 = nlohmann::json::parse(test::read_text_file(h.dir / "o2" / "simulate.json"));
  const auto j1 = nlohmann::json::parse(test::read_text_file(h.dir / "o1" / "simulate.json"));
  const auto j3 = nlohmann::json::parse(test::read_text_file(h.dir / "m3" / "simulate.json"));
  EXPECT_EQ(j2["solver"]["order"], 2);
  EXPECT_EQ(j2["solver"]["limiter"], "mc");
  EXPECT_EQ(j1["solver"]["order"], 1);
  EXPECT_EQ(j3["solver"]["limiter"], "minmod");
  EXPECT_EQ(j3["solver"]["rk_stages"], 3);
  EXPECT_NE(csv_lines(h.dir / "o2" / "stations.csv"), csv_lines(h.dir / "o1" / "stations.csv"));
  EXPECT_EQ(run("--order 3", "bad"), 2) << out;
  EXPECT_EQ(run("--limiter superbee", "bad"), 2) << out;
}

TEST(SolveCli, InletExampleRunsWithItsForcingOnOneAndThreeProcesses) {
  test::TempDir dir;
  const std::string cli = test::cli_path();
  std::string out;
  const std::string mesh = (dir / "inlet.14").string();
  ASSERT_EQ(run_command(cli + " example inlet --size 100 -o " + mesh, &out), 0) << out;
  EXPECT_NE(out.find("inlet.15"), std::string::npos) << out;
  ASSERT_EQ(run_command(cli + " simulate " + mesh + " --days 0.03 --interval 300 -o " + (dir / "p1").string(), &out), 0)
      << out;
  EXPECT_EQ(out.find("warning"), std::string::npos) << out; // the example asks for nothing the solver lacks
  ASSERT_EQ(
      run_command(mpirun(3) + cli + " simulate " + mesh + " --days 0.03 --interval 300 -o " + (dir / "p3").string(),
                  &out),
      0)
      << out;
  const auto a = csv_lines(dir / "p1" / "stations.csv"), b = csv_lines(dir / "p3" / "stations.csv");
  ASSERT_GT(a.size(), 5u);
  EXPECT_EQ(a[0], "time_s,offshore,shelf,mouth,throat,bay_inner,bay_east,bay_west,bay_back");
  EXPECT_EQ(a, b); // byte-identical on three processes (METIS), second order, viscosity, wetting and drying
  const auto j = nlohmann::json::parse(test::read_text_file(dir / "p3" / "simulate.json"));
  EXPECT_EQ(j["partition"], "metis");
  EXPECT_EQ(j["tide_source"], "fort.15 tables");
  EXPECT_EQ(j["solver"]["order"], 2);
  EXPECT_DOUBLE_EQ(j["solver"]["viscosity"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["solver"]["dry_depth"].get<double>(), 0.05);
}

/// Mean M2 amplitude over the four bay stations in the last M2 period of a stations.csv sampled at T/96.
double bay_m2(const std::filesystem::path& csv) {
  const auto lines = csv_lines(csv);
  const double period = 44712.0, w = 2.0 * M_PI / period;
  std::vector<std::vector<double>> rows;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    std::vector<double> r;
    std::istringstream in(lines[k]);
    for (std::string x; std::getline(in, x, ',');)
      r.push_back(std::stod(x));
    rows.push_back(r);
  }
  const double t_end = rows.back()[0];
  double sum = 0.0;
  for (int st = 5; st <= 8; ++st) { // bay_inner, bay_east, bay_west, bay_back
    double c = 0.0, s = 0.0;
    int n = 0;
    for (const auto& r : rows)
      if (r[0] > t_end - period + 1e-6) c += r[st] * std::cos(w * r[0]), s += r[st] * std::sin(w * r[0]), ++n;
    sum += 2.0 / n * std::hypot(c, s);
  }
  return sum / 4.0;
}

// The inlet's back-bay M2 amplitude as scripts/solver_convergence measures it (two M2 periods, 0.25-day ramp, the
// second period's harmonic; docs/results.md) against its finest second-order run (size 25 m, 3.7× the example's
// cells; the runs at 70.7, 50, 35.36 and 25 m agree within 0.6 %): second order on a mesh of half the example's
// cells is within 5 %; first order on a third of them loses more than a quarter of the amplitude to numerical
// dissipation.
TEST(SlowSolveInlet, BayAmplitudeAgainstTheRefinedRun) {
  constexpr double kReference = 0.4628; // m: bay mean of the 25 m run, order 2
  test::TempDir dir;
  const std::string cli = test::cli_path();
  std::string out;
  const auto run = [&](const char* size, int order) {
    const std::string mesh = (dir / (std::string("inlet") + size + ".14")).string();
    EXPECT_EQ(run_command(cli + " -q example inlet --size " + size + " -o " + mesh, &out), 0) << out;
    const auto o = dir / (std::string("run") + size + "_" + std::to_string(order));
    EXPECT_EQ(run_command(cli + " -q simulate " + mesh + " --order " + std::to_string(order) +
                              " --days 1.035 --ramp-days 0.25 --interval 465.75 -o " + o.string(),
                          &out),
              0)
        << out;
    return bay_m2(o / "stations.csv");
  };
  const double second = run("70.71", 2), first = run("100", 1);
  std::printf("bay M2: order 2 (70.7 m) %.4f m, order 1 (100 m) %.4f m, reference %.4f m\n", second, first, kReference);
  EXPECT_NEAR(second, kReference, 0.05 * kReference);
  EXPECT_LT(first, 0.75 * kReference);
}

TEST(SolveCli, BadOptionsExitWithCode2) {
  Harbour h;
  const std::string cli = test::cli_path();
  std::string out;
  EXPECT_EQ(
      run_command(cli + " simulate " + h.mesh + " --days 0.1 --friction sticky:3 -o " + (h.dir / "x").string(), &out),
      2)
      << out;
  EXPECT_NE(out.find("--friction"), std::string::npos) << out;
  EXPECT_EQ(run_command(cli + " simulate " + (h.dir / "missing.14").string() + " --days 0.1", &out), 2) << out;
  test::write_file(h.dir / "st.csv", "name,x,y\nA,abc,3\n");
  EXPECT_EQ(run_command(cli + " simulate " + h.mesh + " --days 0.1 --stations " + (h.dir / "st.csv").string() + " -o " +
                            (h.dir / "y").string(),
                        &out),
            2)
      << out;
  EXPECT_NE(out.find("st.csv:2"), std::string::npos) << out;
  // The lattice kernel needs a grid folder's block lattice.
  EXPECT_EQ(
      run_command(cli + " simulate " + h.mesh + " --days 0.1 --kernel lattice -o " + (h.dir / "z").string(), &out), 2)
      << out;
  EXPECT_NE(out.find("grid folder"), std::string::npos) << out;
}

} // namespace
} // namespace bsgen
