#include "bsgen/draw/picture.hpp"

#include "bsgen/draw/cairo_png.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>

#include <cairo.h>

#include "bsgen/io/atomic_file.hpp"

namespace bsgen::draw {

namespace {

using Rgb = std::array<double, 3>;

constexpr Rgb kMasked{0.90, 0.11, 0.09};     // Fig. 7 red
constexpr Rgb kEdge{0.08, 0.08, 0.10};       // block edges
constexpr Rgb kElement{0.15, 0.15, 0.18};    // element edges (drawn with alpha)
constexpr Rgb kCoast{0.05, 0.16, 0.50};      // the true coastline
constexpr Rgb kWater{0.80, 0.88, 0.96};      // plain mesh fill
constexpr Rgb kNoValue{0.82, 0.82, 0.82};    // NaN cell values
constexpr double kMinElementSpacingPx = 3.0; // below this, element edges would only darken the fill
constexpr double kFaintSidePx = 4.0;         // block sides shorter than this are drawn faint
constexpr int kMaxPixels = 16384;
constexpr double kMaxDevice = 4.0e6; // Cairo's fixed point needs |device coordinates| well below 2^23

// ---------------------------------------------------------------------------------------------------------------
// Cairo resources and output

using cairo::check_status;
using cairo::ContextPtr;
using cairo::set_rgb;
using cairo::SurfacePtr;
using cairo::text;

struct Canvas {
  SurfacePtr surface;
  ContextPtr cr;
  int width = 0;
  int height = 0;
};

Canvas make_canvas(int width, int height, const std::string& path) {
  Canvas c;
  c.width = width;
  c.height = height;
  c.surface.reset(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
  check_status(cairo_surface_status(c.surface.get()), path, "cannot create image");
  c.cr.reset(cairo_create(c.surface.get()));
  check_status(cairo_status(c.cr.get()), path, "cannot create drawing context");
  cairo_set_source_rgb(c.cr.get(), 1.0, 1.0, 1.0);
  cairo_paint(c.cr.get());
  cairo_set_line_join(c.cr.get(), CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(c.cr.get(), CAIRO_LINE_CAP_ROUND);
  return c;
}

void write_png(Canvas& c, const std::string& path) { cairo::write_png_atomically(c.surface.get(), c.cr.get(), path); }

// ---------------------------------------------------------------------------------------------------------------
// Geometry of the view

/// World → device: x' = ox + s·(x − x0), y' = oy − s·(y − y0) (north up).
struct View {
  BBox world;     ///< what is shown
  BBox cull;      ///< world box slightly larger than the plot, for culling
  double s = 1.0; ///< pixels per world unit
  double ox = 0.0, oy = 0.0;
  double px = 0, py = 0, pw = 0, ph = 0; ///< plot rectangle in device pixels (clip)
  double km_per_unit = 0.001;

  Vec2 map(Vec2 p) const {
    const double x = std::clamp(ox + s * (p.x - world.lo.x), -kMaxDevice, kMaxDevice);
    const double y = std::clamp(oy - s * (p.y - world.lo.y), -kMaxDevice, kMaxDevice);
    return {x, y};
  }
  bool visible(const BBox& b) const {
    return !(b.hi.x < cull.lo.x || b.lo.x > cull.hi.x || b.hi.y < cull.lo.y || b.lo.y > cull.hi.y);
  }
  void move(cairo_t* cr, Vec2 p) const {
    const Vec2 d = map(p);
    cairo_move_to(cr, d.x, d.y);
  }
  void line(cairo_t* cr, Vec2 p) const {
    const Vec2 d = map(p);
    cairo_line_to(cr, d.x, d.y);
  }
};

double km_per_unit(const CoordinateSystem& crs, const BBox& box) {
  if (crs.kind != CoordinateKind::Geographic) return 0.001;
  // Degrees: the east-west length of a degree at the view's mid latitude (the scale bar runs east-west).
  const double lat = 0.5 * (box.lo.y + box.hi.y) * M_PI / 180.0;
  return 6371.0 * M_PI / 180.0 * std::max(0.05, std::cos(lat));
}

void check_style(const PictureStyle& style) {
  if (style.width < 64 || style.width > kMaxPixels)
    throw std::invalid_argument("picture width " + std::to_string(style.width) + " outside 64 … 16384");
  if (style.height != 0 && (style.height < 64 || style.height > kMaxPixels))
    throw std::invalid_argument("picture height " + std::to_string(style.height) + " outside 64 … 16384 (or 0)");
  if (style.zoom) {
    const BBox& z = *style.zoom;
    if (!is_finite(z.lo) || !is_finite(z.hi) || !(z.hi.x > z.lo.x) || !(z.hi.y > z.lo.y))
      throw std::invalid_argument("zoom box must be finite with positive width and height");
  }
  if (style.value_min && style.value_max && !(*style.value_max > *style.value_min))
    throw std::invalid_argument("colour range: value_max must exceed value_min");
}

/// The shown world box: the zoom, else the content box padded to a positive size.
BBox view_box(const BBox& content, const PictureStyle& style) {
  if (style.zoom) return *style.zoom;
  BBox b = content;
  const double pad = 1e-9 * std::max({1.0, std::abs(b.lo.x), std::abs(b.lo.y), std::abs(b.hi.x), std::abs(b.hi.y)});
  if (!(b.hi.x - b.lo.x > pad)) b.lo.x -= pad, b.hi.x += pad;
  if (!(b.hi.y - b.lo.y > pad)) b.lo.y -= pad, b.hi.y += pad;
  return b;
}

/// Fits `world` into the rectangle (x, y, w, h) with equal aspect, centred.
View fit_view(const BBox& world, double x, double y, double w, double h, double kmpu) {
  View v;
  v.world = world;
  const Vec2 size = world.size();
  v.s = std::min(w / size.x, h / size.y);
  const double dw = size.x * v.s, dh = size.y * v.s;
  v.px = x + 0.5 * (w - dw);
  v.py = y + 0.5 * (h - dh);
  v.pw = dw;
  v.ph = dh;
  v.ox = v.px;
  v.oy = v.py + dh;
  const double slack = 2.0 / v.s; // two pixels: strokes reaching into the plot
  v.cull.lo = world.lo - Vec2{slack, slack};
  v.cull.hi = world.hi + Vec2{slack, slack};
  v.km_per_unit = kmpu;
  return v;
}

/// The plot height a width `w` gives for the world's aspect, limited to 3 w (very tall domains get a narrower plot).
double auto_plot_height(const BBox& world, double w) {
  const Vec2 size = world.size();
  return std::min(3.0 * w, w * size.y / size.x);
}

// ---------------------------------------------------------------------------------------------------------------
// Text, scale bar, colour bar

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

/// A "nice" length 1, 2 or 5 × 10^k not above `target`.
double nice_length(double target) {
  const double p = std::pow(10.0, std::floor(std::log10(target)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= target) return m * p;
  return p;
}

void scale_bar(cairo_t* cr, const View& v, double x, double y, double font) {
  const double world_km = v.pw / v.s * v.km_per_unit;
  if (!(world_km > 0.0) || !std::isfinite(world_km)) return;
  const double km = nice_length(0.22 * world_km);
  const double len = km / v.km_per_unit * v.s;
  const double h = 0.35 * font;
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, x, y - h, len, h);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 1, 1, 1); // alternating halves read as a classic map scale
  cairo_rectangle(cr, x + 0.5 * len + 1, y - h + 1, 0.5 * len - 2, h - 2);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  const std::string label = km >= 1.0 ? format_number(km) + " km" : format_number(km * 1000.0) + " m";
  text(cr, label, x + len + 0.5 * font, y, 0.9 * font, false, 0.0);
}

struct ValueMap {
  double lo = 0.0, hi = 1.0;
  bool log = false;
  /// t in [0, 1] for value x, NaN when x has no colour.
  double t(double x) const {
    if (log) x = x > 0.0 ? std::log10(x) : std::numeric_limits<double>::quiet_NaN();
    if (!std::isfinite(x)) return std::numeric_limits<double>::quiet_NaN();
    return std::clamp((x - lo) / (hi - lo), 0.0, 1.0);
  }
  double value(double t) const {
    const double x = lo + t * (hi - lo);
    return log ? std::pow(10.0, x) : x;
  }
};

ValueMap value_map(const std::vector<double>& values, const PictureStyle& style) {
  ValueMap m;
  m.log = style.log_scale;
  double lo = INFINITY, hi = -INFINITY;
  for (double x : values) {
    if (m.log) x = x > 0.0 ? std::log10(x) : NAN;
    if (!std::isfinite(x)) continue;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  auto tr = [&](double x) { return m.log ? std::log10(x) : x; };
  if (style.value_min) lo = tr(*style.value_min);
  if (style.value_max) hi = tr(*style.value_max);
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0.0, hi = 1.0;
  if (!(hi > lo)) hi = lo + 1.0;
  m.lo = lo;
  m.hi = hi;
  return m;
}

void colour_bar(cairo_t* cr, const ValueMap& m, const std::string& label, double x, double y, double w, double font) {
  const double h = 0.7 * font;
  const int steps = 64;
  for (int k = 0; k < steps; ++k) {
    set_rgb(cr, viridis((k + 0.5) / steps));
    cairo_rectangle(cr, x + w * k / steps, y - h, w / steps + 0.6, h);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, x, y - h, w, h);
  cairo_stroke(cr);
  text(cr, format_number(m.value(0.0)), x - 0.4 * font, y, 0.85 * font, false, 1.0);
  text(cr, format_number(m.value(1.0)), x + w + 0.4 * font, y, 0.85 * font, false, 0.0);
  if (!label.empty())
    text(cr, label + (m.log ? " (log scale)" : ""), x + 0.5 * w, y - h - 0.35 * font, 0.85 * font, false, 0.5);
}

// ---------------------------------------------------------------------------------------------------------------
// Line widths

/// Block edges: a twelfth of a block, kept between a hairline and a bold line.
double block_width(double block_px) { return std::clamp(block_px / 12.0, 0.35, 2.5); }
double element_width(double element_px) { return std::clamp(element_px / 12.0, 0.25, 0.9); }

/// Element edges: when asked for and the typical (median) element is ≥ 3 px across, or forced.
bool show_elements(const PictureStyle& style, double element_px) {
  return style.draw_elements && (style.force_elements || element_px >= kMinElementSpacingPx);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

void stroke(cairo_t* cr, const Rgb& c, double alpha, double width) {
  cairo_set_source_rgba(cr, c[0], c[1], c[2], alpha);
  cairo_set_line_width(cr, width);
  cairo_stroke(cr);
}

void draw_coast(cairo_t* cr, const View& v, const Coastline* coast, double block_px) {
  if (!coast || coast->empty()) return;
  for (const CoastSegment& s : coast->segments()) {
    BBox b;
    b.add(s.a);
    b.add(s.b);
    if (!v.visible(b)) continue;
    v.move(cr, s.a);
    v.line(cr, s.b);
  }
  stroke(cr, kCoast, 1.0, std::clamp(0.7 * block_width(block_px), 0.5, 1.4));
}

// ---------------------------------------------------------------------------------------------------------------
// Block grid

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

void side_path(cairo_t* cr, const View& v, const BlockGrid& g, int f, int s) {
  for (int t = 0; t < g.n; ++t) {
    const auto ij = side_cell(g.n, static_cast<Side>(s), t);
    const Vec2 p = g.xy[g.node(f, ij[0], ij[1])];
    t == 0 ? v.move(cr, p) : v.line(cr, p);
  }
}

void draw_grid(cairo_t* cr, const View& v, const BlockGrid& g, std::span<const std::uint8_t> active,
               std::span<const int> rank, const Coastline* coast, const PictureStyle& style) {
  const int nf = g.num_fragments();
  const int n = g.n;
  const std::size_t U = static_cast<std::size_t>(g.triangles_per_fragment());
  std::vector<BBox> box(nf);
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
  const double block_px = median(size_px);
  const double element_px = block_px / (n - 1);

  // Fills: one path per colour (rank or fragment); a fragment is one polygon, so shared sides leave no seams.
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

  // Masked triangles in red on top, all in one path.
  if (!active.empty()) {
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

  // Element edges as grid lines (rows, columns, SE–NW diagonals): 3n polylines per fragment instead of 3U segments.
  // Only when the typical element is large enough to be seen: in an overview, lines in the few large blocks would
  // just grey out their colour and hide the block structure.
  if (show_elements(style, element_px)) {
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

  // Block edges once per side; sides between ranks and on the domain boundary bolder, sides shorter than a few pixels
  // faint (where blocks are tiny, full-strength lines would merge into a black smudge).
  if (style.draw_block_edges) {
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
  draw_coast(cr, v, coast, block_px);
}

// ---------------------------------------------------------------------------------------------------------------
// Triangle mesh

void check_mesh(const OceanMesh& m, const std::vector<double>* values) {
  if (m.triangles.empty()) throw std::invalid_argument("picture of an empty mesh");
  for (const auto& t : m.triangles)
    for (int v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= m.xy.size())
        throw std::invalid_argument("mesh: node index out of range");
  if (values && values->size() != m.triangles.size())
    throw std::invalid_argument("cell values: " + std::to_string(values->size()) + " entries for " +
                                std::to_string(m.triangles.size()) + " triangles");
}

BBox mesh_box(const OceanMesh& m) {
  BBox b;
  for (const auto& t : m.triangles)
    for (int v : t)
      b.add(m.xy[v]);
  return b;
}

/// Each undirected edge once (a < b), flagged when only one triangle / quad has it (the boundary).
struct EdgeList {
  std::vector<std::array<int, 2>> edges;
  std::vector<std::uint8_t> boundary;
};

template <std::size_t K> EdgeList unique_edges(const std::vector<std::array<int, K>>& cells) {
  std::vector<std::uint64_t> keys;
  keys.reserve(cells.size() * K);
  for (const auto& c : cells)
    for (std::size_t k = 0; k < K; ++k) {
      const auto a = static_cast<std::uint32_t>(c[k]), b = static_cast<std::uint32_t>(c[(k + 1) % K]);
      keys.push_back(static_cast<std::uint64_t>(std::min(a, b)) << 32 | std::max(a, b));
    }
  std::sort(keys.begin(), keys.end());
  EdgeList out;
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j] == keys[i])
      ++j;
    out.edges.push_back({static_cast<int>(keys[i] >> 32), static_cast<int>(keys[i] & 0xffffffffu)});
    out.boundary.push_back(j - i == 1);
    i = j;
  }
  return out;
}

/// Adds the boundary (or interior) edges in view; returns whether any was added.
bool edge_paths(cairo_t* cr, const View& v, const std::vector<Vec2>& xy, const EdgeList& e, bool boundary) {
  bool any = false;
  for (std::size_t k = 0; k < e.edges.size(); ++k) {
    if (static_cast<bool>(e.boundary[k]) != boundary) continue;
    const Vec2 a = xy[e.edges[k][0]], b = xy[e.edges[k][1]];
    BBox box;
    box.add(a);
    box.add(b);
    if (!v.visible(box)) continue;
    v.move(cr, a);
    v.line(cr, b);
    any = true;
  }
  return any;
}

void draw_mesh(cairo_t* cr, const View& v, const OceanMesh& m, const std::vector<double>* values, const ValueMap* vmap,
               const Coastline* coast, const PictureStyle& style) {
  const std::size_t nt = m.triangles.size();
  std::vector<BBox> box(nt);
  std::vector<double> area(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = m.triangles[t];
    for (int k : tri)
      box[t].add(m.xy[k]);
    area[t] = 0.5 * std::abs(orient2d(m.xy[tri[0]], m.xy[tri[1]], m.xy[tri[2]]));
  }
  // Edge length of an equilateral triangle of the median area.
  const double element_px = std::sqrt(4.0 / std::sqrt(3.0) * median(area)) * v.s;

  auto tri_path = [&](std::size_t t) {
    const auto& tri = m.triangles[t];
    v.move(cr, m.xy[tri[0]]), v.line(cr, m.xy[tri[1]]), v.line(cr, m.xy[tri[2]]);
    cairo_close_path(cr);
  };
  if (values && vmap) {
    // 256 colour classes + NaN, one path each (counting sort keeps triangle order inside a class).
    constexpr int kClasses = 256;
    std::vector<int> cls(nt);
    std::vector<std::size_t> start(kClasses + 2, 0);
    for (std::size_t t = 0; t < nt; ++t) {
      const double tt = vmap->t((*values)[t]);
      cls[t] = std::isfinite(tt) ? std::min(kClasses - 1, static_cast<int>(tt * kClasses)) : kClasses;
      ++start[cls[t] + 1];
    }
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<std::size_t> order(nt);
    std::vector<std::size_t> pos(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
      order[pos[cls[t]]++] = t;
    // Antialiased fills of neighbouring classes would leave light seams along every shared edge; aliased fills tile
    // exactly (the boundary is stroked on top).
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
    for (int c = 0; c <= kClasses; ++c) {
      bool any = false;
      for (std::size_t k = start[c]; k < start[c + 1]; ++k)
        if (v.visible(box[order[k]])) tri_path(order[k]), any = true;
      if (!any) continue;
      set_rgb(cr, c == kClasses ? kNoValue : viridis((c + 0.5) / kClasses));
      cairo_fill(cr);
    }
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
  } else {
    for (std::size_t t = 0; t < nt; ++t)
      if (v.visible(box[t])) tri_path(t);
    set_rgb(cr, kWater);
    cairo_fill(cr);
  }
  const EdgeList edges = unique_edges(m.triangles);
  if (show_elements(style, element_px) && edge_paths(cr, v, m.xy, edges, false))
    stroke(cr, kElement, values ? 0.45 : 0.75, element_width(element_px));
  edge_paths(cr, v, m.xy, edges, true);
  stroke(cr, kEdge, 1.0, std::clamp(block_width(4.0 * element_px), 0.6, 1.5));
  draw_coast(cr, v, coast, 4.0 * element_px);
}

// ---------------------------------------------------------------------------------------------------------------
// Quad mesh

void check_quads(const QuadMesh& m) {
  if (m.quads.empty()) throw std::invalid_argument("picture of an empty quad mesh");
  for (const auto& q : m.quads)
    for (int v : q)
      if (v < 0 || static_cast<std::size_t>(v) >= m.xy.size())
        throw std::invalid_argument("quad mesh: node index out of range");
}

BBox quads_box(const QuadMesh& m) {
  BBox b;
  for (const auto& q : m.quads)
    for (int v : q)
      b.add(m.xy[v]);
  return b;
}

void draw_quads(cairo_t* cr, const View& v, const QuadMesh& m, const Coastline* coast, const PictureStyle& style) {
  const std::size_t nq = m.quads.size();
  std::vector<double> size_px(nq);
  for (std::size_t q = 0; q < nq; ++q) {
    const auto c = m.corners(q);
    BBox b;
    for (const Vec2& p : c)
      b.add(p);
    size_px[q] = std::sqrt(std::abs(0.5 * cross(c[2] - c[0], c[3] - c[1]))) * v.s;
    if (!v.visible(b)) continue;
    v.move(cr, c[0]), v.line(cr, c[1]), v.line(cr, c[2]), v.line(cr, c[3]);
    cairo_close_path(cr);
    set_rgb(cr, class_colour(static_cast<int>(q)));
    cairo_fill(cr);
  }
  const double block_px = median(size_px);
  const EdgeList edges = unique_edges(m.quads);
  const double w = block_width(block_px);
  if (style.draw_block_edges) {
    edge_paths(cr, v, m.xy, edges, false);
    stroke(cr, kEdge, 1.0, w);
  }
  edge_paths(cr, v, m.xy, edges, true);
  stroke(cr, kEdge, 1.0, std::min(2.0 * w, w + 1.5));
  draw_coast(cr, v, coast, block_px);
}

// ---------------------------------------------------------------------------------------------------------------
// Single-plot figures

double font_for(int width) { return std::clamp(width / 60.0, 11.0, 30.0); }

/// Lays out title / plot / footer for `world` and runs `draw` clipped to the plot; footer(cr, view, y, font) draws
/// below it.
template <class Draw, class Footer>
void single_figure(const std::string& path, const BBox& world, double kmpu, const PictureStyle& style,
                   std::string_view title, bool wide_footer, Draw&& draw, Footer&& footer) {
  const double font = font_for(style.width);
  const double margin = std::round(0.9 * font);
  const double title_h = title.empty() ? 0.0 : std::round(1.8 * font);
  const double footer_h = (style.scale_bar || wide_footer) ? std::round((wide_footer ? 2.6 : 1.8) * font) : 0.0;
  const double pw = style.width - 2 * margin;
  double ph = style.height > 0 ? style.height - 2 * margin - title_h - footer_h : auto_plot_height(world, pw);
  if (ph < 16.0) throw std::invalid_argument("picture height too small for its title and scale bar");
  const int height = style.height > 0
                         ? style.height
                         : std::min(kMaxPixels, static_cast<int>(std::ceil(ph + 2 * margin + title_h + footer_h)));
  ph = height - 2 * margin - title_h - footer_h;
  Canvas c = make_canvas(style.width, height, path);
  cairo_t* cr = c.cr.get();
  const View v = fit_view(world, margin, margin + title_h, pw, ph, kmpu);
  if (!title.empty()) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, std::string(title), margin, margin + 1.2 * font, 1.15 * font, true, 0.0);
  }
  cairo_save(cr);
  cairo_rectangle(cr, v.px, v.py, v.pw, v.ph);
  cairo_clip(cr);
  draw(cr, v);
  cairo_restore(cr);
  const double fy = margin + title_h + ph; // footer top
  if (style.scale_bar) scale_bar(cr, v, margin, fy + (wide_footer ? 2.0 : 1.4) * font, font);
  footer(cr, v, fy, font);
  write_png(c, path);
}

void no_footer(cairo_t*, const View&, double, double) {}

} // namespace

// ---------------------------------------------------------------------------------------------------------------
// Public colour helpers

std::array<double, 3> viridis(double t) {
  // matplotlib's viridis at t = 0, 0.1, …, 1.
  static constexpr std::array<std::array<double, 3>, 11> table{{{0.267, 0.005, 0.329},
                                                                {0.283, 0.141, 0.458},
                                                                {0.254, 0.265, 0.530},
                                                                {0.207, 0.372, 0.553},
                                                                {0.164, 0.471, 0.558},
                                                                {0.128, 0.567, 0.551},
                                                                {0.135, 0.659, 0.518},
                                                                {0.267, 0.749, 0.441},
                                                                {0.478, 0.821, 0.318},
                                                                {0.741, 0.873, 0.150},
                                                                {0.993, 0.906, 0.144}}};
  if (std::isnan(t)) return kNoValue;
  t = std::clamp(t, 0.0, 1.0) * 10.0;
  const int k = std::min(9, static_cast<int>(t));
  const double u = t - k;
  Rgb out;
  for (int c = 0; c < 3; ++c)
    out[c] = (1.0 - u) * table[k][c] + u * table[k + 1][c];
  return out;
}

std::array<double, 3> class_colour(int k) {
  // Golden-ratio hue steps never repeat and keep consecutive classes far apart on the hue circle; three
  // saturation/value levels separate classes whose hues come close again after many steps.
  constexpr double phi = 0.6180339887498949;
  const double h = std::fmod(0.11 + phi * static_cast<double>(std::max(0, k)), 1.0) * 6.0;
  static constexpr double sat[3] = {0.45, 0.30, 0.55};
  static constexpr double val[3] = {0.97, 0.90, 0.86};
  const double s = sat[k % 3], v = val[k % 3];
  const int i = static_cast<int>(h) % 6;
  const double f = h - std::floor(h);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (i) {
  case 0: return {v, t, p};
  case 1: return {q, v, p};
  case 2: return {p, v, t};
  case 3: return {p, q, v};
  case 4: return {t, p, v};
  default: return {v, p, q};
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Public renderers

void render_grid_png(const std::string& path, const BlockGrid& grid, std::span<const std::uint8_t> active,
                     std::span<const int> rank, const Coastline* coast, const PictureStyle& style,
                     std::string_view title) {
  check_style(style);
  check_grid(grid, active, rank);
  const BBox world = view_box(grid_box(grid), style);
  single_figure(
      path, world, km_per_unit(grid.crs, world), style, title, false,
      [&](cairo_t* cr, const View& v) { draw_grid(cr, v, grid, active, rank, coast, style); }, no_footer);
}

void render_mesh_png(const std::string& path, const OceanMesh& mesh, const std::vector<double>* cell_values,
                     const Coastline* coast, const PictureStyle& style, std::string_view title) {
  check_style(style);
  check_mesh(mesh, cell_values);
  const BBox world = view_box(mesh_box(mesh), style);
  std::optional<ValueMap> vmap;
  if (cell_values) vmap = value_map(*cell_values, style);
  single_figure(
      path, world, km_per_unit(mesh.crs, world), style, title, vmap.has_value(),
      [&](cairo_t* cr, const View& v) { draw_mesh(cr, v, mesh, cell_values, vmap ? &*vmap : nullptr, coast, style); },
      [&](cairo_t* cr, const View& v, double y, double font) {
        if (!vmap) return;
        const double w = std::min(0.35 * v.pw, 30.0 * font);
        colour_bar(cr, *vmap, style.value_label, style.width - 0.9 * font - 4.0 * font - w, y + 2.0 * font, w, font);
      });
}

void render_quads_png(const std::string& path, const QuadMesh& mesh, const Coastline* coast, const PictureStyle& style,
                      std::string_view title) {
  check_style(style);
  check_quads(mesh);
  const BBox world = view_box(quads_box(mesh), style);
  single_figure(
      path, world, km_per_unit(mesh.crs, world), style, title, false,
      [&](cairo_t* cr, const View& v) { draw_quads(cr, v, mesh, coast, style); }, no_footer);
}

void render_histogram_png(const std::string& path, const std::array<std::size_t, 10>& bins, std::string_view title) {
  constexpr int W = 900, H = 540;
  constexpr double font = 15.0;
  constexpr double left = 80, right = 24, top = 70, bottom = 64;
  Canvas c = make_canvas(W, H, path);
  cairo_t* cr = c.cr.get();
  const std::size_t total = std::accumulate(bins.begin(), bins.end(), std::size_t{0});
  const std::size_t most = *std::max_element(bins.begin(), bins.end());
  // Axis maximum: a nice round number at least the largest bin.
  double ymax = std::max<double>(1.0, static_cast<double>(most));
  const double step = nice_length(ymax / 4.0) * 1.0;
  double tick = step;
  while (ymax / tick > 6.0)
    tick *= 2.0;
  ymax = std::ceil(ymax / tick) * tick;
  const double pw = W - left - right, ph = H - top - bottom;
  cairo_set_source_rgb(cr, 0, 0, 0);
  text(cr, title.empty() ? std::string("Element quality") : std::string(title), left, 30, 1.2 * font, true, 0.0);
  text(cr, std::to_string(total) + " elements", left, 52, 0.9 * font, false, 0.0);
  cairo_set_line_width(cr, 1.0);
  for (double y = 0.0; y <= ymax + 0.5 * tick; y += tick) { // grid lines and count labels
    const double py = std::round(top + ph - y / ymax * ph) + 0.5;
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_move_to(cr, left, py);
    cairo_line_to(cr, left + pw, py);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", y);
    text(cr, buf, left - 8, py + 0.35 * font, 0.85 * font, false, 1.0);
  }
  const double bw = pw / 10.0;
  for (int k = 0; k < 10; ++k) {
    const double h = static_cast<double>(bins[k]) / ymax * ph;
    set_rgb(cr, viridis((k + 0.5) / 10.0));
    cairo_rectangle(cr, left + k * bw + 3, top + ph - h, bw - 6, h);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    if (bins[k] > 0) text(cr, std::to_string(bins[k]), left + (k + 0.5) * bw, top + ph - h - 5, 0.8 * font, false, 0.5);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, left, top + ph + 0.5);
  cairo_line_to(cr, left + pw, top + ph + 0.5);
  cairo_stroke(cr);
  for (int k = 0; k <= 10; ++k) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "%.1f", k / 10.0);
    text(cr, buf, left + k * bw, top + ph + 1.3 * font, 0.85 * font, false, 0.5);
  }
  text(cr, "quality (mean ratio)", left + 0.5 * pw, H - 14, 0.9 * font, false, 0.5);
  write_png(c, path);
}

void render_stages_png(const std::string& path, const std::vector<StagePanel>& panels, const Coastline* coast,
                       const PictureStyle& style, std::string_view title) {
  check_style(style);
  if (panels.empty()) throw std::invalid_argument("stage figure without panels");
  BBox content;
  CoordinateSystem crs;
  for (const StagePanel& p : panels) {
    BBox b;
    if (const auto* m = std::get_if<MeshPanel>(&p.content)) {
      if (!m->mesh) throw std::invalid_argument("stage panel '" + p.title + "' has no mesh");
      check_mesh(*m->mesh, m->cell_values);
      b = mesh_box(*m->mesh);
      crs = m->mesh->crs;
    } else if (const auto* q = std::get_if<QuadPanel>(&p.content)) {
      if (!q->mesh) throw std::invalid_argument("stage panel '" + p.title + "' has no quad mesh");
      check_quads(*q->mesh);
      b = quads_box(*q->mesh);
      crs = q->mesh->crs;
    } else {
      const auto& g = std::get<GridPanel>(p.content);
      if (!g.grid) throw std::invalid_argument("stage panel '" + p.title + "' has no grid");
      check_grid(*g.grid, g.active, g.rank);
      b = grid_box(*g.grid);
      crs = g.grid->crs;
    }
    content.add(b.lo);
    content.add(b.hi);
  }
  const BBox world = view_box(content, style);
  const int cols = std::min<int>(3, static_cast<int>(panels.size()));
  const int rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
  const double font = font_for(style.width) * 0.8;
  const double margin = std::round(0.9 * font), gap = std::round(1.2 * font);
  const double title_h = title.empty() ? 0.0 : std::round(1.9 * font);
  const double label_h = std::round(1.6 * font);
  const double footer_h = style.scale_bar ? std::round(1.8 * font) : 0.0;
  const double pw = (style.width - 2 * margin - (cols - 1) * gap) / cols;
  const double fixed = 2 * margin + title_h + footer_h + rows * label_h + (rows - 1) * gap;
  double ph = style.height > 0 ? (style.height - fixed) / rows : auto_plot_height(world, pw);
  if (!(ph >= 16.0)) throw std::invalid_argument("stage figure height too small for its panels");
  const int height =
      style.height > 0 ? style.height : std::min(kMaxPixels, static_cast<int>(std::ceil(fixed + rows * ph)));
  ph = (height - fixed) / rows;
  Canvas c = make_canvas(style.width, height, path);
  cairo_t* cr = c.cr.get();
  if (!title.empty()) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, std::string(title), margin, margin + 1.25 * font, 1.2 * font, true, 0.0);
  }
  const double kmpu = km_per_unit(crs, world);
  View last;
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const int r = static_cast<int>(k) / cols, col = static_cast<int>(k) % cols;
    const double x = margin + col * (pw + gap);
    const double y = margin + title_h + r * (label_h + ph + gap);
    const View v = fit_view(world, x, y + label_h, pw, ph, kmpu);
    last = v;
    cairo_set_source_rgb(cr, 0, 0, 0);
    std::string label = "(a) "; // built in place: GCC 12 warns (-Wrestrict, falsely) on chained concatenation
    label[1] = static_cast<char>('a' + k % 26);
    label += panels[k].title;
    text(cr, label, x, y + 1.15 * font, font, false, 0.0);
    cairo_save(cr);
    cairo_rectangle(cr, v.px, v.py, v.pw, v.ph);
    cairo_clip(cr);
    const StagePanel& p = panels[k];
    if (const auto* m = std::get_if<MeshPanel>(&p.content)) {
      std::optional<ValueMap> vmap;
      if (m->cell_values) vmap = value_map(*m->cell_values, style);
      draw_mesh(cr, v, *m->mesh, m->cell_values, vmap ? &*vmap : nullptr, coast, style);
    } else if (const auto* q = std::get_if<QuadPanel>(&p.content)) {
      draw_quads(cr, v, *q->mesh, coast, style);
    } else {
      const auto& g = std::get<GridPanel>(p.content);
      draw_grid(cr, v, *g.grid, g.active, g.rank, coast, style);
    }
    cairo_restore(cr);
    // A thin frame separates the panels.
    cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, x + 0.5, y + label_h + 0.5, pw - 1, ph - 1);
    cairo_stroke(cr);
  }
  if (style.scale_bar) scale_bar(cr, last, margin, height - margin - 0.3 * font, font);
  write_png(c, path);
}

} // namespace bsgen::draw
