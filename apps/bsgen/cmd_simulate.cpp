#include <omp.h>

#include <filesystem>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "bsgen/core/version.hpp"
#include "bsgen/solve/distribution.hpp"
#include "bsgen/solve/simulation.hpp"
#include "commands.hpp"

namespace bsgen::cli {

namespace {

/// Refuses forcing that gives no tide at any open-sea edge of the mesh: a fort.15 was given (or found), the mesh has
/// open-sea edges, and no such edge has a node with a nonzero amplitude (the solver would hold the whole open
/// boundary at η = 0). InputError naming the forcing file, with the way out.
void check_tide(const SimulationInput& in) {
  if (!in.mesh.fort15) return;
  const OceanMesh& m = in.mesh.metric;
  std::size_t open = 0, forced = 0;
  for (const BoundaryEdge& e : boundary_edges(m)) {
    if (e.kind != BoundaryKind::OpenSea) continue;
    ++open;
    bool any = false;
    for (const int v : {e.a, e.b})
      for (std::size_t c = 0; c < in.tide.amplitude.size(); ++c)
        if (static_cast<std::size_t>(v) < in.tide.has_value.size() && in.tide.has_value[v] &&
            static_cast<std::size_t>(v) < in.tide.amplitude[c].size() && in.tide.amplitude[c][v] != 0.0)
          any = true;
    forced += any ? 1 : 0;
  }
  if (open == 0 || forced > 0) return;
  const std::string why = in.tide.constituents.empty()
                              ? "it has no forcing constituents (NBFR = 0)"
                              : "it has no EMO/EFA tables and no fort.17 forcing for this mesh";
  throw InputError(
      in.mesh.fort15_path, 0,
      fmt::format("the forcing gives no tide at any of the {} open-sea edges ({}); the open boundary would "
                  "be held at zero elevation. Give the grid's own files (a generate folder, or grid.14 "
                  "with grid.15 and grid.17 beside it), or --allow-no-tide",
                  open, why));
}

} // namespace

Action add_simulate_command(CLI::App& app, const Common& common) {
  struct State {
    std::string mesh, out, forcing, stations, friction, scheme = "rk2", kernel = "auto", limiter = "mc";
    double days = 0.0, interval = 300.0, cfl = 0.9, dt = 0.0, ramp_days = -1.0;
    int order = 2;
    bool linear = false, nonlinear = false, no_coriolis = false, allow_no_tide = false, force = false;
  };
  auto s = std::make_shared<State>();
  auto* cmd = app.add_subcommand(
      "simulate", "tidal shallow-water run on a mesh or a generated grid folder; MPI: mpirun -np P bsgen simulate …");
  cmd->add_option("mesh", s->mesh, "fort.14 / .msh, or a folder written by bsgen generate (grid.14, grid.nc)")
      ->required();
  cmd->add_option("--forcing", s->forcing, "fort.15 (default: beside the mesh; grid.15 in a grid folder)");
  cmd->add_option("--days", s->days, "simulated days (default: fort.15 RNDAY)")->check(positive());
  cmd->add_option("--stations", s->stations, "station CSV: name,x,y or name,lon,lat (default: fort.15 stations)");
  cmd->add_option("-o,--output", s->out, "output folder (stations.csv, simulate.json)")->required();
  cmd->add_flag("--force", s->force,
                "replace an earlier bsgen output folder as a whole (a folder bsgen did not write is never replaced)");
  cmd->add_flag("--allow-no-tide", s->allow_no_tide,
                "run even when the forcing gives no tide at any open-sea edge (the open boundary then holds η = 0)");
  cmd->add_option("--interval", s->interval, "station sampling interval in seconds (default 300)")->check(positive());
  auto* lin = cmd->add_flag("--linear", s->linear, "linearised equations (default: fort.15 NOLIFA = NOLICA = 0)");
  cmd->add_flag("--nonlinear", s->nonlinear, "full nonlinear equations")->excludes(lin);
  cmd->add_option("--friction", s->friction, "linear:TAU, quadratic:CF, hybrid:CF or none (default: fort.15 NOLIBF)");
  cmd->add_option("--scheme", s->scheme, "time stepping: euler, rk2 (SSP-RK2, default) or rk3 (SSP-RK3)")
      ->check(CLI::IsMember({"euler", "rk2", "rk3"}));
  cmd->add_option("--order", s->order,
                  "2 (default): limited linear reconstruction, second order; 1: piecewise constant, first order")
      ->check(CLI::IsMember({1, 2}));
  cmd->add_option("--limiter", s->limiter, "slope limiter of --order 2: mc (default) or minmod")
      ->check(CLI::IsMember({"mc", "minmod"}));
  cmd->add_option("--cfl", s->cfl, "fraction of the stable time step (0, 1], default 0.9");
  cmd->add_option("--dt", s->dt, "fixed time step in seconds (default: CFL)")->check(positive());
  cmd->add_option("--ramp-days", s->ramp_days, "tanh ramp duration in days (default: fort.15 DRAMP when NRAMP > 0)")
      ->check(at_least(0));
  cmd->add_flag("--no-coriolis", s->no_coriolis, "leave out the Coriolis force");
  cmd->add_option("--kernel", s->kernel,
                  "lattice (neighbours by index arithmetic inside the blocks of a grid folder), general (edge "
                  "table), or auto (default: lattice where it applies)")
      ->check(CLI::IsMember({"auto", "general", "lattice"}));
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
    SimulationOptions o;
    o.days = s->days;
    o.stations_file = s->stations;
    o.interval_s = s->interval;
    if (s->linear) o.linear = true;
    if (s->nonlinear) o.linear = false;
    o.friction = s->friction;
    o.rk_stages = s->scheme == "euler" ? 1 : s->scheme == "rk3" ? 3 : 2;
    o.order = s->order;
    o.limiter = s->limiter;
    o.cfl = s->cfl;
    o.dt = s->dt;
    o.coriolis = !s->no_coriolis;
    if (s->ramp_days >= 0.0) o.ramp_days = s->ramp_days;
    o.kernel = s->kernel;
    const SimulationInput input = load_simulation_input(s->mesh, s->forcing, diag);
    if (o.days <= 0.0) {
      if (!input.mesh.fort15 || !(input.mesh.fort15->rnday > 0.0))
        throw OptionError("--days: give the run length (no fort.15 RNDAY to default to)");
      o.days = input.mesh.fort15->rnday;
    }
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
