// Tests of the Cairo pictures (draw/picture.hpp): valid PNGs of the requested size, masked triangles red where they
// are, zoom, colour maps, automatic element edges, and size checks (a real grid: e2e_outputs_test.cpp).

#include "bsgen/draw/picture.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "bsgen/adapt/masking.hpp"
#include "bsgen/metrics/quality.hpp"
#include "bsgen/refine/structured_refinement.hpp"
#include "png_image.hpp"
#include "test_support.hpp"

using namespace bsgen;
using bsgen::test::TempDir;

namespace {

using bsgen::test::Image;
using bsgen::test::PngHeader;
using bsgen::test::read_header;

/// nx × ny unit squares as a quad mesh (CCW, boundary sides Land).
QuadMesh square_quads(int nx, int ny) {
  QuadMesh q;
  q.title = "squares";
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      q.xy.push_back({double(i), double(j)});
      q.depth.push_back(10.0);
    }
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      q.quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  q.boundary = unshared_sides(q, quad_adjacency(q));
  return q;
}

std::string bytes_of(const std::filesystem::path& p) { return bsgen::test::read_text_file(p); }

/// 3 × 2 fragments of n = 5 over [0, 3] × [0, 2]; fragment f covers the unit square of quad f.
BlockGrid small_grid() { return refine_blocks(square_quads(3, 2), {.n = 5}); }

/// The fragment whose quad is q (fragment f refines quad fragments[f].quad).
int fragment_of_quad(const BlockGrid& g, int q) {
  for (int f = 0; f < g.num_fragments(); ++f)
    if (g.fragments[f].quad == q) return f;
  return -1;
}

/// Every triangle of `g` active except those of the fragment of quad `q`.
std::vector<std::uint8_t> all_active_but_quad(const BlockGrid& g, int q) {
  std::vector<std::uint8_t> active(g.num_triangles(), 1);
  const std::size_t U = g.triangles_per_fragment();
  const int f = fragment_of_quad(g, q);
  std::fill(active.begin() + f * U, active.begin() + (f + 1) * U, 0);
  return active;
}

} // namespace

TEST(PictureGrid, ValidPngOfTheRequestedSize) {
  TempDir dir;
  const BlockGrid g = small_grid();
  draw::PictureStyle style;
  style.width = 420;
  style.height = 300;
  draw::render_grid_png((dir / "a.png").string(), g, {}, {}, nullptr, style, "small");
  const PngHeader h = read_header(dir / "a.png");
  EXPECT_TRUE(h.signature);
  EXPECT_EQ(h.width, 420u);
  EXPECT_EQ(h.height, 300u);
  EXPECT_GT(h.bytes, 2000u); // six coloured fragments with edges, not a blank image
  // No temporary file is left beside it.
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path()))
    ++files;
  EXPECT_EQ(files, 1);

  // Height 0: from the aspect ratio (3 : 2 plot plus title and scale bar bands).
  style.height = 0;
  draw::render_grid_png((dir / "b.png").string(), g, {}, {}, nullptr, style, "small");
  const PngHeader hb = read_header(dir / "b.png");
  EXPECT_EQ(hb.width, 420u);
  EXPECT_GT(hb.height, 420u * 2 / 3);
  EXPECT_LT(hb.height, 420u * 2 / 3 + 120);
  // Deterministic bytes.
  draw::render_grid_png((dir / "c.png").string(), g, {}, {}, nullptr, style, "small");
  EXPECT_EQ(bytes_of(dir / "b.png"), bytes_of(dir / "c.png"));
}

TEST(PictureGrid, MaskedTrianglesAreRedWhereTheyAre) {
  TempDir dir;
  const BlockGrid g = small_grid();
  // Mask the whole fragment of quad 0 ([0,1]², bottom left).
  const std::vector<std::uint8_t> active = all_active_but_quad(g, 0);
  draw::PictureStyle style;
  style.width = 600;
  style.scale_bar = false;
  const auto path = dir / "mask.png";
  draw::render_grid_png(path.string(), g, active, {}, nullptr, style, "");
  Image img(path);
  ASSERT_TRUE(img.ok());
  double cx = 0, cy = 0;
  const double frac = img.red_fraction(&cx, &cy);
  // One sixth of the plot (which fills most of the image) is red, centred on the bottom-left fragment.
  EXPECT_GT(frac, 0.10);
  EXPECT_LT(frac, 1.0 / 6.0);
  EXPECT_NEAR(cx / img.width(), 1.0 / 6.0, 0.03);
  EXPECT_NEAR(cy / img.height(), 3.0 / 4.0, 0.04);
  EXPECT_TRUE(img.red(img.width() / 6, img.height() * 3 / 4));
  EXPECT_FALSE(img.red(img.width() / 2, img.height() * 3 / 4));
  EXPECT_FALSE(img.red(img.width() / 6, img.height() / 4));

  // Without the mask: no red at all.
  draw::render_grid_png(path.string(), g, {}, {}, nullptr, style, "");
  Image plain(path);
  EXPECT_EQ(plain.red_fraction(), 0.0);
}

TEST(PictureGrid, ZoomShowsTheDetail) {
  TempDir dir;
  const BlockGrid g = small_grid();
  const std::vector<std::uint8_t> active = all_active_but_quad(g, 0);
  draw::PictureStyle style;
  style.width = 400;
  draw::render_grid_png((dir / "all.png").string(), g, active, {}, nullptr, style, "all");
  BBox z;
  z.add({0.1, 0.1});
  z.add({0.9, 0.9}); // inside the masked fragment
  style.zoom = z;
  draw::render_grid_png((dir / "zoom.png").string(), g, active, {}, nullptr, style, "zoom");
  EXPECT_NE(bytes_of(dir / "all.png"), bytes_of(dir / "zoom.png"));
  Image all(dir / "all.png"), zoom(dir / "zoom.png");
  EXPECT_LT(all.red_fraction(), 0.17);
  EXPECT_GT(zoom.red_fraction(), 0.6); // the plot is all red apart from element edges
  // A square view gives a square-ish image.
  EXPECT_NEAR(double(zoom.height()) / zoom.width(), 1.0, 0.25);
}

TEST(PictureGrid, ElementEdgesOnlyWhenVisible) {
  TempDir dir;
  draw::PictureStyle style;
  style.width = 200;
  // 20 × 20 fragments of 8 × 8 cells on ~180 px: elements ~1 px apart, so "auto" draws none.
  const BlockGrid fine = refine_blocks(square_quads(20, 20), {.n = 9});
  draw::render_grid_png((dir / "auto.png").string(), fine, {}, {}, nullptr, style, "");
  style.draw_elements = false;
  draw::render_grid_png((dir / "off.png").string(), fine, {}, {}, nullptr, style, "");
  EXPECT_EQ(bytes_of(dir / "auto.png"), bytes_of(dir / "off.png"));
  style.draw_elements = true;
  style.force_elements = true;
  draw::render_grid_png((dir / "forced.png").string(), fine, {}, {}, nullptr, style, "");
  EXPECT_NE(bytes_of(dir / "auto.png"), bytes_of(dir / "forced.png"));
  // Few elements (32 px apart): auto draws them.
  const BlockGrid coarse = small_grid();
  style.width = 400;
  style.force_elements = false;
  draw::render_grid_png((dir / "c_auto.png").string(), coarse, {}, {}, nullptr, style, "");
  style.draw_elements = false;
  draw::render_grid_png((dir / "c_off.png").string(), coarse, {}, {}, nullptr, style, "");
  EXPECT_NE(bytes_of(dir / "c_auto.png"), bytes_of(dir / "c_off.png"));
}

TEST(PictureGrid, SizeMismatchesThrow) {
  TempDir dir;
  const BlockGrid g = small_grid();
  const std::string p = (dir / "x.png").string();
  draw::PictureStyle style;
  style.width = 200;
  std::vector<std::uint8_t> short_active(g.num_triangles() - 1, 1);
  EXPECT_THROW(draw::render_grid_png(p, g, short_active, {}, nullptr, style), std::invalid_argument);
  std::vector<int> ranks(g.num_fragments() + 1, 0);
  EXPECT_THROW(draw::render_grid_png(p, g, {}, ranks, nullptr, style), std::invalid_argument);
  ranks.assign(g.num_fragments(), 0);
  ranks[2] = -1;
  EXPECT_THROW(draw::render_grid_png(p, g, {}, ranks, nullptr, style), std::invalid_argument);
  draw::PictureStyle bad = style;
  bad.width = 10;
  EXPECT_THROW(draw::render_grid_png(p, g, {}, {}, nullptr, bad), std::invalid_argument);
  bad = style;
  BBox flat;
  flat.add({0, 0});
  flat.add({1, 0});
  bad.zoom = flat;
  EXPECT_THROW(draw::render_grid_png(p, g, {}, {}, nullptr, bad), std::invalid_argument);
  const OceanMesh m = bsgen::test::grid_mesh(4, 4);
  std::vector<double> values(m.num_triangles() + 3, 0.5);
  EXPECT_THROW(draw::render_mesh_png(p, m, &values, nullptr, style, ""), std::invalid_argument);
  EXPECT_THROW(draw::render_stages_png(p, {}, nullptr, style, ""), std::invalid_argument);
  EXPECT_THROW(draw::render_stages_png(p, {{"null", draw::MeshPanel{}}}, nullptr, style, ""), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(p)); // nothing written by a refused call
  // An unwritable path is a runtime_error.
  EXPECT_THROW(draw::render_grid_png((dir / "no" / "such" / "x.png").string(), g, {}, {}, nullptr, style),
               std::runtime_error);
}

TEST(PictureMesh, ColourMapFollowsTheValues) {
  TempDir dir;
  const OceanMesh m = bsgen::test::grid_mesh(8, 8); // [0, 8]², depth 10 + x
  std::vector<double> values(m.num_triangles());
  for (std::size_t t = 0; t < values.size(); ++t) {
    const auto& tri = m.triangles[t];
    const double cx = (m.xy[tri[0]].x + m.xy[tri[1]].x + m.xy[tri[2]].x) / 3.0;
    values[t] = cx < 4.0 ? 0.0 : 1.0;
  }
  draw::PictureStyle style;
  style.width = 500;
  style.value_label = "quality";
  const auto path = dir / "values.png";
  draw::render_mesh_png(path.string(), m, &values, nullptr, style, "values");
  Image img(path);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img.width(), 500);
  // Sample the middle of each half, between element edges (cells are ~60 px): viridis(0) dark violet, (1) yellow.
  const int y = img.height() / 2 - 10;
  const auto left = img.at(img.width() / 4 + 7, y), right = img.at(3 * img.width() / 4 + 7, y);
  const auto lo = draw::viridis(0.0), hi = draw::viridis(1.0);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(left[c], 255 * lo[c], 25) << c;
    EXPECT_NEAR(right[c], 255 * hi[c], 25) << c;
  }
  // Log scale with a NaN value renders too (NaN grey).
  values[0] = std::nan("");
  for (double& v : values)
    if (v == 0.0) v = 1e-3;
  style.log_scale = true;
  draw::render_mesh_png(path.string(), m, &values, nullptr, style, "log");
  EXPECT_TRUE(read_header(path).signature);
}

TEST(PictureColours, ViridisAndClassColours) {
  const auto a = draw::viridis(0.0), b = draw::viridis(1.0), mid = draw::viridis(0.5);
  EXPECT_LT(a[1], 0.05); // dark violet
  EXPECT_GT(b[0], 0.95); // yellow
  EXPECT_NEAR(mid[1], 0.567, 1e-9);
  // Perceptual order: luminance grows monotonically.
  double prev = -1.0;
  for (int k = 0; k <= 20; ++k) {
    const auto c = draw::viridis(k / 20.0);
    const double lum = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
    EXPECT_GT(lum, prev);
    prev = lum;
  }
  // Consecutive classes differ clearly; none is as saturated a red as the mask colour.
  for (int k = 0; k < 200; ++k) {
    const auto c = draw::class_colour(k), d = draw::class_colour(k + 1);
    const double dist = std::abs(c[0] - d[0]) + std::abs(c[1] - d[1]) + std::abs(c[2] - d[2]);
    EXPECT_GT(dist, 0.2) << k;
    EXPECT_FALSE(c[0] > 0.8 && c[1] < 0.3 && c[2] < 0.3) << k;
    EXPECT_GT(c[0] + c[1] + c[2], 1.2) << k; // light enough for dark edges
  }
}

TEST(PictureHistogram, BarsAndSize) {
  TempDir dir;
  const std::array<std::size_t, 10> bins{0, 0, 1, 3, 10, 40, 100, 300, 900, 400};
  const auto path = dir / "hist.png";
  draw::render_histogram_png(path.string(), bins, "Quality");
  const PngHeader h = read_header(path);
  EXPECT_TRUE(h.signature);
  EXPECT_EQ(h.width, 900u);
  EXPECT_EQ(h.height, 540u);
  Image img(path);
  // The tallest bar (bin 8) reaches the upper half of the plot; the empty bin 0 column stays white there.
  const int x8 = 80 + int(8.5 * (900 - 80 - 24) / 10.0), x0 = 80 + int(0.5 * (900 - 80 - 24) / 10.0);
  const auto bar = img.at(x8, 300), empty = img.at(x0, 300);
  EXPECT_LT(bar[2], 200); // viridis, not white
  EXPECT_EQ(empty[0] + empty[1] + empty[2] > 700, true);
}
