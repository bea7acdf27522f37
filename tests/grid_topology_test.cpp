// End-to-end water topology: generated grids audited against their input (metrics/topology_audit.hpp) on the
// built-in barrier example at several N_B and U (the shared real meshes: e2e_pipeline_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "bsgen/adapt/masking.hpp"
#include "bsgen/examples/barrier_domain.hpp"
#include "bsgen/metrics/quality.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/report/grid_report.hpp"
#include "test_support.hpp"
#include "topology_checks.hpp"

namespace bsgen {
namespace {

using test::expect_clean;
using test::generate;
using test::print;

/// The active triangle containing p, or −1.
int active_at(const GeneratedGrid& g, const std::vector<std::array<int, 3>>& tris, Vec2 p) {
  for (std::size_t t = 0; t < tris.size(); ++t) {
    if (!g.adapt.active[t]) continue;
    const Vec2 a = g.grid.xy[tris[t][0]], b = g.grid.xy[tris[t][1]], c = g.grid.xy[tris[t][2]];
    if (orient2d(a, b, p) >= 0 && orient2d(b, c, p) >= 0 && orient2d(c, a, p) >= 0) return static_cast<int>(t);
  }
  return -1;
}

struct BarrierCase {
  int blocks;
  int n;
};

void PrintTo(const BarrierCase& c, std::ostream* os) { *os << "barrier " << c.blocks << " blocks, n = " << c.n; }

class BarrierTopology : public ::testing::TestWithParam<BarrierCase> {};
class BarrierTopologySlow : public BarrierTopology {};

const OceanMesh& barrier_mesh() {
  static const OceanMesh m = make_barrier();
  return m;
}

void check_barrier(const BarrierCase bc);

TEST_P(BarrierTopology, InletOpenBarrierClosedIslandsKept) { check_barrier(GetParam()); }
TEST_P(BarrierTopologySlow, InletOpenBarrierClosedIslandsKept) { check_barrier(GetParam()); }

void check_barrier(const BarrierCase bc) {
  const BarrierLayout L = describe_barrier();
  const GeneratedGrid g = generate(barrier_mesh(), bc.blocks, bc.n);
  EXPECT_EQ(check_block_grid(g.grid), "");
  const TopologyAudit a = measure_grid_topology(g);
  print("barrier", bc.blocks, bc.n, g, a);
  expect_clean(a);
  EXPECT_EQ(a.input_islands, 3);
  const auto tris = g.grid.triangles();
  // The inlet is open: the lagoon and the sea lie in one active component.
  std::vector<int> comp;
  active_components(g.grid.num_nodes(), tris, g.adapt.active, comp);
  const int lagoon = active_at(g, tris, L.lagoon_point()), sea = active_at(g, tris, L.sea_point());
  ASSERT_GE(lagoon, 0);
  ASSERT_GE(sea, 0);
  EXPECT_EQ(comp[lagoon], comp[sea]) << "the inlet must stay open";
  // The barrier and the headland are land: no active triangle over the spit's centre line or the head.
  for (double x = 1000.0; x < L.spit_tip_x - 500.0; x += 500.0)
    EXPECT_LT(active_at(g, tris, L.spit_point(x)), 0) << "the spit is covered at x = " << x;
  EXPECT_LT(active_at(g, tris, L.head_point()), 0) << "the headland is covered";
  for (const Vec2 c : L.island_centres)
    EXPECT_LT(active_at(g, tris, c), 0) << "an island is covered at (" << c.x << ", " << c.y << ")";
  // Every guarantee of an ordinary grid.
  EXPECT_EQ(count_non_manifold_vertices(g.grid.num_nodes(), tris, g.adapt.active), 0);
  const GridReport r = measure_grid(g, barrier_mesh(), false);
  EXPECT_GE(r.active_quality.min, 0.30);
  EXPECT_EQ(r.all_quality.inverted, 0u);
}

const auto barrier_name = [](const auto& info) {
  return std::to_string(info.param.blocks) + "x" + std::to_string(2 * (info.param.n - 1) * (info.param.n - 1));
};

INSTANTIATE_TEST_SUITE_P(Examples, BarrierTopology, ::testing::Values(BarrierCase{60, 9}, BarrierCase{240, 5}),
                         barrier_name);
INSTANTIATE_TEST_SUITE_P(Examples, BarrierTopologySlow,
                         ::testing::Values(BarrierCase{120, 9}, BarrierCase{240, 9}, BarrierCase{480, 5},
                                           BarrierCase{120, 5}),
                         barrier_name);

TEST(BarrierPaperMaskingSlow, WithoutTheClosureTheBarrierIsBreached) {
  // The same grid with the paper's masking (no closure, no repair): the audit finds what the closure prevents.
  Options o;
  o.blocks = 240;
  o.refine.n = 9;
  o.adapt.mask.keep_land_closed = false;
  o.adapt.closure.rounds = 0;
  const GeneratedGrid g = generate_grid(barrier_mesh(), o);
  const TopologyAudit a = measure_grid_topology(g);
  print("barrier, paper's masking", 240, 9, g, a);
  EXPECT_GT(a.shortcuts + a.land_triangles + a.spurious_holes, 0);
}

} // namespace
} // namespace bsgen
