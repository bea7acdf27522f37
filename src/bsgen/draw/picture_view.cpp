#include "bsgen/draw/picture_detail.hpp"

// The view of the pictures (world box, fit into the plot, kilometres per unit, the style's checks), the line widths
// and strokes, the coastline, and the base font.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace bsgen::draw::detail {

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

BBox view_box(const BBox& content, const PictureStyle& style) {
  if (style.zoom) return *style.zoom;
  BBox b = content;
  const double pad = 1e-9 * std::max({1.0, std::abs(b.lo.x), std::abs(b.lo.y), std::abs(b.hi.x), std::abs(b.hi.y)});
  if (!(b.hi.x - b.lo.x > pad)) b.lo.x -= pad, b.hi.x += pad;
  if (!(b.hi.y - b.lo.y > pad)) b.lo.y -= pad, b.hi.y += pad;
  return b;
}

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

double auto_plot_height(const BBox& world, double w) {
  const Vec2 size = world.size();
  return std::min(3.0 * w, w * size.y / size.x);
}

double block_width(double block_px) { return std::clamp(block_px / 12.0, 0.35, 2.5); }
double element_width(double element_px) { return std::clamp(element_px / 12.0, 0.25, 0.9); }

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

double font_for(int width) { return std::clamp(width / 60.0, 11.0, 30.0); }

} // namespace bsgen::draw::detail
