#include "test_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

#include "bsgen/examples/example_domains.hpp"
#include "bsgen/io/fort14.hpp"
#include "bsgen/mesh/mesh_projection.hpp"
#include "bsgen/simplify/collapse_rules.hpp"
#include <sys/wait.h>

namespace bsgen::test {

std::filesystem::path mesh_dir() {
  if (const char* env = std::getenv("BSGEN_MESH_DIR"); env && *env) return env;
  return BSGEN_DEFAULT_MESH_DIR;
}

std::filesystem::path shared_mesh(const std::string& name) {
  auto p = mesh_dir() / name;
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec) ? p : std::filesystem::path{};
}

TempDir::TempDir() {
  std::random_device rd;
  auto base = std::filesystem::temp_directory_path();
  for (;;) {
    path_ = base / ("bsgen-test-" + std::to_string(rd()));
    if (std::filesystem::create_directory(path_)) break;
  }
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

void write_file(const std::filesystem::path& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  out << content;
}

std::string cli_path() { return BSGEN_CLI_PATH; }

int run_command(const std::string& command, std::string* output) {
  std::string full = command + " 2>&1";
  FILE* pipe = popen(full.c_str(), "r");
  if (!pipe) return -1;
  char buf[4096];
  std::string out;
  while (size_t n = fread(buf, 1, sizeof buf, pipe))
    out.append(buf, n);
  int status = pclose(pipe);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

} // namespace bsgen::test

namespace bsgen::test {

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    out.push_back(l);
  return out;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines)
    s += l + "\n";
  return s;
}

std::vector<Vec2> boundary_feature_points(const OceanMesh& m) {
  std::vector<BoundaryKind> in(m.num_nodes(), BoundaryKind::Interior), out(m.num_nodes(), BoundaryKind::Interior);
  for (const auto& e : boundary_edges(m)) {
    out[e.a] = e.kind;
    in[e.b] = e.kind;
  }
  std::vector<Vec2> f;
  for (std::size_t v = 0; v < m.num_nodes(); ++v)
    if (in[v] != BoundaryKind::Interior && !same_boundary_class(in[v], out[v])) f.push_back(m.xy[v]);
  return f;
}

OceanMesh grid_mesh(int nx, int ny, double h, bool hole) {
  return cell_mesh(
      nx, ny, h, [&](int i, int j) { return hole && i >= nx / 3 && i < 2 * nx / 3 && j >= ny / 3 && j < 2 * ny / 3; });
}

OceanMesh cell_mesh(int nx, int ny, double h, const std::function<bool(int, int)>& land) {
  OceanMesh m;
  m.title = "grid";
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      m.xy.push_back({i * h, j * h});
      m.depth.push_back(10.0 + i);
    }
  std::vector<char> used((nx + 1) * (ny + 1), 0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (land(i, j)) continue;
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  // Drop the nodes the hole left unused so the OceanMesh invariants hold.
  for (const auto& t : m.triangles)
    for (int v : t)
      used[v] = 1;
  std::vector<int> index(used.size(), -1);
  OceanMesh c;
  c.title = m.title;
  for (std::size_t v = 0; v < used.size(); ++v)
    if (used[v]) {
      index[v] = static_cast<int>(c.xy.size());
      c.xy.push_back(m.xy[v]);
      c.depth.push_back(m.depth[v]);
    }
  for (auto t : m.triangles)
    c.triangles.push_back({index[t[0]], index[t[1]], index[t[2]]});
  return c;
}

QuadMesh square_quads(Vec2 origin, int nx, int ny, double h) {
  QuadMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      m.xy.push_back(origin + h * Vec2{double(i), double(j)});
  m.depth.assign(m.xy.size(), 10.0);
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      m.quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  for (int q = 0; q < static_cast<int>(m.quads.size()); ++q) {
    const int i = q % nx, j = q / nx;
    const auto& v = m.quads[q];
    if (j == 0) m.boundary.push_back({v[0], v[1], BoundaryKind::Land, q, 0});
    if (i == nx - 1) m.boundary.push_back({v[1], v[2], BoundaryKind::Land, q, 1});
    if (j == ny - 1) m.boundary.push_back({v[2], v[3], BoundaryKind::Land, q, 2});
    if (i == 0) m.boundary.push_back({v[3], v[0], BoundaryKind::Land, q, 3});
  }
  return m;
}
OceanMesh load_metric(const std::string& path, std::optional<CppProjection> centre) {
  Diagnostics diag;
  OceanMesh om = io::read_fort14(path, diag);
  if (looks_geographic(om)) {
    om.crs.kind = CoordinateKind::Geographic;
    om = project_to_metres(om, centre);
  }
  return om;
}

std::vector<std::array<int, 3>> lattice_triangles(int n) {
  std::vector<std::array<int, 3>> t;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n + 1, d = a + n;
      t.push_back({a, b, c});
      t.push_back({a, c, d});
    }
  return t;
}

const GeneratedGrid& archipelago_grid() {
  static const GeneratedGrid g = [] {
    Options o;
    o.blocks = 20;
    o.refine.n = 5;
    return generate_grid(make_example({"archipelago", 4500.0, 1}), o);
  }();
  return g;
}

} // namespace bsgen::test
