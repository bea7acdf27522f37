#include "bsgen/solve/simulation.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <optional>

#include <fmt/format.h>

#include "bsgen/io/atomic_file.hpp"
#include "bsgen/solve/lattice.hpp"

namespace bsgen {

SolverOptions solver_options(const io::Fort15* f15, const SimulationOptions& o, bool geographic) {
  SolverOptions s;
  s.rk_stages = o.rk_stages;
  s.order = o.order;
  if (o.limiter == "mc")
    s.limiter = Limiter::MC;
  else if (o.limiter == "minmod")
    s.limiter = Limiter::Minmod;
  else
    throw OptionError("--limiter: expected mc or minmod, got '" + o.limiter + "'");
  s.cfl = o.cfl;
  s.fixed_dt = o.dt;
  if (f15) {
    s.g = f15->g;
    s.linear = f15->has_plain_controls && f15->nolifa == 0 && f15->nolica == 0;
    switch (f15->nolibf) {
    case 0:
      s.friction = FrictionLaw::Linear;
      s.tau = f15->tau;
      break;
    case 2:
      s.friction = FrictionLaw::Hybrid;
      s.cf = f15->cf;
      if (f15->has_hybrid_friction) s.hbreak = f15->hbreak, s.ftheta = f15->ftheta, s.fgamma = f15->fgamma;
      break;
    default: s.friction = FrictionLaw::Quadratic; s.cf = f15->cf;
    }
    if (o.coriolis) {
      if (f15->ncor == 1 && geographic)
        s.variable_coriolis = true;
      else
        s.coriolis = f15->cori;
    }
    if (f15->h0 > 0.0) s.min_depth = f15->h0;
    if (f15->has_plain_controls) {
      // ADCIRC: NOLIFA = 2 wets and dries with H0 as the threshold; NOLIFA 0/1 raise shallower depths to H0.
      if (f15->nolifa == 2 && f15->h0 > 0.0) s.dry_depth = f15->h0;
      if (f15->nolifa != 2) s.floor_depth = true;
      if (f15->eslm > 0.0) s.viscosity = f15->eslm;
    } else if (f15->nvisc != 0 && f15->eslm > 0.0) {
      s.viscosity = f15->eslm;
    }
  } else {
    s.friction = FrictionLaw::None;
  }
  if (o.linear) s.linear = *o.linear;
  if (!o.friction.empty()) {
    const auto colon = o.friction.find(':');
    const std::string law = o.friction.substr(0, colon);
    double v = 0.0;
    if (law != "none") {
      char* end = nullptr;
      const std::string num = colon == std::string::npos ? "" : o.friction.substr(colon + 1);
      v = std::strtod(num.c_str(), &end);
      if (num.empty() || *end != '\0' || !std::isfinite(v) || v < 0.0)
        throw OptionError("--friction: expected linear:TAU, quadratic:CF, hybrid:CF or none, got '" + o.friction + "'");
    }
    if (law == "linear")
      s.friction = FrictionLaw::Linear, s.tau = v;
    else if (law == "quadratic")
      s.friction = FrictionLaw::Quadratic, s.cf = v;
    else if (law == "hybrid") // H_break, θ, γ from the fort.15 (NOLIBF 2), else ADCIRC's usual 2 m, 10, 1/3
      s.friction = FrictionLaw::Hybrid, s.cf = v;
    else if (law == "none")
      s.friction = FrictionLaw::None;
    else
      throw OptionError("--friction: expected linear:TAU, quadratic:CF, hybrid:CF or none, got '" + o.friction + "'");
  }
  return s;
}

std::vector<IgnoredSetting> ignored_fort15_settings(const io::Fort15& f, const SolverOptions& s, bool geographic) {
  std::vector<IgnoredSetting> out;
  const auto add = [&](std::string name, std::string msg) { out.push_back({std::move(name), std::move(msg)}); };
  const bool plain = f.has_plain_controls;
  if (f.ihot != 0) add("IHOT", fmt::format("IHOT = {}: hot-start files are not read; the run starts cold", f.ihot));
  if (plain && f.im != 0)
    add("IM", fmt::format("IM = {}: only the 2D depth-integrated barotropic equations are solved", f.im));
  if (f.nwp != 0)
    add("NWP",
        fmt::format("NWP = {}: nodal attributes (fort.13) are not read; the fort.15's constant values apply", f.nwp));
  if (f.nws != 0) add("NWS", fmt::format("NWS = {}: no wind or atmospheric pressure forcing is applied", f.nws));
  if (f.ntip == 2)
    add("NTIP", "NTIP = 2: self-attraction and load (fort.24) are not applied; the tidal potential is (as NTIP = 1)");
  if (f.ntip != 0 && f.ntip != 1 && f.ntip != 2)
    add("NTIP",
        fmt::format("NTIP = {}: unknown tidal potential option; the tidal potential is applied as NTIP = 1", f.ntip));
  if (f.eslm < 0.0)
    add(plain ? "ESLM" : "ESL", fmt::format("{} = {:g}: Smagorinsky viscosity is not available; no lateral viscosity",
                                            plain ? "ESLM" : "ESL", f.eslm));
  if (plain && !s.linear && f.nolica == 0 && f.nolifa != 0)
    add("NOLICA", fmt::format("NOLICA = 0 with NOLIFA = {}: the nonlinear scheme keeps the advective terms", f.nolifa));
  if (plain && f.has_wetdry_controls) {
    if (f.nodedrymin > 0)
      add("NODEDRYMIN",
          fmt::format("NODEDRYMIN = {}: cells dry and wet by their fluxes, without persistence counts", f.nodedrymin));
    if (f.nodewetmin > 0)
      add("NODEWETMIN",
          fmt::format("NODEWETMIN = {}: cells dry and wet by their fluxes, without persistence counts", f.nodewetmin));
    if (f.velmin > 0.0)
      add("VELMIN", fmt::format("VELMIN = {:g}: no minimum wetting velocity; cells wet by their fluxes", f.velmin));
  }
  if (f.nffr > 0 || f.has_flux_section)
    add("NFFR",
        fmt::format("NFFR = {}: flux-boundary (river) forcing is not applied; those boundaries are walls", f.nffr));
  if (f.ncor == 1 && !geographic)
    add("NCOR", fmt::format("NCOR = 1 needs lon/lat input: the constant CORI = {:g} is used", f.cori));
  return out;
}

namespace {

/// The stations to sample: the CSV of --stations, else the fort.15's elevation stations. On Cartesian input their
/// coordinates are the mesh's; a header-less CSV on lon/lat input is lon/lat when every row fits. Throws OptionError
/// when there is none.
std::vector<StationPoint> station_points(const SimulationOptions& o, const io::Fort15* f15, bool geographic) {
  std::vector<StationPoint> points;
  if (!o.stations_file.empty()) {
    points = read_station_csv(o.stations_file);
    if (!geographic)
      for (auto& p : points)
        p.geographic = false;
    else if (!points.empty() && !points.front().geographic) {
      // A header-less CSV on lon/lat input: the columns are lon/lat like the mesh.
      bool lonlat = true;
      for (const auto& p : points)
        lonlat = lonlat && std::abs(p.xy.x) <= 360.0 && std::abs(p.xy.y) <= 90.0;
      for (auto& p : points)
        p.geographic = lonlat;
    }
  } else if (f15) {
    points = stations_from_fort15(*f15);
    if (!geographic)
      for (auto& p : points)
        p.geographic = false;
  }
  if (points.empty()) throw OptionError("no stations: give --stations FILE or a fort.15 with elevation stations");
  return points;
}

/// The owning process of every cell for `size` processes: the grid's ranks when their count is `size` (or a multiple
/// of it: consecutive ranks merged), else METIS (warned about when the grid has ranks); all 0 for one process.
/// `partition` gets the name of the choice ("serial", "grid", "grid (merged)", "metis").
std::vector<int> cell_owners(const SimulationInput& input, const SwMesh& mesh, int size, std::string& partition,
                             Diagnostics& diag) {
  std::vector<int> owner(mesh.num_cells(), 0);
  partition = "serial";
  if (size > 1) {
    if (input.grid_ranks == size && input.ranks.size() == mesh.num_cells()) {
      owner = input.ranks;
      partition = "grid";
    } else if (input.grid_ranks > size && input.grid_ranks % size == 0 && input.ranks.size() == mesh.num_cells()) {
      for (std::size_t c = 0; c < owner.size(); ++c)
        owner[c] = input.ranks[c] / (input.grid_ranks / size);
      partition = "grid (merged)";
    } else {
      owner = metis_cell_partition(mesh, size);
      partition = "metis";
      if (input.grid_ranks > 0)
        diag.warn(fmt::format("the grid has {} ranks, not a multiple of {} processes: METIS partition instead",
                              input.grid_ranks, size));
    }
  }
  return owner;
}

/// The forcing's ramp (s): --ramp-days, else the fort.15's DRAMP when NRAMP ≠ 0, else none (0).
double ramp_seconds(const SimulationOptions& o, const io::Fort15* f15) {
  double ramp_s = 0.0;
  if (o.ramp_days)
    ramp_s = *o.ramp_days * 86400.0;
  else if (f15 && f15->nramp != 0)
    ramp_s = f15->dramp * 86400.0;
  return ramp_s;
}

/// Why the lattice kernel cannot run on this input and partition ("" when it can). Throws OptionError for a --kernel
/// other than auto, general or lattice.
std::string lattice_unavailable(const SimulationOptions& o, const SimulationInput& input,
                                const std::string& partition) {
  if (o.kernel != "auto" && o.kernel != "general" && o.kernel != "lattice")
    throw OptionError("--kernel: expected auto, general or lattice, got '" + o.kernel + "'");
  std::string why_not;
  if (input.lattice.empty())
    why_not = "the input is not a grid folder with grid.nc (the block lattice)";
  else if (partition == "metis")
    why_not = "the cells are split by METIS, not by whole fragments";
  return why_not;
}

/// The nodes' longitudes and latitudes (degrees) for the tidal potential: the input's own on lon/lat input, else
/// about SLAM0/SFEA0 at the domain's centre (a sphere of ADCIRC's radius).
void potential_lon_lat(const SwMesh& mesh, const SimulationInput& input, const io::Fort15& f15, bool geographic,
                       std::vector<double>& lon, std::vector<double>& latn) {
  lon.assign(mesh.nodes.size(), 0.0);
  latn.assign(mesh.nodes.size(), 0.0);
  if (geographic) {
    for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
      lon[i] = input.mesh.input.xy[i].x, latn[i] = input.mesh.input.xy[i].y;
    return;
  }
  BBox box;
  for (const Vec2& p : mesh.nodes)
    box.add(p);
  const double cx = 0.5 * (box.lo.x + box.hi.x), cy = 0.5 * (box.lo.y + box.hi.y);
  constexpr double kR = 6378206.4, kDeg = 180.0 / M_PI;
  const double coslat = std::cos(f15.sfea0 / kDeg);
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    latn[i] = f15.sfea0 + (mesh.nodes[i].y - cy) / kR * kDeg;
    lon[i] = f15.slam0 + (mesh.nodes[i].x - cx) / (kR * std::max(coslat, 1e-6)) * kDeg;
  }
}

/// Advances `solver` to o.days, sampling η at res.stations at the start and every o.interval_s (and at the end) into
/// res.times and res.values (summed over the processes: each station from its owner); adds the steps to res.steps.
/// Returns the wall time of the loop on this process (s).
double run_time_loop(ShallowWaterSolver& solver, const Distribution& dist, const SimulationOptions& o, int rank,
                     SimulationResult& res) {
  const double t_end = o.days * 86400.0;
  std::vector<double> row(res.stations.size());
  const auto sample = [&] {
    for (std::size_t k = 0; k < res.stations.size(); ++k) {
      const int c = res.stations[k].cell;
      row[k] = dist.owner()[c] == rank ? solver.state().eta[c] : 0.0;
    }
    dist.sum(row);
    res.times.push_back(solver.time());
    res.values.push_back(row);
  };
  sample();
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 1;; ++k) {
    const double target = std::min(t_end, k * o.interval_s);
    res.steps += solver.advance_to(target);
    sample();
    if (o.progress) o.progress->update(target / t_end);
    if (target >= t_end) break;
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// res.ranks (cells, halo and loop seconds of every process, gathered), res.seconds (rank 0's), the time steps and
/// the place of the cell that limited them.
void record_run_figures(const ShallowWaterSolver& solver, const Distribution& dist, const SwMesh& mesh, double seconds,
                        SimulationResult& res) {
  const auto secs = dist.all_gather(seconds);
  const auto cells = dist.all_gather(static_cast<double>(dist.owned_cells().size()));
  const auto halo = dist.all_gather(static_cast<double>(dist.halo_size()));
  for (int r = 0; r < static_cast<int>(secs.size()); ++r)
    res.ranks.push_back({r, static_cast<long>(cells[r]), static_cast<long>(halo[r]), secs[r]});
  res.seconds = secs[0];
  res.time_steps = solver.time_steps();
  if (const int c = res.time_steps.limiting_cell; c >= 0) {
    res.limiting_xy = mesh.centroid[c];
    res.limiting_depth = mesh.depth[c];
  }
}

} // namespace

SimulationResult run_simulation(const SimulationInput& input, const SimulationOptions& o, int rank, int size,
                                bool use_mpi, Diagnostics& diag) {
  if (!(o.days > 0.0) || !std::isfinite(o.days)) throw OptionError("--days must be positive");
  if (!(o.interval_s > 0.0)) throw OptionError("--interval must be positive");
  const io::Fort15* f15 = input.mesh.fort15 ? &*input.mesh.fort15 : nullptr;
  const bool geographic = input.mesh.metric.crs.kind == CoordinateKind::ProjectedCpp;
  SimulationResult res;
  res.solver = solver_options(f15, o, geographic);
  if (f15)
    for (const IgnoredSetting& ig : ignored_fort15_settings(*f15, res.solver, geographic)) {
      diag.warn(input.mesh.fort15_path, 0, ig.message);
      res.fort15_ignored.push_back(ig.name);
    }

  std::vector<double> lat;
  if (geographic)
    for (const Vec2& p : input.mesh.input.xy)
      lat.push_back(p.y);
  const SwMesh mesh = build_sw_mesh(input.mesh.metric, lat);
  res.cells = mesh.num_cells();

  res.stations = locate_stations(station_points(o, f15, geographic), input.mesh.metric, diag);
  for (const auto& s : res.stations)
    res.station_names.push_back(s.name);

  const Distribution dist(mesh, cell_owners(input, mesh, size, res.partition, diag), rank, size, use_mpi);

  // Forcing and ramp.
  const double ramp_s = ramp_seconds(o, f15);
  const double t_start = f15 ? f15->statim * 86400.0 : 0.0, t_ref = f15 ? f15->reftim * 86400.0 : 0.0;
  const EdgeTide tide(mesh, input.tide, t_start, t_ref, ramp_s);
  if (tide.missing_edges() > 0)
    diag.warn(fmt::format("{} open-sea edges have no tidal values (held at η = 0)", tide.missing_edges()));

  // Kernel.
  const std::string why_not = lattice_unavailable(o, input, res.partition);
  std::optional<LatticeKernel> lattice;
  if (o.kernel == "lattice" && !why_not.empty()) throw OptionError("--kernel lattice: " + why_not);
  if (o.kernel != "general" && why_not.empty()) lattice.emplace(mesh, input.lattice, dist);
  res.kernel = lattice ? "lattice" : "general";

  // Tidal potential (NTIP ≥ 1).
  std::optional<TidalPotential> potential;
  if (f15 && f15->ntip != 0 && !f15->tidal_potential.empty()) {
    std::vector<double> lon, latn;
    potential_lon_lat(mesh, input, *f15, geographic, lon, latn);
    potential.emplace(mesh, lon, latn, f15->tidal_potential, t_start, t_ref, ramp_s, input.mesh.fort15_path, diag);
    res.potential_constituents = potential->constituents();
  }

  ShallowWaterSolver solver(mesh, tide, res.solver, &dist, lattice ? &*lattice : nullptr,
                            potential ? &*potential : nullptr);
  res.kernel_path = solver.lattice_path();
  const double seconds = run_time_loop(solver, dist, o, rank, res);
  record_run_figures(solver, dist, mesh, seconds, res);
  return res;
}

void write_simulation_outputs(const std::filesystem::path& dir, const SimulationResult& r,
                              const nlohmann::json& extra) {
  std::filesystem::create_directories(dir);
  write_station_csv(dir / "stations.csv", r.station_names, r.times, r.values);
  nlohmann::json j = extra;
  j["cells"] = r.cells;
  j["steps"] = r.steps;
  j["partition"] = r.partition;
  j["kernel"] = r.kernel;
  if (!r.kernel_path.empty()) j["kernel_path"] = r.kernel_path;
  j["processes"] = r.ranks.size();
  nlohmann::json ranks = nlohmann::json::array();
  double max_s = 0.0, mean_cells = 0.0;
  long max_cells = 0;
  for (const auto& f : r.ranks) {
    ranks.push_back({{"rank", f.rank},
                     {"cells", f.cells},
                     {"halo_cells", f.halo},
                     {"seconds", f.seconds},
                     {"seconds_per_step", r.steps > 0 ? f.seconds / r.steps : 0.0}});
    max_s = std::max(max_s, f.seconds);
    max_cells = std::max(max_cells, f.cells);
    mean_cells += static_cast<double>(f.cells) / r.ranks.size();
  }
  j["ranks"] = ranks;
  j["cell_imbalance"] = mean_cells > 0 ? max_cells / mean_cells : 1.0;
  j["seconds"] = max_s;
  j["cell_updates_per_second"] = max_s > 0 ? static_cast<double>(r.cells) * r.steps / max_s : 0.0;
  nlohmann::json st = nlohmann::json::array();
  for (const auto& s : r.stations)
    st.push_back({{"name", s.name}, {"x_m", s.xy_m.x}, {"y_m", s.xy_m.y}, {"cell", s.cell}, {"inside", s.inside}});
  j["stations"] = st;
  j["solver"] = {{"linear", r.solver.linear},
                 {"friction", static_cast<int>(r.solver.friction)},
                 {"tau", r.solver.tau},
                 {"cf", r.solver.cf},
                 {"coriolis", r.solver.coriolis},
                 {"variable_coriolis", r.solver.variable_coriolis},
                 {"rk_stages", r.solver.rk_stages},
                 {"order", r.solver.order},
                 {"limiter", r.solver.limiter == Limiter::MC ? "mc" : "minmod"},
                 {"viscosity", r.solver.viscosity},
                 {"min_depth", r.solver.min_depth},
                 {"dry_depth", r.solver.dry_depth},
                 {"floor_depth", r.solver.floor_depth},
                 {"tidal_potential_constituents", r.potential_constituents},
                 {"cfl", r.solver.cfl}};
  j["fort15_ignored"] = r.fort15_ignored;
  const auto& ts = r.time_steps;
  // The CFL factor is solver.cfl and the step count `steps` above.
  j["time_step"] = {{"fixed", r.solver.fixed_dt > 0.0},
                    {"min_s", ts.min_s},
                    {"max_s", ts.max_s},
                    {"mean_s", ts.steps > 0 ? ts.sum_s / static_cast<double>(ts.steps) : 0.0}};
  if (ts.limiting_cell >= 0)
    j["time_step"]["limiting_cell"] = {{"cell", ts.limiting_cell}, {"x_m", r.limiting_xy.x},
                                       {"y_m", r.limiting_xy.y},   {"depth_m", r.limiting_depth},
                                       {"bound_s", ts.bound_s},    {"at_s", ts.at_s}};
  io::write_text_atomically(dir / "simulate.json", j.dump(2) + "\n");
}

} // namespace bsgen
