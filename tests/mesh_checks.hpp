#pragma once
// Checks of meshes and contours shared by the readers' and the contour's unit tests and their end-to-end tests.

#include <cstdint>
#include <unordered_set>

#include <gtest/gtest.h>

#include "bsgen/fields/coastline.hpp"
#include "bsgen/fields/triangle_locator.hpp"
#include "bsgen/io/fort14.hpp"
#include "test_support.hpp"

namespace bsgen::test {

/// Expects `b` to equal `a` exactly: title, nodes, depths, triangles and every field of every segment.
inline void expect_same_mesh(const OceanMesh& a, const OceanMesh& b) {
  EXPECT_EQ(a.title, b.title);
  ASSERT_EQ(a.xy.size(), b.xy.size());
  for (std::size_t i = 0; i < a.xy.size(); ++i) {
    ASSERT_EQ(a.xy[i].x, b.xy[i].x) << "node " << i;
    ASSERT_EQ(a.xy[i].y, b.xy[i].y) << "node " << i;
  }
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.triangles, b.triangles);
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (std::size_t s = 0; s < a.segments.size(); ++s) {
    const auto &p = a.segments[s], &q = b.segments[s];
    EXPECT_EQ(p.source, q.source) << "segment " << s;
    EXPECT_EQ(p.kind, q.kind) << "segment " << s;
    EXPECT_EQ(p.code, q.code) << "segment " << s;
    EXPECT_EQ(p.nodes, q.nodes) << "segment " << s;
    EXPECT_EQ(p.paired, q.paired) << "segment " << s;
    EXPECT_EQ(p.extra, q.extra) << "segment " << s;
    EXPECT_EQ(p.extra_stride, q.extra_stride) << "segment " << s;
    EXPECT_EQ(p.closed, q.closed) << "segment " << s;
  }
}

/// `m` written as a fort.14 and read back.
inline OceanMesh round_trip(const OceanMesh& m, Diagnostics& diag) {
  bsgen::test::TempDir dir;
  const auto path = (dir / "out.14").string();
  io::write_fort14(m, path);
  return io::read_fort14(path, diag);
}

// Every consecutive node pair of every segment is a directed edge of some triangle (domain on the left).
inline void expect_domain_on_left(const OceanMesh& m) {
  std::unordered_set<std::uint64_t> directed;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k)
      directed.insert((static_cast<std::uint64_t>(t[k]) << 32) | static_cast<std::uint32_t>(t[(k + 1) % 3]));
  for (const auto& s : m.segments) {
    const std::size_t n = s.nodes.size();
    for (std::size_t i = 0; i + 1 < n + (s.closed ? 1 : 0); ++i) {
      const int a = s.nodes[i], b = s.nodes[(i + 1) % n];
      EXPECT_TRUE(directed.count((static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b)))
          << "segment " << s.code << " edge " << a << "-" << b;
    }
  }
}

// Every segment has water on its left: a point just left of its midpoint is in a triangle, just right is not.
inline void expect_water_on_left(const Coastline& c, const OceanMesh& mesh, double offset) {
  const TriangleLocator loc(mesh);
  int checked = 0;
  for (const auto& s : c.segments()) {
    const Vec2 d = s.b - s.a;
    const Vec2 n = Vec2{-d.y, d.x} / norm(d);
    const Vec2 m = midpoint(s.a, s.b);
    EXPECT_GE(loc.locate(m + n * offset), 0);
    EXPECT_LT(loc.locate(m - n * offset), 0);
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(c.size()));
}

} // namespace bsgen::test
