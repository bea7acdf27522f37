#include "bsgen/solve/grid_input.hpp"

#include <netcdf.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "bsgen/io/netcdf_lock.hpp"

namespace bsgen {

namespace fs = std::filesystem;

namespace {

/// A grid.nc open for reading, holding the netCDF lock while open.
struct NcFile {
  std::lock_guard<std::mutex> lock{io::netcdf_mutex()};
  int id = -1;
  std::string path;
  explicit NcFile(const std::string& p) : path(p) {
    if (nc_open(p.c_str(), NC_NOWRITE, &id) != NC_NOERR) throw InputError(p, 0, "cannot open the NetCDF file");
  }
  ~NcFile() { nc_close(id); }
  int var(const char* name) const {
    int v = -1;
    return nc_inq_varid(id, name, &v) == NC_NOERR ? v : -1;
  }
  std::size_t dim(const char* name) const {
    int d = -1;
    std::size_t n = 0;
    if (nc_inq_dimid(id, name, &d) != NC_NOERR || nc_inq_dimlen(id, d, &n) != NC_NOERR)
      throw InputError(path, 0, std::string("missing dimension ") + name);
    return n;
  }
  void ints(const char* name, std::vector<int>& out) const {
    const int v = var(name);
    if (v < 0 || nc_get_var_int(id, v, out.data()) != NC_NOERR)
      throw InputError(path, 0, std::string("cannot read variable ") + name);
  }
};

/// Float64 point arrays of a .vtu written by output::write_vtu (raw appended data, UInt64 headers), by name.
std::map<std::string, std::vector<double>> read_vtu_point_arrays(const std::string& path, const std::string& prefix) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  const auto app = s.find("<AppendedData encoding=\"raw\">");
  if (app == std::string::npos) throw InputError(path, 0, "no raw appended data");
  const auto base = s.find('_', app);
  if (base == std::string::npos) throw InputError(path, 0, "no appended data marker");
  std::map<std::string, std::vector<double>> out;
  const auto pd_end = s.find("</PointData>");
  std::size_t pos = 0;
  while ((pos = s.find("<DataArray type=\"Float64\" Name=\"" + prefix, pos)) != std::string::npos && pos < pd_end) {
    const auto name_b = s.find("Name=\"", pos) + 6;
    const auto name_e = s.find('"', name_b);
    const auto off_b = s.find("offset=\"", pos) + 8;
    const std::string name = s.substr(name_b, name_e - name_b);
    const std::uint64_t off = std::stoull(s.substr(off_b, s.find('"', off_b) - off_b));
    const std::size_t at = base + 1 + off;
    std::uint64_t bytes = 0;
    if (at + 8 > s.size()) throw InputError(path, 0, "array " + name + " lies outside the file");
    std::memcpy(&bytes, s.data() + at, 8);
    if (at + 8 + bytes > s.size() || bytes % 8 != 0) throw InputError(path, 0, "array " + name + " is truncated");
    std::vector<double> v(bytes / 8);
    std::memcpy(v.data(), s.data() + at + 8, bytes);
    out[name] = std::move(v);
    pos = name_e;
  }
  return out;
}

} // namespace

SimulationInput simulation_input(io::LoadedMesh mesh, Diagnostics& diag) {
  SimulationInput in;
  in.mesh = std::move(mesh);
  in.tide = node_tide_from_files(in.mesh.input, in.mesh.fort15 ? &*in.mesh.fort15 : nullptr, in.mesh.fort15_path,
                                 in.mesh.fort17 ? &*in.mesh.fort17 : nullptr, diag);
  in.tide_source = in.tide.constituents.empty()                           ? "none"
                   : in.mesh.fort15 && in.mesh.fort15->has_forcing_tables ? "fort.15 tables"
                   : in.mesh.fort17                                       ? "fort.17"
                                                                          : "none";
  return in;
}

SimulationInput load_simulation_input(const std::string& path, const std::string& forcing, Diagnostics& diag) {
  SimulationInput in;
  io::LoadOptions lo;
  lo.forcing = forcing;
  if (!fs::is_directory(path)) return simulation_input(io::load_mesh(path, lo, diag), diag);
  const fs::path dir(path);
  if (!fs::exists(dir / "grid.14")) throw OptionError(path + ": a grid folder needs grid.14 (from bsgen generate)");
  if (lo.forcing.empty() && fs::exists(dir / "grid.15")) lo.forcing = (dir / "grid.15").string();
  in.mesh = io::load_mesh((dir / "grid.14").string(), lo, diag);
  in.is_grid = true;
  const OceanMesh& m = in.mesh.input;

  // grid.14 node j = the j-th grid node used by an active face; triangle k = the k-th active face.
  std::vector<int> grid_node_of;
  if (fs::exists(dir / "grid.nc")) {
    const NcFile nc((dir / "grid.nc").string());
    const std::size_t nf = nc.dim("mesh2d_nFaces"), nn = nc.dim("mesh2d_nNodes");
    std::vector<int> mask(nf), faces(3 * nf), rank(nf, 0);
    nc.ints("mesh2d_mask", mask);
    nc.ints("mesh2d_face_nodes", faces);
    const bool has_rank = nc.var("mesh2d_rank") >= 0;
    if (has_rank) nc.ints("mesh2d_rank", rank);
    std::vector<char> used(nn, 0);
    for (std::size_t f = 0; f < nf; ++f)
      if (mask[f] == 0) {
        for (int k = 0; k < 3; ++k)
          used.at(faces[3 * f + k]) = 1;
        in.ranks.push_back(rank[f]);
      }
    for (std::size_t v = 0; v < nn; ++v)
      if (used[v]) grid_node_of.push_back(static_cast<int>(v));
    if (in.ranks.size() != m.num_triangles() || grid_node_of.size() != m.num_nodes())
      throw InputError(nc.path, 0,
                       "the active faces (" + std::to_string(in.ranks.size()) + ") and their nodes (" +
                           std::to_string(grid_node_of.size()) + ") do not match grid.14 (" +
                           std::to_string(m.num_triangles()) + " triangles, " + std::to_string(m.num_nodes()) +
                           " nodes)");
    // The block lattice: grid faces are fragment-major in BlockGrid order (output/ugrid.hpp).
    int fragments = 0, n = 0;
    if (nc_get_att_int(nc.id, NC_GLOBAL, "fragments", &fragments) == NC_NOERR &&
        nc_get_att_int(nc.id, NC_GLOBAL, "fragment_nodes_per_side", &n) == NC_NOERR)
      in.lattice = lattice_layout(fragments, n, faces, mask, nn);
    if (has_rank) {
      in.grid_ranks = *std::max_element(in.ranks.begin(), in.ranks.end()) + 1;
    } else {
      in.ranks.clear();
    }
  } else {
    diag.warn(path + ": no grid.nc, so no rank partition (METIS is used)");
  }

  const io::Fort15* f15 = in.mesh.fort15 ? &*in.mesh.fort15 : nullptr;
  if (f15 == nullptr || f15->boundary_forcing.empty() || f15->has_forcing_tables) {
    in.tide = node_tide_from_files(m, f15, in.mesh.fort15_path, nullptr, diag);
    in.tide_source = f15 && f15->has_forcing_tables ? "fort.15 tables" : "none";
    return in;
  }
  // DG-style fort.15 without tables: the values generate interpolated onto the grid nodes, from grid.vtu.
  if (grid_node_of.empty() || !fs::exists(dir / "grid.vtu"))
    throw InputError(in.mesh.fort15_path, 0,
                     "no EMO/EFA tables, and the grid folder has no grid.vtu/grid.nc with tidal values per node");
  const auto arrays = read_vtu_point_arrays((dir / "grid.vtu").string(), "tide_");
  in.tide.has_value.assign(m.num_nodes(), 0);
  if (arrays.empty()) {
    // The input had neither tables nor a fort.17 either: no node has a tide, which the caller refuses or, asked to
    // run without, holds at η = 0 (as for the input mesh itself).
    for (const auto& bf : f15->boundary_forcing) {
      in.tide.constituents.push_back({bf.name, bf.frequency, bf.nodal_factor, bf.equilibrium_arg_deg});
      in.tide.amplitude.emplace_back(m.num_nodes(), 0.0);
      in.tide.phase_deg.emplace_back(m.num_nodes(), 0.0);
    }
    in.tide_source = "none";
    return in;
  }
  for (std::size_t c = 0; c < f15->boundary_forcing.size(); ++c) {
    const auto& bf = f15->boundary_forcing[c];
    in.tide.constituents.push_back({bf.name, bf.frequency, bf.nodal_factor, bf.equilibrium_arg_deg});
    auto a = arrays.find("tide_amplitude_" + bf.name), p = arrays.find("tide_phase_" + bf.name);
    if (a == arrays.end() && p == arrays.end() && arrays.size() == 2 * f15->boundary_forcing.size()) {
      // fort.17 forcing without names: generate calls them c0, c1, …
      a = arrays.find("tide_amplitude_c" + std::to_string(c));
      p = arrays.find("tide_phase_c" + std::to_string(c));
    }
    if (a == arrays.end() || p == arrays.end())
      throw InputError((dir / "grid.vtu").string(), 0, "no tide_amplitude/phase arrays for constituent " + bf.name);
    std::vector<double> amp(m.num_nodes()), ph(m.num_nodes());
    for (std::size_t j = 0; j < m.num_nodes(); ++j) {
      const std::size_t g = static_cast<std::size_t>(grid_node_of[j]);
      if (g >= a->second.size() || g >= p->second.size())
        throw InputError((dir / "grid.vtu").string(), 0, "tide arrays shorter than the grid");
      amp[j] = a->second[g];
      ph[j] = p->second[g];
      if (amp[j] > 0.0) in.tide.has_value[j] = 1;
    }
    in.tide.amplitude.push_back(std::move(amp));
    in.tide.phase_deg.push_back(std::move(ph));
  }
  in.tide_source = "grid.vtu";
  return in;
}

} // namespace bsgen
