#include "bsgen/draw/picture.hpp"

// The picture of the block-structured grid: fragments filled by rank, masked triangles red, element and block edges.

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include <cairo.h>

#include "bsgen/draw/picture_detail.hpp"

namespace bsgen::draw {

namespace detail {

namespace {

/// The fragment's boundary loop (S, E, N, W sides) as a path.
void fragment_outline(cairo_t* cr, const View& v, const BlockGrid& g, int f) {
  const int n = g.n;
  v.move(cr, g.xy[g.node(f, 0, 0)]);
  for (int j = 1; j < n; ++j)
    v.line(cr, g.xy[g.node(f, 0, j)]);
  for (int i = 1; i < n; ++i)
    v.line(cr, g.xy[g.node(f, i, n - 1)]);
  for (int j = n - 2; j >= 0; --j)
    v.line(cr, g.xy[g.node(f, n - 1, j)]);
  for (int i = n - 2; i > 0; --i)
    v.line(cr, g.xy[g.node(f, i, 0)]);
  cairo_close_path(cr);
}

/// Side s (a Side) of fragment f, corner to corner, as an open path.
void side_path(cairo_t* cr, const View& v, const BlockGrid& g, int f, int s) {
  for (int t = 0; t < g.n; ++t) {
    const auto ij = side_cell(g.n, static_cast<Side>(s), t);
    const Vec2 p = g.xy[g.node(f, ij[0], ij[1])];
    t == 0 ? v.move(cr, p) : v.line(cr, p);
  }
}

/// Each fragment's box (from its four sides) and the median fragment's size in pixels (the square root of the area
/// of its corner quad).
struct FragmentSizes {
  std::vector<BBox> box;
  double block_px = 0.0;
};

FragmentSizes fragment_sizes(const View& v, const BlockGrid& g) {
  const int nf = g.num_fragments();
  const int n = g.n;
  FragmentSizes out;
  out.box.resize(nf);
  std::vector<BBox>& box = out.box;
  std::vector<double> size_px(nf);
  for (int f = 0; f < nf; ++f) {
    for (int i : {0, n - 1})
      for (int j = 0; j < n; ++j) {
        box[f].add(g.xy[g.node(f, i, j)]);
        box[f].add(g.xy[g.node(f, j, i)]);
      }
    const Vec2 a = g.xy[g.node(f, 0, 0)], b = g.xy[g.node(f, 0, n - 1)], c = g.xy[g.node(f, n - 1, n - 1)],
               d = g.xy[g.node(f, n - 1, 0)];
    size_px[f] = std::sqrt(std::abs(0.5 * cross(c - a, d - b))) * v.s;
  }
  out.block_px = median(size_px);
  return out;
}

/// Fills the fragments in view with the colour of their rank (of their index when `rank` is empty): one path per
/// colour; a fragment is one polygon, so shared sides leave no seams.
void fill_fragments(cairo_t* cr, const View& v, const BlockGrid& g, std::span<const int> rank,
                    const std::vector<BBox>& box) {
  const int nf = g.num_fragments();
  std::vector<int> order(nf);
  std::iota(order.begin(), order.end(), 0);
  auto key = [&](int f) { return rank.empty() ? f : rank[f]; };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
  for (std::size_t k = 0; k < order.size();) {
    const int c = key(order[k]);
    bool any = false;
    for (; k < order.size() && key(order[k]) == c; ++k)
      if (v.visible(box[order[k]])) {
        fragment_outline(cr, v, g, order[k]);
        any = true;
      }
    if (!any) continue;
    set_rgb(cr, class_colour(c));
    cairo_fill(cr);
  }
}

/// Fills the masked triangles (active[t] == 0) of the fragments in view red on top, all in one path; a fully masked
/// fragment as its outline, a fully masked cell as one quad.
void fill_masked(cairo_t* cr, const View& v, const BlockGrid& g, std::span<const std::uint8_t> active,
                 const std::vector<BBox>& box) {
  const int nf = g.num_fragments();
  const int n = g.n;
  const std::size_t U = static_cast<std::size_t>(g.triangles_per_fragment());
  bool any = false;
  for (int f = 0; f < nf; ++f) {
    if (!v.visible(box[f])) continue;
    const std::uint8_t* a = active.data() + f * U;
    if (std::none_of(a, a + U, [](std::uint8_t x) { return x == 0; })) continue;
    any = true;
    if (std::all_of(a, a + U, [](std::uint8_t x) { return x == 0; })) {
      fragment_outline(cr, v, g, f);
      continue;
    }
    for (int i = 0; i + 1 < n; ++i)
      for (int j = 0; j + 1 < n; ++j) {
        const std::size_t t = 2 * (static_cast<std::size_t>(i) * (n - 1) + j);
        const Vec2 sw = g.xy[g.node(f, i, j)], se = g.xy[g.node(f, i, j + 1)], nw = g.xy[g.node(f, i + 1, j)],
                   ne = g.xy[g.node(f, i + 1, j + 1)];
        if (!a[t] && !a[t + 1]) { // the whole cell: one quad instead of two triangles
          v.move(cr, sw), v.line(cr, se), v.line(cr, ne), v.line(cr, nw);
          cairo_close_path(cr);
        } else if (!a[t]) {
          v.move(cr, sw), v.line(cr, se), v.line(cr, nw);
          cairo_close_path(cr);
        } else if (!a[t + 1]) {
          v.move(cr, ne), v.line(cr, nw), v.line(cr, se);
          cairo_close_path(cr);
        }
      }
  }
  if (any) {
    set_rgb(cr, kMasked);
    cairo_fill(cr);
  }
}

/// Strokes the element edges of the fragments in view as grid lines (rows, columns, SE–NW diagonals): 3n polylines
/// per fragment instead of 3U segments.
void stroke_element_lines(cairo_t* cr, const View& v, const BlockGrid& g, const std::vector<BBox>& box,
                          double element_px) {
  const int nf = g.num_fragments();
  const int n = g.n;
  bool any = false;
  for (int f = 0; f < nf; ++f) {
    if (!v.visible(box[f])) continue;
    any = true;
    for (int i = 0; i < n; ++i) {
      v.move(cr, g.xy[g.node(f, i, 0)]);
      for (int j = 1; j < n; ++j)
        v.line(cr, g.xy[g.node(f, i, j)]);
      v.move(cr, g.xy[g.node(f, 0, i)]);
      for (int j = 1; j < n; ++j)
        v.line(cr, g.xy[g.node(f, j, i)]);
    }
    for (int d = 1; d <= 2 * n - 3; ++d) { // nodes with i + j = d
      const int i0 = std::max(0, d - (n - 1)), i1 = std::min(d, n - 1);
      v.move(cr, g.xy[g.node(f, i0, d - i0)]);
      for (int i = i0 + 1; i <= i1; ++i)
        v.line(cr, g.xy[g.node(f, i, d - i)]);
    }
  }
  if (any) stroke(cr, kElement, 0.75, element_width(element_px));
}

/// Strokes the block edges once per side; sides between ranks and on the domain boundary bolder, sides shorter than a
/// few pixels faint (where blocks are tiny, full-strength lines would merge into a black smudge).
void stroke_block_edges(cairo_t* cr, const View& v, const BlockGrid& g, std::span<const int> rank,
                        const std::vector<BBox>& box, double block_px) {
  const int nf = g.num_fragments();
  const int n = g.n;
  const double w = block_width(block_px);
  enum Class { Faint, Normal, Bold };
  for (Class pass : {Faint, Normal, Bold}) {
    bool any = false;
    for (int f = 0; f < nf; ++f) {
      if (!v.visible(box[f])) continue;
      for (int s = 0; s < 4; ++s) {
        const int nb = g.fragments[f].sides[s].neighbour;
        if (nb >= 0 && nb < f) continue;
        const auto a = side_cell(n, static_cast<Side>(s), 0), b = side_cell(n, static_cast<Side>(s), n - 1);
        const double len_px = distance(g.xy[g.node(f, a[0], a[1])], g.xy[g.node(f, b[0], b[1])]) * v.s;
        const bool bold = nb < 0 || (!rank.empty() && rank[nb] != rank[f]);
        const Class c = len_px < kFaintSidePx ? Faint : bold ? Bold : Normal;
        if (c != pass) continue;
        side_path(cr, v, g, f, s);
        any = true;
      }
    }
    if (!any) continue;
    if (pass == Faint)
      stroke(cr, kEdge, 0.4, w);
    else
      stroke(cr, kEdge, 1.0, pass == Normal ? w : std::min(2.0 * w, w + 1.5));
  }
}

} // namespace

void check_grid(const BlockGrid& g, std::span<const std::uint8_t> active, std::span<const int> rank) {
  if (g.n < 2 || g.fragments.empty()) throw std::invalid_argument("picture of an empty block grid");
  const std::size_t nf = g.fragments.size();
  if (g.fragment_nodes.size() != nf * static_cast<std::size_t>(g.n) * g.n)
    throw std::invalid_argument("block grid: fragment_nodes size does not match n and N_B");
  for (int v : g.fragment_nodes)
    if (v < 0 || v >= g.num_nodes()) throw std::invalid_argument("block grid: node index out of range");
  if (!active.empty() && active.size() != g.num_triangles())
    throw std::invalid_argument("active flags: " + std::to_string(active.size()) + " entries for " +
                                std::to_string(g.num_triangles()) + " triangles");
  if (!rank.empty() && rank.size() != nf)
    throw std::invalid_argument("ranks: " + std::to_string(rank.size()) + " entries for " + std::to_string(nf) +
                                " fragments");
  for (int r : rank)
    if (r < 0) throw std::invalid_argument("ranks must be ≥ 0");
}

BBox grid_box(const BlockGrid& g) {
  BBox b;
  for (int v : g.fragment_nodes)
    b.add(g.xy[v]);
  return b;
}

void draw_grid(cairo_t* cr, const View& v, const BlockGrid& g, std::span<const std::uint8_t> active,
               std::span<const int> rank, const Coastline* coast, const PictureStyle& style) {
  const FragmentSizes sizes = fragment_sizes(v, g);
  const double block_px = sizes.block_px;
  const double element_px = block_px / (g.n - 1);
  fill_fragments(cr, v, g, rank, sizes.box);
  if (!active.empty()) fill_masked(cr, v, g, active, sizes.box);
  // Element edges only when the typical element is large enough to be seen: in an overview, lines in the few large
  // blocks would just grey out their colour and hide the block structure.
  if (show_elements(style, element_px)) stroke_element_lines(cr, v, g, sizes.box, element_px);
  if (style.draw_block_edges) stroke_block_edges(cr, v, g, rank, sizes.box, block_px);
  draw_coast(cr, v, coast, block_px);
}

} // namespace detail

void render_grid_png(const std::string& path, const BlockGrid& grid, std::span<const std::uint8_t> active,
                     std::span<const int> rank, const Coastline* coast, const PictureStyle& style,
                     std::string_view title) {
  detail::check_style(style);
  detail::check_grid(grid, active, rank);
  const BBox world = detail::view_box(detail::grid_box(grid), style);
  detail::single_figure(
      path, world, detail::km_per_unit(grid.crs, world), style, title, false,
      [&](cairo_t* cr, const detail::View& v) { detail::draw_grid(cr, v, grid, active, rank, coast, style); },
      detail::no_footer);
}

} // namespace bsgen::draw
