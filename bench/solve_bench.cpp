// Shallow-water solver throughput: cell updates per second (one SSP-RK2 step = one update of every cell) of the
// general (neighbour-table) kernel on one process, nonlinear and linear, on the harbour example and on bahamas.14.
// The lattice kernel of issue 6 item 5 is not built yet; 2-process figures come from `mpirun -np 2 bsgen simulate`
// (simulate.json: cell_updates_per_second).
#include <benchmark/benchmark.h>

#include "bench_support.hpp"
#include "bsgen/examples/example_domains.hpp"
#include "bsgen/solve/shallow_water.hpp"
#include "bsgen/solve/simulation.hpp"

namespace {

using namespace bsgen;

void run(benchmark::State& state, const OceanMesh& metric, bool linear, const NodeTide* tide_in) {
  const SwMesh sw = build_sw_mesh(metric);
  const NodeTide tide = tide_in ? *tide_in : uniform_tide(sw, {"M2", 2.0 * M_PI / 44712.0, 1.0, 0.0}, 0.3, 0.0);
  const EdgeTide et(sw, tide, 0.0, 0.0, 3600.0);
  SolverOptions o;
  o.linear = linear;
  o.friction = linear ? FrictionLaw::Linear : FrictionLaw::Quadratic;
  o.tau = 1e-4;
  ShallowWaterSolver s(sw, et, o);
  const double dt = s.stable_dt();
  long steps = 0;
  for (auto _ : state) {
    s.step(dt);
    ++steps;
  }
  state.counters["cells"] = static_cast<double>(sw.num_cells());
  state.counters["cell_updates_per_s"] =
      benchmark::Counter(static_cast<double>(sw.num_cells()) * steps, benchmark::Counter::kIsRate);
}

void BM_SolveHarbour(benchmark::State& state, bool linear) {
  static const OceanMesh mesh = make_example({"harbour", 2500.0, 1});
  run(state, mesh, linear, nullptr);
}

void BM_SolveBahamas(benchmark::State& state) {
  const io::LoadedMesh* lm = bench::loaded_mesh("bahamas.14");
  if (!lm) {
    state.SkipWithError("bahamas.14 not found");
    return;
  }
  Diagnostics diag;
  const NodeTide tide = node_tide_from_files(lm->input, lm->fort15 ? &*lm->fort15 : nullptr, lm->fort15_path,
                                             lm->fort17 ? &*lm->fort17 : nullptr, diag);
  run(state, lm->metric, false, &tide);
}

BENCHMARK_CAPTURE(BM_SolveHarbour, nonlinear, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SolveHarbour, linear, true)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SolveBahamas)->Unit(benchmark::kMillisecond);

} // namespace
