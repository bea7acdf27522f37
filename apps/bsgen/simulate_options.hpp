// The options of `bsgen simulate` in one place: the CLI's subcommand and the Python module (python/) bind the same
// table, so both accept the same names and refuse bad values with the same messages.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "bsgen/solve/grid_input.hpp"
#include "bsgen/solve/simulation.hpp"

namespace bsgen::cli {

/// What the options of `simulate` are bound to.
struct SimulateArgs {
  std::string mesh, out, forcing, stations, friction, scheme = "rk2", kernel = "auto", limiter = "mc";
  double days = 0.0, interval = 300.0, cfl = 0.9, dt = 0.0, ramp_days = -1.0;
  int order = 2;
  bool linear = false, nonlinear = false, no_coriolis = false, allow_no_tide = false, force = false;
};

/// Adds the subcommand `simulate` to `app` with every option of `bsgen simulate` bound to `args` and returns it.
CLI::App* add_simulate_options(CLI::App& app, SimulateArgs& args);

/// The simulation options for parsed `args`; days left at 0 when not given (simulation_days fills them in).
SimulationOptions simulation_options(const SimulateArgs& args);

/// The run length: options.days when set, else the fort.15's RNDAY. Throws OptionError when neither is there.
double simulation_days(const SimulationOptions& options, const SimulationInput& input);

/// Refuses forcing that gives no tide at any open-sea edge of the mesh: a fort.15 was given (or found), the mesh has
/// open-sea edges, and no such edge has a node with a nonzero amplitude (the solver would hold the whole open
/// boundary at η = 0). InputError naming the forcing file, with the way out.
void check_tide(const SimulationInput& in);

} // namespace bsgen::cli
