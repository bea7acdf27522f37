#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

#include "bsgen/fields/coastline.hpp"
#include "bsgen/mesh/halfedge_mesh.hpp"
#include "bsgen/simplify/channel_closing.hpp"
#include "bsgen/simplify/edge_collapse_simplification.hpp"

using namespace bsgen;

namespace {

// Unit cells of 100 m kept where `water(i, j)`, each split into two triangles; unused nodes dropped.
OceanMesh cell_mesh(int nx, int ny, const std::function<bool(int, int)>& water) {
  constexpr double h = 100.0;
  OceanMesh m;
  m.title = "cells";
  std::vector<int> index((nx + 1) * (ny + 1), -1);
  auto node = [&](int i, int j) {
    int& k = index[j * (nx + 1) + i];
    if (k < 0) {
      k = static_cast<int>(m.xy.size());
      m.xy.push_back({i * h, j * h});
      m.depth.push_back(10.0);
    }
    return k;
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      if (water(i, j)) {
        m.triangles.push_back({node(i, j), node(i + 1, j), node(i + 1, j + 1)});
        m.triangles.push_back({node(i, j), node(i + 1, j + 1), node(i, j + 1)});
      }
  return m;
}

// Two 30 × 30 basins joined by a strait 2 cells wide and 60 long; a dead-end canal 2 cells wide and 30 long leaves
// the lower basin. Both are 200 m wide.
bool basins(int i, int j) {
  const bool lower = i < 30 && j < 30, upper = i < 30 && j >= 90 && j < 120;
  const bool strait = i >= 5 && i < 7 && j >= 30 && j < 90;
  const bool canal = i >= 20 && i < 22 && j >= 30 && j < 60;
  return lower || upper || strait || canal;
}

struct Counts {
  int canal = 0, strait = 0, basins = 0;
};

Counts count_faces(const HalfedgeMesh& hm) {
  Counts c;
  for (auto f : hm.mesh.faces()) {
    if (hm.mesh.status(f).deleted()) continue;
    Vec2 s{0, 0};
    for (auto v : hm.mesh.fv_range(f))
      s += hm.point(v);
    s = s / 3.0;
    if (s.y > 3000.0 && s.y < 9000.0) (s.x > 1000.0 ? c.canal : c.strait) += 1;
    if (s.y < 3000.0 || s.y > 9000.0) ++c.basins;
  }
  return c;
}

} // namespace

TEST(ChannelClosing, RemovesTheDeadEndCanalAndKeepsTheStrait) {
  const OceanMesh mesh = cell_mesh(30, 120, basins);
  HalfedgeMesh hm = to_halfedge(mesh);
  const Coastline coast = build_coastline(mesh);
  ChannelClosingOptions opt;
  opt.max_width = [](Vec2) { return 500.0; };
  const ChannelClosingResult st = close_dead_end_channels(hm, coast, opt);
  const Counts c = count_faces(hm);
  EXPECT_EQ(c.strait, 2 * 2 * 60) << "the strait joins two basins: it stays whole";
  EXPECT_EQ(c.basins, 2 * 2 * 30 * 30);
  // The canal goes except near its mouth, where discs from the basin still reach.
  EXPECT_LE(c.canal, 2 * 2 * 6);
  EXPECT_GE(st.triangles_removed, 2u * 2 * 24);
  EXPECT_EQ(st.triangles_removed, static_cast<std::size_t>(2 * 2 * 30 - c.canal));
  EXPECT_EQ(st.channels, 1u);
  EXPECT_NEAR(st.area_removed, 100.0 * 100.0 * 0.5 * double(st.triangles_removed), 1e-6);
  hm.mesh.garbage_collection();
  const MeshCheck check = check_mesh(hm, 0.1);
  EXPECT_EQ(check.nonmanifold_vertices, 0u);
  EXPECT_EQ(check.boundary_loops, 1u) << "still one domain without holes";
  EXPECT_EQ(check.inverted, 0u);
}

TEST(ChannelClosing, KeepsChannelsWiderThanTheLimit) {
  const OceanMesh mesh = cell_mesh(30, 120, basins);
  HalfedgeMesh hm = to_halfedge(mesh);
  ChannelClosingOptions opt;
  opt.max_width = [](Vec2) { return 150.0; }; // the channels are 200 m wide
  const ChannelClosingResult st = close_dead_end_channels(hm, build_coastline(mesh), opt);
  EXPECT_EQ(st.triangles_removed, 0u);
  EXPECT_EQ(count_faces(hm).canal, 2 * 2 * 30);
}

TEST(ChannelClosing, OpeningsWithinTheMergeDistanceAreOneMouth) {
  // The canal's mouth is split by a one-cell mole: two openings 100 m apart. Without a merge distance the canal
  // joins the basin twice, like a strait, and stays; with 500 m the openings are one mouth.
  const auto water = [](int i, int j) {
    if (i < 30 && j < 30) return !(i == 21 && j >= 26); // the mole: one cell wide, from the basin's top edge down
    return i >= 20 && i < 23 && j >= 30 && j < 60;
  };
  const OceanMesh mesh = cell_mesh(30, 60, water);
  for (const double merge : {0.0, 500.0}) {
    HalfedgeMesh hm = to_halfedge(mesh);
    ChannelClosingOptions opt;
    opt.max_width = [](Vec2) { return 700.0; };
    if (merge > 0) opt.merge_distance = [merge](Vec2) { return merge; };
    const ChannelClosingResult st = close_dead_end_channels(hm, build_coastline(mesh), opt);
    if (merge > 0) {
      EXPECT_GT(st.triangles_removed, 100u);
      hm.mesh.garbage_collection();
      EXPECT_EQ(check_mesh(hm, 0.1).nonmanifold_vertices, 0u);
    } else {
      EXPECT_EQ(st.triangles_removed, 0u);
    }
  }
}

TEST(ChannelClosing, LeavesOpenSeaBoundariesAlone) {
  // A canal whose dead end is an open-sea boundary is not a dead end: it carries forcing.
  OceanMesh mesh = cell_mesh(30, 60, [](int i, int j) { return (i < 30 && j < 30) || (i >= 20 && i < 22 && j < 60); });
  // Mark the canal's end (y = 6000 m) as open sea.
  BoundarySegment seg;
  seg.kind = BoundaryKind::OpenSea;
  for (std::size_t v = 0; v < mesh.xy.size(); ++v)
    if (mesh.xy[v].y == 6000.0 && mesh.xy[v].x >= 2000.0 && mesh.xy[v].x <= 2200.0) seg.nodes.push_back(int(v));
  ASSERT_EQ(seg.nodes.size(), 3u);
  std::sort(seg.nodes.begin(), seg.nodes.end(), [&](int a, int b) { return mesh.xy[a].x > mesh.xy[b].x; });
  mesh.segments.push_back(seg);
  HalfedgeMesh hm = to_halfedge(mesh);
  ChannelClosingOptions opt;
  opt.max_width = [](Vec2) { return 500.0; };
  EXPECT_EQ(close_dead_end_channels(hm, build_coastline(mesh), opt).triangles_removed, 0u);
}

TEST(ChannelClosing, SimplificationClosesSubElementCanals) {
  // Through simplify_to_faces: 20 blocks of one element over 19.8 km² make elements of about 1 km, so the 200 m
  // canal is closed; the strait (openings 6 km apart, beyond three block sizes) stays.
  const OceanMesh mesh = cell_mesh(30, 120, basins);
  const ScalarGrid size(BBox{{-100, -100}, {3100, 12100}}, 8, 8, 1.0);
  SimplifyOptions so;
  so.target_faces = 40;
  so.block_edge_elements = 1; // elements as large as blocks: every 200 m channel is sub-element
  const SimplifyResult coarse = simplify_to_faces(mesh, size, so);
  EXPECT_GT(coarse.stats.channel_triangles, 90u);
  so.close_channels_elements = 0.0;
  EXPECT_EQ(simplify_to_faces(mesh, size, so).stats.channel_triangles, 0u);
}
