#include "bsgen/quad/triangle_merging.hpp"

#include <gtest/gtest.h>

#include "bsgen/mesh/quad_mesh.hpp"
#include "bsgen/mesh/validate.hpp"
#include "bsgen/metrics/quad_quality.hpp"
#include "bsgen/quad/parity_split.hpp"
#include "test_support.hpp"

using namespace bsgen;

namespace {

double face_area(const std::vector<Vec2>& xy, const HybridFace& f) {
  const int m = f[3] < 0 ? 3 : 4;
  double s = 0.0;
  for (int k = 0; k < m; ++k)
    s += cross(xy[f[k]], xy[f[(k + 1) % m]]);
  return 0.5 * s;
}

/// A row of n unit squares between x = 0 and x = n with a triangle glued to each end (apexes at x = −1 and n + 1).
struct Strip {
  std::vector<Vec2> xy;
  std::vector<HybridFace> faces;
};
Strip strip(int n) {
  Strip s;
  for (int i = 0; i <= n; ++i)
    s.xy.push_back({double(i), 0.0}); // bottom i = node i
  for (int i = 0; i <= n; ++i)
    s.xy.push_back({double(i), 1.0}); // top i = node n+1+i
  const int apex_l = static_cast<int>(s.xy.size());
  s.xy.push_back({-1.0, 0.5});
  const int apex_r = apex_l + 1;
  s.xy.push_back({n + 1.0, 0.5});
  auto b = [&](int i) { return i; };
  auto t = [&](int i) { return n + 1 + i; };
  s.faces.push_back({apex_l, b(0), t(0), -1});
  for (int i = 0; i < n; ++i)
    s.faces.push_back({b(i), b(i + 1), t(i + 1), t(i)});
  s.faces.push_back({b(n), apex_r, t(n), -1});
  return s;
}

void expect_all_quads_valid(const std::vector<Vec2>& xy, const std::vector<HybridFace>& faces) {
  QuadMesh q;
  q.xy = xy;
  q.depth.assign(xy.size(), 0.0);
  q.quads = faces;
  for (const auto& f : faces)
    ASSERT_GE(f[3], 0) << "a triangle is left";
  q.boundary = unshared_sides(q, quad_adjacency(q));
  EXPECT_EQ(check_quad_mesh(q), "");
}

} // namespace

TEST(TriangleMerging, WalksATriangleThroughAStripOfQuads) {
  for (int n : {0, 1, 2, 5}) {
    Strip s = strip(n);
    double area = 0.0;
    for (const auto& f : s.faces)
      area += face_area(s.xy, f);
    const auto stats = merge_triangles(s.xy, s.faces);
    EXPECT_EQ(stats.pairs, 1);
    EXPECT_EQ(stats.steps, n); // one pentagon re-split per quad in between
    ASSERT_EQ(s.faces.size(), static_cast<std::size_t>(n + 1));
    double after = 0.0;
    for (const auto& f : s.faces)
      after += face_area(s.xy, f);
    EXPECT_NEAR(after, area, 1e-12);
    expect_all_quads_valid(s.xy, s.faces);
  }
}

TEST(TriangleMerging, AdjacentTrianglesMergeDirectly) {
  std::vector<Vec2> xy{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::vector<HybridFace> faces{{0, 1, 2, -1}, {0, 2, 3, -1}};
  const auto stats = merge_triangles(xy, faces);
  EXPECT_EQ(stats.pairs, 1);
  EXPECT_EQ(stats.steps, 0);
  ASSERT_EQ(faces.size(), 1u);
  EXPECT_NEAR(blossom_quality({xy[faces[0][0]], xy[faces[0][1]], xy[faces[0][2]], xy[faces[0][3]]}), 1.0, 1e-14);
}

TEST(TriangleMerging, LoneTriangleIsRefused) {
  Strip s = strip(2);
  s.faces.pop_back();
  s.xy.push_back({3.0, 1.0});
  s.faces.push_back({2, 7, 8, 5}); // a quad instead of the right triangle: the left one has no partner
  EXPECT_THROW(merge_triangles(s.xy, s.faces), QuadConversionError);
}

TEST(TriangleMerging, RejectsSameDirectionSides) {
  std::vector<Vec2> xy{{0, 0}, {1, 0}, {1, 1}};
  std::vector<HybridFace> faces{{0, 1, 2, -1}, {0, 1, 2, -1}};
  EXPECT_THROW(merge_triangles(xy, faces), std::invalid_argument);
}

TEST(TriangleMerging, ImproveNonconvexResplitsAHexagon) {
  // Two quads sharing side (1,4); quad 0 is a dart with its reflex corner at node 3 (not on the shared side), so the
  // hexagon 0-1-2-5-4-3 split along 3–2 gives two convex quads.
  std::vector<Vec2> xy{{0, 0}, {1, -0.2}, {2, 0}, {0.7, 0.3}, {1, 1}, {2, 1}};
  std::vector<HybridFace> faces{{0, 1, 4, 3}, {1, 2, 5, 4}};
  auto corners = [&](const HybridFace& f) { return std::array<Vec2, 4>{xy[f[0]], xy[f[1]], xy[f[2]], xy[f[3]]}; };
  ASSERT_FALSE(is_convex(corners(faces[0])));
  const double area = face_area(xy, faces[0]) + face_area(xy, faces[1]);
  const int changes = improve_nonconvex_quads(xy, faces);
  EXPECT_EQ(changes, 1);
  EXPECT_TRUE(is_convex(corners(faces[0])));
  EXPECT_TRUE(is_convex(corners(faces[1])));
  EXPECT_NEAR(face_area(xy, faces[0]) + face_area(xy, faces[1]), area, 1e-12);
  expect_all_quads_valid(xy, faces);
}

// ---- parity split ------------------------------------------------------------------------------------------------

namespace {
/// grid_mesh(2, 1) (nodes 0–2 bottom, 3–5 top) plus node 6 at (3, 0.4) and triangle (2, 6, 5): 5 triangles; the
/// bottom edges are listed as an OpenSea segment.
OceanMesh odd_mesh() {
  OceanMesh m = test::grid_mesh(2, 1);
  m.xy.push_back({3.0, 0.4});
  m.depth.push_back(20.0);
  m.triangles.push_back({2, 6, 5});
  m.segments.push_back(test::open_segment({0, 1, 2}));
  return m;
}
double total_area(const OceanMesh& m) {
  double a = 0.0;
  for (const auto& t : m.triangles)
    a += 0.5 * orient2d(m.xy[t[0]], m.xy[t[1]], m.xy[t[2]]);
  return a;
}
} // namespace

TEST(ParitySplit, SplitsTheLongestBoundaryEdgeAtItsMidpoint) {
  OceanMesh m = odd_mesh();
  const double area = total_area(m);
  // The longest boundary edge is (3, 0.4)–(2, 1) of length √1.36, named by no segment.
  EXPECT_EQ(split_for_even_parity(m), 1);
  ASSERT_EQ(m.triangles.size(), 6u);
  ASSERT_EQ(m.xy.size(), 8u);
  EXPECT_NEAR(m.xy[7].x, 2.5, 1e-15);
  EXPECT_NEAR(m.xy[7].y, 0.7, 1e-15);
  EXPECT_DOUBLE_EQ(m.depth[7], 16.0); // mean of 12 and 20
  EXPECT_NEAR(total_area(m), area, 1e-12);
  for (const auto& t : m.triangles)
    EXPECT_GT(orient2d(m.xy[t[0]], m.xy[t[1]], m.xy[t[2]]), 0.0);
  for (const auto& e : boundary_edges(m))
    if (e.a == 7 || e.b == 7) {
      EXPECT_EQ(e.kind, BoundaryKind::Land);
    }
  EXPECT_EQ(split_for_even_parity(m), 0); // already even
}

TEST(ParitySplit, HalvesKeepTheSegmentKindAndRelativeLengthDecides) {
  OceanMesh m = odd_mesh();
  // Relative length that favours the bottom edge (1,0)–(2,0), which belongs to the OpenSea segment.
  auto rel = [](Vec2 a, Vec2 b) { return (a.y == 0.0 && b.y == 0.0 && a.x + b.x == 3.0) ? 10.0 : distance(a, b); };
  EXPECT_EQ(split_for_even_parity(m, rel), 1);
  ASSERT_EQ(m.triangles.size(), 6u);
  EXPECT_EQ(m.xy.back(), (Vec2{1.5, 0.0}));
  EXPECT_EQ(m.segments[0].nodes, (std::vector<int>{0, 1, 7, 2}));
  int open = 0;
  for (const auto& e : boundary_edges(m))
    if (e.a == 7 || e.b == 7) {
      EXPECT_EQ(e.kind, BoundaryKind::OpenSea);
      ++open;
    }
  EXPECT_EQ(open, 2);
  // The invariants still hold.
  SourceLines lines;
  Diagnostics diag;
  EXPECT_NO_THROW(validate_mesh(m, "split", lines, diag));
  EXPECT_TRUE(diag.warnings.empty());
}

TEST(ParitySplit, EveryOddComponentGetsOneSplit) {
  OceanMesh a = odd_mesh();
  OceanMesh m = a;
  const int off = static_cast<int>(a.xy.size());
  for (auto p : a.xy)
    m.xy.push_back({p.x + 10.0, p.y});
  m.depth.insert(m.depth.end(), a.depth.begin(), a.depth.end());
  for (auto t : a.triangles)
    m.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  EXPECT_EQ(split_for_even_parity(m), 2);
  EXPECT_EQ(m.triangles.size(), 12u);
}
