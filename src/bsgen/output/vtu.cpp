#include "bsgen/output/vtu.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "bsgen/core/version.hpp"
#include "bsgen/io/atomic_file.hpp"
#include "bsgen/io/boundary_codes.hpp"

namespace bsgen::output {

// The readers and format primitives of io/ (fort.14/15/17, atomic files, boundary codes).
using namespace bsgen::io;

namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
    case '&': out += "&amp;"; break;
    case '<': out += "&lt;"; break;
    case '>': out += "&gt;"; break;
    case '"': out += "&quot;"; break;
    case '\'': out += "&apos;"; break;
    default: out += c;
    }
  }
  return out;
}

// The appended block and the XML that points into it, built together so offsets always agree. The arrays are not
// copied into one block: each is written straight from its vector (the block of a 500k-triangle grid is 40 MB).
class Appended {
public:
  template <class T> std::uint64_t add(const T* v, std::size_t n) {
    const std::uint64_t offset = size_;
    pieces_.push_back({reinterpret_cast<const char*>(v), n * sizeof(T), sizeof(T)});
    size_ += sizeof(std::uint64_t) + n * sizeof(T);
    return offset;
  }
  /// Each array as its byte count (UInt64) and its values, little-endian whatever the host.
  void write_to(AtomicFile& file) const {
    std::string swapped;
    for (const Piece& p : pieces_) {
      const std::uint64_t size = p.bytes;
      file.write(little_endian(reinterpret_cast<const char*>(&size), sizeof(size), sizeof(size), swapped));
      file.write(little_endian(p.data, p.bytes, p.element, swapped));
    }
  }

private:
  struct Piece {
    const char* data;
    std::size_t bytes, element;
  };
  static std::string_view little_endian(const char* data, std::size_t bytes, std::size_t element, std::string& buffer) {
    if constexpr (std::endian::native == std::endian::little) {
      return {data, bytes};
    } else {
      buffer.assign(data, bytes);
      for (std::size_t i = 0; element > 1 && i < bytes; i += element)
        std::reverse(buffer.begin() + static_cast<std::ptrdiff_t>(i),
                     buffer.begin() + static_cast<std::ptrdiff_t>(i + element));
      return buffer;
    }
  }
  std::vector<Piece> pieces_;
  std::uint64_t size_ = 0;
};

void check_array(const VtuArray& a, std::size_t count, const char* where) {
  if (a.components != 1 && a.components != 3)
    throw std::invalid_argument("write_vtu: array '" + a.name + "' must have 1 or 3 components");
  if (a.size() != count * static_cast<std::size_t>(a.components))
    throw std::invalid_argument("write_vtu: " + std::string(where) + " array '" + a.name + "' has " +
                                std::to_string(a.size()) + " values, expected " +
                                std::to_string(count * static_cast<std::size_t>(a.components)));
}

void data_array_xml(std::string& xml, Appended& app, const VtuArray& a) {
  std::uint64_t off;
  const char* type;
  if (a.type == VtuArray::Type::Float64) {
    off = app.add(a.f64.data(), a.f64.size());
    type = "Float64";
  } else {
    off = app.add(a.i32.data(), a.i32.size());
    type = "Int32";
  }
  // One-component arrays leave NumberOfComponents at VTK's default of 1: readers (meshio) then return them as 1-D
  // scalars instead of n × 1 columns.
  const std::string components =
      a.components == 1 ? std::string() : " NumberOfComponents=\"" + std::to_string(a.components) + "\"";
  xml += "        <DataArray type=\"" + std::string(type) + "\" Name=\"" + xml_escape(a.name) + "\"" + components +
         " format=\"appended\" offset=\"" + std::to_string(off) + "\"/>\n";
}

/// The FieldData block's one array: "bsgen <version>" as NUL-terminated bytes, NUL-padded to a length that is not a
/// multiple of 4 (see write_vtu's layout note).
std::string version_bytes() {
  std::string v = "bsgen " + std::string(version());
  v.push_back('\0');
  if (v.size() % 4 == 0) v.push_back('\0');
  return v;
}

VtuArray make_array(std::string name, VtuArray::Type type, int components) {
  VtuArray a;
  a.name = std::move(name);
  a.type = type;
  a.components = components;
  return a;
}

std::vector<double> flatten(const std::vector<std::array<double, 3>>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const auto& e : v)
    out.insert(out.end(), e.begin(), e.end());
  return out;
}

/// Text safe inside an XML comment ("--" is not allowed there).
std::string xml_comment(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '-' && !out.empty() && out.back() == '-') out += ' ';
    out += c;
  }
  if (!out.empty() && out.back() == '-') out += ' ';
  return out;
}

} // namespace

void VtuData::add_cell(const std::vector<int>& nodes) {
  const std::size_t n = nodes.size();
  add_cell(nodes, n == 2 ? VtkCell::Line : n == 3 ? VtkCell::Triangle : n == 4 ? VtkCell::Quad : VtkCell::Polygon);
}

void VtuData::add_cell(const std::vector<int>& nodes, VtkCell type) {
  if (nodes.size() < 2) throw std::invalid_argument("VtuData::add_cell: a cell needs at least 2 points");
  connectivity.insert(connectivity.end(), nodes.begin(), nodes.end());
  offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
  types.push_back(static_cast<std::uint8_t>(type));
}

namespace {

/// A Float64 array of `comps` components per tuple.
VtuArray f64_array(std::string name, int comps, std::vector<double> values) {
  auto a = make_array(std::move(name), VtuArray::Type::Float64, comps);
  a.f64 = std::move(values);
  return a;
}

/// An Int32 array of one component.
VtuArray i32_array(std::string name, std::vector<std::int32_t> values) {
  auto a = make_array(std::move(name), VtuArray::Type::Int32, 1);
  a.i32 = std::move(values);
  return a;
}

} // namespace

void VtuData::add_point_scalars(std::string name, std::vector<double> values) {
  point_data.push_back(f64_array(std::move(name), 1, std::move(values)));
}
void VtuData::add_point_ints(std::string name, std::vector<std::int32_t> values) {
  point_data.push_back(i32_array(std::move(name), std::move(values)));
}
void VtuData::add_point_vectors(std::string name, const std::vector<std::array<double, 3>>& values) {
  point_data.push_back(f64_array(std::move(name), 3, flatten(values)));
}
void VtuData::add_cell_scalars(std::string name, std::vector<double> values) {
  cell_data.push_back(f64_array(std::move(name), 1, std::move(values)));
}
void VtuData::add_cell_ints(std::string name, std::vector<std::int32_t> values) {
  cell_data.push_back(i32_array(std::move(name), std::move(values)));
}
void VtuData::add_cell_vectors(std::string name, const std::vector<std::array<double, 3>>& values) {
  cell_data.push_back(f64_array(std::move(name), 3, flatten(values)));
}

void write_vtu(const std::string& path, const VtuData& d) {
  const std::size_t np = d.points.size();
  const std::size_t nc = d.offsets.size();
  if (!d.z.empty() && d.z.size() != np) throw std::invalid_argument("write_vtu: z must be empty or one per point");
  if (d.types.size() != nc) throw std::invalid_argument("write_vtu: one cell type per cell required");
  std::int64_t prev = 0;
  for (std::int64_t o : d.offsets) {
    if (o < prev) throw std::invalid_argument("write_vtu: cell offsets must not decrease");
    prev = o;
  }
  if (static_cast<std::size_t>(prev) != d.connectivity.size())
    throw std::invalid_argument("write_vtu: the last offset must equal the connectivity size");
  for (std::int64_t v : d.connectivity)
    if (v < 0 || static_cast<std::size_t>(v) >= np)
      throw std::invalid_argument("write_vtu: cell point index " + std::to_string(v) + " out of range");
  for (const auto& a : d.point_data)
    check_array(a, np, "point");
  for (const auto& a : d.cell_data)
    check_array(a, nc, "cell");

  // Layout of the raw appended block, in this order: the FieldData version bytes (8 + L bytes with L mod 4 ≠ 0), the
  // point data, the cell data, the points, connectivity and offsets (each 8 + a multiple of 4 bytes: Float64, Int32
  // and Int64 values), and last the UInt8 cell types (any length). So every raw offset after the first is ≡ L (mod 4),
  // never a multiple of 4. meshio 5 reads raw appended data by rewriting it as base64 block by block: for the block
  // at raw offset i it takes the first DataArray whose offset attribute reads i and sets that attribute to the
  // block's base64 position, which is always a multiple of 4 (base64 writes whole 4-character groups). A rewritten
  // offset therefore never equals a raw one still to come, whatever the array sizes, and every block is matched to
  // its own array (with all offsets multiples of 8 a rewritten position equalled a later raw offset, and meshio
  // assigned that block to the wrong array).
  const std::string version_data = version_bytes();
  Appended app;
  std::string xml;
  xml += "<?xml version=\"1.0\"?>\n";
  xml += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  if (!d.comment.empty()) xml += "  <!-- " + xml_comment(d.comment) + " -->\n";
  xml += "  <UnstructuredGrid>\n";
  xml += "    <FieldData>\n";
  xml += "      <DataArray type=\"UInt8\" Name=\"bsgen_version\" NumberOfTuples=\"" +
         std::to_string(version_data.size()) + "\" format=\"appended\" offset=\"" +
         std::to_string(app.add(version_data.data(), version_data.size())) + "\"/>\n";
  xml += "    </FieldData>\n";
  xml += "    <Piece NumberOfPoints=\"" + std::to_string(np) + "\" NumberOfCells=\"" + std::to_string(nc) + "\">\n";
  xml += "      <PointData>\n";
  for (const auto& a : d.point_data)
    data_array_xml(xml, app, a);
  xml += "      </PointData>\n      <CellData>\n";
  for (const auto& a : d.cell_data)
    data_array_xml(xml, app, a);
  xml += "      </CellData>\n      <Points>\n";
  std::vector<double> xyz(3 * np);
  for (std::size_t i = 0; i < np; ++i) {
    xyz[3 * i] = d.points[i].x;
    xyz[3 * i + 1] = d.points[i].y;
    xyz[3 * i + 2] = d.z.empty() ? 0.0 : d.z[i];
  }
  xml += "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"appended\" offset=\"" +
         std::to_string(app.add(xyz.data(), xyz.size())) + "\"/>\n";
  xml += "      </Points>\n      <Cells>\n";
  xml += "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"appended\" offset=\"" +
         std::to_string(app.add(d.connectivity.data(), d.connectivity.size())) + "\"/>\n";
  xml += "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"appended\" offset=\"" +
         std::to_string(app.add(d.offsets.data(), d.offsets.size())) + "\"/>\n";
  xml += "        <DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" offset=\"" +
         std::to_string(app.add(d.types.data(), d.types.size())) + "\"/>\n";
  xml += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";

  AtomicFile file(path);
  file.write(xml);
  app.write_to(file);
  file.write("\n  </AppendedData>\n</VTKFile>\n");
  file.commit();
}

VtuData vtu_from_mesh(const OceanMesh& mesh) {
  VtuData d;
  d.points = mesh.xy;
  const auto edges = boundary_edges(mesh);
  const std::size_t nt = mesh.triangles.size();
  const std::size_t nc = nt + edges.size();
  d.connectivity.reserve(3 * nt + 2 * edges.size());
  d.offsets.reserve(nc);
  d.types.reserve(nc);
  for (const auto& t : mesh.triangles)
    d.add_cell({t[0], t[1], t[2]}, VtkCell::Triangle);
  std::vector<std::int32_t> kind(nc, 0), segment(nc, -1), loop(nc, -1);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    d.add_cell({edges[i].a, edges[i].b}, VtkCell::Line);
    kind[nt + i] = static_cast<std::int32_t>(edges[i].kind);
    segment[nt + i] = edges[i].segment;
    loop[nt + i] = edges[i].loop;
  }
  d.add_point_scalars("depth", mesh.depth);
  d.add_cell_ints("boundary_kind", std::move(kind));
  d.add_cell_ints("segment", std::move(segment));
  d.add_cell_ints("loop", std::move(loop));
  d.comment = "bsgen " + std::string(version()) + "; boundary_kind: " + boundary_kind_legend();
  return d;
}

} // namespace bsgen::output
