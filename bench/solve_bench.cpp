// Shallow-water solver throughput: cell updates per second (one SSP-RK2 step = one update of every cell) on one
// process: the general (edge-table) kernel, nonlinear and linear, on the harbour example and on bahamas.14; and the
// general against the lattice kernel on one generated grid (bahamas.14, N_B 84, U 2048, masks). 1 against 2
// processes: scripts/solver_bench (mpirun, simulate.json's cell_updates_per_second).
#include <benchmark/benchmark.h>

#include <optional>

#include "bench_support.hpp"
#include "bsgen/examples/example_domains.hpp"
#include "bsgen/output/adcirc_output.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/solve/lattice.hpp"
#include "bsgen/solve/shallow_water.hpp"
#include "bsgen/solve/simulation.hpp"

namespace {

using namespace bsgen;

void run_sw(benchmark::State& state, const SwMesh& sw, bool linear, const NodeTide* tide_in,
            const LatticeLayout* layout = nullptr, const SwState* start = nullptr) {
  const NodeTide tide = tide_in ? *tide_in : uniform_tide(sw, {"M2", 2.0 * M_PI / 44712.0, 1.0, 0.0}, 0.3, 0.0);
  const EdgeTide et(sw, tide, 0.0, 0.0, 3600.0);
  SolverOptions o;
  o.linear = linear;
  o.friction = linear ? FrictionLaw::Linear : FrictionLaw::Quadratic;
  o.tau = 1e-4;
  const Distribution serial(sw);
  std::optional<LatticeKernel> lk;
  if (layout) lk.emplace(sw, *layout, serial);
  ShallowWaterSolver s(sw, et, o, &serial, lk ? &*lk : nullptr);
  if (start) s.set_state(*start);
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

void run(benchmark::State& state, const OceanMesh& metric, bool linear, const NodeTide* tide_in) {
  run_sw(state, build_sw_mesh(metric), linear, tide_in);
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

/// The Bahamas grid of the validation run, refined to U = 2048 (n = 33): 84 fragments, its active cells and lattice.
struct GridCase {
  SwMesh sw;
  LatticeLayout layout;
  SwState flowing; ///< after 30 min of tide (ramp 15 min): the kernels are timed on moving water, not at rest
};
const GridCase* bahamas_grid() {
  static const std::optional<GridCase> c = []() -> std::optional<GridCase> {
    const io::LoadedMesh* lm = bench::loaded_mesh("bahamas.14");
    if (!lm) return std::nullopt;
    Options o;
    o.blocks = 84;
    o.refine.n = 33;
    const GeneratedGrid g = generate_grid(lm->metric, o);
    std::vector<int> faces, mask;
    for (const auto& t : g.grid.triangles())
      faces.insert(faces.end(), t.begin(), t.end());
    for (const auto a : g.adapt.active)
      mask.push_back(a ? 0 : 1);
    GridCase c{build_sw_mesh(output::active_mesh(g, lm->metric.crs)),
               lattice_layout(g.grid.num_fragments(), g.grid.n, faces, mask, g.grid.xy.size()),
               {}};
    const EdgeTide et(c.sw, uniform_tide(c.sw, {"M2", 2.0 * M_PI / 44712.0, 1.0, 0.0}, 0.3, 0.0), 0.0, 0.0, 900.0);
    ShallowWaterSolver spin(c.sw, et, SolverOptions{});
    spin.advance_to(1800.0);
    c.flowing = spin.state();
    return c;
  }();
  return c ? &*c : nullptr;
}

void BM_SolveGrid(benchmark::State& state, bool lattice) {
  const GridCase* c = bahamas_grid();
  if (!c) {
    state.SkipWithError("bahamas.14 not found");
    return;
  }
  run_sw(state, c->sw, false, nullptr, lattice ? &c->layout : nullptr, &c->flowing);
}

// The same 100 steps from the same state for both kernels.
BENCHMARK_CAPTURE(BM_SolveGrid, general, false)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(100);
BENCHMARK_CAPTURE(BM_SolveGrid, lattice, true)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(100);
BENCHMARK_CAPTURE(BM_SolveHarbour, nonlinear, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SolveHarbour, linear, true)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SolveBahamas)->Unit(benchmark::kMillisecond);

} // namespace
