// Tests of the block-structure stage (paper §3) on built-in examples: input mesh → exactly N_B quad blocks (the shared
// real meshes and `bsgen blocks`: e2e_blocks_test.cpp).

#include "bsgen/pipeline/block_structure.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "block_structure_checks.hpp"
#include "bsgen/examples/example_domains.hpp"
#include "bsgen/mesh/topology.hpp"
#include "test_support.hpp"

using namespace bsgen;

namespace {

using test::expect_covers;
using test::expect_valid_blocks;
using test::run;

// Slow under the sanitizers (40 s): the Release pass runs it.
TEST(BlockStructureSlow, ArchipelagoRandomSweep) {
  std::mt19937 rng(20261213);
  for (int k = 0; k < 6; ++k) {
    const unsigned seed = 1 + rng() % 40;
    const int blocks = 40 + static_cast<int>(rng() % 900);
    const OceanMesh mesh = make_example({"archipelago", 0.0, seed});
    const BlockStructure bs = run(mesh, blocks);
    expect_valid_blocks(mesh, bs, blocks,
                        "archipelago seed " + std::to_string(seed) + " N_B=" + std::to_string(blocks));
    expect_covers(mesh, bs);
  }
}

TEST(BlockStructure, ImpossibleCountsAreRefusedWithTheNearestFeasibleValue) {
  Options opt;
  opt.blocks = 0;
  const OceanMesh mesh = make_example({"harbour", 0.0, 1});
  EXPECT_THROW(build_block_structure(mesh, opt), OptionError);
  // Every change of boundary kind is a fixed corner of the coarse mesh: a square whose 40 boundary edges alternate
  // between open sea and land keeps 40 corners, far more than 2 blocks can have.
  OceanMesh grid = test::grid_mesh(10, 10, 1000.0);
  const auto edges = boundary_edges(grid);
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const auto& e = edges[k];
    BoundarySegment s;
    s.source = SegmentSource::OpenList;
    s.kind = k % 2 ? BoundaryKind::OpenSea : BoundaryKind::Land;
    s.nodes = {e.a, e.b};
    grid.segments.push_back(s);
  }
  opt.blocks = 2;
  try {
    build_block_structure(grid, opt);
    FAIL() << "expected FeasibilityError";
  } catch (const FeasibilityError& e) {
    EXPECT_GT(e.nearest(), 2);
    EXPECT_NE(std::string(e.what()).find("nearest feasible: --blocks"), std::string::npos) << e.what();
  }
  // With ranks, the value named also splits evenly over them (the sweep's case: 69 blocks named for --ranks 4).
  opt.partition.ranks = 5;
  opt.blocks = 5; // valid for the ranks, below the coarsest structure
  try {
    build_block_structure(grid, opt);
    FAIL() << "expected FeasibilityError";
  } catch (const FeasibilityError& e) {
    EXPECT_GT(e.nearest(), 2);
    EXPECT_EQ(e.nearest() % 5, 0) << e.what();
    EXPECT_NE(std::string(e.what()).find("not reachable"), std::string::npos) << e.what();
  }
}

} // namespace
