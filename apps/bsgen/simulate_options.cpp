#include "simulate_options.hpp"

#include <fmt/format.h>

#include "commands.hpp"

namespace bsgen::cli {

CLI::App* add_simulate_options(CLI::App& app, SimulateArgs& s) {
  auto* cmd = app.add_subcommand(
      "simulate", "tidal shallow-water run on a mesh or a generated grid folder; MPI: mpirun -np P bsgen simulate …");
  cmd->add_option("mesh", s.mesh, "fort.14 / .msh, or a folder written by bsgen generate (grid.14, grid.nc)")
      ->required();
  cmd->add_option("--forcing", s.forcing, "fort.15 (default: beside the mesh; grid.15 in a grid folder)");
  cmd->add_option("--days", s.days, "simulated days (default: fort.15 RNDAY)")->check(positive());
  cmd->add_option("--stations", s.stations, "station CSV: name,x,y or name,lon,lat (default: fort.15 stations)");
  cmd->add_option("-o,--output", s.out, "output folder (stations.csv, simulate.json)")->required();
  cmd->add_flag("--force", s.force,
                "replace an earlier bsgen output folder as a whole (a folder bsgen did not write is never replaced)");
  cmd->add_flag("--allow-no-tide", s.allow_no_tide,
                "run even when the forcing gives no tide at any open-sea edge (the open boundary then holds η = 0)");
  cmd->add_option("--interval", s.interval, "station sampling interval in seconds (default 300)")->check(positive());
  auto* lin = cmd->add_flag("--linear", s.linear, "linearised equations (default: fort.15 NOLIFA = NOLICA = 0)");
  cmd->add_flag("--nonlinear", s.nonlinear, "full nonlinear equations")->excludes(lin);
  cmd->add_option("--friction", s.friction, "linear:TAU, quadratic:CF, hybrid:CF or none (default: fort.15 NOLIBF)");
  cmd->add_option("--scheme", s.scheme, "time stepping: euler, rk2 (SSP-RK2, default) or rk3 (SSP-RK3)")
      ->check(CLI::IsMember({"euler", "rk2", "rk3"}));
  cmd->add_option("--order", s.order,
                  "2 (default): limited linear reconstruction, second order; 1: piecewise constant, first order")
      ->check(CLI::IsMember({1, 2}));
  cmd->add_option("--limiter", s.limiter, "slope limiter of --order 2: mc (default) or minmod")
      ->check(CLI::IsMember({"mc", "minmod"}));
  cmd->add_option("--cfl", s.cfl, "fraction of the stable time step (0, 1], default 0.9");
  cmd->add_option("--dt", s.dt, "fixed time step in seconds (default: CFL)")->check(positive());
  cmd->add_option("--ramp-days", s.ramp_days, "tanh ramp duration in days (default: fort.15 DRAMP when NRAMP > 0)")
      ->check(at_least(0));
  cmd->add_flag("--no-coriolis", s.no_coriolis, "leave out the Coriolis force");
  cmd->add_option("--kernel", s.kernel,
                  "lattice (neighbours by index arithmetic inside the blocks of a grid folder), general (edge "
                  "table), or auto (default: lattice where it applies)")
      ->check(CLI::IsMember({"auto", "general", "lattice"}));
  return cmd;
}

SimulationOptions simulation_options(const SimulateArgs& s) {
  SimulationOptions o;
  o.days = s.days;
  o.stations_file = s.stations;
  o.interval_s = s.interval;
  if (s.linear) o.linear = true;
  if (s.nonlinear) o.linear = false;
  o.friction = s.friction;
  o.rk_stages = s.scheme == "euler" ? 1 : s.scheme == "rk3" ? 3 : 2;
  o.order = s.order;
  o.limiter = s.limiter;
  o.cfl = s.cfl;
  o.dt = s.dt;
  o.coriolis = !s.no_coriolis;
  if (s.ramp_days >= 0.0) o.ramp_days = s.ramp_days;
  o.kernel = s.kernel;
  return o;
}

double simulation_days(const SimulationOptions& o, const SimulationInput& input) {
  if (o.days > 0.0) return o.days;
  if (!input.mesh.fort15 || !(input.mesh.fort15->rnday > 0.0))
    throw OptionError("--days: give the run length (no fort.15 RNDAY to default to)");
  return input.mesh.fort15->rnday;
}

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

} // namespace bsgen::cli
