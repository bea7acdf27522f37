// UGRID-1.0 NetCDF output, re-read with the netCDF C API.

#include "bsgen/output/ugrid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <netcdf.h>

#include "bsgen/core/version.hpp"
#include "bsgen/examples/example_domains.hpp"
#include "bsgen/geometry/projection.hpp"
#include "bsgen/mesh/topology.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

const GeneratedGrid& archipelago() { return test::archipelago_grid(); }

/// Minimal reader over the C API for the checks.
class Nc {
public:
  explicit Nc(const std::string& path) { EXPECT_EQ(nc_open(path.c_str(), NC_NOWRITE, &id_), NC_NOERR); }
  ~Nc() { nc_close(id_); }
  std::size_t dim(const char* name) const {
    int d = -1;
    std::size_t n = 0;
    EXPECT_EQ(nc_inq_dimid(id_, name, &d), NC_NOERR) << name;
    EXPECT_EQ(nc_inq_dimlen(id_, d, &n), NC_NOERR);
    return n;
  }
  int var(const char* name) const {
    int v = -1;
    EXPECT_EQ(nc_inq_varid(id_, name, &v), NC_NOERR) << name;
    return v;
  }
  bool has_var(const char* name) const {
    int v = -1;
    return nc_inq_varid(id_, name, &v) == NC_NOERR;
  }
  std::string text(int var, const char* name) const {
    std::size_t n = 0;
    if (nc_inq_attlen(id_, var, name, &n) != NC_NOERR) return "<missing>";
    std::string s(n, '\0');
    EXPECT_EQ(nc_get_att_text(id_, var, name, s.data()), NC_NOERR);
    return s;
  }
  int int_att(int var, const char* name) const {
    int x = -12345;
    EXPECT_EQ(nc_get_att_int(id_, var, name, &x), NC_NOERR) << name;
    return x;
  }
  std::vector<double> doubles(const char* name, std::size_t n) const {
    std::vector<double> out(n);
    EXPECT_EQ(nc_get_var_double(id_, var(name), out.data()), NC_NOERR) << name;
    return out;
  }
  std::vector<int> ints(const char* name, std::size_t n) const {
    std::vector<int> out(n);
    EXPECT_EQ(nc_get_var_int(id_, var(name), out.data()), NC_NOERR) << name;
    return out;
  }

  int id() const { return id_; }

private:
  int id_ = -1;
};

std::vector<double> synthetic_quality(std::size_t n) {
  std::vector<double> q(n);
  for (std::size_t t = 0; t < n; ++t)
    q[t] = 0.3 + 0.7 * static_cast<double>(t % 97) / 96.0;
  return q;
}

TEST(Ugrid, WritesAUgridMeshThatReadsBack) {
  const GeneratedGrid& g = archipelago();
  const std::size_t nf = g.grid.num_triangles();
  const std::size_t nn = g.grid.xy.size();
  std::vector<int> rank(g.grid.num_fragments());
  for (std::size_t f = 0; f < rank.size(); ++f)
    rank[f] = static_cast<int>(f % 4);
  const std::vector<double> q = synthetic_quality(nf);
  test::TempDir dir;
  const std::string path = (dir / "grid.nc").string();
  output::write_ugrid(path, g, rank, q);
  // Only the final file is left (the temporary one is renamed).
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path()))
    ++files;
  EXPECT_EQ(files, 1u);

  const Nc nc(path);
  EXPECT_EQ(nc.dim("mesh2d_nNodes"), nn);
  EXPECT_EQ(nc.dim("mesh2d_nFaces"), nf);
  EXPECT_EQ(nc.dim("mesh2d_nMax_face_nodes"), 3u);
  EXPECT_EQ(nc.text(NC_GLOBAL, "Conventions"), "CF-1.8 UGRID-1.0");
  EXPECT_EQ(nc.text(NC_GLOBAL, "source"), "bsgen " + std::string(version()));
  EXPECT_EQ(nc.text(NC_GLOBAL, "bsgen_version"), std::string(version()));
  const int mesh = nc.var("mesh2d");
  EXPECT_EQ(nc.text(mesh, "cf_role"), "mesh_topology");
  EXPECT_EQ(nc.int_att(mesh, "topology_dimension"), 2);
  EXPECT_EQ(nc.text(mesh, "node_coordinates"), "mesh2d_node_x mesh2d_node_y");
  EXPECT_EQ(nc.text(mesh, "face_node_connectivity"), "mesh2d_face_nodes");
  EXPECT_EQ(nc.text(mesh, "face_dimension"), "mesh2d_nFaces");
  const int faces = nc.var("mesh2d_face_nodes");
  EXPECT_EQ(nc.text(faces, "cf_role"), "face_node_connectivity");
  EXPECT_EQ(nc.int_att(faces, "start_index"), 0);
  EXPECT_EQ(nc.int_att(faces, "_FillValue"), -1);
  EXPECT_EQ(nc.text(nc.var("mesh2d_node_x"), "standard_name"), "projection_x_coordinate");
  EXPECT_EQ(nc.text(nc.var("mesh2d_node_y"), "units"), "m");
  EXPECT_FALSE(nc.has_var("mesh2d_node_lon")) << "metric input: no lon/lat";
  for (const char* v : {"mesh2d_fragment", "mesh2d_rank", "mesh2d_mask", "mesh2d_quality"}) {
    EXPECT_EQ(nc.text(nc.var(v), "location"), "face") << v;
    EXPECT_EQ(nc.text(nc.var(v), "mesh"), "mesh2d") << v;
  }
  EXPECT_EQ(nc.text(nc.var("mesh2d_node_z"), "location"), "node");
  // The bed elevation MDAL (QGIS) recognises, and the depth.
  EXPECT_EQ(nc.text(nc.var("mesh2d_node_z"), "standard_name"), "altitude");
  EXPECT_EQ(nc.text(nc.var("mesh2d_node_z"), "positive"), "up");
  EXPECT_EQ(nc.text(nc.var("mesh2d_depth"), "standard_name"), "sea_floor_depth_below_geoid");
  // A grid mapping for every data variable; metres of the input: an engineering CRS, no CF projection name.
  for (const char* v : {"mesh2d_node_z", "mesh2d_depth", "mesh2d_mask", "mesh2d_quality", "mesh2d_edge_boundary_kind"})
    EXPECT_EQ(nc.text(nc.var(v), "grid_mapping"), "mesh2d_crs") << v;
  const int crs = nc.var("mesh2d_crs");
  EXPECT_EQ(nc.text(crs, "crs_wkt").rfind("ENGCRS[", 0), 0u) << nc.text(crs, "crs_wkt");
  EXPECT_EQ(nc.text(crs, "wkt"), nc.text(crs, "crs_wkt"));
  EXPECT_EQ(nc.text(crs, "grid_mapping_name"), "<missing>");
  EXPECT_EQ(nc.text(mesh, "face_coordinates"), "mesh2d_face_x mesh2d_face_y");
  EXPECT_EQ(nc.text(mesh, "edge_node_connectivity"), "mesh2d_edge_nodes");

  // Values.
  std::vector<double> elevation(nn);
  for (std::size_t v = 0; v < nn; ++v)
    elevation[v] = -g.grid.depth[v];
  EXPECT_EQ(nc.doubles("mesh2d_node_z", nn), elevation);
  EXPECT_EQ(nc.doubles("mesh2d_depth", nn), g.grid.depth);
  const auto x = nc.doubles("mesh2d_node_x", nn);
  const auto y = nc.doubles("mesh2d_node_y", nn);
  for (std::size_t v = 0; v < nn; v += 13) {
    EXPECT_EQ(x[v], g.grid.xy[v].x);
    EXPECT_EQ(y[v], g.grid.xy[v].y);
  }
  const auto conn = nc.ints("mesh2d_face_nodes", 3 * nf);
  const auto tris = g.grid.triangles();
  for (std::size_t t = 0; t < nf; ++t)
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(conn[3 * t + k], tris[t][k]);
  const std::size_t U = g.grid.triangles_per_fragment();
  const auto frag = nc.ints("mesh2d_fragment", nf);
  const auto rk = nc.ints("mesh2d_rank", nf);
  const auto mask = nc.ints("mesh2d_mask", nf);
  std::size_t masked = 0;
  for (std::size_t t = 0; t < nf; ++t) {
    EXPECT_EQ(frag[t], static_cast<int>(t / U));
    EXPECT_EQ(rk[t], rank[t / U]);
    EXPECT_EQ(mask[t], g.adapt.active[t] ? 0 : 1);
    masked += mask[t];
  }
  EXPECT_GT(masked, 0u) << "masked triangles are written too";
  EXPECT_LT(masked, nf);
  EXPECT_EQ(nc.doubles("mesh2d_quality", nf), q);
  // Face centres are the centroids.
  const auto fx = nc.doubles("mesh2d_face_x", nf);
  for (std::size_t t = 0; t < nf; t += 7)
    EXPECT_DOUBLE_EQ(fx[t], (g.grid.xy[tris[t][0]].x + g.grid.xy[tris[t][1]].x + g.grid.xy[tris[t][2]].x) / 3.0);
  // Every edge once; the active-boundary edges carry their kind, all others 0.
  const std::size_t ne = nc.dim("mesh2d_nEdges");
  EXPECT_EQ(ne, group_edges(tris, nn).groups());
  const auto en = nc.ints("mesh2d_edge_nodes", 2 * ne);
  const auto ek = nc.ints("mesh2d_edge_boundary_kind", ne);
  std::map<std::pair<int, int>, int> kind_of;
  for (const auto& e : g.boundary.edges)
    kind_of[{std::min(e.a, e.b), std::max(e.a, e.b)}] = static_cast<int>(e.kind);
  std::size_t kinds = 0;
  for (std::size_t e = 0; e < ne; ++e) {
    const auto it = kind_of.find({std::min(en[2 * e], en[2 * e + 1]), std::max(en[2 * e], en[2 * e + 1])});
    EXPECT_EQ(ek[e], it == kind_of.end() ? 0 : it->second);
    kinds += ek[e] != 0;
  }
  EXPECT_EQ(kinds, g.boundary.edges.size());
  EXPECT_NE(nc.text(nc.var("mesh2d_edge_boundary_kind"), "flag_meanings").find("open_sea"), std::string::npos);

  if (std::filesystem::exists("/usr/bin/ncdump")) {
    std::string out;
    EXPECT_EQ(test::run_command("/usr/bin/ncdump -h '" + path + "'", &out), 0) << out;
    EXPECT_NE(out.find("cf_role = \"mesh_topology\""), std::string::npos) << out;
  }
}

TEST(Ugrid, LonLatInputAlsoGetsLonLatAndNoRankWithoutRanks) {
  const GeneratedGrid& g = archipelago();
  const CoordinateSystem crs = test::archipelago_lonlat();
  const std::size_t nn = g.grid.xy.size();
  test::TempDir dir;
  const std::string path = (dir / "grid.nc").string();
  output::write_ugrid(path, g, {}, synthetic_quality(g.grid.num_triangles()), &crs);
  const Nc nc(path);
  EXPECT_FALSE(nc.has_var("mesh2d_rank"));
  EXPECT_EQ(nc.text(nc.var("mesh2d_node_lon"), "standard_name"), "longitude");
  EXPECT_EQ(nc.text(nc.var("mesh2d_node_lat"), "standard_name"), "latitude");
  EXPECT_EQ(nc.text(nc.var("mesh2d_node_lat"), "units"), "degrees_north");
  // The CPP projection as a grid mapping, and lon/lat as auxiliary coordinates of the data.
  const int crs_var = nc.var("mesh2d_crs");
  EXPECT_EQ(nc.text(crs_var, "grid_mapping_name"), "equidistant_cylindrical");
  double sp = 0.0, lon0 = 0.0, radius = 0.0;
  EXPECT_EQ(nc_get_att_double(nc.id(), crs_var, "standard_parallel", &sp), NC_NOERR);
  EXPECT_EQ(nc_get_att_double(nc.id(), crs_var, "longitude_of_central_meridian", &lon0), NC_NOERR);
  EXPECT_EQ(nc_get_att_double(nc.id(), crs_var, "earth_radius", &radius), NC_NOERR);
  EXPECT_EQ(sp, 24.5);
  EXPECT_EQ(lon0, -77.0);
  EXPECT_EQ(radius, 6378206.4);
  const std::string wkt = nc.text(crs_var, "crs_wkt");
  EXPECT_NE(wkt.find("Equidistant Cylindrical (Spherical)"), std::string::npos) << wkt;
  EXPECT_NE(wkt.find("ELLIPSOID[\"Sphere\",6378206.4,0"), std::string::npos) << wkt;
  EXPECT_EQ(nc.text(crs_var, "proj4"), "+proj=eqc +lat_ts=24.5 +lat_0=0 +lon_0=-77 +x_0=0 +y_0=0 +R=6378206.4 "
                                       "+units=m +no_defs");
  EXPECT_EQ(nc.text(nc.var("mesh2d_node_z"), "coordinates"), "mesh2d_node_lon mesh2d_node_lat");
  EXPECT_EQ(nc.text(nc.var("mesh2d_mask"), "coordinates"), "mesh2d_face_lon mesh2d_face_lat");
  EXPECT_TRUE(nc.has_var("mesh2d_face_lat"));
  const auto lon = nc.doubles("mesh2d_node_lon", nn);
  const auto lat = nc.doubles("mesh2d_node_lat", nn);
  for (std::size_t v = 0; v < nn; v += 11) {
    const Vec2 ll = cpp_inverse(crs.projection, g.grid.xy[v]);
    EXPECT_EQ(lon[v], ll.x);
    EXPECT_EQ(lat[v], ll.y);
  }
}

TEST(Ugrid, TidesOnTheOpenSeaNodes) {
  GeneratedGrid g = archipelago();
  const std::size_t nn = g.grid.xy.size();
  g.forcing.names = {"M2"};
  g.forcing.frequency = {1.405e-4};
  g.forcing.amplitude.assign(1, std::vector<double>(nn, 0.0));
  g.forcing.phase_deg.assign(1, std::vector<double>(nn, 0.0));
  std::size_t open = 0;
  for (std::size_t v = 0; v < nn; ++v)
    if (g.boundary.node_kind[v] == BoundaryKind::OpenSea) {
      g.forcing.amplitude[0][v] = 0.25 + 1e-3 * static_cast<double>(v % 10);
      g.forcing.phase_deg[0][v] = 40.0;
      ++open;
    }
  ASSERT_GT(open, 0u);
  test::TempDir dir;
  const std::string path = (dir / "grid.nc").string();
  output::write_ugrid(path, g, {}, synthetic_quality(g.grid.num_triangles()));
  const Nc nc(path);
  const int amp = nc.var("mesh2d_tide_amplitude_M2");
  EXPECT_EQ(nc.text(amp, "location"), "node");
  EXPECT_EQ(nc.text(amp, "tidal_constituent"), "M2");
  EXPECT_EQ(nc.text(amp, "units"), "m");
  const auto a = nc.doubles("mesh2d_tide_amplitude_M2", nn);
  const auto p = nc.doubles("mesh2d_tide_phase_M2", nn);
  const auto kind = nc.ints("mesh2d_node_boundary_kind", nn);
  for (std::size_t v = 0; v < nn; ++v) {
    EXPECT_EQ(kind[v], static_cast<int>(g.boundary.node_kind[v]));
    if (g.boundary.node_kind[v] == BoundaryKind::OpenSea) {
      EXPECT_EQ(a[v], g.forcing.amplitude[0][v]);
      EXPECT_EQ(p[v], 40.0);
    } else {
      EXPECT_TRUE(std::isnan(a[v])) << "fill value off the open boundary";
    }
  }
}

TEST(Ugrid, DeterministicAndRefusesBadInput) {
  const GeneratedGrid& g = archipelago();
  const auto q = synthetic_quality(g.grid.num_triangles());
  test::TempDir dir;
  output::write_ugrid((dir / "a.nc").string(), g, {}, q);
  output::write_ugrid((dir / "b.nc").string(), g, {}, q);
  EXPECT_EQ(test::read_text_file(dir / "a.nc"), test::read_text_file(dir / "b.nc"));
  EXPECT_THROW(output::write_ugrid((dir / "c.nc").string(), g, {1, 2}, q), std::invalid_argument);
  EXPECT_THROW(output::write_ugrid((dir / "c.nc").string(), g, {}, {1.0}), std::invalid_argument);
  try {
    output::write_ugrid((dir / "missing" / "c.nc").string(), g, {}, q);
    ADD_FAILURE() << "no error for a missing folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("create"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "c.nc"));
}

} // namespace
} // namespace bsgen
