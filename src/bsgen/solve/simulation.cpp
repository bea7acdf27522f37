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
        throw OptionError("--friction: expected linear:TAU, quadratic:CF or none, got '" + o.friction + "'");
    }
    if (law == "linear")
      s.friction = FrictionLaw::Linear, s.tau = v;
    else if (law == "quadratic")
      s.friction = FrictionLaw::Quadratic, s.cf = v;
    else if (law == "none")
      s.friction = FrictionLaw::None;
    else
      throw OptionError("--friction: expected linear:TAU, quadratic:CF or none, got '" + o.friction + "'");
  }
  return s;
}

SimulationResult run_simulation(const SimulationInput& input, const SimulationOptions& o, int rank, int size,
                                bool use_mpi, Diagnostics& diag) {
  if (!(o.days > 0.0) || !std::isfinite(o.days)) throw OptionError("--days must be positive");
  if (!(o.interval_s > 0.0)) throw OptionError("--interval must be positive");
  const io::Fort15* f15 = input.mesh.fort15 ? &*input.mesh.fort15 : nullptr;
  const bool geographic = input.mesh.metric.crs.kind == CoordinateKind::ProjectedCpp;
  SimulationResult res;
  res.solver = solver_options(f15, o, geographic);

  std::vector<double> lat;
  if (geographic)
    for (const Vec2& p : input.mesh.input.xy)
      lat.push_back(p.y);
  const SwMesh mesh = build_sw_mesh(input.mesh.metric, lat);
  res.cells = mesh.num_cells();

  // Stations.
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
  res.stations = locate_stations(points, input.mesh.metric, diag);
  for (const auto& s : res.stations)
    res.station_names.push_back(s.name);

  // Distribution.
  std::vector<int> owner(mesh.num_cells(), 0);
  res.partition = "serial";
  if (size > 1) {
    if (input.grid_ranks == size && input.ranks.size() == mesh.num_cells()) {
      owner = input.ranks;
      res.partition = "grid";
    } else if (input.grid_ranks > size && input.grid_ranks % size == 0 && input.ranks.size() == mesh.num_cells()) {
      for (std::size_t c = 0; c < owner.size(); ++c)
        owner[c] = input.ranks[c] / (input.grid_ranks / size);
      res.partition = "grid (merged)";
    } else {
      owner = metis_cell_partition(mesh, size);
      res.partition = "metis";
      if (input.grid_ranks > 0)
        diag.warn(fmt::format("the grid has {} ranks, not a multiple of {} processes: METIS partition instead",
                              input.grid_ranks, size));
    }
  }
  const Distribution dist(mesh, owner, rank, size, use_mpi);

  // Forcing and ramp.
  double ramp_s = 0.0;
  if (o.ramp_days)
    ramp_s = *o.ramp_days * 86400.0;
  else if (f15 && f15->nramp != 0)
    ramp_s = f15->dramp * 86400.0;
  const double t_start = f15 ? f15->statim * 86400.0 : 0.0, t_ref = f15 ? f15->reftim * 86400.0 : 0.0;
  const EdgeTide tide(mesh, input.tide, t_start, t_ref, ramp_s);
  if (tide.missing_edges() > 0)
    diag.warn(fmt::format("{} open-sea edges have no tidal values (held at η = 0)", tide.missing_edges()));

  // Kernel.
  if (o.kernel != "auto" && o.kernel != "general" && o.kernel != "lattice")
    throw OptionError("--kernel: expected auto, general or lattice, got '" + o.kernel + "'");
  std::string why_not;
  if (input.lattice.empty())
    why_not = "the input is not a grid folder with grid.nc (the block lattice)";
  else if (res.partition == "metis")
    why_not = "the cells are split by METIS, not by whole fragments";
  std::optional<LatticeKernel> lattice;
  if (o.kernel == "lattice" && !why_not.empty()) throw OptionError("--kernel lattice: " + why_not);
  if (o.kernel != "general" && why_not.empty()) lattice.emplace(mesh, input.lattice, dist);
  res.kernel = lattice ? "lattice" : "general";

  ShallowWaterSolver solver(mesh, tide, res.solver, &dist, lattice ? &*lattice : nullptr);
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
    if (target >= t_end) break;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto secs = dist.all_gather(seconds);
  const auto cells = dist.all_gather(static_cast<double>(dist.owned_cells().size()));
  const auto halo = dist.all_gather(static_cast<double>(dist.halo_size()));
  for (int r = 0; r < static_cast<int>(secs.size()); ++r)
    res.ranks.push_back({r, static_cast<long>(cells[r]), static_cast<long>(halo[r]), secs[r]});
  res.seconds = secs[0];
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
                 {"cfl", r.solver.cfl}};
  io::write_text_atomically(dir / "simulate.json", j.dump(2) + "\n");
}

} // namespace bsgen
