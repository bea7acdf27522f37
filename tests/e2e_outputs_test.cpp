// End-to-end tests of the output files and pictures on ../shared/meshes, each skipped with a message where absent.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <omp.h>

#include "adcirc_checks.hpp"
#include "bsgen/adapt/masking.hpp"
#include "bsgen/attributes/grid_attributes.hpp"
#include "bsgen/draw/picture.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/metrics/quality.hpp"
#include "bsgen/output/adcirc_output.hpp"
#include "bsgen/output/exastencils.hpp"
#include "bsgen/output/grid_output.hpp"
#include "bsgen/pipeline/block_structure.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/refine/structured_refinement.hpp"
#include "bsgen/report/grid_report.hpp"
#include "exastencils_reader.hpp"
#include "grid_attributes_checks.hpp"
#include "png_image.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace bsgen::test::e2e_outputs {

using exa::check_folder;
using exa::read_block;
using exa::Summary;

// ---- ADCIRC output (unit tests: adcirc_output_test.cpp)

TEST(AdcircOutput, BahamasGrid15WithoutTablesIsCopied) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  const io::LoadedMesh lm = test::load_shared(path);
  ASSERT_TRUE(lm.fort15.has_value());
  ASSERT_FALSE(lm.fort15->has_forcing_tables);
  Options o;
  o.blocks = 20;
  o.refine.n = 5;
  ForcingSources src;
  src.fort15 = &*lm.fort15;
  src.fort17 = lm.fort17 ? &*lm.fort17 : nullptr;
  const GeneratedGrid g = generate_grid(lm.metric, o, nullptr, src);
  std::vector<int> old_of;
  const OceanMesh m = output::active_mesh(g, lm.input.crs, &old_of);
  EXPECT_EQ(m.num_triangles(), active_count(g));
  EXPECT_EQ(m.crs.kind, lm.input.crs.kind);
  expect_segments_cover_boundary(m);
  expect_adcirc_order(m);
  std::size_t neta = 0;
  for (const auto& s : m.segments)
    if (s.source == SegmentSource::OpenList) neta += s.nodes.size();
  EXPECT_GT(neta, 0u) << "Bahamas has an open boundary";
  std::printf("[adcirc] bahamas: crs kind %d, %zu triangles, %zu segments, NETA %zu\n", static_cast<int>(m.crs.kind),
              m.num_triangles(), m.segments.size(), neta);
  // Back in the input's coordinates: inside the input's bounding box (grown by a tenth).
  Vec2 lo = lm.input.xy[0], hi = lm.input.xy[0];
  for (Vec2 p : lm.input.xy) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  const Vec2 pad = {0.1 * (hi.x - lo.x), 0.1 * (hi.y - lo.y)};
  for (Vec2 p : m.xy) {
    EXPECT_GE(p.x, lo.x - pad.x);
    EXPECT_LE(p.x, hi.x + pad.x);
    EXPECT_GE(p.y, lo.y - pad.y);
    EXPECT_LE(p.y, hi.y + pad.y);
  }

  test::TempDir dir;
  output::write_grid14((dir / "grid.14").string(), m);
  output::write_grid15((dir / "grid.15").string(), *lm.fort15, m, g.forcing, old_of);
  EXPECT_EQ(test::read_text_file(dir / "grid.15"), test::join_lines(lm.fort15->lines));
  Diagnostics diag;
  const io::Fort15 r = io::read_fort15((dir / "grid.15").string(), diag);
  EXPECT_EQ(r.variant, lm.fort15->variant);
  EXPECT_EQ(r.elevation_stations.size(), lm.fort15->elevation_stations.size());
  EXPECT_EQ(r.boundary_forcing.size(), lm.fort15->boundary_forcing.size());
  // The pair loads as the user's input would (grid.15 beside grid.14 is picked up).
  const io::LoadedMesh back = io::load_mesh((dir / "grid.14").string(), {}, diag);
  EXPECT_TRUE(back.fort15.has_value());
  EXPECT_EQ(back.input.num_triangles(), m.num_triangles());
  EXPECT_EQ(back.input.crs.kind, lm.input.crs.kind);
}

// ---- ExaStencils / GHODDESS files (unit tests: exastencils_test.cpp), re-read by exastencils_reader.hpp

TEST(ExaStencilsFormat, BahamasP4N33) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  const io::LoadedMesh lm = test::load_shared(path);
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
  const io::LoadedMesh lm = test::load_shared(path);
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

// ---- Grid attributes (unit tests: grid_attributes_test.cpp)

TEST(GridAttributesRealMesh, BahamasOpenNodesGetTheirOwnForcing) {
  BSGEN_REQUIRE_MESH(path, "bahamas.14");
  const io::LoadedMesh lm = test::load_shared(path);
  ASSERT_TRUE(lm.fort15.has_value());
  ASSERT_TRUE(lm.fort17.has_value());
  const OceanMesh& in = lm.metric;
  const Coastline coast = build_coastline(in);
  const std::vector<std::uint8_t> active(in.triangles.size(), 1);
  const ActiveBoundary b = classify_active_boundary(in.xy, in.triangles, active, coast);

  // The input's own boundary edges get the input's kinds back.
  std::map<std::pair<int, int>, BoundaryKind> input_kind;
  for (const auto& e : boundary_edges(in))
    input_kind[{e.a, e.b}] = e.kind;
  ASSERT_EQ(b.edges.size(), input_kind.size());
  for (const auto& e : b.edges)
    EXPECT_EQ(e.kind, input_kind.at({e.a, e.b})) << e.a << "-" << e.b;

  std::vector<int> neta;
  for (const auto& s : in.segments)
    if (s.source == SegmentSource::OpenList) neta.insert(neta.end(), s.nodes.begin(), s.nodes.end());
  ASSERT_EQ(neta.size(), 39u);
  for (int v : neta)
    EXPECT_EQ(b.node_kind[v], kO) << v;

  // fort.15 tables (the shared file has none: its forcing is in the fort.17), synthetic values per NETA row.
  io::Fort15 f15 = *lm.fort15;
  ASSERT_FALSE(f15.boundary_forcing.empty());
  for (std::size_t c = 0; c < f15.boundary_forcing.size(); ++c) {
    auto& bf = f15.boundary_forcing[c];
    bf.amplitude.clear();
    bf.phase_deg.clear();
    for (std::size_t r = 0; r < neta.size(); ++r) {
      bf.amplitude.push_back(0.1 + 0.01 * r + 0.001 * c);
      bf.phase_deg.push_back(std::fmod(37.0 * r + 71.0 * c, 360.0));
    }
  }
  f15.has_forcing_tables = true;
  f15.forcing_nodes = neta.size();
  const NodeForcing nf = interpolate_open_forcing(in.xy, b, in, coast, &f15, nullptr);
  ASSERT_EQ(nf.names.size(), f15.boundary_forcing.size());
  std::set<int> open(nf.open_nodes.begin(), nf.open_nodes.end());
  for (std::size_t r = 0; r < neta.size(); ++r) {
    ASSERT_TRUE(open.count(neta[r]));
    for (std::size_t c = 0; c < nf.names.size(); ++c) {
      EXPECT_NEAR(nf.amplitude[c][neta[r]], f15.boundary_forcing[c].amplitude[r], 1e-9);
      EXPECT_LT(circular_diff(nf.phase_deg[c][neta[r]], f15.boundary_forcing[c].phase_deg[r]), 1e-9);
    }
  }

  // The shared fort.17 forcing: each open node gets the complex mean of its sea edges.
  const io::Fort17& f17 = *lm.fort17;
  ASSERT_FALSE(f17.constituents.empty());
  const NodeForcing n17 = interpolate_open_forcing(in.xy, b, in, coast, &*lm.fort15, &f17);
  ASSERT_EQ(n17.names.size(), f17.constituents.size());
  for (std::size_t c = 0; c < f17.constituents.size(); ++c) {
    std::vector<std::complex<double>> z(in.xy.size());
    std::vector<int> cnt(in.xy.size(), 0);
    for (std::size_t r = 0; r < f17.sea.size(); ++r)
      for (int v : f17.edges[f17.sea[r]].nodes) {
        z[v] += std::polar(f17.constituents[c].emo[r], f17.constituents[c].efa[r] * std::numbers::pi / 180.0);
        ++cnt[v];
      }
    for (int v : neta) {
      ASSERT_GT(cnt[v], 0) << v;
      const std::complex<double> mean = z[v] / double(cnt[v]);
      EXPECT_NEAR(n17.amplitude[c][v], std::abs(mean), 1e-9);
      EXPECT_LT(circular_diff(n17.phase_deg[c][v], std::arg(mean) * 180.0 / std::numbers::pi), 1e-9);
    }
  }

  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const NodeForcing n1 = interpolate_open_forcing(in.xy, b, in, coast, &*lm.fort15, &f17);
  omp_set_num_threads(threads);
  EXPECT_EQ(n1.amplitude, n17.amplitude);
  EXPECT_EQ(n1.phase_deg, n17.phase_deg);
}

// ---- Pictures (unit tests: picture_test.cpp)

TEST(PictureStages, SixPanelsOfTheRealPipeline) {
  BSGEN_REQUIRE_MESH(mesh_path, "bahamas.14");
  TempDir dir;
  Diagnostics diag;
  const io::LoadedMesh lm = io::load_mesh(mesh_path.string(), {}, diag);
  Options opt;
  opt.blocks = 53;
  const BlockStructure bs = build_block_structure(lm.metric, opt);
  const BlockGrid g = refine_blocks(bs.quads, {.n = 5});
  const Coastline coast = build_coastline(lm.metric);
  const MaskResult mask = mask_grid(g.xy, g.triangles(), coast);
  std::vector<int> rank(g.num_fragments());
  for (int f = 0; f < g.num_fragments(); ++f)
    rank[f] = f * 4 / g.num_fragments(); // four ranks in index order
  const int masked = static_cast<int>(g.num_triangles()) - mask.active_triangles;
  ASSERT_GT(masked, 0);

  draw::PictureStyle style;
  style.width = 1400;
  const auto overview = dir / "bahamas_overview.png";
  draw::render_grid_png(overview.string(), g, mask.active, rank, &coast, style, "Bahamas, N_B = 53, n = 5, 4 ranks");
  test::keep_picture(overview);
  const PngHeader h = read_header(overview);
  EXPECT_TRUE(h.signature);
  EXPECT_EQ(h.width, 1400u);
  Image img(overview);
  ASSERT_TRUE(img.ok());
  // Masked triangles are a few percent of the grid; their red shows in proportion (the plot covers part of the image).
  double cx = 0, cy = 0;
  const double red = img.red_fraction(&cx, &cy);
  EXPECT_GT(red, 0.001);
  EXPECT_LT(red, 0.2);
  // Every rank's fill colour appears somewhere.
  for (int r = 0; r < 4; ++r) {
    const auto want = draw::class_colour(r);
    bool found = false;
    for (int y = 0; y < img.height() && !found; y += 3)
      for (int x = 0; x < img.width() && !found; x += 3) {
        const auto c = img.at(x, y);
        found = std::abs(c[0] - 255 * want[0]) < 3 && std::abs(c[1] - 255 * want[1]) < 3 &&
                std::abs(c[2] - 255 * want[2]) < 3;
      }
    EXPECT_TRUE(found) << "rank " << r;
  }

  // The six steps of Fig. 1 in one figure, then a quality map and histogram of the refined grid.
  const OceanMesh refined = to_ocean_mesh(g);
  const std::vector<double> quality = triangle_quality(refined);
  std::vector<std::uint8_t> all_active(g.num_triangles(), 1);
  const std::vector<draw::StagePanel> panels{{"input", draw::MeshPanel{&lm.metric}},
                                             {"simplified", draw::MeshPanel{&bs.simplified}},
                                             {"quads", draw::QuadPanel{&bs.quads}},
                                             {"refined", draw::GridPanel{&g, all_active, {}}},
                                             {"masked", draw::GridPanel{&g, mask.active, {}}},
                                             {"final, 4 ranks", draw::GridPanel{&g, mask.active, rank}}};
  const auto stages = dir / "bahamas_stages.png";
  draw::render_stages_png(stages.string(), panels, nullptr, style, "Bahamas, N_B = 53");
  test::keep_picture(stages);
  const PngHeader hs = read_header(stages);
  EXPECT_TRUE(hs.signature);
  EXPECT_EQ(hs.width, 1400u);
  EXPECT_GT(hs.height, 400u);
  Image simg(stages);
  ASSERT_TRUE(simg.ok());
  EXPECT_GT(simg.red_fraction(), 0.0); // panels (e) and (f) show the mask

  style.value_label = "mean ratio";
  style.value_min = 0.0;
  style.value_max = 1.0;
  const auto qmap = dir / "bahamas_quality.png";
  draw::render_mesh_png(qmap.string(), refined, &quality, &coast, style, "Bahamas, element quality");
  test::keep_picture(qmap);
  EXPECT_TRUE(read_header(qmap).signature);
  const auto hist = dir / "bahamas_histogram.png";
  draw::render_histogram_png(hist.string(), quality_stats(quality).histogram, "Bahamas, element quality");
  test::keep_picture(hist);
  EXPECT_TRUE(read_header(hist).signature);
}

} // namespace bsgen::test::e2e_outputs
