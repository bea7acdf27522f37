// Tests of the VTK XML .vtu writer: the XML header and the raw appended block are parsed back here, byte by byte.

#include <cstring>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "bsgen/core/version.hpp"
#include "bsgen/output/vtu.hpp"
#include "test_support.hpp"

using namespace bsgen;
using bsgen::output::VtuData;

namespace {

struct ArrayInfo {
  std::string type;
  int components = 1;
  std::uint64_t offset = 0;
};

// A minimal reader for exactly what write_vtu produces.
struct ParsedVtu {
  std::string xml;                         // everything before the appended block
  std::string block;                       // bytes after '_' up to the closing tags
  std::string tail;                        // what follows the block
  std::map<std::string, ArrayInfo> arrays; // by Name as written (XML-escaped)
  std::vector<std::string> order;          // names in document order
  long long points = -1, cells = -1;

  template <class T> std::vector<T> values(const std::string& name) const {
    const ArrayInfo& a = arrays.at(name);
    std::uint64_t bytes = 0;
    EXPECT_LE(a.offset + 8, block.size());
    std::memcpy(&bytes, block.data() + a.offset, 8);
    EXPECT_EQ(bytes % sizeof(T), 0u);
    EXPECT_LE(a.offset + 8 + bytes, block.size());
    std::vector<T> v(bytes / sizeof(T));
    if (bytes) std::memcpy(v.data(), block.data() + a.offset + 8, bytes);
    return v;
  }
};

ParsedVtu parse(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string all = ss.str();
  ParsedVtu p;
  const std::string marker = "<AppendedData encoding=\"raw\">\n   _";
  const auto at = all.find(marker);
  EXPECT_NE(at, std::string::npos);
  p.xml = all.substr(0, at);
  const std::string end = "\n  </AppendedData>\n</VTKFile>\n";
  EXPECT_GE(all.size(), at + marker.size() + end.size());
  p.block = all.substr(at + marker.size(), all.size() - at - marker.size() - end.size());
  p.tail = all.substr(all.size() - end.size());
  const std::regex array_re(R"re(<DataArray type="(\w+)" Name="([^"]+)"(?: NumberOfComponents="(\d+)")?)re"
                            R"re((?: NumberOfTuples="\d+")? format="appended" offset="(\d+)"/>)re");
  for (auto it = std::sregex_iterator(p.xml.begin(), p.xml.end(), array_re); it != std::sregex_iterator(); ++it) {
    ArrayInfo a;
    a.type = (*it)[1];
    a.components = (*it)[3].matched ? std::stoi((*it)[3]) : 1;
    a.offset = std::stoull((*it)[4]);
    p.arrays[(*it)[2]] = a;
    p.order.push_back((*it)[2]);
  }
  std::smatch m;
  if (std::regex_search(p.xml, m, std::regex(R"re(NumberOfPoints="(\d+)" NumberOfCells="(\d+)")re"))) {
    p.points = std::stoll(m[1]);
    p.cells = std::stoll(m[2]);
  }
  return p;
}

} // namespace

TEST(VtuWrite, HeaderAndAppendedBlockAreExact) {
  VtuData d;
  d.points = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 2}};
  d.z = {0, 0, 0, 0, -1.5};
  d.add_cell({0, 1, 2});       // triangle
  d.add_cell({0, 1, 2, 3});    // quad
  d.add_cell({3, 0});          // line
  d.add_cell({0, 1, 2, 4, 3}); // polygon
  d.add_point_scalars("depth & <h>", {1, 2, 3, 4, 5});
  d.add_point_ints("id", {10, 11, 12, 13, -14});
  d.add_point_vectors("velocity", {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {0, 0, 0}, {-1, -2, -3}});
  d.add_cell_ints("boundary_kind", {0, 0, 2, 0});
  d.add_cell_scalars("quality", {0.5, 0.25, 0.0, 1.0});
  test::TempDir dir;
  output::write_vtu((dir / "g.vtu").string(), d);
  const ParsedVtu p = parse(dir / "g.vtu");

  EXPECT_EQ(p.xml.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
                        "byte_order=\"LittleEndian\" header_type=\"UInt64\">",
                        0),
            0u);
  EXPECT_EQ(p.tail, "\n  </AppendedData>\n</VTKFile>\n");
  EXPECT_EQ(p.points, 5);
  EXPECT_EQ(p.cells, 4);
  ASSERT_EQ(p.order.size(), 10u);
  EXPECT_EQ(p.order.front(), "bsgen_version"); // FieldData comes first
  const auto version = p.values<std::uint8_t>("bsgen_version");
  EXPECT_EQ(std::string(version.begin(), version.end()).substr(0, 6 + bsgen::version().size()),
            "bsgen " + std::string(bsgen::version()));
  EXPECT_EQ(version.back(), 0);
  // One-component arrays are scalars: no NumberOfComponents, so readers return 1-D arrays.
  EXPECT_EQ(p.xml.find("Name=\"id\" NumberOfComponents"), std::string::npos);
  EXPECT_NE(p.xml.find("Name=\"velocity\" NumberOfComponents=\"3\""), std::string::npos);
  EXPECT_NE(p.xml.find("Name=\"depth &amp; &lt;h&gt;\""), std::string::npos);
  EXPECT_LT(p.xml.find("<PointData>"), p.xml.find("Name=\"id\""));
  EXPECT_LT(p.xml.find("<CellData>"), p.xml.find("Name=\"quality\""));

  // Blocks are contiguous in document order: offset(k+1) = offset(k) + 8 + bytes(k), the last one ends the block.
  std::uint64_t expect_offset = 0;
  for (const auto& name : p.order) {
    const ArrayInfo& a = p.arrays.at(name);
    EXPECT_EQ(a.offset, expect_offset) << name;
    std::uint64_t bytes = 0;
    std::memcpy(&bytes, p.block.data() + a.offset, 8);
    expect_offset = a.offset + 8 + bytes;
  }
  EXPECT_EQ(expect_offset, p.block.size());

  EXPECT_EQ(p.arrays.at("depth &amp; &lt;h&gt;").type, "Float64");
  EXPECT_EQ(p.values<double>("depth &amp; &lt;h&gt;"), (std::vector<double>{1, 2, 3, 4, 5}));
  EXPECT_EQ(p.arrays.at("id").type, "Int32");
  EXPECT_EQ(p.values<std::int32_t>("id"), (std::vector<std::int32_t>{10, 11, 12, 13, -14}));
  EXPECT_EQ(p.arrays.at("velocity").components, 3);
  EXPECT_EQ(p.values<double>("velocity").size(), 15u);
  EXPECT_EQ(p.values<double>("velocity")[14], -3.0);
  EXPECT_EQ(p.values<std::int32_t>("boundary_kind"), (std::vector<std::int32_t>{0, 0, 2, 0}));
  EXPECT_EQ(p.values<double>("quality"), (std::vector<double>{0.5, 0.25, 0.0, 1.0}));
  EXPECT_EQ(p.arrays.at("Points").components, 3);
  EXPECT_EQ(p.values<double>("Points"), (std::vector<double>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 2, -1.5}));
  EXPECT_EQ(p.arrays.at("connectivity").type, "Int64");
  EXPECT_EQ(p.values<std::int64_t>("connectivity"),
            (std::vector<std::int64_t>{0, 1, 2, 0, 1, 2, 3, 3, 0, 0, 1, 2, 4, 3}));
  EXPECT_EQ(p.values<std::int64_t>("offsets"), (std::vector<std::int64_t>{3, 7, 9, 14}));
  EXPECT_EQ(p.arrays.at("types").type, "UInt8");
  EXPECT_EQ(p.values<std::uint8_t>("types"), (std::vector<std::uint8_t>{5, 9, 3, 7}));
}

namespace {

/// meshio 5's conversion of raw appended data, replayed on the offsets of a written file: it walks the raw blocks in
/// order and gives the block at raw offset i to the first DataArray (document order) whose offset attribute reads
/// i, then sets that attribute to the block's position in its base64 text. Returns, per block in order, the name of
/// the array it went to.
std::vector<std::string> meshio_assignment(const ParsedVtu& p) {
  std::vector<std::pair<std::string, std::string>> attr; // document order: name, current offset text
  for (const auto& name : p.order)
    attr.emplace_back(name, std::to_string(p.arrays.at(name).offset));
  std::vector<std::string> got;
  std::uint64_t i = 0, base64 = 0;
  while (i < p.block.size()) {
    std::string who;
    for (auto& [name, off] : attr)
      if (off == std::to_string(i)) {
        who = name;
        off = std::to_string(base64);
        break;
      }
    got.push_back(who);
    std::uint64_t bytes = 0;
    std::memcpy(&bytes, p.block.data() + i, 8);
    base64 += 4 * ((8 + bytes + 2) / 3);
    i += 8 + bytes;
  }
  return got;
}

} // namespace

TEST(VtuWrite, MeshioMatchesEveryBlockToItsArrayWhateverTheSizes) {
  // The grid of the README's archipelago example (19982 points, 38400 cells) made meshio give the on_skeleton block
  // to another array; random sizes and array mixes, and that case, must all match.
  test::TempDir dir;
  std::uint64_t state = 12345;
  const auto next = [&state](std::uint64_t n) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return (state >> 33) % n;
  };
  for (int run = 0; run < 300; ++run) {
    const std::size_t np = run == 0 ? 19982 : 3 + next(3000), nc = run == 0 ? 38400 : 1 + next(6000);
    VtuData d;
    d.points.resize(np);
    for (std::size_t c = 0; c < nc; ++c)
      d.add_cell({static_cast<int>(c % np), static_cast<int>((c + 1) % np), static_cast<int>((c + 2) % np)});
    const int arrays = run == 0 ? 6 : 1 + static_cast<int>(next(8));
    for (int a = 0; a < arrays; ++a) {
      const bool point = run == 0 ? a < 3 : next(2) == 0;
      const std::string name = "a" + std::to_string(a);
      switch (run == 0 ? (a % 3 == 2 ? 1 : 0) : next(3)) {
      case 0:
        point ? d.add_point_scalars(name, std::vector<double>(np)) : d.add_cell_scalars(name, std::vector<double>(nc));
        break;
      case 1:
        point ? d.add_point_ints(name, std::vector<std::int32_t>(np))
              : d.add_cell_ints(name, std::vector<std::int32_t>(nc));
        break;
      default:
        point ? d.add_point_vectors(name, std::vector<std::array<double, 3>>(np))
              : d.add_cell_vectors(name, std::vector<std::array<double, 3>>(nc));
      }
    }
    const std::string path = (dir / "r.vtu").string();
    output::write_vtu(path, d);
    const ParsedVtu p = parse(path);
    ASSERT_EQ(meshio_assignment(p), p.order) << "run " << run << ": " << np << " points, " << nc << " cells";
    // The reason: after the first block every raw offset is ≢ 0 (mod 4); base64 positions are ≡ 0.
    for (std::size_t k = 1; k < p.order.size(); ++k)
      ASSERT_NE(p.arrays.at(p.order[k]).offset % 4, 0u) << p.order[k];
  }
}

TEST(VtuWrite, RejectsInconsistentData) {
  test::TempDir dir;
  const auto path = (dir / "bad.vtu").string();
  VtuData d;
  d.points = {{0, 0}, {1, 0}, {0, 1}};
  d.add_cell({0, 1, 2});
  VtuData bad = d;
  bad.add_point_scalars("short", {1, 2});
  EXPECT_THROW(output::write_vtu(path, bad), std::invalid_argument);
  bad = d;
  bad.add_cell_ints("long", {1, 2});
  EXPECT_THROW(output::write_vtu(path, bad), std::invalid_argument);
  bad = d;
  bad.connectivity[1] = 3;
  EXPECT_THROW(output::write_vtu(path, bad), std::invalid_argument);
  bad = d;
  bad.z = {1.0};
  EXPECT_THROW(output::write_vtu(path, bad), std::invalid_argument);
  bad = d;
  bad.types.push_back(5);
  EXPECT_THROW(output::write_vtu(path, bad), std::invalid_argument);
  bad = d;
  bad.offsets[0] = 2;
  EXPECT_THROW(output::write_vtu(path, bad), std::invalid_argument);
  EXPECT_THROW(d.add_cell({1}), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(path));
  // An empty grid is still a valid file.
  output::write_vtu(path, VtuData{});
  const ParsedVtu p = parse(path);
  EXPECT_EQ(p.points, 0);
  EXPECT_EQ(p.values<double>("Points").size(), 0u);
}

TEST(VtuWrite, FromMeshShowsBoundaryKinds) {
  // Unit square, two triangles; the bottom edge is open sea, the rest is unlisted (Land on the outer loop).
  OceanMesh m;
  m.xy = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.depth = {5, 6, 7, 8};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.segments.push_back(test::open_segment({0, 1}));
  const VtuData d = output::vtu_from_mesh(m);
  ASSERT_EQ(d.num_cells(), 6u);
  EXPECT_EQ(d.types, (std::vector<std::uint8_t>{5, 5, 3, 3, 3, 3}));
  test::TempDir dir;
  output::write_vtu((dir / "m.vtu").string(), d);
  const ParsedVtu p = parse(dir / "m.vtu");
  EXPECT_EQ(p.values<double>("depth"), m.depth);
  const auto kind = p.values<std::int32_t>("boundary_kind");
  const auto seg = p.values<std::int32_t>("segment");
  const auto conn = p.values<std::int64_t>("connectivity");
  ASSERT_EQ(kind.size(), 6u);
  EXPECT_EQ(kind[0], 0);
  EXPECT_EQ(kind[1], 0);
  int open_edges = 0, land_edges = 0;
  for (int c = 2; c < 6; ++c) {
    const auto a = conn[6 + 2 * (c - 2)], b = conn[6 + 2 * (c - 2) + 1];
    if (kind[c] == static_cast<int>(BoundaryKind::OpenSea)) {
      ++open_edges;
      EXPECT_EQ(a, 0);
      EXPECT_EQ(b, 1);
      EXPECT_EQ(seg[c], 0);
    } else {
      EXPECT_EQ(kind[c], static_cast<int>(BoundaryKind::Land));
      EXPECT_EQ(seg[c], -1);
      ++land_edges;
    }
  }
  EXPECT_EQ(open_edges, 1);
  EXPECT_EQ(land_edges, 3);
  EXPECT_EQ(p.values<std::int32_t>("loop"), (std::vector<std::int32_t>{-1, -1, 0, 0, 0, 0}));
}
