#include "bsgen/draw/picture.hpp"

// The bar chart of the element-quality histogram.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include <cairo.h>

#include "bsgen/draw/picture_detail.hpp"

namespace bsgen::draw {

void render_histogram_png(const std::string& path, const std::array<std::size_t, 10>& bins, std::string_view title) {
  constexpr int W = 900, H = 540;
  constexpr double font = 15.0;
  constexpr double left = 80, right = 24, top = 70, bottom = 64;
  cairo::Canvas c = cairo::make_canvas(W, H, path);
  cairo_t* cr = c.cr.get();
  const std::size_t total = std::accumulate(bins.begin(), bins.end(), std::size_t{0});
  const std::size_t most = *std::max_element(bins.begin(), bins.end());
  // Axis maximum: a nice round number at least the largest bin.
  double ymax = std::max<double>(1.0, static_cast<double>(most));
  const double step = detail::nice_length(ymax / 4.0) * 1.0;
  double tick = step;
  while (ymax / tick > 6.0)
    tick *= 2.0;
  ymax = std::ceil(ymax / tick) * tick;
  const double pw = W - left - right, ph = H - top - bottom;
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo::text(cr, title.empty() ? std::string("Element quality") : std::string(title), left, 30, 1.2 * font, true, 0.0);
  cairo::text(cr, std::to_string(total) + " elements", left, 52, 0.9 * font, false, 0.0);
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
    cairo::text(cr, buf, left - 8, py + 0.35 * font, 0.85 * font, false, 1.0);
  }
  const double bw = pw / 10.0;
  for (int k = 0; k < 10; ++k) {
    const double h = static_cast<double>(bins[k]) / ymax * ph;
    cairo::set_rgb(cr, viridis((k + 0.5) / 10.0));
    cairo_rectangle(cr, left + k * bw + 3, top + ph - h, bw - 6, h);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    if (bins[k] > 0)
      cairo::text(cr, std::to_string(bins[k]), left + (k + 0.5) * bw, top + ph - h - 5, 0.8 * font, false, 0.5);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, left, top + ph + 0.5);
  cairo_line_to(cr, left + pw, top + ph + 0.5);
  cairo_stroke(cr);
  for (int k = 0; k <= 10; ++k) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "%.1f", k / 10.0);
    cairo::text(cr, buf, left + k * bw, top + ph + 1.3 * font, 0.85 * font, false, 0.5);
  }
  cairo::text(cr, "quality (mean ratio)", left + 0.5 * pw, H - 14, 0.9 * font, false, 0.5);
  detail::write_png(c, path);
}

} // namespace bsgen::draw
