// Shallow-water solver: lake at rest (well-balanced to round-off at both orders, with dry cells, over rough
// bathymetry; the shared meshes' real bathymetry: e2e_solver_test.cpp), the Lynch & Gray harbour (linear, linear
// friction, M2) against the analytic solution of solve/lynch_gray.hpp with mesh refinement at first and second order,
// the nonlinear harbour against a refined run, lateral viscosity against the analytic decay of a shear mode, the
// tidal potential against the equilibrium tide of a small closed basin, and the hybrid friction table against its
// formula.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "bsgen/examples/example_domains.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/output/adcirc_output.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/solve/hybrid_friction.hpp"
#include "bsgen/solve/lynch_gray.hpp"
#include "bsgen/solve/shallow_water.hpp"
#include "bsgen/solve/sw_mesh.hpp"
#include "bsgen/solve/tidal_forcing.hpp"
#include "bsgen/solve/tidal_potential.hpp"
#include "solve_checks.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

using test::kM2Period;
using test::rest_error;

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
  for (int order : {1, 2})
    for (int stages : {1, 2, 3}) {
      SolverOptions o;
      o.order = order;
      o.rk_stages = stages;
      o.friction = FrictionLaw::Hybrid;
      o.cf = 0.003;
      o.coriolis = 1e-4;
      o.viscosity = 5.0;
      ShallowWaterSolver s(sw, tide, o);
      s.advance_to(20000.0);
      const auto [max_eta, max_q] = rest_error(s, sw);
      EXPECT_LT(max_eta, 1e-12) << "order " << order << ", " << stages << " stages";
      EXPECT_LT(max_q, 1e-11) << "order " << order << ", " << stages << " stages";
    }
}

TEST(SolveLakeAtRest, RaisedLakeWithFrontsStaysAtRestAtSecondOrder) {
  // η = 1.5 m over the rough bottom of the test above: the lake's shore runs through the domain, so the second-order
  // cells next to it fall back to first order while those further in keep their limited gradients.
  OceanMesh mesh = make_example({"harbour", 7000.0, 1});
  for (std::size_t i = 0; i < mesh.num_nodes(); ++i) {
    const double x = mesh.xy[i].x, y = mesh.xy[i].y;
    mesh.depth[i] = 1.0 + 4.0 * std::sin(x / 9000.0) * std::cos(y / 6000.0);
  }
  const SwMesh sw = build_sw_mesh(mesh);
  const EdgeTide tide(sw, uniform_tide(sw, {"M2", 2.0 * M_PI / kM2Period, 1.0, 0.0}, 0.0, 0.0), 0.0, 0.0, 0.0);
  SolverOptions o;
  o.friction = FrictionLaw::Quadratic;
  ShallowWaterSolver s(sw, tide, o);
  SwState st = s.state();
  int wet = 0, dry = 0;
  for (std::size_t c = 0; c < sw.num_cells(); ++c) {
    st.eta[c] = std::max(-0.5, -sw.depth[c]); // lake level −0.5 m; cells above it dry
    (st.eta[c] + sw.depth[c] > 0.0 ? wet : dry)++;
  }
  ASSERT_GT(wet, 50);
  ASSERT_GT(dry, 50);
  s.set_state(st);
  const SwState start = s.state();
  // The open boundary holds η = 0, not the lake's −0.5 m: its bore has come to r ≈ 108 km after 3000 s, so look at
  // the cells inside r < 95 km only.
  s.advance_to(3000.0);
  double max_eta = 0.0, max_q = 0.0;
  int inside = 0, inside_wet = 0;
  for (std::size_t c = 0; c < sw.num_cells(); ++c)
    if (std::hypot(sw.centroid[c].x, sw.centroid[c].y) < 95000.0) {
      ++inside;
      inside_wet += start.eta[c] + sw.depth[c] > 0.0;
      max_eta = std::max(max_eta, std::abs(s.state().eta[c] - start.eta[c]));
      max_q = std::max(max_q, std::hypot(s.state().qx[c], s.state().qy[c]));
    }
  ASSERT_GT(inside_wet, 20);
  ASSERT_GT(inside - inside_wet, 20);
  EXPECT_LT(max_eta, 1e-12);
  EXPECT_LT(max_q, 1e-11);
}

TEST(SolveLakeAtRest, LinearModeStaysAtRest) {
  const OceanMesh mesh = make_example({"harbour", 10000.0, 1});
  const SwMesh sw = build_sw_mesh(mesh);
  const EdgeTide tide(sw, uniform_tide(sw, {"M2", 1.4e-4, 1.0, 0.0}, 0.0, 0.0), 0.0, 0.0, 0.0);
  for (int order : {1, 2}) {
    SolverOptions o;
    o.order = order;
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
    EXPECT_LT(max_q, 1e-9) << "order " << order;
  }
}

TEST(SolveTimeStep, RecordsTheStepsAndTheCellThatLimitsThem) {
  // A lake at rest in linear mode: every cell's signal speed is √(g d) at all times, so the bound of each cell is
  // area / (perimeter · max of its own and its neighbours' √(g d)), and the smallest belongs to the lowest cell index
  // attaining it.
  const OceanMesh mesh = make_example({"harbour", 10000.0, 1});
  const SwMesh sw = build_sw_mesh(mesh);
  const EdgeTide tide(sw, uniform_tide(sw, {"M2", 1.4e-4, 0.0, 0.0}, 0.0, 0.0), 0.0, 0.0, 0.0);
  SolverOptions o;
  o.linear = true;
  o.friction = FrictionLaw::None;
  ShallowWaterSolver s(sw, tide, o);
  const long steps = s.advance_to(500.0) + s.advance_to(1000.0);
  const auto& ts = s.time_steps();
  EXPECT_EQ(ts.steps, steps);
  double best = INFINITY;
  int cell = -1;
  for (std::size_t c = 0; c < sw.num_cells(); ++c) {
    double lam = std::sqrt(o.g * sw.depth[c]);
    for (int k = 0; k < 3; ++k)
      if (const int n = sw.neighbour(static_cast<int>(c), sw.cell_edges[c][k]); n >= 0)
        lam = std::max(lam, std::sqrt(o.g * sw.depth[n]));
    const double b = sw.area[c] / (sw.perimeter[c] * lam);
    if (b < best) best = b, cell = static_cast<int>(c);
  }
  EXPECT_EQ(ts.limiting_cell, cell);
  EXPECT_NEAR(ts.bound_s, best, 1e-12 * best);
  EXPECT_NEAR(ts.min_s, o.cfl * best, 1e-12 * best);
  EXPECT_NEAR(ts.max_s, o.cfl * best, 1e-12 * best); // at rest the step never changes
  EXPECT_NEAR(ts.sum_s, static_cast<double>(steps) * o.cfl * best, 1e-9 * steps * best);
  EXPECT_EQ(ts.at_s, 0.0);
}

struct HarbourError {
  double amplitude = 0.0;   ///< max | |η̂_h| − |η̂| | / a over cells
  double phase_deg = 0.0;   ///< max phase difference (degrees)
  double complex_rms = 0.0; ///< area-weighted RMS of |η̂_h − η̂| / a
  std::size_t cells = 0;
};

/// Runs the linear harbour for `periods` M2 periods and compares the last period's M2 harmonic with Lynch & Gray.
HarbourError harbour_error(const OceanMesh& mesh, double tau, int periods, int order = 1,
                           Limiter limiter = Limiter::MC) {
  const SwMesh sw = build_sw_mesh(mesh);
  const double omega = 2.0 * M_PI / kM2Period, a = 0.3048;
  const EdgeTide tide(sw, uniform_tide(sw, {"M2", omega, 1.0, 0.0}, a, 0.0), 0.0, 0.0, 0.25 * kM2Period);
  SolverOptions o;
  o.linear = true;
  o.order = order;
  o.limiter = limiter;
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
// taken over the fourth. First order: the errors halve when the size halves (figures in docs/results.md).
TEST(SolveHarbour, LinearM2MatchesLynchGrayAndConvergesAtFirstOrder) {
  const double tau = 1e-4;
  const HarbourError coarse = harbour_error(make_example({"harbour", 10000.0, 1}), tau, 4);
  const HarbourError fine = harbour_error(make_example({"harbour", 7000.0, 1}), tau, 4);
  print_error("order 1, harbour h = 10 km", coarse);
  print_error("order 1, harbour h = 7 km", fine);
  EXPECT_LT(coarse.amplitude, 0.09);
  EXPECT_LT(fine.amplitude, 0.06);
  EXPECT_LT(fine.phase_deg, 3.0);
  EXPECT_LT(fine.complex_rms, 0.85 * coarse.complex_rms);
  EXPECT_LT(fine.amplitude, coarse.amplitude);
}

// Second order (the default): at h = 5 km the M2 amplitude is within 1 % of the forcing everywhere, and halving the
// size divides the RMS error by about four (figures and the slope over three sizes in docs/results.md). Six
// periods: after three the start-up transients (0.1 %) would still be a tenth of the error at 5 km.
TEST(SolveHarbour, LinearM2IsSecondOrder) {
  const double tau = 1e-4;
  const HarbourError coarse = harbour_error(make_example({"harbour", 10000.0, 1}), tau, 6, 2);
  const HarbourError fine = harbour_error(make_example({"harbour", 5000.0, 1}), tau, 6, 2);
  print_error("order 2, harbour h = 10 km", coarse);
  print_error("order 2, harbour h = 5 km", fine);
  EXPECT_LT(fine.amplitude, 0.01);
  EXPECT_LT(fine.phase_deg, 1.0);
  const double slope = std::log2(coarse.complex_rms / fine.complex_rms);
  std::printf("observed order (RMS, 10 -> 5 km): %.2f\n", slope);
  EXPECT_GT(slope, 1.7);
}

TEST(SolveHarbour, GeneratedGridMatchesLynchGray) {
  // The harbour turned into 12 blocks of 128 triangles (n = 9); the solver runs on the active triangles.
  const OceanMesh mesh = make_example({"harbour", 5000.0, 1});
  Options o;
  o.blocks = 12;
  o.refine.n = 9;
  const GeneratedGrid g = generate_grid(mesh, o);
  const OceanMesh active = output::active_mesh(g, mesh.crs);
  const HarbourError e1 = harbour_error(active, 1e-4, 4, 1);
  const HarbourError e2 = harbour_error(active, 1e-4, 4, 2);
  print_error("order 1, harbour grid 12 x 128", e1);
  print_error("order 2, harbour grid 12 x 128", e2);
  // First order: about as many cells as the 7 km mesh, and about as accurate (7 km: amplitude 0.052, phase 2.71°;
  // this grid 0.054, 3.02°). Second order: within 1 % like the 5 km mesh.
  EXPECT_LT(e1.amplitude, 0.06);
  EXPECT_LT(e1.phase_deg, 3.1);
  EXPECT_LT(e2.amplitude, 0.015);
  EXPECT_LT(e2.complex_rms, 0.3 * e1.complex_rms);
}

/// The nonlinear harbour (quadratic friction, 0.5-day ramp, no wetting and drying): M2 amplitude and phase per cell
/// over the third period, sampled on the cells of `probe` (by containing cell).
std::vector<std::complex<double>> nonlinear_harbour(const OceanMesh& mesh, int order, const std::vector<Vec2>& probe) {
  const SwMesh sw = build_sw_mesh(mesh);
  const double omega = 2.0 * M_PI / kM2Period;
  const EdgeTide tide(sw, uniform_tide(sw, {"M2", omega, 1.0, 0.0}, 0.3048, 0.0), 0.0, 0.0, 0.5 * 86400.0);
  SolverOptions o;
  o.order = order;
  o.friction = FrictionLaw::Quadratic;
  o.cf = 0.0025;
  ShallowWaterSolver s(sw, tide, o);
  std::vector<int> cells;
  for (const Vec2 p : probe) {
    int best = 0;
    double bd = INFINITY;
    for (std::size_t c = 0; c < sw.num_cells(); ++c)
      if (const double d = norm2(sw.centroid[c] - p); d < bd) bd = d, best = static_cast<int>(c);
    cells.push_back(best);
  }
  s.advance_to(2 * kM2Period);
  const int samples = 48;
  std::vector<std::complex<double>> acc(probe.size());
  for (int j = 0; j < samples; ++j) {
    s.advance_to(2 * kM2Period + (j + 1) * kM2Period / samples);
    const std::complex<double> w = std::exp(std::complex<double>(0.0, -omega * s.time())) * (2.0 / samples);
    for (std::size_t k = 0; k < cells.size(); ++k)
      acc[k] += s.state().eta[cells[k]] * w;
  }
  return acc;
}

// Nonlinear, against a run of our own with 4× the cells: second order at 10 km is far closer to the reference than
// first order (the study over three sizes against a 16× refined reference is in docs/results.md).
TEST(SlowSolveHarbour, NonlinearSecondOrderIsCloserToTheRefinedRun) {
  std::vector<Vec2> probe;
  for (double r : {70000.0, 90000.0, 110000.0, 130000.0})
    for (double th : {0.2, 0.8, 1.3})
      probe.push_back({r * std::cos(th), r * std::sin(th)});
  const auto ref = nonlinear_harbour(make_example({"harbour", 5000.0, 1}), 2, probe);
  const auto first = nonlinear_harbour(make_example({"harbour", 10000.0, 1}), 1, probe);
  const auto second = nonlinear_harbour(make_example({"harbour", 10000.0, 1}), 2, probe);
  double e1 = 0.0, e2 = 0.0;
  for (std::size_t k = 0; k < probe.size(); ++k) {
    e1 = std::max(e1, std::abs(first[k] - ref[k]) / 0.3048);
    e2 = std::max(e2, std::abs(second[k] - ref[k]) / 0.3048);
  }
  std::printf("nonlinear harbour, 10 km against 5 km: max |M2 error| / a  order 1 %.4f, order 2 %.4f\n", e1, e2);
  EXPECT_LT(e2, 0.3 * e1);
  EXPECT_LT(e2, 0.05);
}

// The convergence studies of docs/results.md (minutes; run with --gtest_also_run_disabled_tests
// --gtest_filter='SolveConvergenceStudy.*'). Linear: against Lynch & Gray at 10, 5, 2.5 km. Nonlinear (quadratic
// friction, 0.5-day ramp): the M2 harmonic of the third period on 36 probes against the second-order run at 625 m,
// 16× the cells of the finest.
TEST(SolveConvergenceStudy, DISABLED_HarbourLinear) {
  for (int order : {1, 2}) {
    double prev = 0.0;
    for (double h : {10000.0, 5000.0, 2500.0}) {
      const HarbourError e = harbour_error(make_example({"harbour", h, 1}), 1e-4, 6, order);
      std::printf("linear order %d h %5.0f m: %6zu cells, max amplitude error %.4f %%, max phase error %.3f deg, RMS "
                  "%.4f %%%s\n",
                  order, h, e.cells, 100 * e.amplitude, e.phase_deg, 100 * e.complex_rms,
                  prev > 0 ? (", slope " + std::to_string(std::log2(prev / e.complex_rms))).c_str() : "");
      prev = e.complex_rms;
    }
  }
}

TEST(SolveConvergenceStudy, DISABLED_HarbourNonlinear) {
  std::vector<Vec2> probe;
  for (double r : {65000.0, 80000.0, 95000.0, 110000.0, 125000.0, 140000.0})
    for (double th : {0.1, 0.4, 0.7, 0.9, 1.2, 1.45})
      probe.push_back({r * std::cos(th), r * std::sin(th)});
  const auto ref = nonlinear_harbour(make_example({"harbour", 625.0, 1}), 2, probe);
  for (int order : {1, 2}) {
    double prev = 0.0;
    for (double h : {10000.0, 5000.0, 2500.0}) {
      const auto m = nonlinear_harbour(make_example({"harbour", h, 1}), order, probe);
      double worst = 0.0, rms = 0.0, amp = 0.0, phase = 0.0;
      for (std::size_t k = 0; k < probe.size(); ++k) {
        worst = std::max(worst, std::abs(m[k] - ref[k]) / 0.3048);
        rms += std::norm(m[k] - ref[k]) / (0.3048 * 0.3048);
        amp = std::max(amp, std::abs(std::abs(m[k]) - std::abs(ref[k])) / 0.3048);
        phase = std::max(phase, std::abs(std::arg(m[k] / ref[k])) * 180.0 / M_PI);
      }
      rms = std::sqrt(rms / probe.size());
      std::printf("nonlinear order %d h %5.0f m: max |error| %.4f %%, RMS %.4f %%, max amplitude %.4f %%, max phase "
                  "%.3f deg%s\n",
                  order, h, 100 * worst, 100 * rms, 100 * amp, phase,
                  prev > 0 ? (", slope " + std::to_string(std::log2(prev / rms))).c_str() : "");
      prev = rms;
    }
  }
}

// ν ∇²q: in a channel between walls at x = 0 and L, open (radiation) at its ends, q = (0, q0 cos(π x / L)) has
// ∇·q = 0 (η stays 0) and free slip at the walls (∂q_y/∂x = 0), so it decays as exp(−ν (π/L)² t). The right triangles
// of the grid have centroid lines oblique to the horizontal and vertical edges: a two-point difference alone would not
// converge there. The water is 1 cm deep so that the Riemann solver's own dissipation (≈ c h) stays small against ν.
TEST(SolveViscosity, ShearModeDecaysAtTheAnalyticRate) {
  const double h = 100.0, L = 40 * h;
  OceanMesh mesh = test::grid_mesh(40, 20, h);
  for (double& d : mesh.depth)
    d = 0.01;
  SwMesh sw = build_sw_mesh(mesh);
  for (SwEdge& e : sw.edges) // the ends y = 0, 20 h let the flow through (radiation); x = 0, L stay walls
    if (e.right < 0 && std::abs(e.normal.y) > 0.5) e.kind = BoundaryKind::Radiation;
  const EdgeTide tide(sw, NodeTide{}, 0.0, 0.0, 0.0);
  for (int order : {1, 2}) {
    SolverOptions o;
    o.linear = true;
    o.order = order;
    o.min_depth = 1e-3;
    o.friction = FrictionLaw::None;
    o.viscosity = 500.0;
    ShallowWaterSolver s(sw, tide, o);
    SwState st = s.state();
    for (std::size_t c = 0; c < sw.num_cells(); ++c)
      st.qy[c] = 1e-3 * std::cos(M_PI * sw.centroid[c].x / L);
    s.set_state(st);
    const double t = 3000.0;
    s.advance_to(t);
    // Project onto the mode.
    double num = 0.0, den = 0.0;
    for (std::size_t c = 0; c < sw.num_cells(); ++c) {
      const double m = 1e-3 * std::cos(M_PI * sw.centroid[c].x / L);
      num += sw.area[c] * m * s.state().qy[c];
      den += sw.area[c] * m * m;
    }
    const double expected = std::exp(-o.viscosity * M_PI * M_PI / (L * L) * t);
    std::printf("order %d: mode amplitude %.5f, analytic %.5f\n", order, num / den, expected);
    EXPECT_NEAR(num / den, expected, 0.02 * expected) << "order " << order;
  }
}

// The tidal potential: a 400 km closed basin, 4 km deep, at 30° N under an M2 potential alone is far smaller than the
// tidal wavelength (8 900 km), so it follows the equilibrium tide: η = Ψ − mean(Ψ) (volume is conserved).
TEST(SolveTidalPotential, SmallClosedBasinFollowsTheEquilibriumTide) {
  const double h = 20000.0;
  OceanMesh mesh = test::grid_mesh(20, 20, h);
  for (double& d : mesh.depth)
    d = 4000.0;
  const SwMesh sw = build_sw_mesh(mesh);
  // Node lon/lat: a CPP-like local mapping about (−60°, 30°).
  const double R = 6378206.4, lat0 = 30.0, lon0 = -60.0, deg = 180.0 / M_PI;
  std::vector<double> lon, lat;
  for (const Vec2 p : sw.nodes) {
    lat.push_back(lat0 + (p.y - 200000.0) / R * deg);
    lon.push_back(lon0 + (p.x - 200000.0) / (R * std::cos(lat0 / deg)) * deg);
  }
  io::TidalPotentialConstituent m2;
  m2.name = "M2";
  m2.tpk = 0.242334;
  m2.amigt = 2.0 * M_PI / kM2Period;
  m2.etrf = 0.69;
  m2.fft = 1.0;
  m2.facet = 40.0;
  Diagnostics diag;
  const TidalPotential pot(sw, lon, lat, {m2}, 0.0, 0.0, 0.0, "test.15", diag);
  ASSERT_EQ(pot.constituents(), 1u);
  EXPECT_TRUE(diag.warnings.empty());
  // ADCIRC's formula at one point.
  const double t = 12345.0;
  EXPECT_NEAR(pot.potential(-60.0, 30.0, t),
              0.69 * 0.242334 * std::cos(30.0 / deg) * std::cos(30.0 / deg) *
                  std::cos(m2.amigt * t + 40.0 / deg + 2.0 * (-60.0) / deg),
              1e-15);
  // Ramped over half a day (ten periods of the basin's gravest mode), so the free modes are barely excited.
  const TidalPotential ramped(sw, lon, lat, {m2}, 0.0, 0.0, 43200.0, "test.15", diag);
  const auto psi_minus_mean = [&](double time) {
    std::vector<double> v(sw.num_cells());
    double mean = 0.0, area = 0.0;
    for (std::size_t c = 0; c < sw.num_cells(); ++c) {
      v[c] = 0.0;
      for (int k = 0; k < 3; ++k)
        v[c] += ramped.potential(lon[sw.cells[c][k]], lat[sw.cells[c][k]], time) / 3.0;
      mean += sw.area[c] * v[c];
      area += sw.area[c];
    }
    for (double& x : v)
      x -= mean / area;
    return v;
  };
  const EdgeTide tide(sw, NodeTide{}, 0.0, 0.0, 0.0);
  for (int order : {1, 2}) {
    SolverOptions o;
    o.order = order;
    o.linear = true;
    o.friction = FrictionLaw::Linear;
    o.tau = 2e-5; // damps what free modes there are; shifts the quasi-static response by ~0.3 %
    ShallowWaterSolver s(sw, tide, o, nullptr, nullptr, &ramped);
    s.advance_to(1.5 * 86400.0);
    const auto eq = psi_minus_mean(s.time());
    double err = 0.0, scale = 0.0;
    for (std::size_t c = 0; c < sw.num_cells(); ++c) {
      err = std::max(err, std::abs(s.state().eta[c] - eq[c]));
      scale = std::max(scale, std::abs(eq[c]));
    }
    std::printf("order %d: max |eta - equilibrium| %.3g m of %.3g m\n", order, err, scale);
    ASSERT_GT(scale, 1e-3); // the equilibrium tide varies by centimetres across the basin
    EXPECT_LT(err, 0.03 * scale) << "order " << order;
  }
}

TEST(SolveTidalPotential, SpeciesFollowAdcirc) {
  EXPECT_EQ(tidal_species(1.405189e-4), 2); // M2
  EXPECT_EQ(tidal_species(1.454441e-4), 2); // S2
  EXPECT_EQ(tidal_species(7.292117e-5), 1); // K1
  EXPECT_EQ(tidal_species(6.759774e-5), 1); // O1
  EXPECT_EQ(tidal_species(5.323414e-6), 0); // Mf: long period, no potential term
  EXPECT_EQ(tidal_species(0.0), 0);
}

TEST(SolveHybridFriction, TableMatchesTheFormula) {
  for (const auto& [hb, th, ga] : std::vector<std::array<double, 3>>{
           {2.0, 10.0, 1.0 / 3.0}, {1.0, 1.0, 1.0 / 3.0}, {5.0, 20.0, 0.5}, {2.0, 10.0, 0.0}}) {
    const HybridFrictionFactor f(hb, th, ga, 0.05);
    double worst = 0.0;
    for (double h = 0.01; h < 1e4; h *= 1.0007) {
      const double exact = std::pow(1.0 + std::pow(hb / h, th), ga / th);
      worst = std::max(worst, std::abs(f(h) - exact) / exact);
    }
    EXPECT_LT(worst, 1e-7) << hb << " " << th << " " << ga;
  }
  const HybridFrictionFactor none;
  EXPECT_EQ(none(0.3), 1.0);
  EXPECT_THROW(HybridFrictionFactor(2.0, 0.0, 0.3, 0.1), OptionError);
  EXPECT_THROW(HybridFrictionFactor(2.0, 10.0, 0.3, 0.0), OptionError);
}

TEST(SolveOptions, RefusesBadOrderStagesAndViscosity) {
  const OceanMesh mesh = make_example({"harbour", 20000.0, 1});
  const SwMesh sw = build_sw_mesh(mesh);
  const EdgeTide tide(sw, NodeTide{}, 0.0, 0.0, 0.0);
  SolverOptions o;
  o.order = 3;
  EXPECT_THROW(ShallowWaterSolver(sw, tide, o), OptionError);
  o.order = 2;
  o.rk_stages = 4;
  EXPECT_THROW(ShallowWaterSolver(sw, tide, o), OptionError);
  o.rk_stages = 3;
  o.viscosity = -1.0;
  EXPECT_THROW(ShallowWaterSolver(sw, tide, o), OptionError);
}

} // namespace
} // namespace bsgen
