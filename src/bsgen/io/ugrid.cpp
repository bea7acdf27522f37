#include "bsgen/io/ugrid.hpp"

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include <netcdf.h>
#include <unistd.h>

#include "bsgen/geometry/projection.hpp"

namespace bsgen::io {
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

} // namespace

void write_ugrid(const std::string& path, const GeneratedGrid& g, const std::vector<int>& rank,
                 const std::vector<double>& quality, const CoordinateSystem* input_crs) {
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
  const CoordinateSystem& crs = input_crs ? *input_crs : g.blocks.simplified.crs;
  const bool lonlat = crs.kind == CoordinateKind::Geographic || crs.kind == CoordinateKind::ProjectedCpp;

  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  TempDataset ds(tmp);
  check(nc_create(tmp.c_str(), NC_CLOBBER | NC_64BIT_OFFSET, &ds.ncid_), "create", path);
  const int nc = ds.ncid_;
  Writer w(nc, path);

  int d_node = -1, d_face = -1, d_max = -1;
  check(nc_def_dim(nc, "mesh2d_nNodes", nn, &d_node), "mesh2d_nNodes", path);
  check(nc_def_dim(nc, "mesh2d_nFaces", nf, &d_face), "mesh2d_nFaces", path);
  check(nc_def_dim(nc, "mesh2d_nMax_face_nodes", 3, &d_max), "mesh2d_nMax_face_nodes", path);

  w.text(NC_GLOBAL, "Conventions", "CF-1.8 UGRID-1.0");
  w.text(NC_GLOBAL, "title", "bsgen block-structured grid");
  w.text(NC_GLOBAL, "source", "bsgen");
  w.integer(NC_GLOBAL, "fragments", grid.num_fragments());
  w.integer(NC_GLOBAL, "fragment_nodes_per_side", grid.n);

  const int v_mesh = w.var("mesh2d", NC_INT, {});
  w.text(v_mesh, "cf_role", "mesh_topology");
  w.text(v_mesh, "long_name", "Topology data of 2D mesh");
  w.integer(v_mesh, "topology_dimension", 2);
  w.text(v_mesh, "node_coordinates", "mesh2d_node_x mesh2d_node_y");
  w.text(v_mesh, "face_node_connectivity", "mesh2d_face_nodes");
  w.text(v_mesh, "face_dimension", "mesh2d_nFaces");
  w.text(v_mesh, "node_dimension", "mesh2d_nNodes");
  w.text(v_mesh, "max_face_nodes_dimension", "mesh2d_nMax_face_nodes");

  auto coord = [&](const char* name, const char* standard, const char* units, const char* long_name) {
    const int id = w.var(name, NC_DOUBLE, {d_node});
    w.text(id, "standard_name", standard);
    w.text(id, "units", units);
    w.text(id, "long_name", long_name);
    w.text(id, "mesh", "mesh2d");
    w.text(id, "location", "node");
    return id;
  };
  const int v_x = coord("mesh2d_node_x", "projection_x_coordinate", "m", "x of mesh nodes");
  const int v_y = coord("mesh2d_node_y", "projection_y_coordinate", "m", "y of mesh nodes");
  int v_lon = -1, v_lat = -1;
  if (lonlat) {
    v_lon = coord("mesh2d_node_lon", "longitude", "degrees_east", "longitude of mesh nodes");
    v_lat = coord("mesh2d_node_lat", "latitude", "degrees_north", "latitude of mesh nodes");
  }

  const int v_faces = w.var("mesh2d_face_nodes", NC_INT, {d_face, d_max});
  w.text(v_faces, "cf_role", "face_node_connectivity");
  w.text(v_faces, "long_name", "Vertex nodes of mesh faces (counterclockwise)");
  w.integer(v_faces, "start_index", 0);
  const int fill = -1;
  check(nc_put_att_int(nc, v_faces, "_FillValue", NC_INT, 1, &fill), "_FillValue", path);

  const int v_z = w.data("mesh2d_node_z", NC_DOUBLE, d_node, "node", "bathymetry (depth below datum)");
  w.text(v_z, "standard_name", "sea_floor_depth_below_geoid");
  w.text(v_z, "units", "m");
  w.text(v_z, "positive", "down");
  if (lonlat) w.text(v_z, "coordinates", "mesh2d_node_lon mesh2d_node_lat");

  const int v_frag = w.data("mesh2d_fragment", NC_INT, d_face, "face", "fragment (block) index");
  int v_rank = -1;
  if (!rank.empty()) v_rank = w.data("mesh2d_rank", NC_INT, d_face, "face", "process rank of the fragment");
  const int v_mask = w.data("mesh2d_mask", NC_BYTE, d_face, "face", "mask (0 active, 1 masked)");
  const signed char flags[2] = {0, 1};
  check(nc_put_att_schar(nc, v_mask, "flag_values", NC_BYTE, 2, flags), "flag_values", path);
  w.text(v_mask, "flag_meanings", "active masked");
  const int v_q = w.data("mesh2d_quality", NC_DOUBLE, d_face, "face", "mean ratio quality of the triangle");
  w.text(v_q, "units", "1");
  check(nc_enddef(nc), "enddef", path);

  std::vector<double> a(nn), b(nn);
  for (std::size_t i = 0; i < nn; ++i) {
    a[i] = grid.xy[i].x;
    b[i] = grid.xy[i].y;
  }
  check(nc_put_var_double(nc, v_x, a.data()), "mesh2d_node_x", path);
  check(nc_put_var_double(nc, v_y, b.data()), "mesh2d_node_y", path);
  if (lonlat) {
    const std::vector<Vec2> ll = to_input_coordinates({CoordinateKind::ProjectedCpp, crs.projection, true}, grid.xy);
    for (std::size_t i = 0; i < nn; ++i) {
      a[i] = ll[i].x;
      b[i] = ll[i].y;
    }
    check(nc_put_var_double(nc, v_lon, a.data()), "mesh2d_node_lon", path);
    check(nc_put_var_double(nc, v_lat, b.data()), "mesh2d_node_lat", path);
  }
  check(nc_put_var_double(nc, v_z, grid.depth.data()), "mesh2d_node_z", path);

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

  const int status = nc_close(nc);
  ds.ncid_ = -1;
  check(status, "close", path);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("UGRID " + path + ": rename: " + ec.message());
  ds.done_ = true;
}

} // namespace bsgen::io
