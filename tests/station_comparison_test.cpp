// Tests of the station comparison (report/station_comparison) and `bsgen compare`: the CSV reader's errors (file and
// line), RMS / max / range against hand-computed values, alignment by station name and by time (linear
// interpolation), the overlap and spin-up window, the outputs, and the CLI's exit codes.

#include "bsgen/report/station_comparison.hpp"

#include <cmath>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bsgen/core/error.hpp"
#include "test_support.hpp"

using namespace bsgen;
using bsgen::test::TempDir;

namespace {

/// The InputError parse_station_series throws for `text` (fails the test when none is thrown).
InputError parse_error(const std::string& text) {
  try {
    parse_station_series("in.csv", text);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError("", 0, "");
}

/// A CSV of the given stations, `rows` rows at times t0 + k·dt, values f(station index, time).
template <class F> std::string make_csv(const std::vector<std::string>& names, int rows, double t0, double dt, F f) {
  std::string s = "time_s";
  for (const auto& n : names)
    s += "," + n;
  s += "\n";
  for (int k = 0; k < rows; ++k) {
    const double t = t0 + k * dt;
    s += fmt::format("{:.17g}", t);
    for (std::size_t i = 0; i < names.size(); ++i)
      s += fmt::format(",{:.17g}", f(static_cast<int>(i), t));
    s += "\n";
  }
  return s;
}

const StationDifference& station(const StationComparison& c, const std::string& name) {
  for (const auto& d : c.stations)
    if (d.name == name) return d;
  throw std::runtime_error("station " + name + " not compared");
}

} // namespace

TEST(StationSeriesCsv, ReadsNamesTimesAndValues) {
  const auto s = parse_station_series("x.csv", "time_s,harbour,\"Nassau, pier\", reef \n0,0.5,-1,2\n60,0.25,1e-3,+3\n");
  ASSERT_EQ(s.names.size(), 3u);
  EXPECT_EQ(s.names[0], "harbour");
  EXPECT_EQ(s.names[1], "Nassau, pier"); // quoted: the comma belongs to the name
  EXPECT_EQ(s.names[2], "reef");         // surrounding spaces trimmed
  EXPECT_EQ(s.time_s, (std::vector<double>{0.0, 60.0}));
  EXPECT_EQ(s.values[0], (std::vector<double>{0.5, 0.25}));
  EXPECT_EQ(s.values[1], (std::vector<double>{-1.0, 1e-3}));
  EXPECT_EQ(s.values[2], (std::vector<double>{2.0, 3.0}));
}

TEST(StationSeriesCsv, CommentsBlankLinesAndCrlfAreSkippedAndLinesStillCounted) {
  const auto s = parse_station_series("x.csv", "# from bsgen simulate\r\n\r\ntime_s,a\r\n0,1\r\n\r\n10,2\r\n");
  EXPECT_EQ(s.time_s, (std::vector<double>{0.0, 10.0}));
  EXPECT_EQ(s.values[0], (std::vector<double>{1.0, 2.0}));
  const InputError e = parse_error("# comment\n\ntime_s,a\n0,1\n\n10,oops\n");
  EXPECT_EQ(e.line(), 6u);
}

TEST(StationSeriesCsv, EveryMalformedInputNamesFileAndLine) {
  struct Case {
    std::string text;
    std::size_t line;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"", 0, "empty file"},
      {"\n# only a comment\n", 0, "empty file"},
      {"time,a,b\n0,1,2\n", 1, "header must start with 'time_s'"},
      {"time_s\n0\n", 1, "no station"},
      {"time_s,a,,b\n0,1,2,3\n", 1, "column 3: empty station name"},
      {"time_s,a,b,a\n0,1,2,3\n", 1, "station 'a' repeats column 2"},
      {"time_s,a,b\n0,1,2\n10,1\n", 3, "missing columns"},
      {"time_s,a,b\n0,1,2,3\n", 2, "extra columns"},
      {"time_s,a,b\n0,1,2\n10,nan,2\n", 3, "column 2 (station 'a'): 'nan' is not a finite number"},
      {"time_s,a,b\n0,1,inf\n", 2, "not a finite number"},
      {"time_s,a\n0,1e999\n", 2, "out of the range"},
      {"time_s,a,b\n0,1,2\n10,1,x2\n", 3, "column 3 (station 'b'): expected a number, found 'x2'"},
      {"time_s,a,b\n0,1,2\n10,1,\n", 3, "column 3 (station 'b'): empty field"},
      {"time_s,a\n0,1\n20,1\n10,1\n", 4, "time_s 10 does not increase"},
      {"time_s,a\n0,1\n0,1\n", 3, "does not increase"},
      {"time_s,a\nNaN,1\n", 2, "column 1 (time_s)"},
      {"time_s,a\n", 1, "no data rows"},
      {"time_s,\"a\n0,1\n", 1, "unterminated quoted field"},
      {"time_s,\"a\"b\n0,1\n", 1, "unexpected text after the quoted field"},
  };
  for (const Case& c : cases) {
    const InputError e = parse_error(c.text);
    EXPECT_EQ(e.file(), "in.csv") << c.text;
    EXPECT_EQ(e.line(), c.line) << c.text << " -> " << e.what();
    EXPECT_NE(e.message().find(c.says), std::string::npos) << c.text << " -> " << e.what();
    const std::string prefix = c.line > 0 ? "in.csv:" + std::to_string(c.line) + ": " : "in.csv: ";
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
  }
}

TEST(StationSeriesCsv, MissingFileIsAnInputError) {
  TempDir dir;
  try {
    read_station_series((dir / "absent.csv").string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir / "absent.csv").string());
    EXPECT_NE(e.message().find("cannot open"), std::string::npos);
  }
}

TEST(StationComparison, ConstantOffsetGivesExactRmsAndMax) {
  // A = sin over two whole periods, 8 samples a period (range exactly 2: sin reaches ±1 at k = 2, 6); B = A + 0.1.
  const double T = 44712.0, dt = T / 8.0;
  const auto a = parse_station_series(
      "a.csv", make_csv({"s"}, 17, 0.0, dt, [&](int, double t) { return std::sin(2.0 * M_PI * t / T); }));
  const auto b = parse_station_series(
      "b.csv", make_csv({"s"}, 17, 0.0, dt, [&](int, double t) { return std::sin(2.0 * M_PI * t / T) + 0.1; }));
  const StationComparison c = compare_stations(a, b, {});
  ASSERT_EQ(c.stations.size(), 1u);
  const StationDifference& d = c.stations[0];
  EXPECT_NEAR(d.rms_m, 0.1, 1e-12);
  EXPECT_NEAR(d.max_abs_m, 0.1, 1e-12);
  EXPECT_NEAR(d.bias_m, 0.1, 1e-12);
  EXPECT_NEAR(d.range_m, 2.0, 1e-12);
  EXPECT_NEAR(d.rms_rel, 0.05, 1e-12);
  EXPECT_NEAR(d.max_rel, 0.05, 1e-12);
  EXPECT_EQ(c.samples, 17u);
  EXPECT_EQ(c.t_begin_s, 0.0);
  EXPECT_NEAR(c.t_end_s, 2.0 * T, 1e-9);
  EXPECT_NEAR(c.mean_rms_rel, 0.05, 1e-12);
  EXPECT_NEAR(c.worst_rms_rel, 0.05, 1e-12);
  EXPECT_EQ(c.worst_station, "s");
}

TEST(StationComparison, PhaseShiftedCosineGivesAmplitudeOverRootTwo) {
  // B − A = 0.05 cos(ωt) sampled 8 times a period over exactly two periods: the discrete mean of cos² is exactly
  // 1/2, so RMS = 0.05/√2; max 0.05 at t = 0; mean 0.
  const double T = 3600.0, dt = T / 8.0, w = 2.0 * M_PI / T;
  const auto a =
      parse_station_series("a.csv", make_csv({"s"}, 16, 0.0, dt, [&](int, double t) { return std::sin(w * t); }));
  const auto b = parse_station_series(
      "b.csv", make_csv({"s"}, 16, 0.0, dt, [&](int, double t) { return std::sin(w * t) + 0.05 * std::cos(w * t); }));
  const StationDifference d = compare_stations(a, b, {}).stations.at(0);
  EXPECT_NEAR(d.rms_m, 0.05 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(d.max_abs_m, 0.05, 1e-12);
  EXPECT_EQ(d.max_abs_time_s, 0.0);
  EXPECT_NEAR(d.bias_m, 0.0, 1e-12);
}

TEST(StationComparison, BIsInterpolatedLinearlyOntoATimes) {
  // A: zero at t = 0, 1, 2, 3, 4; B: 0, 2, 0 at t = 0, 2, 4 → B(A's times) = 0, 1, 2, 1, 0.
  const auto a = parse_station_series("a.csv", "time_s,p\n0,0\n1,0\n2,0\n3,0\n4,0\n");
  const auto b = parse_station_series("b.csv", "time_s,p\n0,0\n2,2\n4,0\n");
  const StationComparison c = compare_stations(a, b, {});
  const StationDifference& d = c.stations.at(0);
  EXPECT_NEAR(d.rms_m, std::sqrt(6.0 / 5.0), 1e-14);
  EXPECT_EQ(d.max_abs_m, 2.0);
  EXPECT_EQ(d.max_abs_time_s, 2.0);
  EXPECT_NEAR(d.bias_m, 0.8, 1e-14);
  EXPECT_EQ(d.range_m, 0.0);
  EXPECT_TRUE(std::isnan(d.rms_rel)); // no tidal range: relative figures undefined, not infinite
  EXPECT_TRUE(std::isnan(d.max_rel));
  EXPECT_TRUE(std::isnan(c.mean_rms_rel));
  EXPECT_EQ(c.worst_station, "");
  EXPECT_TRUE(to_json(c)["stations"][0]["rms_rel"].is_null());
  EXPECT_NE(to_text(c).find("undefined"), std::string::npos);

  // A linear signal is reproduced exactly by interpolation from a coarser, offset output interval.
  const auto a2 = parse_station_series("a.csv", make_csv({"s"}, 61, 0.0, 60.0, [](int, double t) { return 1e-4 * t; }));
  const auto b2 =
      parse_station_series("b.csv", make_csv({"s"}, 26, -30.0, 150.0, [](int, double t) { return 1e-4 * t + 0.25; }));
  const StationDifference d2 = compare_stations(a2, b2, {}).stations.at(0);
  EXPECT_NEAR(d2.rms_m, 0.25, 1e-12);
  EXPECT_NEAR(d2.max_abs_m, 0.25, 1e-12);
}

TEST(StationComparison, StationsAreMatchedByNameAndUnmatchedOnesReported) {
  // Each station has its own offset in B; B lists them in another order and has one A lacks; A has one B lacks.
  const auto a = parse_station_series(
      "a.csv", make_csv({"n1", "n2", "onlyA", "n3"}, 10, 0.0, 100.0, [](int s, double t) { return s + 1e-3 * t; }));
  const std::vector<std::string> bn = {"n3", "onlyB", "n1", "n2"};
  const auto b = parse_station_series("b.csv", make_csv(bn, 10, 0.0, 100.0, [&](int s, double t) {
                                        const std::string& n = bn[s];
                                        const int ia = n == "n1" ? 0 : n == "n2" ? 1 : n == "n3" ? 3 : 7;
                                        const double offset = n == "n1" ? 0.01 : n == "n2" ? 0.02 : 0.03;
                                        return ia + 1e-3 * t + offset;
                                      }));
  const StationComparison c = compare_stations(a, b, {});
  ASSERT_EQ(c.stations.size(), 3u);
  EXPECT_EQ(c.stations[0].name, "n1"); // A's order
  EXPECT_EQ(c.stations[1].name, "n2");
  EXPECT_EQ(c.stations[2].name, "n3");
  EXPECT_NEAR(station(c, "n1").rms_m, 0.01, 1e-12);
  EXPECT_NEAR(station(c, "n2").rms_m, 0.02, 1e-12);
  EXPECT_NEAR(station(c, "n3").rms_m, 0.03, 1e-12);
  EXPECT_NEAR(station(c, "n3").range_m, 0.9, 1e-12);
  EXPECT_EQ(c.only_in_a, std::vector<std::string>{"onlyA"});
  EXPECT_EQ(c.only_in_b, std::vector<std::string>{"onlyB"});
  EXPECT_EQ(c.worst_station, "n3");
  EXPECT_NEAR(c.mean_rms_rel, (0.01 + 0.02 + 0.03) / 0.9 / 3.0, 1e-12);
  const std::string text = to_text(c);
  EXPECT_NE(text.find("only in A (not compared): onlyA"), std::string::npos) << text;
  EXPECT_NE(text.find("only in B (not compared): onlyB"), std::string::npos) << text;

  const auto other = parse_station_series("c.csv", "time_s,x,y\n0,1,2\n");
  const auto e = test::input_error_of([&] { compare_stations(a, other, {}); }, "an error without common stations");
  ASSERT_TRUE(e);
  EXPECT_NE(std::string(e->what()).find("no station in common with c.csv"), std::string::npos) << e->what();
}

TEST(StationComparison, OnlyTheOverlapAndTimesAfterTheSpinUpCount) {
  // A hourly over 0 … 48 h, B from 12 h to 60 h; a large spike in A at 13 h is the spin-up transient.
  const auto a = parse_station_series("a.csv", make_csv({"s"}, 49, 0.0, 3600.0, [](int, double t) {
                                        return t == 13.0 * 3600.0 ? 5.0 : std::sin(t / 7200.0);
                                      }));
  const auto b = parse_station_series(
      "b.csv", make_csv({"s"}, 49, 12.0 * 3600.0, 3600.0, [](int, double t) { return std::sin(t / 7200.0) + 0.01; }));
  const StationComparison all = compare_stations(a, b, {});
  EXPECT_EQ(all.samples, 37u); // 12 h … 48 h
  EXPECT_EQ(all.t_begin_s, 12.0 * 3600.0);
  EXPECT_EQ(all.t_end_s, 48.0 * 3600.0);
  EXPECT_NEAR(all.stations[0].max_abs_m, 5.0 - std::sin(13.0 / 2.0) - 0.01, 1e-12);
  const StationComparison later = compare_stations(a, b, {.skip_hours = 14.0});
  EXPECT_EQ(later.samples, 35u);
  EXPECT_EQ(later.t_begin_s, 14.0 * 3600.0);
  EXPECT_NEAR(later.stations[0].rms_m, 0.01, 1e-12);
  EXPECT_NEAR(later.stations[0].max_abs_m, 0.01, 1e-12);

  EXPECT_THROW(compare_stations(a, b, {.skip_hours = 49.0}), OptionError);
  EXPECT_THROW(compare_stations(a, b, {.skip_hours = -1.0}), OptionError);
  EXPECT_THROW(compare_stations(a, b, {.skip_hours = NAN}), OptionError);

  const auto c = parse_station_series("c.csv", "time_s,s\n200000,1\n300000,1\n");
  const auto e = test::input_error_of([&] { compare_stations(a, c, {}); }, "an error for disjoint time ranges");
  ASSERT_TRUE(e);
  EXPECT_NE(std::string(e->what()).find("does not overlap c.csv"), std::string::npos) << e->what();
}

TEST(StationComparison, EndTimesRoundOffApartStillOverlap) {
  const auto a = parse_station_series("a.csv", "time_s,s\n0,0\n1800,1\n3600,0\n");
  const auto b = parse_station_series("b.csv", "time_s,s\n1e-10,0\n1800,1\n3599.9999999999,0\n");
  const StationComparison c = compare_stations(a, b, {});
  EXPECT_EQ(c.samples, 3u);
  EXPECT_NEAR(c.stations[0].rms_m, 0.0, 1e-12);
  // A single common instant is a valid (if thin) comparison.
  const auto d = parse_station_series("d.csv", "time_s,s\n3600,0.5\n7200,0\n");
  const StationComparison one = compare_stations(a, d, {});
  EXPECT_EQ(one.samples, 1u);
  EXPECT_NEAR(one.stations[0].rms_m, 0.5, 1e-15);
}

TEST(StationComparison, JsonAndTextCarryTheFigures) {
  const auto a = parse_station_series("a.csv", "time_s,p,q\n0,0,1\n10,1,1\n20,0,1\n");
  const auto b = parse_station_series("b.csv", "time_s,q,p\n0,1,0.1\n10,1,1.1\n20,1,0.1\n");
  const StationComparison c = compare_stations(a, b, {});
  const nlohmann::json j = to_json(c);
  EXPECT_EQ(j["a"]["file"], "a.csv");
  EXPECT_EQ(j["b"]["stations"], 2);
  EXPECT_EQ(j["samples"], 3);
  ASSERT_EQ(j["stations"].size(), 2u);
  EXPECT_EQ(j["stations"][0]["name"], "p");
  EXPECT_NEAR(j["stations"][0]["rms_m"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(j["stations"][0]["rms_rel"].get<double>(), 0.1, 1e-12);
  EXPECT_TRUE(j["stations"][1]["rms_rel"].is_null()); // q is constant in A
  EXPECT_EQ(j["summary"]["worst_station"], "p");
  EXPECT_EQ(j["summary"]["compared"], 2);
  const std::string t = to_text(c);
  EXPECT_NE(t.find("RMS/range %"), std::string::npos) << t;
  EXPECT_NE(t.find("p            0.1000      0.1000      1.0000        10.00        10.00"), std::string::npos) << t;
  EXPECT_NE(t.find("RMS/range: mean 10.00 %, worst 10.00 % (p)"), std::string::npos) << t;

  const draw::TimeSeriesFigure fig = comparison_figure(a, b, c, "mesh", "grid");
  ASSERT_EQ(fig.panels.size(), 2u);
  EXPECT_EQ(fig.panels[0].title, "p");
  EXPECT_EQ(fig.panels[0].curves[1].value[1], 1.1); // B's own p column, not q
  EXPECT_EQ(fig.series_labels, (std::vector<std::string>{"mesh", "grid"}));
}

// ---- CLI ----

namespace {
// Built by appending: GCC 12's -Wrestrict misfires on `"'" + std::string&&` (a libstdc++ false positive).
std::string q(const std::filesystem::path& p) {
  std::string s = "'";
  s += p.string();
  s += '\'';
  return s;
}
} // namespace

TEST(CompareCli, TableJsonPlotAndExitCodes) {
  TempDir dir;
  const double T = 44712.0;
  bsgen::test::write_file(dir / "mesh.csv",
                          make_csv({"Nassau", "Bimini", "Andros"}, 97, 0.0, 1800.0,
                                   [&](int s, double t) { return (0.4 + 0.1 * s) * std::sin(2.0 * M_PI * t / T); }));
  bsgen::test::write_file(dir / "grid.csv",
                          make_csv({"Andros", "Nassau", "Bimini"}, 49, 0.0, 3600.0, [&](int s, double t) {
                            const double amplitude[] = {0.6, 0.4, 0.5}; // Andros, Nassau, Bimini as in mesh.csv
                            return amplitude[s] * std::sin(2.0 * M_PI * t / T + 0.05);
                          }));
  const std::string cli = bsgen::test::cli_path();
  std::string out;
  ASSERT_EQ(bsgen::test::run_command(cli + " compare " + q(dir / "mesh.csv") + " " + q(dir / "grid.csv") +
                                         " --skip-hours 6 -o " + q(dir / "plots" / "cmp.png"),
                                     &out),
            0)
      << out;
  EXPECT_NE(out.find("RMS/range %"), std::string::npos) << out;
  EXPECT_NE(out.find("Bimini"), std::string::npos) << out;
  EXPECT_NE(out.find("first 6 h skipped as spin-up"), std::string::npos) << out;
  EXPECT_TRUE(std::filesystem::file_size(dir / "plots" / "cmp.png") > 5000u);
  const std::string png = bsgen::test::read_text_file(dir / "plots" / "cmp.png");
  EXPECT_EQ(png.substr(1, 3), "PNG");

  ASSERT_EQ(bsgen::test::run_command(cli + " compare --json " + q(dir / "mesh.csv") + " " + q(dir / "grid.csv"), &out),
            0)
      << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j["stations"].size(), 3u);
  EXPECT_EQ(j["samples"], 97);
  for (const auto& s : j["stations"])
    EXPECT_LT(s["rms_rel"].get<double>(), 0.05) << s.dump(); // 0.05 rad phase lag + hourly interpolation

  bsgen::test::write_file(dir / "bad.csv", "time_s,Nassau\n0,0\n3600,nan\n");
  ASSERT_EQ(bsgen::test::run_command(cli + " compare " + q(dir / "mesh.csv") + " " + q(dir / "bad.csv"), &out), 2);
  EXPECT_NE(out.find((dir / "bad.csv").string() + ":3: column 2 (station 'Nassau')"), std::string::npos) << out;
  bsgen::test::write_file(dir / "late.csv", "time_s,Nassau\n1e7,0\n2e7,0\n");
  ASSERT_EQ(bsgen::test::run_command(cli + " compare " + q(dir / "mesh.csv") + " " + q(dir / "late.csv"), &out), 2);
  EXPECT_NE(out.find("does not overlap"), std::string::npos) << out;
  EXPECT_EQ(bsgen::test::run_command(cli + " compare " + q(dir / "mesh.csv") + " " + q(dir / "absent.csv"), &out), 2);
  EXPECT_EQ(bsgen::test::run_command(
                cli + " compare " + q(dir / "mesh.csv") + " " + q(dir / "grid.csv") + " -o " + q(dir / "x.txt"), &out),
            2);
  EXPECT_NE(out.find("PNG"), std::string::npos) << out;
  EXPECT_EQ(bsgen::test::run_command(
                cli + " compare " + q(dir / "mesh.csv") + " " + q(dir / "grid.csv") + " --skip-hours 1000", &out),
            2);
  EXPECT_EQ(bsgen::test::run_command(cli + " compare " + q(dir / "mesh.csv"), &out), 2); // B missing
  EXPECT_FALSE(std::filesystem::exists(dir / "x.txt"));
}
