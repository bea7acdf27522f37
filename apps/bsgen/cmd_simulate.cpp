#include <omp.h>

#include <filesystem>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "bsgen/core/version.hpp"
#include "bsgen/solve/distribution.hpp"
#include "bsgen/solve/simulation.hpp"
#include "commands.hpp"
#include "simulate_options.hpp"

namespace bsgen::cli {

Action add_simulate_command(CLI::App& app, const Common& common) {
  auto s = std::make_shared<SimulateArgs>();
  add_simulate_options(app, *s);
  return [s, &common] {
    MpiSession mpi(nullptr, nullptr);
    const bool root = mpi.rank() == 0;
    if (!std::filesystem::is_directory(s->mesh)) check_readable_file(s->mesh, "mesh");
    if (!s->forcing.empty()) check_readable_file(s->forcing, "forcing");
    if (!s->stations.empty()) check_readable_file(s->stations, "station");
    // Checked on every process (the same answer everywhere, so a refusal stops them all); only rank 0 writes.
    output::OutputFolder folder(s->out, s->force, output_rules());
    if (mpi.active() && common.threads == 0) omp_set_num_threads(1);
    Diagnostics diag;
    SimulationOptions o = simulation_options(*s);
    const SimulationInput input = load_simulation_input(s->mesh, s->forcing, diag);
    o.days = simulation_days(o, input);
    if (!s->allow_no_tide) check_tide(input);
    const SimulationResult r = run_simulation(input, o, mpi.rank(), mpi.size(), mpi.active(), diag);
    if (!root) return 0;
    print_warnings(diag, common);
    nlohmann::json extra = {
        {"input", s->mesh}, {"forcing", input.mesh.fort15_path}, {"tide_source", input.tide_source},
        {"days", o.days},   {"interval_s", s->interval},         {"bsgen_version", std::string(version())}};
    write_simulation_outputs(folder.staging(), r, extra);
    folder.commit();
    if (!common.quiet) {
      std::cout << fmt::format(
          "simulated {} days on {} cells: {} steps, {:.2f} s ({} process{}, partition {}, {} kernel)\n", o.days,
          r.cells, r.steps, r.seconds, r.ranks.size(), r.ranks.size() == 1 ? "" : "es", r.partition, r.kernel);
      for (const auto& f : r.ranks)
        std::cout << fmt::format("  rank {:3d}: {:8d} cells, {:6d} halo, {:9.3f} ms/step\n", f.rank, f.cells, f.halo,
                                 r.steps > 0 ? 1e3 * f.seconds / r.steps : 0.0);
      if (const auto& ts = r.time_steps; ts.steps > 0)
        std::cout << fmt::format("  time step {:.4g} - {:.4g} s (mean {:.4g}){}\n", ts.min_s, ts.max_s,
                                 ts.sum_s / static_cast<double>(ts.steps),
                                 ts.limiting_cell >= 0
                                     ? fmt::format(", smallest set by cell {} at ({:.0f}, {:.0f}) m, depth {:.2f} m",
                                                   ts.limiting_cell, r.limiting_xy.x, r.limiting_xy.y, r.limiting_depth)
                                     : std::string());
      std::cout << fmt::format("wrote {}/stations.csv ({} stations, {} times) and simulate.json\n", s->out,
                               r.station_names.size(), r.times.size());
    }
    return 0;
  };
}

} // namespace bsgen::cli
