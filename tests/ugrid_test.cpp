// UGRID-1.0 NetCDF output (issue 5 item 4), re-read with the netCDF C API.

#include "bsgen/io/ugrid.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <netcdf.h>

#include "bsgen/examples/example_domains.hpp"
#include "bsgen/geometry/projection.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

const GeneratedGrid& archipelago() {
  static const GeneratedGrid g = [] {
    Options o;
    o.blocks = 20;
    o.refine.n = 5;
    return generate_grid(make_example({"archipelago", 4500.0, 1}), o);
  }();
  return g;
}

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
  io::write_ugrid(path, g, rank, q);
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
  EXPECT_EQ(nc.text(NC_GLOBAL, "source"), "bsgen");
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

  // Values.
  EXPECT_EQ(nc.doubles("mesh2d_node_z", nn), g.grid.depth);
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

  if (std::filesystem::exists("/usr/bin/ncdump")) {
    std::string out;
    EXPECT_EQ(test::run_command("/usr/bin/ncdump -h '" + path + "'", &out), 0) << out;
    EXPECT_NE(out.find("cf_role = \"mesh_topology\""), std::string::npos) << out;
  }
}

TEST(Ugrid, LonLatInputAlsoGetsLonLatAndNoRankWithoutRanks) {
  const GeneratedGrid& g = archipelago();
  CoordinateSystem crs;
  crs.kind = CoordinateKind::Geographic;
  crs.projection.lon0_deg = -77.0;
  crs.projection.lat0_deg = 24.5;
  const std::size_t nn = g.grid.xy.size();
  test::TempDir dir;
  const std::string path = (dir / "grid.nc").string();
  io::write_ugrid(path, g, {}, synthetic_quality(g.grid.num_triangles()), &crs);
  const Nc nc(path);
  EXPECT_FALSE(nc.has_var("mesh2d_rank"));
  EXPECT_EQ(nc.text(nc.var("mesh2d_node_lon"), "standard_name"), "longitude");
  EXPECT_EQ(nc.text(nc.var("mesh2d_node_lat"), "standard_name"), "latitude");
  EXPECT_EQ(nc.text(nc.var("mesh2d_node_lat"), "units"), "degrees_north");
  const auto lon = nc.doubles("mesh2d_node_lon", nn);
  const auto lat = nc.doubles("mesh2d_node_lat", nn);
  for (std::size_t v = 0; v < nn; v += 11) {
    const Vec2 ll = cpp_inverse(crs.projection, g.grid.xy[v]);
    EXPECT_EQ(lon[v], ll.x);
    EXPECT_EQ(lat[v], ll.y);
  }
}

TEST(Ugrid, DeterministicAndRefusesBadInput) {
  const GeneratedGrid& g = archipelago();
  const auto q = synthetic_quality(g.grid.num_triangles());
  test::TempDir dir;
  io::write_ugrid((dir / "a.nc").string(), g, {}, q);
  io::write_ugrid((dir / "b.nc").string(), g, {}, q);
  EXPECT_EQ(test::read_text_file(dir / "a.nc"), test::read_text_file(dir / "b.nc"));
  EXPECT_THROW(io::write_ugrid((dir / "c.nc").string(), g, {1, 2}, q), std::invalid_argument);
  EXPECT_THROW(io::write_ugrid((dir / "c.nc").string(), g, {}, {1.0}), std::invalid_argument);
  try {
    io::write_ugrid((dir / "missing" / "c.nc").string(), g, {}, q);
    ADD_FAILURE() << "no error for a missing folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("create"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "c.nc"));
}

} // namespace
} // namespace bsgen
