// The ExaStencils / GHODDESS writer on real meshes: Bahamas at n = 33 on four ranks, and `generate` end to end on the
// acceptance cases, each folder re-read (exastencils_reader.hpp) and checked against the grid.
#include "bsgen/output/exastencils.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include <gtest/gtest.h>

#include "bsgen/io/load_mesh.hpp"
#include "bsgen/mesh/quad_mesh.hpp"
#include "bsgen/output/grid_output.hpp"
#include "bsgen/pipeline/block_structure.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/refine/structured_refinement.hpp"
#include "bsgen/report/grid_report.hpp"
#include "exastencils_reader.hpp"
#include "test_support.hpp"

using namespace bsgen;
namespace fs = std::filesystem;

using bsgen::test::exa::check_folder;
using bsgen::test::exa::read_block;
using bsgen::test::exa::Summary;

TEST(ExaStencilsFormat, BahamasP4N33) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  Diagnostics load_diag;
  const io::LoadedMesh lm = io::load_mesh(path.string(), {}, load_diag);
  Options opt;
  opt.blocks = 84;
  const BlockStructure bs = build_block_structure(lm.metric, opt);
  ASSERT_EQ(bs.quads.quads.size(), 84u);
  const BlockGrid g = refine_blocks(bs.quads, {.n = 33});
  ASSERT_EQ(check_block_grid(g), "");

  output::ExaStencilsData d;
  d.name = "bahamas";
  d.grid = &g;
  d.ranks = 4;
  for (int f = 0; f < g.num_fragments(); ++f)
    d.rank.push_back(f / 21); // the authors' index order
  d.comm_id = output::comm_ids_in_fragment_order(d.rank, 4);
  test::TempDir tmp;
  Diagnostics diag;
  const auto t0 = std::chrono::steady_clock::now();
  const auto written = output::write_exastencils(tmp.path(), d, &diag);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(diag.warnings.empty());
  Summary s;
  ASSERT_NO_THROW(s = check_folder(tmp.path(), d, written));
  for (int r = 0; r < 4; ++r)
    EXPECT_EQ(read_block(tmp.path() / ("b" + std::to_string(r) + "_33.block")).frags.size(), 21u);
  EXPECT_EQ(s.boundary_lines + s.shared_lines, 4 * 84);
  EXPECT_GT(s.boundary_lines, 0);
  std::uintmax_t bytes = 0;
  for (const auto& p : written)
    bytes += fs::file_size(p);
  std::cout << "bahamas N_B=84 n=33 P=4: " << g.num_nodes() << " nodes, " << written.size() << " files, " << bytes
            << " bytes written in " << seconds << " s; " << s.boundary_lines << " boundary sides, "
            << s.cross_rank_lines / 2 << " sides shared across ranks (index order)\n";
}

// ---------------------------------------------------------------------------------------------------------------
// End to end (the acceptance cases): `generate` writes every file; the ExaStencils folder re-read by the
// format-description reader above matches the grid, with exactly N_B/P fragments per rank and masks that agree with
// the grid's own active flags.

struct EndToEndCase {
  const char* mesh;
  int blocks, n, ranks;
};

void PrintTo(const EndToEndCase& c, std::ostream* os) {
  *os << c.mesh << " " << c.blocks << " blocks, n = " << c.n << ", " << c.ranks << " ranks";
}

class ExaStencilsEndToEndSlow : public ::testing::TestWithParam<EndToEndCase> {};

TEST_P(ExaStencilsEndToEndSlow, GenerateWritesConsistentFiles) {
  const EndToEndCase c = GetParam();
  BSGEN_REQUIRE_MESH(path, c.mesh);
  Diagnostics load_diag;
  const io::LoadedMesh lm = io::load_mesh(path.string(), {}, load_diag);
  Options opt;
  opt.blocks = c.blocks;
  opt.refine.n = c.n;
  opt.partition.ranks = c.ranks;
  const GeneratedGrid g =
      generate_grid(lm.metric, opt, nullptr, {lm.fort15 ? &*lm.fort15 : nullptr, lm.fort17 ? &*lm.fort17 : nullptr});
  const GridReport r = measure_grid(g, lm.metric);
  output::OutputContext ctx;
  ctx.name = path.stem().string();
  ctx.input_crs = lm.input.crs;
  ctx.fort15 = lm.fort15 ? &*lm.fort15 : nullptr;
  ctx.input = &lm.metric;
  test::TempDir tmp;
  const auto files = output::write_generated_grid(tmp.path(), g, r, report_json(r, g), ctx);
  for (const char* f : {"grid.vtu", "grid.14", "grid.15", "grid.nc", "overview.png", "quality.png", "report.json"})
    EXPECT_TRUE(fs::is_regular_file(tmp.path() / f)) << f;

  // The folder against the grid: counts, neighbour symmetry, shared-node coordinates, masks, forcing.
  const output::ExaStencilsData d = output::exastencils_data(g, ctx.name);
  std::vector<std::string> written;
  for (const auto& f : files)
    if (f.rfind("exastencils/", 0) == 0) written.push_back((tmp.path() / f).string());
  Summary s;
  ASSERT_NO_THROW(s = check_folder(tmp.path() / "exastencils", d, written));
  EXPECT_EQ(s.boundary_lines + s.shared_lines, 4 * c.blocks);
  for (int rank = 0; rank < c.ranks; ++rank)
    EXPECT_EQ(
        read_block(tmp.path() / "exastencils" / ("b" + std::to_string(rank) + "_" + std::to_string(c.n) + ".block"))
            .frags.size(),
        static_cast<std::size_t>(c.blocks / c.ranks));

  // Masks against the grid itself, not the writer's input: 0 exactly on active triangles, −5000 or a boundary code
  // (1 land, 2 island, 3 open sea … per the format) on masked ones, and a code only next to an active triangle.
  ASSERT_EQ(g.mask_codes.size(), g.adapt.active.size());
  std::size_t active = 0;
  for (std::size_t t = 0; t < g.mask_codes.size(); ++t) {
    active += g.adapt.active[t] ? 1 : 0;
    EXPECT_EQ(g.mask_codes[t] == 0, g.adapt.active[t] != 0) << t;
  }
  EXPECT_EQ(static_cast<long long>(active), r.active_triangles);
  EXPECT_GT(active, 0u);

  // grid.14 re-reads as a valid mesh of exactly the active triangles.
  Diagnostics diag14;
  io::LoadOptions no_forcing;
  no_forcing.auto_forcing = false;
  const io::LoadedMesh back = io::load_mesh((tmp.path() / "grid.14").string(), no_forcing, diag14);
  EXPECT_EQ(back.input.num_triangles(), active);
  std::cout << c.mesh << " N_B=" << c.blocks << " n=" << c.n << " P=" << c.ranks << ": " << files.size() << " files, "
            << active << " active of " << g.mask_codes.size() << ", " << s.cross_rank_lines / 2
            << " sides shared across ranks\n";
}

INSTANTIATE_TEST_SUITE_P(Shared, ExaStencilsEndToEndSlow,
                         ::testing::Values(EndToEndCase{"bahamas.14", 84, 33, 4},
                                           EndToEndCase{"gulf_of_mexico.14", 300, 9, 12}),
                         [](const auto& info) { return std::string(info.param.blocks == 84 ? "Bahamas" : "Gulf"); });
