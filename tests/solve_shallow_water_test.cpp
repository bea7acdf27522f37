// Shallow-water solver: lake at rest (well-balanced to round-off, also with dry cells) and the Lynch & Gray harbour
// (linear, linear friction, M2) against the analytic solution of solve/lynch_gray.hpp, with mesh refinement.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "bsgen/examples/example_domains.hpp"
#include "bsgen/io/adcirc_output.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/solve/lynch_gray.hpp"
#include "bsgen/solve/shallow_water.hpp"
#include "bsgen/solve/sw_mesh.hpp"
#include "bsgen/solve/tidal_forcing.hpp"

namespace bsgen {
namespace {

constexpr double kM2Period = 44712.0;

TEST(SolveLakeAtRest, RoughBathymetryWithDryCellsStaysAtRest) {
  OceanMesh mesh = make_example({"harbour", 10000.0, 1});
  // Rough, partly emerged bottom: smooth waves plus a node hash of ±3 m; some nodes stand above the datum.
  for (std::size_t i = 0; i < mesh.num_nodes(); ++i) {
    const double x = mesh.xy[i].x, y = mesh.xy[i].y;
    const double noise = static_cast<double>((i * 2654435761u) % 1000) / 1000.0 - 0.5;
    mesh.depth[i] = 4.0 + 3.0 * std::sin(x / 7000.0) * std::cos(y / 5000.0) + 6.0 * noise;
  }
  const SwMesh sw = build_sw_mesh(mesh);
  int dry = 0;
  for (double d : sw.depth)
    dry += d < 0.0;
  ASSERT_GT(dry, 0);
  const NodeTide none = uniform_tide(sw, {"M2", 2.0 * M_PI / kM2Period, 1.0, 0.0}, 0.0, 0.0);
  const EdgeTide tide(sw, none, 0.0, 0.0, 0.0);
  for (int stages : {1, 2}) {
    SolverOptions o;
    o.rk_stages = stages;
    o.friction = FrictionLaw::Quadratic;
    o.cf = 0.003;
    o.coriolis = 1e-4;
    ShallowWaterSolver s(sw, tide, o);
    s.advance_to(20000.0);
    double max_eta = 0.0, max_q = 0.0;
    for (std::size_t c = 0; c < sw.num_cells(); ++c) {
      const double eta_rest = sw.depth[c] < 0.0 ? -sw.depth[c] : 0.0;
      max_eta = std::max(max_eta, std::abs(s.state().eta[c] - eta_rest));
      max_q = std::max(max_q, std::hypot(s.state().qx[c], s.state().qy[c]));
    }
    EXPECT_LT(max_eta, 1e-12) << stages << " stages";
    EXPECT_LT(max_q, 1e-11) << stages << " stages";
  }
}

TEST(SolveLakeAtRest, LinearModeStaysAtRest) {
  const OceanMesh mesh = make_example({"harbour", 10000.0, 1});
  const SwMesh sw = build_sw_mesh(mesh);
  const EdgeTide tide(sw, uniform_tide(sw, {"M2", 1.4e-4, 1.0, 0.0}, 0.0, 0.0), 0.0, 0.0, 0.0);
  SolverOptions o;
  o.linear = true;
  o.friction = FrictionLaw::Linear;
  o.tau = 1e-4;
  ShallowWaterSolver s(sw, tide, o);
  SwState st = s.state();
  for (double& e : st.eta)
    e = 0.25; // a raised lake; the open boundary (η = 0) disturbs it only near r2
  s.set_state(st);
  // Check a short time later, on the cells far from the open boundary.
  s.advance_to(200.0);
  double max_q = 0.0;
  for (std::size_t c = 0; c < sw.num_cells(); ++c) {
    const double r = std::hypot(sw.centroid[c].x, sw.centroid[c].y);
    if (r < 120000.0) max_q = std::max(max_q, std::hypot(s.state().qx[c], s.state().qy[c]));
  }
  // Round-off of g·d·η·Σ n|e| against the discharge scale √(g d)·η ≈ 3 m²/s: relative 1e-9 at most.
  EXPECT_LT(max_q, 1e-9);
}

struct HarbourError {
  double amplitude = 0.0;   ///< max | |η̂_h| − |η̂| | / a over cells
  double phase_deg = 0.0;   ///< max phase difference (degrees)
  double complex_rms = 0.0; ///< area-weighted RMS of |η̂_h − η̂| / a
  std::size_t cells = 0;
};

/// Runs the linear harbour for `periods` M2 periods and compares the last period's M2 harmonic with Lynch & Gray.
HarbourError harbour_error(const OceanMesh& mesh, double tau, int periods) {
  const SwMesh sw = build_sw_mesh(mesh);
  const double omega = 2.0 * M_PI / kM2Period, a = 0.3048;
  const EdgeTide tide(sw, uniform_tide(sw, {"M2", omega, 1.0, 0.0}, a, 0.0), 0.0, 0.0, 0.25 * kM2Period);
  SolverOptions o;
  o.linear = true;
  o.friction = FrictionLaw::Linear;
  o.tau = tau;
  ShallowWaterSolver s(sw, tide, o);
  s.advance_to((periods - 1) * kM2Period);
  const int samples = 48;
  std::vector<std::complex<double>> acc(sw.num_cells());
  for (int j = 0; j < samples; ++j) {
    s.advance_to((periods - 1) * kM2Period + (j + 1) * kM2Period / samples);
    const std::complex<double> w = std::exp(std::complex<double>(0.0, -omega * s.time())) * (2.0 / samples);
    for (std::size_t c = 0; c < sw.num_cells(); ++c)
      acc[c] += s.state().eta[c] * w;
  }
  LynchGray lg;
  lg.tau = tau;
  HarbourError err;
  err.cells = sw.num_cells();
  double area = 0.0;
  for (std::size_t c = 0; c < sw.num_cells(); ++c) {
    const auto exact = lg.elevation(std::hypot(sw.centroid[c].x, sw.centroid[c].y));
    err.amplitude = std::max(err.amplitude, std::abs(std::abs(acc[c]) - std::abs(exact)) / a);
    double dp = std::abs(std::arg(acc[c] / exact)) * 180.0 / M_PI;
    err.phase_deg = std::max(err.phase_deg, dp);
    err.complex_rms += sw.area[c] * std::norm(acc[c] - exact);
    area += sw.area[c];
  }
  err.complex_rms = std::sqrt(err.complex_rms / area) / a;
  return err;
}

TEST(SolveHarbour, AnalyticSolutionIsSelfConsistent) {
  LynchGray lg;
  lg.tau = 1e-4;
  EXPECT_NEAR(std::abs(lg.elevation(lg.r2)), 0.3048, 1e-12);
  EXPECT_NEAR(std::arg(lg.elevation(lg.r2)), 0.0, 1e-12);
  // η̂'(r1) = 0 and the ODE r² η'' + 3 r η' = (k/α) η̂ by finite differences.
  const double h = 1.0;
  const auto d1 = (lg.elevation(lg.r1 + h) - lg.elevation(lg.r1)) / h;
  EXPECT_LT(std::abs(d1) * lg.r1, 1e-3 * 0.3048);
  const double r = 100000.0, dh = 10.0;
  const auto e0 = lg.elevation(r), ep = lg.elevation(r + dh), em = lg.elevation(r - dh);
  const auto lhs = r * r * (ep - 2.0 * e0 + em) / (dh * dh) + 3.0 * r * (ep - em) / (2.0 * dh);
  const std::complex<double> i(0, 1);
  const auto k = i * lg.omega * (i * lg.omega + lg.tau) / lg.g;
  const auto rhs = k / (lg.h0 / (lg.r1 * lg.r1)) * e0;
  EXPECT_LT(std::abs(lhs - rhs), 1e-5 * std::abs(rhs));
}

void print_error(const char* what, const HarbourError& e) {
  std::printf("%s: %zu cells, amplitude err %.4f, phase err %.3f deg, rms %.4f\n", what, e.cells, e.amplitude,
              e.phase_deg, e.complex_rms);
}

// Spin-up: τ = 1e-4 s⁻¹ damps the start-up transients by e^{−τt/2}, 0.1 % after three periods; the M2 harmonic is
// taken over the fourth. First order: the errors halve when the size halves (figures in the README).
TEST(SolveHarbour, LinearM2MatchesLynchGrayAndConverges) {
  const double tau = 1e-4;
  const HarbourError coarse = harbour_error(make_example({"harbour", 10000.0, 1}), tau, 4);
  const HarbourError fine = harbour_error(make_example({"harbour", 7000.0, 1}), tau, 4);
  print_error("harbour h = 10 km", coarse);
  print_error("harbour h = 7 km", fine);
  EXPECT_LT(coarse.amplitude, 0.09);
  EXPECT_LT(fine.amplitude, 0.06);
  EXPECT_LT(fine.phase_deg, 3.0);
  EXPECT_LT(fine.complex_rms, 0.85 * coarse.complex_rms);
  EXPECT_LT(fine.amplitude, coarse.amplitude);
}

TEST(SlowSolveHarbour, ConvergesAtFirstOrder) {
  const double tau = 1e-4;
  double prev = 0.0;
  for (double h : {10000.0, 5000.0}) { // 2500 m: rms 0.0180 (README); 2 min, too slow for the suite
    const HarbourError e = harbour_error(make_example({"harbour", h, 1}), tau, 4);
    print_error(("harbour h = " + std::to_string(static_cast<int>(h)) + " m").c_str(), e);
    if (prev > 0.0) {
      EXPECT_LT(e.complex_rms, 0.6 * prev); // ≈ 0.5 for first order
    }
    prev = e.complex_rms;
  }
  EXPECT_LT(prev, 0.04);
}

TEST(SolveHarbour, GeneratedGridMatchesLynchGray) {
  // The harbour turned into 12 blocks of 128 triangles (n = 9); the solver runs on the active triangles.
  const OceanMesh mesh = make_example({"harbour", 5000.0, 1});
  Options o;
  o.blocks = 12;
  o.refine.n = 9;
  const GeneratedGrid g = generate_grid(mesh, o);
  const OceanMesh active = io::active_mesh(g, mesh.crs);
  const HarbourError e = harbour_error(active, 1e-4, 4);
  print_error("harbour grid 12 x 128", e);
  // About as many cells as the 7 km mesh, and about as accurate (7 km: amplitude 0.052, phase 2.71°; this grid 0.054,
  // 3.02° since the final density pass stops at 20 % moves, 0.053, 2.95° at 10 %).
  EXPECT_LT(e.amplitude, 0.06);
  EXPECT_LT(e.phase_deg, 3.1);
}

} // namespace
} // namespace bsgen
