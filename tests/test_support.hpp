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

#include "bsgen/geometry/projection.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"
#include "bsgen/mesh/quad_mesh.hpp"
#include "bsgen/pipeline/generate.hpp"

namespace bsgen::test {
/// The whole file as a string ("" when it cannot be read).
std::string read_text_file(const std::filesystem::path& path);
/// Lines of `text` without their newlines; join_lines is the inverse (every line ends with a newline).
std::vector<std::string> split_lines(const std::string& text);
std::string join_lines(const std::vector<std::string>& lines);

/// Positions of the boundary vertices where the boundary kind changes class (e.g. open sea ↔ land; land ↔ island is
/// no change): the fixed corners of simplification and remeshing.
std::vector<Vec2> boundary_feature_points(const OceanMesh& mesh);

/// A structured (nx+1)×(ny+1)-node grid of spacing h, each cell split into two CCW triangles; with `hole`, the cells
/// of the central block [nx/3, 2nx/3)×[ny/3, 2ny/3) are left out (an island). Depth = 10 + x/h. No segments.
OceanMesh grid_mesh(int nx, int ny, double h = 1.0, bool hole = false);

/// A structured mesh like grid_mesh whose cells (i, j) with land(i, j) are left out (land); unused nodes dropped.
OceanMesh cell_mesh(int nx, int ny, double h, const std::function<bool(int, int)>& land);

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
} // namespace bsgen::test
