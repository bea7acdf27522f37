#include "bsgen/io/fort15.hpp"

#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "fort15_checks.hpp"
#include "test_support.hpp"

using namespace bsgen;
using bsgen::io::Fort15;
using bsgen::io::Fort15Variant;
using bsgen::io::read_fort15;
using bsgen::io::read_fort15_text;
using bsgen::test::expect_fort15_error;
using bsgen::test::line_of;
using bsgen::test::strip_comments;

namespace {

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
