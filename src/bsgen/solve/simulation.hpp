#pragma once
// One tidal simulation as `bsgen simulate` runs it: solver options from the fort.15 (and overrides), the cell
// distribution (the grid's rank partition or METIS), station sampling at a fixed interval, per-rank timing, and the
// output files (stations.csv, simulate.json) written by rank 0.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bsgen/core/progress.hpp"
#include "bsgen/solve/grid_input.hpp"
#include "bsgen/solve/shallow_water.hpp"
#include "bsgen/solve/stations.hpp"

namespace bsgen {

struct SimulationOptions {
  double days = 1.0;
  std::string stations_file;  ///< CSV; empty: the fort.15 elevation stations
  double interval_s = 300.0;  ///< station sampling interval
  std::optional<bool> linear; ///< unset: fort.15 NOLIFA = NOLICA = 0 means linear
  std::string friction;       ///< "", "linear:TAU", "quadratic:CF", "hybrid:CF", "none"
  int rk_stages = 2;          ///< 1 Euler, 2 SSP-RK2, 3 SSP-RK3
  int order = 2;              ///< 1 first order, 2 limited linear reconstruction
  std::string limiter = "mc"; ///< "mc" or "minmod"
  double cfl = 0.9;
  double dt = 0.0; ///< fixed step; 0 = CFL
  bool coriolis = true;
  std::optional<double> ramp_days; ///< unset: fort.15 NRAMP/DRAMP
  /// "lattice": the block-lattice kernel (a grid folder with grid.nc, whole fragments per process); "general": the
  /// edge-table kernel; "auto": lattice where it applies, else general.
  std::string kernel = "auto";
  /// Told the simulated fraction after every sampling interval (null: no reports). It may throw to end the run (the
  /// Python module's Ctrl-C and callbacks); with several processes every one must then throw at the same interval.
  Progress* progress = nullptr;
};

/// The solver options a fort.15 asks for, with the overrides of `o`. f15 null: no friction, no Coriolis.
///  - NOLIFA = NOLICA = 0: linear; plain NOLIFA = 2: wetting and drying with ADCIRC's threshold H0 as the water
///    column below which a cell carries no velocity (dry_depth) and near which the reconstruction is first order;
///    plain NOLIFA = 0 or 1 (no wetting and drying in ADCIRC): depths below H0 raised to H0, as ADCIRC does.
///  - NOLIBF 0/1/2 + TAU / CF / CF HBREAK FTHETA FGAMMA; NCOR/CORI; G; H0 (also the friction depth floor).
///  - lateral viscosity: plain ESLM > 0; DG ESL when NVISC ≠ 0.
/// Throws OptionError for a malformed --friction or limiter.
SolverOptions solver_options(const io::Fort15* f15, const SimulationOptions& o, bool geographic);

/// One fort.15 setting that was read and asks for something the solver does not do.
struct IgnoredSetting {
  std::string name;    ///< e.g. "NWS"
  std::string message; ///< the warning, naming the setting, its value and what happens instead
};

/// The settings of `f15` that ask for physics or a run the solver does not do: hot start, 3D, nodal attributes,
/// meteorology, self-attraction and load, Smagorinsky viscosity, NOLICA = 0 with finite amplitude, ADCIRC's wet/dry
/// persistence counts and VELMIN, flux boundaries, NCOR = 1 on Cartesian input. The numerical controls of ADCIRC's
/// GWCE and DG solvers (DTDP/DT — the step follows the CFL condition or --dt —, TAU0, A00 B00 C00, NOLICAT, NQUAD,
/// IRK, ISLOPE, NDTVAR, ITRANS, CONVCR) have no counterpart in this scheme and are not listed.
std::vector<IgnoredSetting> ignored_fort15_settings(const io::Fort15& f15, const SolverOptions& s, bool geographic);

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
  std::string partition;   ///< "grid", "grid (merged)", "metis", "serial"
  std::string kernel;      ///< "general" or "lattice"
  std::string kernel_path; ///< the lattice kernel's ShallowWaterSolver::lattice_path ("" general)
  SolverOptions solver;
  std::size_t cells = 0;
  std::vector<std::string> fort15_ignored;  ///< IgnoredSetting names (each also warned about)
  std::size_t potential_constituents = 0;   ///< tidal potential terms applied (NTIP ≥ 1)
  ShallowWaterSolver::TimeSteps time_steps; ///< the CFL steps taken and the cell that limits them
  Vec2 limiting_xy;                         ///< centroid of time_steps.limiting_cell (metres)
  double limiting_depth = 0.0;              ///< its depth (m, positive below the datum)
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
