#pragma once
// One tidal simulation as `bsgen simulate` runs it: solver options from the fort.15 (and overrides), the cell
// distribution (the grid's rank partition or METIS), station sampling at a fixed interval, per-rank timing, and the
// output files (stations.csv, simulate.json) written by rank 0.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bsgen/solve/grid_input.hpp"
#include "bsgen/solve/shallow_water.hpp"
#include "bsgen/solve/stations.hpp"

namespace bsgen {

struct SimulationOptions {
  double days = 1.0;
  std::string stations_file;  ///< CSV; empty: the fort.15 elevation stations
  double interval_s = 300.0;  ///< station sampling interval
  std::optional<bool> linear; ///< unset: fort.15 NOLIFA = NOLICA = 0 means linear
  std::string friction;       ///< "", "linear:TAU", "quadratic:CF", "none"
  int rk_stages = 2;
  double cfl = 0.9;
  double dt = 0.0; ///< fixed step; 0 = CFL
  bool coriolis = true;
  std::optional<double> ramp_days; ///< unset: fort.15 NRAMP/DRAMP
  /// "lattice": the block-lattice kernel (a grid folder with grid.nc, whole fragments per process); "general": the
  /// edge-table kernel; "auto": lattice where it applies, else general.
  std::string kernel = "auto";
};

/// The solver options a fort.15 asks for (NOLIFA/NOLICA, NOLIBF + TAU/CF/hybrid, NCOR/CORI, G, H0), with the
/// overrides of `o`. f15 null: linear friction τ = 0, no Coriolis. Throws OptionError for a malformed --friction.
SolverOptions solver_options(const io::Fort15* f15, const SimulationOptions& o, bool geographic);

struct RankFigures {
  int rank = 0;
  long cells = 0;
  long halo = 0;
  double seconds = 0.0;
};

struct SimulationResult {
  std::vector<std::string> station_names;
  std::vector<LocatedStation> stations;
  std::vector<double> times;               ///< seconds since the start
  std::vector<std::vector<double>> values; ///< [time][station] η (m)
  long steps = 0;
  double seconds = 0.0; ///< wall time of the time loop (rank 0)
  std::vector<RankFigures> ranks;
  std::string partition; ///< "grid", "grid (merged)", "metis", "serial"
  std::string kernel;    ///< "general" or "lattice"
  SolverOptions solver;
  std::size_t cells = 0;
};

/// Runs the simulation on the processes of `session_rank`/`session_size` (use_mpi: MPI initialised; every process
/// calls this with the same arguments). Cells are distributed by input.ranks when its rank count equals the process
/// count (or is a multiple: consecutive ranks merged), else by METIS. Results are identical for any process count.
/// Throws OptionError (days ≤ 0, interval ≤ 0, no station, bad options, kernel "lattice" where it cannot run),
/// InputError (station file, a lattice that does not match the mesh).
SimulationResult run_simulation(const SimulationInput& input, const SimulationOptions& options, int session_rank,
                                int session_size, bool use_mpi, Diagnostics& diag);

/// stations.csv and simulate.json (per-rank cells, halo, seconds per step; options) in `dir` (created), atomically.
void write_simulation_outputs(const std::filesystem::path& dir, const SimulationResult& result,
                              const nlohmann::json& extra);

} // namespace bsgen
