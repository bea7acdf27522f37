#include "bsgen/io/vtu_read.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

#include "bsgen/core/error.hpp"

namespace bsgen::io {
namespace {

/// The value of attribute `name` in the tag text `tag` ("" when absent).
std::string attribute(std::string_view tag, std::string_view name) {
  std::string key = " "; // appended, not `" " + std::string(name)`: GCC 12's -Wrestrict false positive
  key += name;
  key += "=\"";
  const std::size_t p = tag.find(key);
  if (p == std::string_view::npos) return {};
  const std::size_t b = p + key.size(), e = tag.find('"', b);
  return e == std::string_view::npos ? std::string{} : std::string(tag.substr(b, e - b));
}

/// The count in attribute `name` of `tag` (0 when absent), as std::stoull reads "0" followed by the value. Built by
/// appending: GCC 12 warns (-Wrestrict, a false positive) on an inlined `"0" + attribute(…)`.
std::size_t count_attribute(std::string_view tag, std::string_view name) {
  std::string text = "0";
  text += attribute(tag, name);
  return std::stoull(text);
}

struct Array {
  std::string name, type, format;
  std::size_t offset = 0;
  int components = 1;
  std::string_view text; ///< ascii content
};

std::size_t type_size(const std::string& t) {
  if (t == "Float64" || t == "Int64" || t == "UInt64") return 8;
  if (t == "Float32" || t == "Int32" || t == "UInt32") return 4;
  if (t == "Int16" || t == "UInt16") return 2;
  if (t == "Int8" || t == "UInt8") return 1;
  return 0;
}

/// The T stored (in the machine's byte order) at `p`, as a double.
template <class T> double stored_value(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return static_cast<double>(v);
}

double value_at(const char* p, const std::string& t) {
  if (t == "Float64") return stored_value<double>(p);
  if (t == "Float32") return stored_value<float>(p);
  if (t == "Int64") return stored_value<std::int64_t>(p);
  if (t == "UInt64") return stored_value<std::uint64_t>(p);
  if (t == "Int32") return stored_value<std::int32_t>(p);
  if (t == "UInt32") return stored_value<std::uint32_t>(p);
  if (t == "Int16") return stored_value<std::int16_t>(p);
  if (t == "UInt16") return stored_value<std::uint16_t>(p);
  if (t == "Int8") return stored_value<std::int8_t>(p);
  return stored_value<std::uint8_t>(p);
}

/// A DataArray with the section of the Piece it is in (Points, Cells, CellData, PointData, FieldData).
struct FoundArray {
  std::string section;
  Array a;
};

/// One .vtu file in memory: the XML part, the raw appended data, and the DataArrays of its Piece.
class VtuFile {
public:
  explicit VtuFile(const std::string& path) : path_(path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "cannot open the file");
    std::ostringstream ss;
    ss << in.rdbuf();
    raw_ = ss.str();
  }
  VtuFile(const VtuFile&) = delete; // xml_ and the arrays' text point into raw_
  VtuFile& operator=(const VtuFile&) = delete;

  /// Finds the appended data, the header size, the Piece's point and cell counts and its DataArrays.
  void scan() {
    const std::size_t app = raw_.find("<AppendedData");
    xml_ = std::string_view(raw_.data(), app == std::string::npos ? raw_.size() : app);
    if (app != std::string::npos) {
      const std::size_t gt = raw_.find('>', app);
      const std::string enc = attribute(std::string_view(raw_).substr(app, gt - app), "encoding");
      if (enc != "raw") throw fail("appended data encoded as '" + enc + "' (only raw is read)");
      data_start_ = raw_.find('_', gt);
      if (data_start_ == std::string::npos) throw fail("appended data without its '_' marker");
      ++data_start_;
    }
    const std::size_t vtkfile = xml_.find("<VTKFile");
    if (vtkfile == std::string_view::npos) throw fail("not a VTK XML file (no VTKFile element)");
    const std::string header_type = attribute(xml_.substr(vtkfile, xml_.find('>', vtkfile) - vtkfile), "header_type");
    hsize_ = header_type == "UInt64" ? 8 : 4;
    const std::size_t piece = xml_.find("<Piece");
    if (piece == std::string_view::npos) throw fail("no Piece element");
    const std::string_view ptag = xml_.substr(piece, xml_.find('>', piece) - piece);
    np_ = count_attribute(ptag, "NumberOfPoints");
    nc_ = count_attribute(ptag, "NumberOfCells");
    collect_arrays(piece);
  }

  std::size_t points() const { return np_; }
  std::size_t cells() const { return nc_; }
  const std::vector<FoundArray>& arrays() const { return arrays_; }

  /// The values of `a` (appended raw or ascii), converted to double.
  std::vector<double> values(const Array& a) const {
    std::vector<double> v;
    if (type_size(a.type) == 0) throw fail("array '" + a.name + "' has the unsupported type '" + a.type + "'");
    if (a.format == "appended") {
      if (data_start_ == std::string::npos) throw fail("array '" + a.name + "' is appended but the file has no data");
      const std::size_t at = data_start_ + a.offset;
      if (at + hsize_ > raw_.size()) throw fail("array '" + a.name + "' runs past the end of the file");
      std::uint64_t bytes = 0;
      std::memcpy(&bytes, raw_.data() + at, hsize_);
      if (at + hsize_ + bytes > raw_.size()) throw fail("array '" + a.name + "' runs past the end of the file");
      const std::size_t ts = type_size(a.type);
      v.reserve(bytes / ts);
      for (std::size_t k = 0; k + ts <= bytes; k += ts)
        v.push_back(value_at(raw_.data() + at + hsize_ + k, a.type));
    } else if (a.format == "ascii") {
      std::istringstream is{std::string(a.text)};
      for (double x; is >> x;)
        v.push_back(x);
    } else {
      throw fail("array '" + a.name + "' has the unsupported format '" + a.format + "'");
    }
    return v;
  }

  InputError fail(const std::string& why) const { return InputError(path_, 0, why); }

private:
  /// Every DataArray from the Piece tag at `piece` on, with the section it is in.
  void collect_arrays(std::size_t piece) {
    std::string section;
    for (std::size_t p = piece; p < xml_.size();) {
      const std::size_t lt = xml_.find('<', p + 1);
      if (lt == std::string_view::npos) break;
      const std::size_t gt = xml_.find('>', lt);
      if (gt == std::string_view::npos) break;
      const std::string_view tag = xml_.substr(lt, gt - lt);
      for (const char* s : {"Points", "Cells", "CellData", "PointData", "FieldData"})
        if (tag.substr(0, std::strlen(s) + 1) == std::string("<") + s) section = s;
      if (tag.substr(0, 10) == "<DataArray") arrays_.push_back({section, data_array(tag, gt)});
      p = gt;
    }
  }

  /// The DataArray whose opening tag is `tag`, ending at `gt`.
  Array data_array(std::string_view tag, std::size_t gt) const {
    Array a;
    a.name = attribute(tag, "Name");
    a.type = attribute(tag, "type");
    a.format = attribute(tag, "format");
    const std::string nc_attr = attribute(tag, "NumberOfComponents");
    a.components = nc_attr.empty() ? 1 : std::stoi(nc_attr);
    if (a.format == "appended") {
      a.offset = count_attribute(tag, "offset");
    } else if (tag.back() != '/') {
      const std::size_t end = xml_.find("</DataArray>", gt);
      a.text = xml_.substr(gt + 1, end - gt - 1);
    }
    return a;
  }

  std::string path_;
  std::string raw_;
  std::string_view xml_;
  std::size_t data_start_ = std::string::npos;
  std::size_t hsize_ = 4;
  std::size_t np_ = 0, nc_ = 0;
  std::vector<FoundArray> arrays_;
};

/// The x, y of the first Points array.
void read_points(const VtuFile& file, const Array& points, VtuGrid& g) {
  const std::size_t np = file.points();
  const std::vector<double> p = file.values(points);
  const int pc = points.components;
  if (pc < 2 || p.size() != np * static_cast<std::size_t>(pc)) throw file.fail("Points has the wrong number of values");
  g.xy.resize(np);
  for (std::size_t i = 0; i < np; ++i)
    g.xy[i] = {p[i * pc], p[i * pc + 1]};
}

/// The triangle cells (VTK type 5 with 3 points) into `g`; returns per cell whether it was kept.
std::vector<std::uint8_t> read_triangles(const VtuFile& file, const Array& conn, const Array& offs, const Array& types,
                                         VtuGrid& g) {
  const std::size_t np = file.points(), nc = file.cells();
  const std::vector<double> c = file.values(conn), o = file.values(offs), t = file.values(types);
  if (o.size() != nc || t.size() != nc) throw file.fail("offsets or types do not match NumberOfCells");
  std::vector<std::uint8_t> keep(nc, 0);
  for (std::size_t k = 0; k < nc; ++k) {
    const std::size_t start = k == 0 ? 0 : static_cast<std::size_t>(o[k - 1]), end = static_cast<std::size_t>(o[k]);
    if (end > c.size() || start > end) throw file.fail("cell " + std::to_string(k) + " runs past the connectivity");
    if (t[k] != 5 || end - start != 3) continue;
    keep[k] = 1;
    std::array<int, 3> tri{};
    for (int j = 0; j < 3; ++j) {
      const double v = c[start + j];
      if (!(v >= 0 && v < static_cast<double>(np)))
        throw file.fail("cell " + std::to_string(k) + " names a point out of range");
      tri[j] = static_cast<int>(v);
    }
    g.triangles.push_back(tri);
  }
  return keep;
}

/// Every one-component CellData array of NumberOfCells values, restricted to the kept cells.
void read_cell_data(const VtuFile& file, const std::vector<std::uint8_t>& keep, VtuGrid& g) {
  const std::size_t nc = file.cells();
  for (const FoundArray& f : file.arrays()) {
    if (f.section != "CellData" || f.a.components != 1) continue;
    const std::vector<double> v = file.values(f.a);
    if (v.size() != nc) continue;
    std::vector<double>& out = g.cell_data[f.a.name];
    for (std::size_t k = 0; k < nc; ++k)
      if (keep[k]) out.push_back(v[k]);
  }
}

} // namespace

VtuGrid read_vtu_grid(const std::string& path) {
  VtuFile file(path);
  file.scan();
  VtuGrid g;
  const Array* points = nullptr;
  const Array *conn = nullptr, *offs = nullptr, *types = nullptr;
  for (const FoundArray& f : file.arrays()) {
    if (f.section == "Points" && !points) points = &f.a;
    if (f.section == "Cells" && f.a.name == "connectivity") conn = &f.a;
    if (f.section == "Cells" && f.a.name == "offsets") offs = &f.a;
    if (f.section == "Cells" && f.a.name == "types") types = &f.a;
  }
  if (!points) throw file.fail("no Points array");
  if (!conn || !offs || !types) throw file.fail("no Cells connectivity, offsets and types");
  read_points(file, *points, g);
  const std::vector<std::uint8_t> keep = read_triangles(file, *conn, *offs, *types, g);
  read_cell_data(file, keep, g);
  return g;
}

} // namespace bsgen::io
