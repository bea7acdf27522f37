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
OceanMesh read_fort14_file(const std::filesystem::path& path) {
  Diagnostics diag;
  return io::read_fort14(path.string(), diag);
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

CoordinateSystem archipelago_lonlat() {
  CoordinateSystem crs;
  crs.kind = CoordinateKind::Geographic;
  crs.projection.lon0_deg = -77.0;
  crs.projection.lat0_deg = 24.5;
  return crs;
}

BoundarySegment open_segment(std::vector<int> nodes) {
  BoundarySegment open;
  open.source = SegmentSource::OpenList;
  open.kind = BoundaryKind::OpenSea;
  open.nodes = std::move(nodes);
  return open;
}

std::vector<Vec2> rectangle(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

std::vector<Vec2> random_points(const BBox& box, int n, unsigned seed, double grow) {
  std::mt19937_64 rng(seed);
  const Vec2 e = box.size();
  std::uniform_real_distribution<double> ux(box.lo.x - grow * e.x, box.hi.x + grow * e.x);
  std::uniform_real_distribution<double> uy(box.lo.y - grow * e.y, box.hi.y + grow * e.y);
  std::vector<Vec2> pts(n);
  for (auto& p : pts)
    p = {ux(rng), uy(rng)};
  return pts;
}

RingedTriangles::RingedTriangles(std::vector<Vec2> points, std::vector<std::array<int, 3>> triangles)
    : xy(std::move(points)), tris(std::move(triangles)) {
  rings = build_one_rings(static_cast<int>(xy.size()), tris);
}

namespace {
/// The integers at the start of a fort.14 line, up to a "!" comment.
std::vector<long> leading_integers(const std::string& line) {
  std::istringstream in(line.substr(0, line.find('!')));
  std::vector<long> v;
  for (long x; in >> x;)
    v.push_back(x);
  return v;
}
} // namespace

Mini14 read_mini14(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  const auto ne_np = leading_integers(line);
  Mini14 m;
  for (long i = 0; i < ne_np.at(1); ++i)
    std::getline(in, line);
  for (long i = 0; i < ne_np.at(0); ++i) {
    std::getline(in, line);
    const auto v = leading_integers(line);
    m.triangles.push_back(
        {static_cast<int>(v.at(2) - 1), static_cast<int>(v.at(3) - 1), static_cast<int>(v.at(4) - 1)});
  }
  for (auto* segs : {&m.open_segments, &m.land_segments}) {
    std::getline(in, line);
    const long nseg = leading_integers(line).at(0);
    std::getline(in, line); // total nodes
    if (segs == &m.open_segments) m.neta = leading_integers(line).at(0);
    for (long s = 0; s < nseg; ++s) {
      std::getline(in, line);
      const long n = leading_integers(line).at(0);
      segs->emplace_back();
      for (long j = 0; j < n; ++j) {
        std::getline(in, line);
        segs->back().push_back(static_cast<int>(leading_integers(line).at(0) - 1));
      }
    }
  }
  return m;
}

std::string PlainFort15::text() const {
  std::string s;
  const auto line = [&s](const std::string& l) { s += l + "\n"; };
  // A value padded to 33 columns, then its "! NAME" comment.
  const auto row = [&line](const std::string& value, const std::string& name) {
    line(value + std::string(value.size() < 33 ? 33 - value.size() : 1, ' ') + "! " + name);
  };
  const auto count = [&row](std::size_t n, const std::string& name) { row(std::to_string(n), name); };
  const std::string window = "0.0 " + rnday; // from the start to RNDAY, in days
  row(rundes, "RUNDES");
  row(runid, "RUNID");
  row("1", "NFOVER");
  row("0", "NABOUT");
  row(std::to_string(nscreen), "NSCREEN");
  row("0", "IHOT");
  row(std::to_string(ics), "ICS");
  row("0", "IM");
  row(std::to_string(nolibf), "NOLIBF");
  row(std::to_string(nolifa), "NOLIFA");
  row(std::to_string(nolica), "NOLICA");
  row(std::to_string(nolicat), "NOLICAT");
  count(nodal_attributes.size(), "NWP");
  for (const auto& a : nodal_attributes)
    line(a);
  row(std::to_string(ncor), "NCOR");
  row(std::to_string(ntip), "NTIP");
  row("0", "NWS");
  row("1", "NRAMP");
  row("9.81", "G");
  row("0.005", "TAU0");
  row(dtdp, "DTDP");
  row("0.0", "STATIM");
  row("0.0", "REFTIM");
  row(rnday, "RNDAY");
  row(dramp, "DRAMP");
  row("0.35 0.30 0.35", "A00 B00 C00");
  row(h0, "H0 ...");
  row(slam0_sfea0, "SLAM0 SFEA0");
  row(friction.values, friction.name);
  row(eslm, "ESLM");
  row("0.0", "CORI");
  count(tidal_potential.size(), "NTIF");
  for (const auto& c : tidal_potential) {
    row(c.name, "TIPOTAG");
    line(c.values);
  }
  count(boundary_forcing.size(), "NBFR");
  for (const auto& c : boundary_forcing) {
    line(c.name);
    line(c.values);
  }
  for (const auto& [name, rows] : forcing_tables) {
    line(name);
    for (const auto& r : rows)
      line(r);
  }
  row(anginn, "ANGINN");
  row("1 " + window + " 30", "NOUTE TOUTSE TOUTFE NSPOOLE");
  count(elevation_stations.size(), "NSTAE");
  for (const auto& st : elevation_stations)
    row(st.values, st.name);
  row("0 " + window + " 30", "NOUTV TOUTSV TOUTFV NSPOOLV");
  row("0", "NSTAV");
  row(std::to_string(noutge) + " " + window + " 300", "NOUTGE");
  row("0 " + window + " 300", "NOUTGV");
  row("0", "NFREQ");
  if (with_tail) {
    row(window + " 30 0.0", "THAS THAF NHAINC FMV");
    row("0 0 0 0", "NHALE NHALV NHAGE NHAGV");
    row("0 0", "NHSTAR NHSINC");
    row("1 0 1.0E-5 25", "ITITER ISLDIA CONVCR ITMAX");
  }
  return s;
}

void ArchipelagoMeshTest::SetUp() {
  mesh_ = (dir_ / "a.14").string();
  std::string out;
  ASSERT_EQ(run_command(cli_path() + " -q example archipelago -o " + mesh_, &out), 0) << out;
}

io::LoadedMesh load_shared(const std::filesystem::path& path) {
  Diagnostics diag;
  return io::load_mesh(path.string(), {}, diag);
}

} // namespace bsgen::test
