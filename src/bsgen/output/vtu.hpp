#pragma once
// VTK XML UnstructuredGrid (.vtu) output for ParaView: a small builder (VtuData) and its writer.
//
// The file uses one appended block in raw binary encoding, little endian, with UInt64 size headers; connectivity and
// offsets are Int64, cell types UInt8. Each array is preceded by its byte count (UInt64) as VTK expects. The raw
// encoding stays (scripts/check_topology and other audit tools read it directly); the block is laid out so that
// meshio 5's raw-data conversion, which re-finds arrays by their offset text, matches every array (write_vtu).
// FieldData holds `bsgen_version` ("bsgen X.Y.Z" as NUL-terminated UInt8 bytes); one-component arrays are written
// without NumberOfComponents (VTK's default 1), so readers return them as scalars.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "bsgen/geometry/vec2.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen::output {

/// VTK cell type codes used here.
enum class VtkCell : std::uint8_t { Line = 3, Triangle = 5, Polygon = 7, Quad = 9 };

/// One named data array attached to points or cells; exactly one of the value vectors is used.
struct VtuArray {
  enum class Type { Float64, Int32 };
  std::string name;
  Type type = Type::Float64;
  int components = 1;            ///< 1 (scalar) or 3 (vector)
  std::vector<double> f64;       ///< Float64 values, `components` per entry
  std::vector<std::int32_t> i32; ///< Int32 values
  std::size_t size() const { return type == Type::Float64 ? f64.size() : i32.size(); }
};

/// A grid to write: points (x, y, z), cells in CSR form, point and cell data.
struct VtuData {
  std::vector<Vec2> points;
  std::vector<double> z;                  ///< empty: all 0; else one per point
  std::vector<std::int64_t> connectivity; ///< point indices of all cells, concatenated
  std::vector<std::int64_t> offsets;      ///< end of each cell in `connectivity` (VTK convention)
  std::vector<std::uint8_t> types;        ///< VTK cell type per cell
  std::vector<VtuArray> point_data;
  std::vector<VtuArray> cell_data;
  /// Written as an XML comment after the VTKFile tag when not empty (e.g. what the codes of an array mean).
  std::string comment;

  std::size_t num_cells() const { return offsets.size(); }
  /// Appends a cell; its type follows from its size (2 line, 3 triangle, 4 quad, more polygon).
  /// Throws std::invalid_argument for fewer than 2 points.
  void add_cell(const std::vector<int>& nodes);
  void add_cell(const std::vector<int>& nodes, VtkCell type);

  void add_point_scalars(std::string name, std::vector<double> values);
  void add_point_ints(std::string name, std::vector<std::int32_t> values);
  void add_point_vectors(std::string name, const std::vector<std::array<double, 3>>& values);
  void add_cell_scalars(std::string name, std::vector<double> values);
  void add_cell_ints(std::string name, std::vector<std::int32_t> values);
  void add_cell_vectors(std::string name, const std::vector<std::array<double, 3>>& values);
};

/// Writes `data` as a .vtu file through AtomicFile.
/// Throws std::invalid_argument when sizes disagree (z, offsets/types/connectivity, a data array's length ≠
/// components × points or cells, components not 1 or 3), offsets decrease, or a cell names a missing point;
/// std::runtime_error on I/O failure. Non-finite values are written as they are (VTK reads them).
void write_vtu(const std::string& path, const VtuData& data);

/// The mesh for ParaView: points at z = 0, triangles followed by one line cell per boundary edge (boundary_edges).
/// Point data "depth"; cell data "boundary_kind" (Int32 BoundaryKind value: 0 for triangles), "segment" (index into
/// mesh.segments or −1) and "loop" (boundary loop, −1 for triangles).
/// Precondition: the OceanMesh invariants hold.
VtuData vtu_from_mesh(const OceanMesh& mesh);

} // namespace bsgen::output
