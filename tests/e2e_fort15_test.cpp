// End-to-end tests of the fort.15 reader on ../shared/meshes, each skipped with a message where absent.

#include "bsgen/io/fort15.hpp"

#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "fort15_checks.hpp"
#include "test_support.hpp"

namespace bsgen::test::e2e_fort15 {

using io::Fort15;
using io::Fort15Variant;
using io::read_fort15;
using io::read_fort15_text;

// ---- DG-ADCIRC fort.15 files (unit tests: fort15_test.cpp)

/// A station whose position or name a shared file's case checks (unset: not checked).
struct StationCheck {
  std::size_t index;
  std::optional<double> x, y;
  std::optional<std::string> name;
};

/// What a shared DG-ADCIRC fort.15 gives: read with the NETA its fort.14 declares (when it has one), the header
/// values, the constituents and the stations. Unset optionals and empty names are not checked.
struct SharedFort15 {
  std::string name; ///< the case's name
  std::string file;
  std::string mesh{}; ///< the fort.14 whose NETA the file is read with; "": read without
  long neta = -1;
  std::optional<std::string> rundes{}, runid{};
  int ics = 0;
  double slam0 = 0.0;
  std::optional<double> sfea0{};
  std::optional<std::vector<std::string>> tidal_potential{}; ///< the constituents' names
  std::vector<std::string> forcing{};                        ///< the boundary constituents' names
  std::vector<std::pair<std::size_t, double>> frequencies{}; ///< (boundary constituent, frequency)
  std::optional<bool> forcing_tables{};
  std::size_t elevation_stations = 0, velocity_stations = 0;
  std::vector<StationCheck> stations{}; ///< elevation stations
};

void PrintTo(const SharedFort15& c, std::ostream* os) { *os << c.file; }

std::vector<SharedFort15> shared_fort15_files() {
  using Names = std::vector<std::string>;
  // Bahamas' station_1: the first-line comment describes the columns.
  return {
      {.name = "Bahamas",
       .file = "bahamas.15",
       .mesh = "bahamas.14",
       .neta = 39,
       .rundes = "BAHAMA_G02",
       .runid = "R02",
       .ics = 1,
       .slam0 = 282.5,
       .sfea0 = 24.0,
       .tidal_potential = Names{},
       .forcing = {"O1", "K1", "N2", "M2", "S2"},
       .frequencies = {{0, 0.000067597751162},
                       {1, 0.000072921165921},
                       {2, 0.000137879713787},
                       {3, 0.000140518917083},
                       {4, 0.000145444119418}},
       .forcing_tables = false,
       .elevation_stations = 4,
       .velocity_stations = 4,
       .stations = {{0, 38666.66, std::nullopt, "station_1"}, {3, std::nullopt, 41149.62, std::nullopt}}},
      {.name = "GulfOfMexico",
       .file = "gulf_of_mexico.15",
       .mesh = "gulf_of_mexico.14",
       .neta = 20,
       .ics = 2,
       .slam0 = -94.5,
       .sfea0 = 29.0,
       .tidal_potential = Names{"K1", "O1", "P1", "M2", "S2"},
       .forcing = {"K1", "O1", "P1", "M2", "S2"},
       .frequencies = {{2, 0.000072522946}},
       .forcing_tables = false,
       .elevation_stations = 20,
       .velocity_stations = 30,
       .stations = {{0, -81.800003, 24.716, "station_1"}}},
      {.name = "WesternNorthAtlantic",
       .file = "wnat_east.15",
       .mesh = "wnat_east.14",
       .neta = 77,
       .runid = "RUN GG4",
       .ics = 2,
       .slam0 = 265.5,
       .sfea0 = 29.0,
       .tidal_potential = Names{"M2"},
       .forcing = {"M2"},
       .frequencies = {{0, 0.000140518917083}},
       .forcing_tables = false,
       .elevation_stations = 147,
       .velocity_stations = 147,
       .stations = {{0, -66.116666666667, std::nullopt, std::nullopt}, {146, std::nullopt, 36.588590, "station_147"}}},
      {.name = "Galveston",
       .file = "galveston_utm.15",
       .neta = -1,
       .rundes = "GALVESTON BAY",
       .ics = 1,
       .slam0 = 282.5,
       .forcing = {"", "", "", "M2", ""},
       .elevation_stations = 0,
       .velocity_stations = 0},
  };
}

/// Reads a shared file of the table with the NETA its fort.14 declares (checked first), or without NETA.
Fort15 read_shared_fort15(const std::filesystem::path& path, const std::filesystem::path& mesh, long neta,
                          Diagnostics& d) {
  if (mesh.empty()) return read_fort15(path.string(), d);
  EXPECT_EQ(test::read_mini14(mesh).neta, neta);
  return read_fort15(path.string(), d, static_cast<int>(neta));
}

class Fort15SharedFile : public ::testing::TestWithParam<SharedFort15> {};

TEST_P(Fort15SharedFile, ReadsAsDgAdcirc) {
  const SharedFort15& c = GetParam();
  BSGEN_REQUIRE_MESH(path, c.file);
  std::filesystem::path mesh;
  if (!c.mesh.empty()) {
    BSGEN_REQUIRE_MESH(found, c.mesh);
    mesh = found;
  }
  Diagnostics d;
  const Fort15 f = read_shared_fort15(path, mesh, c.neta, d);
  EXPECT_EQ(f.variant, Fort15Variant::Dg);
  if (c.rundes) {
    EXPECT_EQ(f.rundes, *c.rundes);
  }
  if (c.runid) {
    EXPECT_EQ(f.runid, *c.runid);
  }
  EXPECT_EQ(f.ics, c.ics);
  EXPECT_DOUBLE_EQ(f.slam0, c.slam0);
  if (c.sfea0) {
    EXPECT_DOUBLE_EQ(f.sfea0, *c.sfea0);
  }
  if (c.tidal_potential) {
    ASSERT_EQ(f.tidal_potential.size(), c.tidal_potential->size());
    for (std::size_t k = 0; k < c.tidal_potential->size(); ++k)
      EXPECT_EQ(f.tidal_potential[k].name, (*c.tidal_potential)[k]);
  }
  ASSERT_EQ(f.boundary_forcing.size(), c.forcing.size());
  for (std::size_t k = 0; k < c.forcing.size(); ++k)
    if (!c.forcing[k].empty()) {
      EXPECT_EQ(f.boundary_forcing[k].name, c.forcing[k]);
    }
  for (const auto& [k, frequency] : c.frequencies)
    EXPECT_DOUBLE_EQ(f.boundary_forcing[k].frequency, frequency);
  if (c.forcing_tables) {
    EXPECT_EQ(f.has_forcing_tables, *c.forcing_tables);
  }
  ASSERT_EQ(f.elevation_stations.size(), c.elevation_stations);
  for (const StationCheck& s : c.stations) {
    if (s.x) {
      EXPECT_DOUBLE_EQ(f.elevation_stations[s.index].x, *s.x);
    }
    if (s.y) {
      EXPECT_DOUBLE_EQ(f.elevation_stations[s.index].y, *s.y);
    }
    if (s.name) {
      EXPECT_EQ(f.elevation_stations[s.index].name, *s.name);
    }
  }
  EXPECT_EQ(f.velocity_stations.size(), c.velocity_stations);
}

INSTANTIATE_TEST_SUITE_P(Shared, Fort15SharedFile, ::testing::ValuesIn(shared_fort15_files()),
                         [](const auto& info) { return info.param.name; });

TEST(Fort15Shared, BahamasControlsLineRangesAndNoComments) {
  BSGEN_REQUIRE_MESH(path, "bahamas.15");
  BSGEN_REQUIRE_MESH(mesh, "bahamas.14");
  Diagnostics d;
  const Fort15 f = read_fort15(path.string(), d, static_cast<int>(test::read_mini14(mesh).neta));
  const std::vector<std::tuple<const char*, double, double>> controls{
      {"G", f.g, 9.81},   {"DT", f.dt, 5.0},      {"RNDAY", f.rnday, 12.0}, {"DRAMP", f.dramp, 2.0},
      {"H0", f.h0, 0.25}, {"TAU", f.tau, 0.0001}, {"CF", f.cf, 0.009},      {"CORI", f.cori, 3.19e-5}};
  for (const auto& [name, value, expected] : controls)
    EXPECT_DOUBLE_EQ(value, expected) << name;
  ASSERT_EQ(f.quadrature_points.size(), 3u);
  EXPECT_DOUBLE_EQ(f.quadrature_points[2][0], 0.5);
  EXPECT_EQ(f.islope, 2);
  EXPECT_DOUBLE_EQ(f.convcr, 1e-5);
  ASSERT_EQ(f.boundary_forcing.size(), 5u);
  for (const auto& c : f.boundary_forcing) {
    EXPECT_DOUBLE_EQ(c.nodal_factor, 1.0);
    EXPECT_TRUE(c.amplitude.empty()); // the forcing is in bahamas.17
  }
  EXPECT_TRUE(f.forcing_table_lines.empty());
  ASSERT_EQ(f.elevation_stations.size(), 4u);
  EXPECT_NE(f.lines[f.boundary_forcing_lines.begin].find("NBFR"), std::string::npos);
  EXPECT_NE(f.lines[f.elevation_station_lines.begin].find("NOUTE"), std::string::npos);
  EXPECT_NE(f.lines[f.elevation_station_lines.end - 1].find("59594.66"), std::string::npos);
  EXPECT_NE(f.lines[f.tail_begin].find("hot start"), std::string::npos);
  EXPECT_EQ(f.tail_begin + 1, f.lines.size());
  EXPECT_TRUE(d.warnings.empty());
  // The same file without any comment is still recognised by its structure.
  Diagnostics d2;
  const Fort15 g = read_fort15_text("bahamas-nocomment.15", strip_comments(test::read_text_file(path)), d2);
  EXPECT_EQ(g.variant, Fort15Variant::Dg);
  EXPECT_DOUBLE_EQ(g.slam0, 282.5);
  EXPECT_EQ(g.boundary_forcing.size(), 5u);
  EXPECT_EQ(g.elevation_stations.size(), 4u);

  // G written as an integer and no comments: the structure suggests plain ADCIRC, which fails, so the DG layout is
  // tried and a warning says so.
  auto lines = test::split_lines(strip_comments(test::read_text_file(path)));
  lines.at(10) = "10";
  Diagnostics d3;
  const Fort15 h = read_fort15_text("bahamas-g10.15", test::join_lines(lines), d3);
  EXPECT_EQ(h.variant, Fort15Variant::Dg);
  EXPECT_DOUBLE_EQ(h.g, 10.0);
  EXPECT_EQ(h.boundary_forcing.size(), 5u);
  ASSERT_EQ(d3.warnings.size(), 1u);
  EXPECT_NE(d3.warnings[0].find("read as DG-ADCIRC/UTBEST"), std::string::npos) << d3.warnings[0];
}

TEST(Fort15Shared, BahamasWithTablesAppended) {
  // The DG dialect may also carry EMO/EFA tables after the constituent list.
  BSGEN_REQUIRE_MESH(path, "bahamas.15");
  auto lines = test::split_lines(test::read_text_file(path));
  const std::size_t at = line_of(lines, "NOUTE") - 1;
  std::vector<std::string> tables;
  for (const char* name : {"O1", "K1", "N2", "M2", "S2"}) {
    tables.push_back(name);
    for (int j = 0; j < 39; ++j)
      tables.push_back(std::to_string(0.01 * j) + " " + std::to_string(j));
  }
  lines.insert(lines.begin() + static_cast<long>(at), tables.begin(), tables.end());
  Diagnostics d;
  const Fort15 f = read_fort15_text("bahamas+tables.15", test::join_lines(lines), d, 39);
  EXPECT_TRUE(f.has_forcing_tables);
  EXPECT_EQ(f.forcing_nodes, 39u);
  ASSERT_EQ(f.boundary_forcing[4].amplitude.size(), 39u);
  EXPECT_DOUBLE_EQ(f.boundary_forcing[4].amplitude[38], 0.38);
  EXPECT_DOUBLE_EQ(f.boundary_forcing[4].phase_deg[38], 38.0);
  EXPECT_EQ(f.forcing_table_lines.begin, at);
  EXPECT_EQ(f.forcing_table_lines.end, at + tables.size());
  EXPECT_EQ(f.elevation_stations.size(), 4u);
  // With the wrong NETA the table length is reported at the first line that does not fit.
  expect_fort15_error([&] { read_fort15_text("bahamas+tables.15", test::join_lines(lines), d, 40); }, at + 41,
                      "ends after 39 lines, expected 40");
}

TEST(Fort15Shared, GulfOfMexicoTidalPotentialAndHotStart) {
  BSGEN_REQUIRE_MESH(path, "gulf_of_mexico.15");
  BSGEN_REQUIRE_MESH(mesh, "gulf_of_mexico.14");
  Diagnostics d;
  const Fort15 f = read_fort15(path.string(), d, static_cast<int>(test::read_mini14(mesh).neta));
  EXPECT_EQ(f.ihot_file, "OUTPUT/GOM.hot");
  EXPECT_EQ(f.ncor, 1);
  EXPECT_DOUBLE_EQ(f.h0, 2e-3);
  ASSERT_EQ(f.tidal_potential.size(), 5u);
  ASSERT_EQ(f.boundary_forcing.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k)
    EXPECT_DOUBLE_EQ(f.tidal_potential[k].amigt, f.boundary_forcing[k].frequency);
  EXPECT_DOUBLE_EQ(f.tidal_potential[0].tpk, 0.141565);
  EXPECT_DOUBLE_EQ(f.tidal_potential[0].etrf, 0.736);
}

TEST(Fort15Shared, GalvestonHotStartWithoutQuadrature) {
  BSGEN_REQUIRE_MESH(path, "galveston_utm.15");
  Diagnostics d;
  const Fort15 f = read_fort15(path.string(), d);
  EXPECT_EQ(f.ihot, 1);
  EXPECT_EQ(f.ihot_file, "swe/initialConditions/galv10dStartup_lin.mat");
  EXPECT_TRUE(f.quadrature_points.empty());
  EXPECT_DOUBLE_EQ(f.statim, 10.0);
  EXPECT_NE(f.lines[f.tail_begin].find("hot start"), std::string::npos);
}

TEST(Fort15Errors, SharedFileDamaged) {
  BSGEN_REQUIRE_MESH(path, "bahamas.15");
  const auto lines = test::split_lines(test::read_text_file(path));
  Diagnostics d;
  auto with = [&](const std::string& key, const std::string& value) {
    auto l = lines;
    l[line_of(l, key) - 1] = value;
    return test::join_lines(l);
  };
  expect_fort15_error([&] { read_fort15_text("b.15", with("! DT -", " 5.0x ! DT - TIME STEP"), d); },
                      line_of(lines, "! DT -"), "DT");
  expect_fort15_error([&] { read_fort15_text("b.15", with("SLAM0", " 282.5 nan ! SLAM0,SFEA0"), d); },
                      line_of(lines, "SLAM0"), "SFEA0");
  // NBFR 6 with 5 constituents: a number is found where the sixth name should be.
  expect_fort15_error([&] { read_fort15_text("b.15", with("NBFR", " 6 ! NBFR"), d); }, line_of(lines, "NOUTE"),
                      "expected a constituent name");
  expect_fort15_error([&] { read_fort15_text("b.15", with("ELEVATION RECORDING", " 5 ! NSTAE"), d); },
                      line_of(lines, "NOUTV"), "NSTAE = 5 but only 4");
  std::vector<std::string> head(lines.begin(), lines.begin() + 30);
  expect_fort15_error([&] { read_fort15_text("b.15", test::join_lines(head), d); }, 30, "unexpected end of file");
}

} // namespace bsgen::test::e2e_fort15
