#include "bsgen/output/ugrid.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include <fmt/format.h>

#include <netcdf.h>
#include <netcdf_mem.h>
#include <unistd.h>

#include "bsgen/core/version.hpp"
#include "bsgen/geometry/projection.hpp"
#include "bsgen/io/boundary_codes.hpp"
#include "bsgen/io/netcdf_lock.hpp"
#include "bsgen/mesh/topology.hpp"

namespace bsgen::output {

// The readers and format primitives of io/ (fort.14/15/17, atomic files, boundary codes).
using namespace bsgen::io;
namespace {

/// Throws on a NetCDF error, naming the step and the file.
void check(int status, const char* what, const std::string& path) {
  if (status != NC_NOERR) throw std::runtime_error("UGRID " + path + ": " + what + ": " + nc_strerror(status));
}

/// Closes the dataset and removes the temporary file unless released (the writer threw).
class TempDataset {
public:
  TempDataset(std::string tmp) : tmp_(std::move(tmp)) {}
  ~TempDataset() {
    if (ncid_ >= 0) nc_close(ncid_);
    if (!done_) {
      std::error_code ec;
      std::filesystem::remove(tmp_, ec);
    }
  }
  TempDataset(const TempDataset&) = delete;
  TempDataset& operator=(const TempDataset&) = delete;
  int ncid_ = -1;
  bool done_ = false;
  std::string tmp_;
};

class Writer {
public:
  Writer(int ncid, const std::string& path) : ncid_(ncid), path_(path) {}

  void text(int var, const char* name, const std::string& value) {
    check(nc_put_att_text(ncid_, var, name, value.size(), value.c_str()), name, path_);
  }
  void integer(int var, const char* name, int value) {
    check(nc_put_att_int(ncid_, var, name, NC_INT, 1, &value), name, path_);
  }
  void real(int var, const char* name, double value) {
    check(nc_put_att_double(ncid_, var, name, NC_DOUBLE, 1, &value), name, path_);
  }
  int var(const char* name, nc_type type, std::initializer_list<int> dims) {
    std::vector<int> d(dims);
    int id = -1;
    check(nc_def_var(ncid_, name, type, static_cast<int>(d.size()), d.data(), &id), name, path_);
    return id;
  }
  /// A data variable on the mesh: location, mesh and descriptive names.
  int data(const char* name, nc_type type, int dim, const char* location, const std::string& long_name) {
    const int id = var(name, type, {dim});
    text(id, "mesh", "mesh2d");
    text(id, "location", location);
    text(id, "long_name", long_name);
    return id;
  }

private:
  int ncid_;
  const std::string& path_;
};

/// A number for WKT / PROJ text: shortest round-trip form.
std::string num(double v) { return fmt::format("{}", v); }

bool is_lonlat(const CoordinateSystem& crs) {
  return crs.kind == CoordinateKind::Geographic || crs.kind == CoordinateKind::ProjectedCpp;
}

} // namespace

std::string crs_wkt(const CoordinateSystem& crs) {
  if (!is_lonlat(crs))
    return R"w(ENGCRS["planar coordinates of the input mesh (metres)",EDATUM["unknown (not stated in the input)"],)w"
           R"w(CS[Cartesian,2],AXIS["x",east,ORDER[1],LENGTHUNIT["metre",1]],)w"
           R"w(AXIS["y",north,ORDER[2],LENGTHUNIT["metre",1]]])w";
  const CppProjection& p = crs.projection;
  const std::string deg = R"w(ANGLEUNIT["degree",0.0174532925199433])w";
  const std::string sphere = "Sphere R=" + num(p.radius);
  return fmt::format(
      R"w(PROJCRS["ADCIRC CPP about {lon}E {lat}N",BASEGEOGCRS["{sphere}",DATUM["{sphere}",ELLIPSOID["Sphere",{r},0,)w"
      R"w(LENGTHUNIT["metre",1]]],PRIMEM["Greenwich",0,{deg}]],CONVERSION["ADCIRC CPP",)w"
      R"w(METHOD["Equidistant Cylindrical (Spherical)",ID["EPSG",1029]],)w"
      R"w(PARAMETER["Latitude of 1st standard parallel",{lat},{deg},ID["EPSG",8823]],)w"
      R"w(PARAMETER["Longitude of natural origin",{lon},{deg},ID["EPSG",8802]],)w"
      R"w(PARAMETER["False easting",0,LENGTHUNIT["metre",1],ID["EPSG",8806]],)w"
      R"w(PARAMETER["False northing",0,LENGTHUNIT["metre",1],ID["EPSG",8807]]],CS[Cartesian,2],)w"
      R"w(AXIS["easting (X)",east,ORDER[1],LENGTHUNIT["metre",1]],)w"
      R"w(AXIS["northing (Y)",north,ORDER[2],LENGTHUNIT["metre",1]]])w",
      fmt::arg("lon", num(p.lon0_deg)), fmt::arg("lat", num(p.lat0_deg)), fmt::arg("sphere", sphere),
      fmt::arg("r", num(p.radius)), fmt::arg("deg", deg));
}

std::string crs_proj4(const CoordinateSystem& crs) {
  if (!is_lonlat(crs)) return {};
  const CppProjection& p = crs.projection;
  return fmt::format("+proj=eqc +lat_ts={} +lat_0=0 +lon_0={} +x_0=0 +y_0=0 +R={} +units=m +no_defs", num(p.lat0_deg),
                     num(p.lon0_deg), num(p.radius));
}

void write_ugrid(const std::string& path, const GeneratedGrid& g, const std::vector<int>& rank,
                 const std::vector<double>& quality, const CoordinateSystem* input_crs) {
  UgridOptions o;
  o.input_crs = input_crs;
  write_ugrid(path, g, rank, quality, o);
}

namespace {

/// write_ugrid's work: into the file `path` (through a temporary file), or with `memory` into that buffer (`path`
/// then only names the dataset in messages).
void put_ugrid(const std::string& path, std::vector<unsigned char>* memory, const GeneratedGrid& g,
               const std::vector<int>& rank, const std::vector<double>& quality, const UgridOptions& options) {
  const BlockGrid& grid = g.grid;
  const std::vector<std::array<int, 3>> tris = grid.triangles();
  const std::size_t nf = tris.size();
  const std::size_t nn = grid.xy.size();
  if (quality.size() != nf)
    throw std::invalid_argument("write_ugrid: " + std::to_string(quality.size()) + " quality values for " +
                                std::to_string(nf) + " triangles");
  if (g.adapt.active.size() != nf) throw std::invalid_argument("write_ugrid: adapt.active size differs from triangles");
  if (!rank.empty() && rank.size() != static_cast<std::size_t>(grid.num_fragments()))
    throw std::invalid_argument("write_ugrid: " + std::to_string(rank.size()) + " ranks for " +
                                std::to_string(grid.num_fragments()) + " fragments");
  if (grid.depth.size() != nn) throw std::invalid_argument("write_ugrid: grid depth size differs from the node count");
  const CoordinateSystem& crs = options.input_crs ? *options.input_crs : g.blocks.simplified.crs;
  const bool lonlat = is_lonlat(crs);

  // Edges: every undirected edge once, in (smaller node, larger node) order, oriented as in its first half-edge;
  // the boundary kind of an active-boundary edge from g.boundary (per triangle and local edge).
  const EdgeGroups groups = group_edges(tris, nn);
  const std::size_t ne = groups.groups();
  std::vector<int> edge_nodes(2 * ne);
  std::vector<signed char> edge_kind(ne, 0);
  const bool have_kinds = g.boundary.edge_kind.size() == nf;
  for (std::size_t e = 0; e < ne; ++e) {
    int first = std::numeric_limits<int>::max();
    for (int k = groups.start[e]; k < groups.start[e + 1]; ++k) {
      const int h = groups.half[static_cast<std::size_t>(k)].h;
      first = std::min(first, h);
      if (have_kinds) {
        const BoundaryKind kind =
            g.boundary.edge_kind[static_cast<std::size_t>(h / 3)][static_cast<std::size_t>(h % 3)];
        if (kind != BoundaryKind::Interior) edge_kind[e] = static_cast<signed char>(kind);
      }
    }
    const auto& t = tris[static_cast<std::size_t>(first / 3)];
    edge_nodes[2 * e] = t[static_cast<std::size_t>(first % 3)];
    edge_nodes[2 * e + 1] = t[static_cast<std::size_t>((first % 3 + 1) % 3)];
  }

  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  const std::lock_guard<std::mutex> lock(netcdf_mutex()); // before the dataset: released after its close
  TempDataset ds(memory ? std::string() : tmp);
  if (memory)
    check(nc_create_mem(path.c_str(), NC_64BIT_OFFSET, 0, &ds.ncid_), "create in memory", path);
  else
    check(nc_create(tmp.c_str(), NC_CLOBBER | NC_64BIT_OFFSET, &ds.ncid_), "create", path);
  const int nc = ds.ncid_;
  Writer w(nc, path);

  int d_node = -1, d_edge = -1, d_face = -1, d_max = -1, d_two = -1;
  check(nc_def_dim(nc, "mesh2d_nNodes", nn, &d_node), "mesh2d_nNodes", path);
  check(nc_def_dim(nc, "mesh2d_nEdges", ne, &d_edge), "mesh2d_nEdges", path);
  check(nc_def_dim(nc, "mesh2d_nFaces", nf, &d_face), "mesh2d_nFaces", path);
  check(nc_def_dim(nc, "mesh2d_nMax_face_nodes", 3, &d_max), "mesh2d_nMax_face_nodes", path);
  check(nc_def_dim(nc, "Two", 2, &d_two), "Two", path);

  const std::string legend = boundary_kind_legend();
  w.text(NC_GLOBAL, "Conventions", "CF-1.8 UGRID-1.0");
  w.text(NC_GLOBAL, "title", options.title.empty() ? std::string("bsgen block-structured grid") : options.title);
  w.text(NC_GLOBAL, "source", "bsgen " + std::string(version()));
  w.text(NC_GLOBAL, "bsgen_version", std::string(version()));
  w.integer(NC_GLOBAL, "fragments", grid.num_fragments());
  w.integer(NC_GLOBAL, "fragment_nodes_per_side", grid.n);
  w.text(NC_GLOBAL, "comment",
         std::string(lonlat ? "x/y: metres of ADCIRC's CPP projection of the input's lon/lat (mesh2d_crs); lon/lat: "
                              "the input's degrees. "
                            : "x/y: the input's planar metres. ") +
             "Masked faces are included (mesh2d_mask = 1). boundary_kind codes: " + legend);

  const int v_crs = w.var("mesh2d_crs", NC_INT, {});
  const std::string wkt = crs_wkt(crs);
  if (lonlat) {
    w.text(v_crs, "grid_mapping_name", "equidistant_cylindrical");
    w.real(v_crs, "standard_parallel", crs.projection.lat0_deg);
    w.real(v_crs, "longitude_of_central_meridian", crs.projection.lon0_deg);
    w.real(v_crs, "false_easting", 0.0);
    w.real(v_crs, "false_northing", 0.0);
    w.real(v_crs, "earth_radius", crs.projection.radius);
    w.text(v_crs, "proj4", crs_proj4(crs));
    w.text(v_crs, "long_name", "ADCIRC CPP projection (equidistant cylindrical on a sphere) of the input's lon/lat");
  } else {
    w.text(v_crs, "long_name", "the input's planar coordinates in metres (projection not stated in the input)");
  }
  w.text(v_crs, "crs_wkt", wkt);
  w.text(v_crs, "spatial_ref", wkt);
  w.text(v_crs, "wkt", wkt);

  const int v_mesh = w.var("mesh2d", NC_INT, {});
  w.text(v_mesh, "cf_role", "mesh_topology");
  w.text(v_mesh, "long_name", "Topology data of 2D mesh");
  w.integer(v_mesh, "topology_dimension", 2);
  w.text(v_mesh, "node_coordinates", "mesh2d_node_x mesh2d_node_y");
  w.text(v_mesh, "face_coordinates", "mesh2d_face_x mesh2d_face_y");
  w.text(v_mesh, "face_node_connectivity", "mesh2d_face_nodes");
  w.text(v_mesh, "edge_node_connectivity", "mesh2d_edge_nodes");
  w.text(v_mesh, "face_dimension", "mesh2d_nFaces");
  w.text(v_mesh, "edge_dimension", "mesh2d_nEdges");
  w.text(v_mesh, "node_dimension", "mesh2d_nNodes");
  w.text(v_mesh, "max_face_nodes_dimension", "mesh2d_nMax_face_nodes");

  auto coord = [&](const char* name, int dim, const char* location, const char* standard, const char* units,
                   const char* long_name) {
    const int id = w.var(name, NC_DOUBLE, {dim});
    w.text(id, "standard_name", standard);
    w.text(id, "units", units);
    w.text(id, "long_name", long_name);
    w.text(id, "mesh", "mesh2d");
    w.text(id, "location", location);
    return id;
  };
  const int v_x = coord("mesh2d_node_x", d_node, "node", "projection_x_coordinate", "m", "x of mesh nodes");
  const int v_y = coord("mesh2d_node_y", d_node, "node", "projection_y_coordinate", "m", "y of mesh nodes");
  const int v_fx = coord("mesh2d_face_x", d_face, "face", "projection_x_coordinate", "m", "x of face centroids");
  const int v_fy = coord("mesh2d_face_y", d_face, "face", "projection_y_coordinate", "m", "y of face centroids");
  int v_lon = -1, v_lat = -1, v_flon = -1, v_flat = -1;
  if (lonlat) {
    v_lon = coord("mesh2d_node_lon", d_node, "node", "longitude", "degrees_east", "longitude of mesh nodes");
    v_lat = coord("mesh2d_node_lat", d_node, "node", "latitude", "degrees_north", "latitude of mesh nodes");
    v_flon = coord("mesh2d_face_lon", d_face, "face", "longitude", "degrees_east", "longitude of face centroids");
    v_flat = coord("mesh2d_face_lat", d_face, "face", "latitude", "degrees_north", "latitude of face centroids");
  }

  const int v_faces = w.var("mesh2d_face_nodes", NC_INT, {d_face, d_max});
  w.text(v_faces, "cf_role", "face_node_connectivity");
  w.text(v_faces, "long_name", "Vertex nodes of mesh faces (counterclockwise)");
  w.integer(v_faces, "start_index", 0);
  const int fill = -1;
  check(nc_put_att_int(nc, v_faces, "_FillValue", NC_INT, 1, &fill), "_FillValue", path);
  const int v_edges = w.var("mesh2d_edge_nodes", NC_INT, {d_edge, d_two});
  w.text(v_edges, "cf_role", "edge_node_connectivity");
  w.text(v_edges, "long_name", "Start and end nodes of mesh edges");
  w.integer(v_edges, "start_index", 0);

  // Data variables: mesh, location, the grid mapping and (lon/lat input) the auxiliary coordinates.
  const auto data = [&](const char* name, nc_type type, int dim, const char* location, const std::string& long_name) {
    const int id = w.data(name, type, dim, location, long_name);
    w.text(id, "grid_mapping", "mesh2d_crs");
    if (lonlat && std::string_view(location) == "node") w.text(id, "coordinates", "mesh2d_node_lon mesh2d_node_lat");
    if (lonlat && std::string_view(location) == "face") w.text(id, "coordinates", "mesh2d_face_lon mesh2d_face_lat");
    return id;
  };
  const auto kind_flags = [&](int id) {
    std::vector<signed char> values;
    for (const int v : boundary_kind_values())
      values.push_back(static_cast<signed char>(v));
    check(nc_put_att_schar(nc, id, "flag_values", NC_BYTE, values.size(), values.data()), "flag_values", path);
    w.text(id, "flag_meanings", boundary_kind_meanings());
  };

  const int v_z = data("mesh2d_node_z", NC_DOUBLE, d_node, "node", "bed elevation (negative depth)");
  w.text(v_z, "standard_name", "altitude");
  w.text(v_z, "units", "m");
  w.text(v_z, "positive", "up");
  const int v_depth = data("mesh2d_depth", NC_DOUBLE, d_node, "node", "bathymetry (depth below datum)");
  w.text(v_depth, "standard_name", "sea_floor_depth_below_geoid");
  w.text(v_depth, "units", "m");
  w.text(v_depth, "positive", "down");
  const int v_nkind =
      data("mesh2d_node_boundary_kind", NC_BYTE, d_node, "node", "boundary kind of active-boundary nodes");
  kind_flags(v_nkind);
  std::vector<std::pair<int, int>> v_tide;
  const NodeForcing& fo = g.forcing;
  for (std::size_t c = 0; c < fo.names.size() && c < fo.amplitude.size() && c < fo.phase_deg.size(); ++c) {
    const std::string a = "mesh2d_tide_amplitude_" + fo.names[c], p = "mesh2d_tide_phase_" + fo.names[c];
    const int ia = data(a.c_str(), NC_DOUBLE, d_node, "node", "tidal elevation amplitude " + fo.names[c]);
    const int ip = data(p.c_str(), NC_DOUBLE, d_node, "node", "tidal elevation phase " + fo.names[c]);
    for (const int id : {ia, ip}) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      check(nc_put_att_double(nc, id, "_FillValue", NC_DOUBLE, 1, &nan), "_FillValue", path);
      w.text(id, "tidal_constituent", fo.names[c]);
      if (c < fo.frequency.size()) w.real(id, "frequency", fo.frequency[c]);
      w.text(id, "comment", "on the open-sea nodes (mesh2d_node_boundary_kind 1), fill value elsewhere");
    }
    w.text(ia, "units", "m");
    w.text(ip, "units", "degrees");
    v_tide.emplace_back(ia, ip);
  }
  const int v_ekind = data("mesh2d_edge_boundary_kind", NC_BYTE, d_edge, "edge",
                           "boundary kind of active-boundary edges (0: interior, or between masked faces)");
  kind_flags(v_ekind);

  const int v_frag = data("mesh2d_fragment", NC_INT, d_face, "face", "fragment (block) index");
  int v_rank = -1;
  if (!rank.empty()) v_rank = data("mesh2d_rank", NC_INT, d_face, "face", "process rank of the fragment");
  const int v_mask = data("mesh2d_mask", NC_BYTE, d_face, "face", "mask (0 active, 1 masked)");
  const signed char flags[2] = {0, 1};
  check(nc_put_att_schar(nc, v_mask, "flag_values", NC_BYTE, 2, flags), "flag_values", path);
  w.text(v_mask, "flag_meanings", "active masked");
  const int v_q = data("mesh2d_quality", NC_DOUBLE, d_face, "face", "mean ratio quality of the triangle");
  w.text(v_q, "units", "1");
  check(nc_enddef(nc), "enddef", path);

  std::vector<double> a(nn), b(nn);
  for (std::size_t i = 0; i < nn; ++i) {
    a[i] = grid.xy[i].x;
    b[i] = grid.xy[i].y;
  }
  check(nc_put_var_double(nc, v_x, a.data()), "mesh2d_node_x", path);
  check(nc_put_var_double(nc, v_y, b.data()), "mesh2d_node_y", path);
  const CoordinateSystem to_lonlat{CoordinateKind::ProjectedCpp, crs.projection, true};
  if (lonlat) {
    const std::vector<Vec2> ll = to_input_coordinates(to_lonlat, grid.xy);
    for (std::size_t i = 0; i < nn; ++i) {
      a[i] = ll[i].x;
      b[i] = ll[i].y;
    }
    check(nc_put_var_double(nc, v_lon, a.data()), "mesh2d_node_lon", path);
    check(nc_put_var_double(nc, v_lat, b.data()), "mesh2d_node_lat", path);
  }
  std::vector<Vec2> centre(nf);
  for (std::size_t t = 0; t < nf; ++t)
    centre[t] = (grid.xy[tris[t][0]] + grid.xy[tris[t][1]] + grid.xy[tris[t][2]]) * (1.0 / 3.0);
  std::vector<double> fa(nf), fb(nf);
  for (std::size_t t = 0; t < nf; ++t) {
    fa[t] = centre[t].x;
    fb[t] = centre[t].y;
  }
  check(nc_put_var_double(nc, v_fx, fa.data()), "mesh2d_face_x", path);
  check(nc_put_var_double(nc, v_fy, fb.data()), "mesh2d_face_y", path);
  if (lonlat) {
    const std::vector<Vec2> ll = to_input_coordinates(to_lonlat, centre);
    for (std::size_t t = 0; t < nf; ++t) {
      fa[t] = ll[t].x;
      fb[t] = ll[t].y;
    }
    check(nc_put_var_double(nc, v_flon, fa.data()), "mesh2d_face_lon", path);
    check(nc_put_var_double(nc, v_flat, fb.data()), "mesh2d_face_lat", path);
  }
  for (std::size_t i = 0; i < nn; ++i)
    a[i] = -grid.depth[i];
  check(nc_put_var_double(nc, v_z, a.data()), "mesh2d_node_z", path);
  check(nc_put_var_double(nc, v_depth, grid.depth.data()), "mesh2d_depth", path);
  std::vector<signed char> nkind(nn, 0);
  for (std::size_t v = 0; v < nn && v < g.boundary.node_kind.size(); ++v)
    nkind[v] = static_cast<signed char>(g.boundary.node_kind[v]);
  check(nc_put_var_schar(nc, v_nkind, nkind.data()), "mesh2d_node_boundary_kind", path);
  for (std::size_t c = 0; c < v_tide.size(); ++c) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const bool sized = fo.amplitude[c].size() == nn && fo.phase_deg[c].size() == nn;
    for (std::size_t v = 0; v < nn; ++v) {
      const bool open = sized && v < nkind.size() && nkind[v] == static_cast<signed char>(BoundaryKind::OpenSea);
      a[v] = open ? fo.amplitude[c][v] : nan;
      b[v] = open ? fo.phase_deg[c][v] : nan;
    }
    check(nc_put_var_double(nc, v_tide[c].first, a.data()), "tide amplitude", path);
    check(nc_put_var_double(nc, v_tide[c].second, b.data()), "tide phase", path);
  }
  check(nc_put_var_int(nc, v_edges, edge_nodes.data()), "mesh2d_edge_nodes", path);
  check(nc_put_var_schar(nc, v_ekind, edge_kind.data()), "mesh2d_edge_boundary_kind", path);

  std::vector<int> conn(nf * 3);
  for (std::size_t t = 0; t < nf; ++t)
    for (int k = 0; k < 3; ++k)
      conn[3 * t + k] = tris[t][k];
  check(nc_put_var_int(nc, v_faces, conn.data()), "mesh2d_face_nodes", path);

  const std::size_t U = static_cast<std::size_t>(grid.triangles_per_fragment());
  std::vector<int> ints(nf);
  for (std::size_t t = 0; t < nf; ++t)
    ints[t] = static_cast<int>(t / U);
  check(nc_put_var_int(nc, v_frag, ints.data()), "mesh2d_fragment", path);
  if (!rank.empty()) {
    for (std::size_t t = 0; t < nf; ++t)
      ints[t] = rank[t / U];
    check(nc_put_var_int(nc, v_rank, ints.data()), "mesh2d_rank", path);
  }
  std::vector<signed char> mask(nf);
  for (std::size_t t = 0; t < nf; ++t)
    mask[t] = g.adapt.active[t] ? 0 : 1;
  check(nc_put_var_schar(nc, v_mask, mask.data()), "mesh2d_mask", path);
  check(nc_put_var_double(nc, v_q, quality.data()), "mesh2d_quality", path);

  if (memory) {
    NC_memio io{};
    const int status = nc_close_memio(nc, &io);
    ds.ncid_ = -1;
    ds.done_ = true;
    check(status, "close in memory", path);
    const auto* bytes = static_cast<const unsigned char*>(io.memory);
    memory->assign(bytes, bytes + io.size);
    std::free(io.memory);
    return;
  }
  const int status = nc_close(nc);
  ds.ncid_ = -1;
  check(status, "close", path);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("UGRID " + path + ": rename: " + ec.message());
  ds.done_ = true;
}

} // namespace

void write_ugrid(const std::string& path, const GeneratedGrid& g, const std::vector<int>& rank,
                 const std::vector<double>& quality, const UgridOptions& options) {
  put_ugrid(path, nullptr, g, rank, quality, options);
}

std::vector<unsigned char> ugrid_bytes(const GeneratedGrid& g, const std::vector<int>& rank,
                                       const std::vector<double>& quality, const UgridOptions& options) {
  std::vector<unsigned char> bytes;
  put_ugrid("grid.nc", &bytes, g, rank, quality, options);
  return bytes;
}

} // namespace bsgen::output
