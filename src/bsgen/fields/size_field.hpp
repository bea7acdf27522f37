#pragma once
// Background fields of a mesh on a regular grid: the size field h (mean incident edge length) and the depth field
// (notes §2). Inside the mesh a field is the piecewise linear interpolation of its vertex values; outside it is the
// harmonic extension (harmonic_extension.hpp).

#include <cstdint>
#include <vector>

#include "bsgen/fields/harmonic_extension.hpp"
#include "bsgen/fields/scalar_grid.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen {

struct FieldOptions {
  /// Cap on nx·ny.
  int max_nodes = 1 << 20;
  /// Grid cells per "small" element size: spacing = quantile(vertex h, small_h_quantile) / cells_per_min_h.
  double cells_per_min_h = 1.0;
  double small_h_quantile = 0.05;
  /// Lower bound on nodes per side, so that tiny meshes still get a usable grid.
  int min_nodes_per_side = 16;
  /// Explicit node counts (both > 0) replace the automatic choice (the authors' sizegridSizeX/Y).
  int nx = 0;
  int ny = 0;
  /// Fraction of the bounding-box range added on each side (the authors' 10 %).
  double margin = 0.1;
  HarmonicOptions harmonic;
};

/// Grid geometry for a mesh: its node bounding box enlarged by margin·range on each side, and node counts.
/// Automatic counts: spacing s = quantile_q(vertex h)/cells_per_min_h so that the small elements are resolved; if
/// that needs more than max_nodes nodes, s grows to about the smallest value with nx·ny ≤ max_nodes; each side has at
/// least min_nodes_per_side nodes (which may exceed max_nodes only when max_nodes < min_nodes_per_side²). Finally
/// nx−1 and ny−1 are rounded to multiples of a power of two 2^L (shorter side 16–32·2^L cells; up, or down when up
/// would exceed max_nodes) so that the harmonic extension can use L coarser grids. The spacing is then the box extent
/// divided by nx−1 (ny−1) and is at most s when not rounded down.
/// Throws OptionError for non-positive options, or a mesh without triangles.
ScalarGrid field_grid(const OceanMesh& mesh, const std::vector<double>& vertex_h, const FieldOptions& options);

/// Mean length of the distinct edges incident to each vertex (coordinate units); 0 for a vertex in no triangle.
/// OpenMP parallel, deterministic.
std::vector<double> vertex_mean_edge_length(const OceanMesh& mesh);

/// Sets every node of `grid` inside (or on) a triangle to the barycentric interpolation of `vertex_values` and marks it
/// in `fixed` (resized to the node count; other nodes 0 and untouched). A node shared by triangles takes the last one
/// in triangle order (their values agree up to rounding). Returns the number of fixed nodes.
std::size_t rasterise(const OceanMesh& mesh, const std::vector<double>& vertex_values, ScalarGrid& grid,
                      std::vector<std::uint8_t>& fixed);

/// A field on `grid`'s geometry: rasterise `vertex_values`, then extend harmonically. If no grid node lies in a
/// triangle (a grid coarser than the mesh), the nearest node of each vertex is fixed to that vertex's value instead.
ScalarGrid build_field(const OceanMesh& mesh, const std::vector<double>& vertex_values, const ScalarGrid& geometry,
                       const HarmonicOptions& options = {}, HarmonicResult* report = nullptr);

struct MeshFields {
  ScalarGrid size;  ///< h: mean incident edge length, metres
  ScalarGrid depth; ///< vertex depth, metres (negative on dry land)
};

/// The two fields of build_fields before their harmonic extension: both grids hold the rasterised vertex values where
/// fixed[k] != 0 (the free nodes are 0). harmonic_extension(fields.size, fixed, options.harmonic) and the same for
/// depth complete them bit for bit as build_fields does, in either order and on any thread, so that a caller can run
/// each extension beside other work. Same errors as build_fields.
struct RasterisedFields {
  MeshFields fields;
  std::vector<std::uint8_t> fixed;
};
RasterisedFields rasterise_fields(const OceanMesh& metric_mesh, const FieldOptions& options = {});

/// Size and depth field of a metric mesh on one common grid (field_grid), built concurrently (two OpenMP threads,
/// one per field; the result does not depend on the thread count). Throws OptionError if the mesh is
/// Geographic (project it first) or has no triangles.
MeshFields build_fields(const OceanMesh& metric_mesh, const FieldOptions& options = {});

} // namespace bsgen
