#pragma once
// Shared helpers for the test suite: where the real meshes are, temporary folders, the CLI path.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace bsgen::test {

/// The folder with the shared real meshes: $BSGEN_MESH_DIR, else the CMake setting (default ../shared/meshes).
std::filesystem::path mesh_dir();

/// Path of a shared mesh file, or empty if the folder or file is absent.
std::filesystem::path shared_mesh(const std::string& name);

/// A fresh temporary folder removed when the object dies.
class TempDir {
public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
  std::filesystem::path path_;
};

/// Writes `content` to `path` (for malformed-input tests).
void write_file(const std::filesystem::path& path, const std::string& content);

/// Path of the bsgen CLI built with the tests.
std::string cli_path();

/// Runs a shell command; returns its exit code and captures stdout+stderr in `output`.
int run_command(const std::string& command, std::string* output = nullptr);

} // namespace bsgen::test

/// Skips the current test with a message when the shared mesh `name` is not available.
#define BSGEN_REQUIRE_MESH(var, name)                                                                                  \
  const auto var = ::bsgen::test::shared_mesh(name);                                                                   \
  if (var.empty())                                                                                                     \
  GTEST_SKIP() << "shared mesh " << (name) << " not found in " << ::bsgen::test::mesh_dir() << " (set BSGEN_MESH_DIR)"

#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "bsgen/core/error.hpp"
#include "bsgen/dmo/dmo.hpp"
#include "bsgen/geometry/projection.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"
#include "bsgen/mesh/quad_mesh.hpp"
#include "bsgen/pipeline/generate.hpp"

namespace bsgen::test {
/// `path` read by io::load_mesh with the default options, its warnings dropped (the e2e tests on the shared meshes).
io::LoadedMesh load_shared(const std::filesystem::path& path);

/// The whole file as a string ("" when it cannot be read).
std::string read_text_file(const std::filesystem::path& path);
/// Lines of `text` without their newlines; join_lines is the inverse (every line ends with a newline).
std::vector<std::string> split_lines(const std::string& text);
std::string join_lines(const std::vector<std::string>& lines);

/// Runs `f`; returns the InputError it throws, or fails the test (naming what was `expected`) and returns nothing.
template <class F> std::optional<InputError> input_error_of(F&& f, const std::string& expected) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError (expected " << expected << ")";
  return std::nullopt;
}

/// Runs `f`, which must throw an InputError located at `line` whose what() contains `part`; returns that error for
/// further checks (nothing, after failing the test, when `f` throws none).
template <class F> std::optional<InputError> expect_input_error(F&& f, std::size_t line, const std::string& part) {
  auto e = input_error_of(f, "line " + std::to_string(line) + ": " + part);
  if (e) {
    EXPECT_EQ(e->line(), line) << e->what();
    EXPECT_NE(std::string(e->what()).find(part), std::string::npos) << e->what();
  }
  return e;
}

/// Positions of the boundary vertices where the boundary kind changes class (e.g. open sea ↔ land; land ↔ island is
/// no change): the fixed corners of simplification and remeshing.
std::vector<Vec2> boundary_feature_points(const OceanMesh& mesh);

/// A structured (nx+1)×(ny+1)-node grid of spacing h, each cell split into two CCW triangles; with `hole`, the cells
/// of the central block [nx/3, 2nx/3)×[ny/3, 2ny/3) are left out (an island). Depth = 10 + x/h. No segments.
OceanMesh grid_mesh(int nx, int ny, double h = 1.0, bool hole = false);

/// A structured mesh like grid_mesh whose cells (i, j) with land(i, j) are left out (land); unused nodes dropped.
OceanMesh cell_mesh(int nx, int ny, double h, const std::function<bool(int, int)>& land);

/// A fort.14 as read, its warnings dropped.
OceanMesh read_fort14_file(const std::filesystem::path& path);

/// A fort.14 in metres: read, and projected (CPP, centre `centre` or the domain's) when it looks like lon/lat.
OceanMesh load_metric(const std::string& path, std::optional<CppProjection> centre = std::nullopt);

/// A QuadMesh of nx × ny squares of side `h` with lower-left corner `origin`, all boundary sides Land.
QuadMesh square_quads(Vec2 origin, int nx, int ny, double h = 1.0);

/// The triangles of an n × n vertex lattice (vertex (i, j) is j·n + i), each cell split along the same diagonal
/// (i, j)–(i+1, j+1), CCW: valence 6 inside.
std::vector<std::array<int, 3>> lattice_triangles(int n);

/// One small generated grid for the writers' tests, made once: the "archipelago" example at 4.5 km, 20 blocks of
/// n = 5 (generation is the slow part).
const GeneratedGrid& archipelago_grid();

/// Lon/lat coordinates whose projection centre is (−77°, 24.5°): the system the writers' tests give the archipelago
/// grid.
CoordinateSystem archipelago_lonlat();

/// An open-sea segment from the open-boundary list along `nodes` (not closed).
BoundarySegment open_segment(std::vector<int> nodes);

/// The corners of the rectangle [x0, x1] × [y0, y1], counter-clockwise from (x0, y0).
std::vector<Vec2> rectangle(double x0, double y0, double x1, double y1);

/// `n` points uniform in `box` grown by the fraction `grow` of its size on every side, drawn from an mt19937_64 seeded
/// with `seed`.
std::vector<Vec2> random_points(const BBox& box, int n, unsigned seed, double grow);

/// Triangles with their one-rings (build_one_rings), the inputs of the adapt step's local operations.
struct RingedTriangles {
  std::vector<Vec2> xy;
  std::vector<std::array<int, 3>> tris;
  OneRings rings;
  RingedTriangles(std::vector<Vec2> points, std::vector<std::array<int, 3>> triangles);
};

/// The parts of a fort.14 the reader tests compare with, read by a tiny parser independent of io/fort14.
struct Mini14 {
  std::vector<std::array<int, 3>> triangles;   ///< 0-based nodes
  std::vector<std::vector<int>> open_segments; ///< 0-based nodes
  std::vector<std::vector<int>> land_segments; ///< 0-based nodes
  long neta = -1;                              ///< the NETA line as written
};
Mini14 read_mini14(const std::filesystem::path& path);

/// A hand-written plain ADCIRC fort.15 (no DG controls): one value a line, its "! NAME" comment at column 34. The
/// defaults: spherical (ICS 2), nonlinear with wetting and drying, one nodal attribute, Coriolis and tidal potential
/// with one constituent, two forced constituents with EMO/EFA tables for 3 open nodes, two named elevation stations,
/// output from 0 to RNDAY, and the harmonic-analysis, hot-start and solver lines after NFREQ. A test changes the
/// fields it needs.
struct PlainFort15 {
  /// A name and its line of numbers (a constituent, a station, the friction row).
  struct Entry {
    std::string name, values;
  };
  /// One constituent's EMO/EFA table: its name line, then one "amplitude phase" row per open node.
  struct Table {
    std::string name;
    std::vector<std::string> rows;
  };
  std::string rundes = "test run", runid = "run01";
  int nscreen = 1, ics = 2;
  int nolibf = 1, nolifa = 2, nolica = 1, nolicat = 1;
  std::vector<std::string> nodal_attributes{"mannings_n_at_sea_floor"}; ///< the NWP names
  int ncor = 1, ntip = 1;
  std::string dtdp = "2.0", rnday = "3.5", dramp = "0.5"; ///< rnday also ends the output and analysis windows
  std::string h0 = "0.05 0 0 0.01";                       ///< H0 NODEDRYMIN NODEWETMIN VELMIN
  std::string slam0_sfea0 = "-70.5 40.25";
  Entry friction{"CF", "0.0025"}; ///< the friction row and its comment (CF, TAU, …)
  std::string eslm = "5.0";
  std::vector<Entry> tidal_potential{{"M2", "0.242334 0.000140518902509 0.69 1.0 0.0"}};
  std::vector<Entry> boundary_forcing{{"M2", "0.000140518902509 0.98 12.5"}, {"K1", "0.000072921158358 1.05 -3.0"}};
  std::vector<Table> forcing_tables{{"M2", {"0.5 10.0", "0.6 11.0", "0.7 12.0"}},
                                    {"K1", {"0.1 200.0", "0.2 201.0", "0.3 202.0"}}};
  std::string anginn = "110.0";
  std::vector<Entry> elevation_stations{{"Pier A", "-70.1 40.1"}, {"Buoy B", "-70.2 40.2"}};
  int noutge = 1;
  bool with_tail = true; ///< the lines after NFREQ

  /// The file's text, every line ending in a newline.
  std::string text() const;
};

/// A test with a fresh folder holding the archipelago example as a fort.14 (`mesh_`), made by the CLI.
class ArchipelagoMeshTest : public ::testing::Test {
protected:
  void SetUp() override;
  TempDir dir_;
  std::string mesh_;
};
} // namespace bsgen::test
