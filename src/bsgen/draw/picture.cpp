#include "bsgen/draw/picture.hpp"

// The colour maps (viridis, the class colours) and the legends (scale bar, colour bar) of the pictures. The view and
// line widths: picture_view.cpp; the contents: picture_grid.cpp, picture_mesh.cpp; the figures: picture_grid.cpp,
// picture_mesh.cpp, picture_histogram.cpp, picture_stages.cpp.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <cairo.h>

#include "bsgen/draw/picture_detail.hpp"

namespace bsgen::draw {

namespace detail {

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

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

} // namespace detail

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
  if (std::isnan(t)) return detail::kNoValue;
  t = std::clamp(t, 0.0, 1.0) * 10.0;
  const int k = std::min(9, static_cast<int>(t));
  const double u = t - k;
  std::array<double, 3> out;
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

} // namespace bsgen::draw
