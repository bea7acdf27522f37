#pragma once
// The ADCIRC output's checks, shared by its unit tests and its end-to-end tests on the shared meshes.

#include <cstddef>
#include <map>
#include <utility>

#include <gtest/gtest.h>

#include "bsgen/io/fort14.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/output/adcirc_output.hpp"
#include "bsgen/pipeline/generate.hpp"

namespace bsgen::test {

/// The number of active triangles of `g`.
inline std::size_t active_count(const GeneratedGrid& g) {
  std::size_t n = 0;
  for (auto a : g.adapt.active)
    n += a ? 1 : 0;
  return n;
}

/// Every boundary edge of `m` is spanned by exactly one segment (consecutive nodes, plus last → first if closed), and
/// every segment edge is a boundary edge in the domain-on-the-left direction.
inline void expect_segments_cover_boundary(const OceanMesh& m) {
  std::map<std::pair<int, int>, int> count;
  for (const auto& e : boundary_edges(m))
    count[{e.a, e.b}] = 0;
  for (const auto& s : m.segments) {
    ASSERT_GE(s.nodes.size(), 2u);
    const std::size_t k = s.closed ? s.nodes.size() : s.nodes.size() - 1;
    for (std::size_t i = 0; i < k; ++i) {
      auto it = count.find({s.nodes[i], s.nodes[(i + 1) % s.nodes.size()]});
      ASSERT_NE(it, count.end()) << "segment edge " << s.nodes[i] << "-" << s.nodes[(i + 1) % s.nodes.size()]
                                 << " is no boundary edge with the domain on its left";
      ++it->second;
    }
  }
  for (const auto& [e, c] : count)
    EXPECT_EQ(c, 1) << "boundary edge " << e.first << "-" << e.second;
}

/// Open segments first, then land; codes as documented.
inline void expect_adcirc_order(const OceanMesh& m) {
  bool land_seen = false;
  for (const auto& s : m.segments) {
    if (s.source == SegmentSource::OpenList) {
      EXPECT_FALSE(land_seen) << "open segment after a land segment";
      EXPECT_EQ(s.kind, BoundaryKind::OpenSea);
      EXPECT_EQ(s.code, 0);
    } else {
      ASSERT_EQ(s.source, SegmentSource::LandList);
      land_seen = true;
      const int expected = s.kind == BoundaryKind::Island      ? 1
                           : s.kind == BoundaryKind::River     ? output::kRiverIbtype
                           : s.kind == BoundaryKind::Radiation ? 30
                                                               : 0;
      EXPECT_EQ(s.code, expected);
      EXPECT_EQ(kind_from_ibtype(s.code), s.kind);
    }
  }
}

} // namespace bsgen::test
