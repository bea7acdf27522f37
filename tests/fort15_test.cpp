#include "bsgen/io/fort15.hpp"

#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace bsgen;
using bsgen::io::Fort15;
using bsgen::io::Fort15Variant;
using bsgen::io::read_fort15;
using bsgen::io::read_fort15_text;

namespace {

/// 1-based number of the first line containing `needle`.
std::size_t line_of(const std::vector<std::string>& lines, const std::string& needle) {
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].find(needle) != std::string::npos) return i + 1;
  ADD_FAILURE() << "no line contains " << needle;
  return 0;
}

std::string strip_comments(const std::string& text) {
  std::string out;
  for (const auto& l : test::split_lines(text))
    out += l.substr(0, l.find('!')) + "\n";
  return out;
}

/// Expects an InputError whose location is `line` and whose message contains `part` and names the line.
template <class F> void expect_fort15_error(F&& f, std::size_t line, const std::string& part) {
  if (const auto e = test::expect_input_error(f, line, part)) {
    EXPECT_NE(std::string(e->what()).find(":" + std::to_string(line) + ":"), std::string::npos) << e->what();
  }
}

// The plain ADCIRC fort.15 of test::PlainFort15: NWP 1 attribute, NTIF 1, NBFR 2 with 3 open-boundary nodes, 2
// stations.
const std::string kPlain = test::PlainFort15{}.text();

} // namespace

TEST(Fort15Plain, HandWrittenFileParses) {
  Diagnostics d;
  const Fort15 f = read_fort15_text("plain.15", kPlain, d);
  EXPECT_EQ(f.variant, Fort15Variant::Plain);
  EXPECT_EQ(f.rundes, "test run");
  EXPECT_EQ(f.runid, "run01");
  EXPECT_TRUE(f.has_plain_controls);
  EXPECT_FALSE(f.has_dg_controls);
  EXPECT_EQ(f.nfover, 1);
  EXPECT_EQ(f.nabout, 0);
  EXPECT_EQ(f.ics, 2);
  EXPECT_TRUE(f.spherical());
  EXPECT_EQ(f.nolifa, 2);
  ASSERT_EQ(f.nodal_attributes.size(), 1u);
  EXPECT_EQ(f.nodal_attributes[0], "mannings_n_at_sea_floor");
  EXPECT_EQ(f.ncor, 1);
  EXPECT_DOUBLE_EQ(f.tau0, 0.005);
  EXPECT_DOUBLE_EQ(f.dt, 2.0);
  EXPECT_DOUBLE_EQ(f.rnday, 3.5);
  EXPECT_DOUBLE_EQ(f.b00, 0.30);
  EXPECT_DOUBLE_EQ(f.h0, 0.05);
  EXPECT_TRUE(f.has_wetdry_controls); // NOLIFA = 2: H0 NODEDRYMIN NODEWETMIN VELMIN
  EXPECT_EQ(f.nodedrymin, 0);
  EXPECT_EQ(f.nodewetmin, 0);
  EXPECT_DOUBLE_EQ(f.velmin, 0.01);
  EXPECT_DOUBLE_EQ(f.slam0, -70.5);
  EXPECT_DOUBLE_EQ(f.sfea0, 40.25);
  EXPECT_TRUE(f.has_cf);
  EXPECT_FALSE(f.has_tau);
  EXPECT_DOUBLE_EQ(f.cf, 0.0025);
  EXPECT_DOUBLE_EQ(f.eslm, 5.0);
  ASSERT_EQ(f.tidal_potential.size(), 1u);
  EXPECT_EQ(f.tidal_potential[0].name, "M2");
  EXPECT_DOUBLE_EQ(f.tidal_potential[0].tpk, 0.242334);
  EXPECT_DOUBLE_EQ(f.tidal_potential[0].etrf, 0.69);
  ASSERT_EQ(f.boundary_forcing.size(), 2u);
  const auto& k1 = f.boundary_forcing[1];
  EXPECT_EQ(k1.name, "K1");
  EXPECT_DOUBLE_EQ(k1.frequency, 0.000072921158358);
  EXPECT_DOUBLE_EQ(k1.nodal_factor, 1.05);
  EXPECT_DOUBLE_EQ(k1.equilibrium_arg_deg, -3.0);
  EXPECT_TRUE(f.has_forcing_tables);
  EXPECT_EQ(f.forcing_nodes, 3u);
  EXPECT_EQ(f.boundary_forcing[0].amplitude, (std::vector<double>{0.5, 0.6, 0.7}));
  EXPECT_EQ(f.boundary_forcing[0].phase_deg, (std::vector<double>{10.0, 11.0, 12.0}));
  EXPECT_EQ(k1.amplitude, (std::vector<double>{0.1, 0.2, 0.3}));
  EXPECT_EQ(k1.phase_deg, (std::vector<double>{200.0, 201.0, 202.0}));
  EXPECT_DOUBLE_EQ(f.anginn, 110.0);
  EXPECT_FALSE(f.has_flux_section);
  ASSERT_EQ(f.elevation_stations.size(), 2u);
  EXPECT_EQ(f.elevation_stations[0].name, "Pier A");
  EXPECT_EQ(f.elevation_stations[1].name, "Buoy B");
  EXPECT_DOUBLE_EQ(f.elevation_stations[1].x, -70.2);
  EXPECT_DOUBLE_EQ(f.elevation_stations[1].y, 40.2);
  EXPECT_TRUE(f.velocity_stations.empty());
  EXPECT_TRUE(f.meteorological_station_lines.empty());

  // Section ranges (0-based, half-open) point at the right lines.
  const auto lines = test::split_lines(kPlain);
  ASSERT_EQ(f.lines.size(), lines.size());
  EXPECT_EQ(f.tidal_potential_lines.begin, line_of(lines, "! NTIF") - 1);
  EXPECT_EQ(f.tidal_potential_lines.end, line_of(lines, "! NBFR") - 1);
  EXPECT_EQ(f.boundary_forcing_lines.begin, line_of(lines, "! NBFR") - 1);
  EXPECT_EQ(f.forcing_table_lines.begin, line_of(lines, "! NBFR") - 1 + 5);
  EXPECT_EQ(f.forcing_table_lines.end, line_of(lines, "! ANGINN") - 1);
  EXPECT_EQ(f.boundary_forcing_lines.end, f.forcing_table_lines.end);
  EXPECT_EQ(f.elevation_station_lines.begin, line_of(lines, "! NOUTE") - 1);
  EXPECT_EQ(f.elevation_station_lines.end, line_of(lines, "! NOUTV") - 1);
  EXPECT_EQ(f.velocity_station_lines.end, line_of(lines, "! NOUTGE") - 1);
  EXPECT_EQ(f.tail_begin, line_of(lines, "! NFREQ") - 1);
  EXPECT_TRUE(d.warnings.empty());
}

TEST(Fort15Plain, StructureDetectsVariantWithoutComments) {
  Diagnostics d;
  const Fort15 f = read_fort15_text("plain.15", strip_comments(kPlain), d, 3);
  EXPECT_EQ(f.variant, Fort15Variant::Plain);
  EXPECT_EQ(f.boundary_forcing[1].amplitude.size(), 3u);
  // Without comments the stations have no names.
  EXPECT_EQ(f.elevation_stations[0].name, "station_1");
  EXPECT_EQ(f.elevation_stations[1].name, "station_2");
}

TEST(Fort15Plain, HybridFrictionIdenWtimincAndFluxSection) {
  auto lines = test::split_lines(kPlain);
  auto set = [&](const std::string& key, const std::string& value) { lines[line_of(lines, key) - 1] = value; };
  set("! IM", "21   ! IM");
  lines.insert(lines.begin() + static_cast<long>(line_of(lines, "! IM")), "1  ! IDEN");
  set("! NOLIBF", "2  ! NOLIBF");
  set("! CF", "0.003 10.0 10.0 0.3333 ! CF HBREAK FTHETA FGAMMA");
  set("! NWS", "2  ! NWS");
  lines.insert(lines.begin() + static_cast<long>(line_of(lines, "! REFTIM")), "3600.0 ! WTIMINC");
  // Flux boundary forcing after ANGINN: NFFR 1, one table with two flux nodes.
  const auto ang = static_cast<long>(line_of(lines, "! ANGINN"));
  lines.insert(lines.begin() + ang, {"1  ! NFFR", "M2", "0.000140518902509 1.0 0.0", "M2", "0.1 5.0", "0.2 6.0"});
  // NWS != 0: meteorological stations after the velocity stations.
  const auto ge = static_cast<long>(line_of(lines, "! NOUTGE")) - 1;
  lines.insert(lines.begin() + ge, {"1 0.0 3.5 30 ! NOUTM", "1 ! NSTAM", "-70.3 40.3 ! Met C"});
  lines.insert(lines.begin() + static_cast<long>(line_of(lines, "! NOUTGV")), "0 0.0 3.5 300 ! NOUTGW");

  Diagnostics d;
  const Fort15 f = read_fort15_text("hybrid.15", test::join_lines(lines), d, 3);
  EXPECT_TRUE(f.has_iden);
  EXPECT_EQ(f.iden, 1);
  EXPECT_TRUE(f.has_hybrid_friction);
  EXPECT_DOUBLE_EQ(f.cf, 0.003);
  EXPECT_DOUBLE_EQ(f.hbreak, 10.0);
  EXPECT_DOUBLE_EQ(f.fgamma, 0.3333);
  EXPECT_DOUBLE_EQ(f.rnday, 3.5); // WTIMINC was skipped, not taken for RNDAY
  EXPECT_TRUE(f.has_flux_section);
  EXPECT_EQ(f.nffr, 1);
  EXPECT_EQ(f.flux_lines.end - f.flux_lines.begin, 6u);
  ASSERT_EQ(f.elevation_stations.size(), 2u);
  ASSERT_EQ(f.meteorological_stations.size(), 1u);
  EXPECT_EQ(f.meteorological_stations[0].name, "Met C");
  EXPECT_DOUBLE_EQ(f.meteorological_stations[0].y, 40.3);
}

TEST(Fort15Plain, TableLengthMustMatchNeta) {
  const auto lines = test::split_lines(kPlain);
  Diagnostics d;
  // NETA = 4: the M2 table ends at the K1 name line.
  expect_fort15_error([&] { read_fort15_text("plain.15", kPlain, d, 4); }, line_of(lines, "0.1 200.0") - 1,
                      "ends after 3 lines, expected 4");
  // NETA = 2: the third row is one too many.
  expect_fort15_error([&] { read_fort15_text("plain.15", kPlain, d, 2); }, line_of(lines, "0.7 12.0"),
                      "more than 2 lines");
}

TEST(Fort15Plain, InferredTablesMustAgree) {
  auto lines = test::split_lines(kPlain);
  const std::size_t k1_last = line_of(lines, "0.3 202.0");
  lines.erase(lines.begin() + static_cast<long>(k1_last) - 1); // K1 table now has 2 rows
  Diagnostics d;
  expect_fort15_error([&] { read_fort15_text("plain.15", test::join_lines(lines), d); }, k1_last,
                      "ends after 2 lines, expected 3");
}

TEST(Fort15Errors, NonNumericNanTruncatedAndCounts) {
  auto lines = test::split_lines(kPlain);
  Diagnostics d;
  auto with = [&](const std::string& key, const std::string& value) {
    auto l = lines;
    l[line_of(l, key) - 1] = value;
    return test::join_lines(l);
  };
  expect_fort15_error([&] { read_fort15_text("p.15", with("! DTDP", "two ! DTDP"), d); }, line_of(lines, "! DTDP"),
                      "expected a number");
  expect_fort15_error([&] { read_fort15_text("p.15", with("! G", "nan ! G"), d); }, line_of(lines, "! G"), "G");
  expect_fort15_error([&] { read_fort15_text("p.15", with("! ICS", "x ! ICS"), d); }, line_of(lines, "! ICS"),
                      "expected an integer");
  // NBFR larger than the list: the first table name is taken as a third constituent, then its first row fails as
  // "AMIG FF FACE".
  expect_fort15_error([&] { read_fort15_text("p.15", with("! NBFR", "3 ! NBFR"), d); }, line_of(lines, "0.5 10.0"),
                      "AMIG FF FACE");
  // NSTAE larger than the station list.
  expect_fort15_error([&] { read_fort15_text("p.15", with("! NSTAE", "3 ! NSTAE"), d); }, line_of(lines, "! NOUTV"),
                      "NSTAE = 3 but only 2");
  // NSTAE smaller than the station list.
  expect_fort15_error([&] { read_fort15_text("p.15", with("! NSTAE", "1 ! NSTAE"), d); }, line_of(lines, "Buoy B"),
                      "more station lines");
  expect_fort15_error([&] { read_fort15_text("p.15", with("! NTIF", "-1 ! NTIF"), d); }, line_of(lines, "! NTIF"),
                      "negative count");
  // Truncated in the middle of the station list.
  const std::size_t cut = line_of(lines, "Pier A");
  std::vector<std::string> head(lines.begin(), lines.begin() + static_cast<long>(cut));
  expect_fort15_error([&] { read_fort15_text("p.15", test::join_lines(head), d); }, cut, "unexpected end of file");
  EXPECT_THROW(read_fort15("/nonexistent/fort.15", d), InputError);
}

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
