#pragma once
// Internal to the pictures of picture.hpp (picture*.cpp): the palette, the view from world to device coordinates, the
// legends, the line widths, the layout of a single-plot figure, and per content (block grid, triangle mesh, quad mesh)
// its checks, its box and its drawing, which the single figures and the stage figure share.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <cairo.h>

#include "bsgen/draw/cairo_png.hpp"
#include "bsgen/draw/picture.hpp"

namespace bsgen::draw::detail {

using Rgb = std::array<double, 3>;

inline constexpr Rgb kMasked{0.90, 0.11, 0.09};     // Fig. 7 red
inline constexpr Rgb kEdge{0.08, 0.08, 0.10};       // block edges
inline constexpr Rgb kElement{0.15, 0.15, 0.18};    // element edges (drawn with alpha)
inline constexpr Rgb kCoast{0.05, 0.16, 0.50};      // the true coastline
inline constexpr Rgb kWater{0.80, 0.88, 0.96};      // plain mesh fill
inline constexpr Rgb kNoValue{0.82, 0.82, 0.82};    // NaN cell values
inline constexpr double kMinElementSpacingPx = 3.0; // below this, element edges would only darken the fill
inline constexpr double kFaintSidePx = 4.0;         // block sides shorter than this are drawn faint
inline constexpr int kMaxPixels = 16384;
inline constexpr double kMaxDevice = 4.0e6; // Cairo's fixed point needs |device coordinates| well below 2^23

// ---------------------------------------------------------------------------------------------------------------
// Cairo resources and output

using cairo::Canvas;
using cairo::make_canvas;
using cairo::set_rgb;
using cairo::text;

/// Encodes the canvas as PNG into `path` (atomically; cairo::write_png_atomically).
inline void write_png(Canvas& c, const std::string& path) {
  cairo::write_png_atomically(c.surface.get(), c.cr.get(), path);
}

// ---------------------------------------------------------------------------------------------------------------
// Geometry of the view (picture_view.cpp)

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

/// Kilometres per world unit: 0.001 for metres; for degrees the east-west length of a degree at the box's mid latitude.
double km_per_unit(const CoordinateSystem& crs, const BBox& box);

/// Throws std::invalid_argument for a size outside 64 … 16384 (height 0 allowed), an empty or non-finite zoom, or a
/// colour range with value_max ≤ value_min.
void check_style(const PictureStyle& style);

/// The shown world box: the zoom, else the content box padded to a positive size.
BBox view_box(const BBox& content, const PictureStyle& style);

/// Fits `world` into the rectangle (x, y, w, h) with equal aspect, centred.
View fit_view(const BBox& world, double x, double y, double w, double h, double kmpu);

/// The plot height a width `w` gives for the world's aspect, limited to 3 w (very tall domains get a narrower plot).
double auto_plot_height(const BBox& world, double w);

// ---------------------------------------------------------------------------------------------------------------
// Text, scale bar, colour bar (picture.cpp)

/// `v` as "%.3g".
std::string format_number(double v);

/// A "nice" length 1, 2 or 5 × 10^k not above `target`.
double nice_length(double target);

/// A scale bar in km (or m) about a fifth of the plot wide, its left end at x and its bottom at y, labelled right.
void scale_bar(cairo_t* cr, const View& v, double x, double y, double font);

/// The map of cell values to colour positions t ∈ [0, 1], linear or log10.
struct ValueMap {
  double lo = 0.0, hi = 1.0;
  bool log = false;
  /// t in [0, 1] for value x, NaN when x has no colour.
  double t(double x) const {
    if (log) x = x > 0.0 ? std::log10(x) : std::numeric_limits<double>::quiet_NaN();
    if (!std::isfinite(x)) return std::numeric_limits<double>::quiet_NaN();
    return std::clamp((x - lo) / (hi - lo), 0.0, 1.0);
  }
  /// The value at t.
  double value(double t) const {
    const double x = lo + t * (hi - lo);
    return log ? std::pow(10.0, x) : x;
  }
};

/// The value map of the style's range, else the finite values' range (log10 with style.log_scale; values ≤ 0 then
/// have no colour), widened to a positive span.
ValueMap value_map(const std::vector<double>& values, const PictureStyle& style);

/// A horizontal viridis bar (x, y − h, w, h) with h = 0.7 font, the range's ends beside it and `label` above.
void colour_bar(cairo_t* cr, const ValueMap& m, const std::string& label, double x, double y, double w, double font);

// ---------------------------------------------------------------------------------------------------------------
// Line widths and strokes (picture_view.cpp)

/// Block edges: a twelfth of a block, kept between a hairline and a bold line.
double block_width(double block_px);
/// Element edges: a twelfth of an element, between 0.25 and 0.9 px.
double element_width(double element_px);

/// Element edges: when asked for and the typical (median) element is ≥ 3 px across, or forced.
bool show_elements(const PictureStyle& style, double element_px);

/// The median of `v` (the upper one for an even count; 0 when empty).
double median(std::vector<double> v);

/// Strokes the current path in colour c with `alpha` and line `width`.
void stroke(cairo_t* cr, const Rgb& c, double alpha, double width);

/// The coastline's segments in view, as a thin dark blue line scaled with `block_px`; nothing when coast is null.
void draw_coast(cairo_t* cr, const View& v, const Coastline* coast, double block_px);

// ---------------------------------------------------------------------------------------------------------------
// Single-plot figures

/// The base font size of a figure `width` pixels wide.
double font_for(int width);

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

/// A footer that draws nothing (single_figure).
inline void no_footer(cairo_t*, const View&, double, double) {}

// ---------------------------------------------------------------------------------------------------------------
// The contents (picture_grid.cpp, picture_mesh.cpp)

/// Throws std::invalid_argument as render_grid_png does for the grid, `active` and `rank`.
void check_grid(const BlockGrid& g, std::span<const std::uint8_t> active, std::span<const int> rank);
/// The box of the fragments' nodes.
BBox grid_box(const BlockGrid& g);
/// The grid as render_grid_png describes it, in view v (the grid checked).
void draw_grid(cairo_t* cr, const View& v, const BlockGrid& g, std::span<const std::uint8_t> active,
               std::span<const int> rank, const Coastline* coast, const PictureStyle& style);

/// Throws std::invalid_argument as render_mesh_png does for the mesh and `values` (may be null).
void check_mesh(const OceanMesh& m, const std::vector<double>* values);
/// The box of the triangles' nodes.
BBox mesh_box(const OceanMesh& m);
/// The mesh as render_mesh_png describes it, in view v, coloured by `vmap` when values and vmap are non-null.
void draw_mesh(cairo_t* cr, const View& v, const OceanMesh& m, const std::vector<double>* values, const ValueMap* vmap,
               const Coastline* coast, const PictureStyle& style);

/// Throws std::invalid_argument as render_quads_png does for the quad mesh.
void check_quads(const QuadMesh& m);
/// The box of the quads' nodes.
BBox quads_box(const QuadMesh& m);
/// The quad mesh as render_quads_png describes it, in view v.
void draw_quads(cairo_t* cr, const View& v, const QuadMesh& m, const Coastline* coast, const PictureStyle& style);

} // namespace bsgen::draw::detail
