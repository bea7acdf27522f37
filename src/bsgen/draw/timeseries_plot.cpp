#include "bsgen/draw/timeseries_plot.hpp"

#include "bsgen/draw/cairo_png.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <stdexcept>
#include <vector>

#include <cairo.h>

#include "bsgen/io/atomic_file.hpp"

namespace bsgen::draw {

namespace {

using Rgb = std::array<double, 3>;

// Distinct on white and for the common colour-vision deficiencies (blue / vermilion first, as in Okabe–Ito).
constexpr std::array<Rgb, 6> kSeries{{{0.00, 0.35, 0.70},
                                      {0.90, 0.33, 0.05},
                                      {0.00, 0.62, 0.45},
                                      {0.80, 0.47, 0.65},
                                      {0.45, 0.30, 0.10},
                                      {0.40, 0.40, 0.40}}};
constexpr Rgb kFrame{0.25, 0.25, 0.28};
constexpr Rgb kGrid{0.88, 0.88, 0.88};
constexpr Rgb kShade{0.93, 0.93, 0.93}; // outside the window that counts
constexpr int kMaxSeries = 6;

using cairo::set_rgb;
using cairo::text;

/// The smallest 1, 2 or 5 × 10^k at least `x` (> 0).
double nice_step(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= x * (1.0 - 1e-12)) return m * p;
  return 10.0 * p;
}

/// The next smaller 1, 2, 5 step (1 → 0.5, 2 → 1, 5 → 2, × 10^k).
double smaller_step(double step) {
  const double p = std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  const double m = step / p;
  return m > 4.0 ? 2.0 * p : m > 1.5 ? p : 0.5 * p;
}

/// A time step in hours that reads as a clock: 1, 2, 3, 6, 12, 24 h …, below an hour 1, 2, 5 steps.
double hour_step(double x) {
  if (x <= 1.0) return nice_step(x);
  for (double h : {1.0, 2.0, 3.0, 6.0, 12.0, 24.0, 48.0})
    if (h >= x) return h;
  return nice_step(x);
}

/// "%.Nf" with as many decimals as the tick step needs.
std::string tick_label(double v, double step) {
  const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 9);
  if (std::abs(v) < 0.5 * step) v = 0.0; // no "-0.00"
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

/// The multiples of `step` within [lo, hi] (by index, so no round-off creeps in).
std::vector<double> ticks(double lo, double hi, double step) {
  std::vector<double> t;
  const long long k0 = static_cast<long long>(std::ceil(lo / step - 1e-9));
  const long long k1 = static_cast<long long>(std::floor(hi / step + 1e-9));
  for (long long k = k0; k <= k1 && t.size() < 1000; ++k)
    t.push_back(static_cast<double>(k) * step);
  return t;
}

struct Axis {
  double lo = 0.0, hi = 1.0; // data range shown
  double p0 = 0.0, p1 = 1.0; // device coordinates of lo and hi
  double map(double v) const { return p0 + (v - lo) / (hi - lo) * (p1 - p0); }
};

/// Polyline of one curve inside the plot box, reduced to the min/max of each pixel column when it is dense, so a
/// million samples draw as fast as a thousand and still show the envelope.
void stroke_curve(cairo_t* cr, const TimeSeriesCurve& c, const Axis& xa, const Axis& ya, double scale_t) {
  const std::size_t n = c.time_s.size();
  bool open = false;
  auto point = [&](double t, double v) {
    const double x = xa.map(t / scale_t), y = ya.map(v);
    if (open)
      cairo_line_to(cr, x, y);
    else
      cairo_move_to(cr, x, y);
    open = true;
  };
  const bool dense = static_cast<double>(n) > 3.0 * std::abs(xa.p1 - xa.p0);
  long column = 0;
  std::size_t kmin = n, kmax = n; // in the current column
  auto flush = [&] {
    if (kmin == n) return;
    const std::size_t first = std::min(kmin, kmax), second = std::max(kmin, kmax);
    point(c.time_s[first], c.value[first]);
    if (second != first) point(c.time_s[second], c.value[second]);
    kmin = kmax = n;
  };
  for (std::size_t k = 0; k < n; ++k) {
    const double v = c.value[k];
    if (!std::isfinite(v) || !std::isfinite(c.time_s[k])) { // a gap
      flush();
      open = false;
      continue;
    }
    if (!dense) {
      point(c.time_s[k], v);
      continue;
    }
    const long col = std::lround(std::floor(xa.map(c.time_s[k] / scale_t)));
    if (col != column) flush();
    column = col;
    if (kmin == n || v < c.value[kmin]) kmin = k;
    if (kmax == n || v > c.value[kmax]) kmax = k;
  }
  flush();
  cairo_stroke(cr);
}

/// Throws std::invalid_argument for no panels, more than 6 series, or width / max_panels out of range.
void check_figure(const TimeSeriesFigure& fig) {
  if (fig.panels.empty()) throw std::invalid_argument("time-series figure: no panels");
  if (fig.series_labels.size() > static_cast<std::size_t>(kMaxSeries))
    throw std::invalid_argument("time-series figure: more than 6 series");
  if (fig.width < 320 || fig.width > 8000)
    throw std::invalid_argument("time-series figure: width " + std::to_string(fig.width) + " outside 320 … 8000");
  if (fig.max_panels < 1 || fig.max_panels > 64)
    throw std::invalid_argument("time-series figure: max_panels outside 1 … 64");
}

/// The shared time axis: the common hull of the curves' finite samples, in hours, or in days when it spans more than
/// two days; a single instant widened by half a unit each way.
struct TimeAxis {
  bool days = false;
  double unit = 3600.0;      ///< seconds per axis unit
  double lo = 0.0, hi = 1.0; ///< the hull in axis units
};

/// The time axis of the figure's panels. Throws std::invalid_argument for a panel with more than 6 curves, a curve
/// whose spans differ in length, or no finite sample at all.
TimeAxis time_axis(const TimeSeriesFigure& fig) {
  double t_lo = INFINITY, t_hi = -INFINITY;
  for (const TimeSeriesPanel& p : fig.panels) {
    if (p.curves.size() > static_cast<std::size_t>(kMaxSeries))
      throw std::invalid_argument("time-series figure: panel '" + p.title + "' has more than 6 curves");
    for (const TimeSeriesCurve& c : p.curves) {
      if (c.time_s.size() != c.value.size())
        throw std::invalid_argument("time-series figure: panel '" + p.title + "': time and value lengths differ");
      for (std::size_t k = 0; k < c.time_s.size(); ++k)
        if (std::isfinite(c.time_s[k]) && std::isfinite(c.value[k])) {
          t_lo = std::min(t_lo, c.time_s[k]);
          t_hi = std::max(t_hi, c.time_s[k]);
        }
    }
  }
  if (!(t_lo <= t_hi)) throw std::invalid_argument("time-series figure: no finite sample");
  const bool days = t_hi - t_lo > 2.0 * 86400.0;
  const double unit = days ? 86400.0 : 3600.0;
  double u_lo = t_lo / unit, u_hi = t_hi / unit;
  if (!(u_hi > u_lo)) u_lo -= 0.5, u_hi += 0.5;
  return {days, unit, u_lo, u_hi};
}

/// Where the parts of the figure go (device pixels): the grid of shown panels, the font, the header above them, each
/// panel cell with its title, plot and tick labels, and the total height.
struct FigureLayout {
  std::size_t shown = 0; ///< panels drawn
  int cols = 1, rows = 1;
  double W = 0.0; ///< the width
  double font = 0.0, margin = 0.0;
  double y_label_band = 0.0; ///< the rotated value label at the far left
  double header = 0.0;       ///< height of title, subtitle and legend
  double cell_w = 0.0, cell_h = 0.0;
  double left_ticks = 0.0; ///< width of the value tick labels
  double plot_w = 0.0, plot_h = 0.0;
  double title_h = 0.0; ///< a panel's title band
  bool omitted = false; ///< panels beyond max_panels (named in the footnote)
  int H = 0;            ///< the height
};

FigureLayout figure_layout(const TimeSeriesFigure& fig) {
  const std::size_t shown = std::min(fig.panels.size(), fig.max_panels);
  const int cols = std::min(4, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(shown)) - 1e-9)));
  const int rows = static_cast<int>((shown + cols - 1) / cols);

  const double W = fig.width;
  const double font = std::clamp(W / 110.0, 10.0, 16.0);
  const double margin = 1.2 * font;
  const double y_label_band = 1.8 * font; // the rotated value label at the far left
  double header = margin;
  if (!fig.title.empty()) header += 1.6 * font;
  if (!fig.subtitle.empty()) header += 1.4 * font;
  if (!fig.series_labels.empty()) header += 1.8 * font;
  header += 0.6 * font;
  const double cell_w = (W - 2.0 * margin - y_label_band) / cols;
  const double left_ticks = 4.2 * font;                   // value tick labels
  const double plot_w = cell_w - left_ticks - 1.8 * font; // the gap leaves room for the last time label
  const double plot_h = std::clamp(0.48 * plot_w, 110.0, 420.0);
  const double title_h = 1.6 * font, ticks_h = 1.7 * font, gap = 0.8 * font;
  const double cell_h = title_h + plot_h + ticks_h + gap;
  const bool omitted = shown < fig.panels.size();
  const double footer = 2.0 * font + (omitted ? 1.5 * font : 0.0) + margin;
  const int H = static_cast<int>(std::ceil(header + rows * cell_h + footer));
  FigureLayout l;
  l.shown = shown, l.cols = cols, l.rows = rows, l.W = W, l.font = font, l.margin = margin;
  l.y_label_band = y_label_band, l.header = header, l.cell_w = cell_w, l.cell_h = cell_h, l.left_ticks = left_ticks;
  l.plot_w = plot_w, l.plot_h = plot_h, l.title_h = title_h, l.omitted = omitted, l.H = H;
  return l;
}

/// The line width of series i at `font`: the first series thick, later ones thinner on top of it.
double series_width(double font, std::size_t i) {
  const double line_w0 = std::max(1.6, 0.17 * font);
  return std::max(1.0, line_w0 * (i == 0 ? 1.0 : 0.62));
}

/// Title, subtitle and legend above the panels.
void draw_figure_header(cairo_t* cr, const TimeSeriesFigure& fig, const FigureLayout& l) {
  const double font = l.font, margin = l.margin;
  double y = margin;
  cairo_set_source_rgb(cr, 0, 0, 0);
  if (!fig.title.empty()) {
    y += 1.3 * font;
    text(cr, fig.title, margin, y, 1.3 * font, true, 0.0);
    y += 0.3 * font;
  }
  if (!fig.subtitle.empty()) {
    y += 1.3 * font;
    cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
    text(cr, fig.subtitle, margin, y, 0.95 * font, false, 0.0);
    y += 0.1 * font;
  }
  if (!fig.series_labels.empty()) {
    y += 1.6 * font;
    double x = margin;
    for (std::size_t i = 0; i < fig.series_labels.size(); ++i) {
      set_rgb(cr, kSeries[i]);
      cairo_set_line_width(cr, series_width(font, i) + 1.0);
      cairo_move_to(cr, x, y - 0.35 * font);
      cairo_line_to(cr, x + 2.2 * font, y - 0.35 * font);
      cairo_stroke(cr);
      cairo_set_source_rgb(cr, 0, 0, 0);
      x += 2.7 * font;
      x += text(cr, fig.series_labels[i], x, y, font, false, 0.0) + 2.0 * font;
    }
  }
}

/// One panel's place and value axis.
struct PanelBox {
  double cy = 0.0;                             ///< top of the panel's cell (its title band)
  double px = 0.0, py = 0.0;                   ///< top left of the plot
  double v_lo = 0.0, v_hi = 1.0, v_step = 1.0; ///< value range and tick step
  Axis xa, ya;                                 ///< time (axis units) and value to device
};

/// Panel i's box: its cell in the grid, and the value range of its curves' finite samples, padded (with headroom
/// for its note) and with a tick step that gives at least three ticks.
PanelBox panel_box(const TimeSeriesPanel& p, std::size_t i, const FigureLayout& l, const TimeAxis& ta) {
  const int cols = l.cols;
  const double font = l.font, margin = l.margin, y_label_band = l.y_label_band, header = l.header;
  const double cell_w = l.cell_w, cell_h = l.cell_h, left_ticks = l.left_ticks, title_h = l.title_h;
  const double plot_w = l.plot_w, plot_h = l.plot_h;
  const int r = static_cast<int>(i) / cols, c = static_cast<int>(i) % cols;
  const double cx = margin + y_label_band + c * cell_w, cy = header + r * cell_h;
  const double px = cx + left_ticks, py = cy + title_h;

  // Value range of this panel's curves, padded and rounded to ticks.
  double v_lo = INFINITY, v_hi = -INFINITY;
  for (const TimeSeriesCurve& cu : p.curves)
    for (std::size_t k = 0; k < cu.value.size(); ++k)
      if (std::isfinite(cu.value[k]) && std::isfinite(cu.time_s[k])) {
        v_lo = std::min(v_lo, cu.value[k]);
        v_hi = std::max(v_hi, cu.value[k]);
      }
  if (!(v_lo <= v_hi)) v_lo = -1.0, v_hi = 1.0; // an empty panel still gets axes
  if (!(v_hi - v_lo > 1e-12 * std::max(1.0, std::abs(v_lo)))) {
    const double pad = std::max(0.05, 0.1 * std::abs(v_lo));
    v_lo -= pad, v_hi += pad;
  } else {
    const double pad = 0.06 * (v_hi - v_lo);
    v_lo -= pad, v_hi += pad;
  }
  if (!p.note.empty()) { // headroom so the note sits above the curves, not on them
    const double note_px = 1.6 * 0.82 * font;
    v_hi += (v_hi - v_lo) * note_px / (plot_h - note_px);
  }
  double v_step = nice_step((v_hi - v_lo) / std::max(2.0, plot_h / (4.0 * font)));
  while (ticks(v_lo, v_hi, v_step).size() < 3)
    v_step = smaller_step(v_step);
  const Axis xa{ta.lo, ta.hi, px, px + plot_w};
  const Axis ya{v_lo, v_hi, py + plot_h, py};
  return {cy, px, py, v_lo, v_hi, v_step, xa, ya};
}

/// Inside the plot (clipped to it): the shading outside the window that counts, the grid lines and the curves.
void draw_panel_plot(cairo_t* cr, const TimeSeriesFigure& fig, const TimeSeriesPanel& p, const FigureLayout& l,
                     const TimeAxis& ta, const PanelBox& b, double t_step) {
  const double px = b.px, py = b.py, plot_w = l.plot_w, plot_h = l.plot_h, unit = ta.unit;
  const double v_lo = b.v_lo, v_hi = b.v_hi, v_step = b.v_step, u_lo = ta.lo, u_hi = ta.hi;
  const Axis &xa = b.xa, &ya = b.ya;
  cairo_save(cr);
  cairo_rectangle(cr, px, py, plot_w, plot_h);
  cairo_clip(cr);
  if (fig.window_s) {
    const double w0 = std::clamp(xa.map(fig.window_s->first / unit), px, px + plot_w);
    const double w1 = std::clamp(xa.map(fig.window_s->second / unit), px, px + plot_w);
    set_rgb(cr, kShade);
    cairo_rectangle(cr, px, py, w0 - px, plot_h);
    cairo_rectangle(cr, w1, py, px + plot_w - w1, plot_h);
    cairo_fill(cr);
  }
  set_rgb(cr, kGrid);
  cairo_set_line_width(cr, 1.0);
  for (double v : ticks(v_lo, v_hi, v_step)) {
    const double yy = std::round(ya.map(v)) + 0.5;
    cairo_move_to(cr, px, yy);
    cairo_line_to(cr, px + plot_w, yy);
  }
  for (double t : ticks(u_lo, u_hi, t_step)) {
    const double xx = std::round(xa.map(t)) + 0.5;
    cairo_move_to(cr, xx, py);
    cairo_line_to(cr, xx, py + plot_h);
  }
  cairo_stroke(cr);
  for (std::size_t s = 0; s < p.curves.size(); ++s) {
    set_rgb(cr, kSeries[s]);
    cairo_set_line_width(cr, series_width(l.font, s));
    stroke_curve(cr, p.curves[s], xa, ya, unit);
  }
  cairo_restore(cr);
}

/// Around the plot: its frame, the value and time ticks with their labels, and the panel's note.
void draw_panel_axes(cairo_t* cr, const TimeSeriesPanel& p, const FigureLayout& l, const TimeAxis& ta,
                     const PanelBox& b, double t_step) {
  const double px = b.px, py = b.py, plot_w = l.plot_w, plot_h = l.plot_h, font = l.font;
  const double v_lo = b.v_lo, v_hi = b.v_hi, v_step = b.v_step, u_lo = ta.lo, u_hi = ta.hi;
  const Axis &xa = b.xa, &ya = b.ya;
  set_rgb(cr, kFrame);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, std::round(px) + 0.5, std::round(py) + 0.5, std::round(plot_w), std::round(plot_h));
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  const double tick = 0.35 * font, small = 0.82 * font;
  for (double v : ticks(v_lo, v_hi, v_step)) {
    const double yy = std::round(ya.map(v)) + 0.5;
    cairo_move_to(cr, px - tick, yy);
    cairo_line_to(cr, px, yy);
    cairo_stroke(cr);
    text(cr, tick_label(v, v_step), px - tick - 0.25 * font, yy + 0.33 * small, small, false, 1.0);
  }
  for (double t : ticks(u_lo, u_hi, t_step)) {
    const double xx = std::round(xa.map(t)) + 0.5;
    cairo_move_to(cr, xx, py + plot_h);
    cairo_line_to(cr, xx, py + plot_h + tick);
    cairo_stroke(cr);
    text(cr, tick_label(t, t_step), xx, py + plot_h + tick + 1.0 * small, small, false, 0.5);
  }
  if (!p.note.empty()) { // on a light box so curves under it do not hide it
    const double nw = text(cr, p.note, 0, 0, small, false, 0.0, false);
    const double nx = px + plot_w - nw - 0.5 * font, ny = py + 0.4 * font;
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_rectangle(cr, nx - 0.3 * font, ny, nw + 0.6 * font, 1.3 * small);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, p.note, nx, ny + 1.0 * small, small, false, 0.0);
  }
}

/// The axis captions once for the whole figure, and the footnote naming the panels left out.
void draw_figure_captions(cairo_t* cr, const TimeSeriesFigure& fig, const FigureLayout& l, const TimeAxis& ta) {
  const double W = l.W, font = l.font, margin = l.margin, y_label_band = l.y_label_band, header = l.header;
  const double cell_h = l.cell_h;
  const int rows = l.rows;
  const std::size_t shown = l.shown;
  const bool days = ta.days, omitted = l.omitted;
  cairo_set_source_rgb(cr, 0, 0, 0);
  const double grid_bottom = header + rows * cell_h;
  text(cr, days ? "time (days)" : "time (hours)", margin + y_label_band + 0.5 * (W - 2 * margin - y_label_band),
       grid_bottom + 0.9 * font, font, false, 0.5);
  cairo_save(cr);
  cairo_translate(cr, margin + 1.0 * font, header + 0.5 * rows * cell_h);
  cairo_rotate(cr, -M_PI / 2.0);
  text(cr, fig.value_label, 0, 0, font, false, 0.5);
  cairo_restore(cr);
  if (omitted) {
    std::string names;
    const std::size_t rest = fig.panels.size() - shown;
    for (std::size_t i = shown; i < fig.panels.size(); ++i) {
      const std::string next = (names.empty() ? "" : ", ") + fig.panels[i].title;
      if (text(cr, names + next, 0, 0, 0.9 * font, false, 0.0, false) > W - 2 * margin - 24 * font) {
        names += ", …";
        break;
      }
      names += next;
    }
    cairo_set_source_rgb(cr, 0.3, 0.1, 0.1);
    text(cr, std::to_string(rest) + " more station" + (rest == 1 ? "" : "s") + " not shown: " + names, margin,
         grid_bottom + 2.6 * font, 0.9 * font, false, 0.0);
  }
}

} // namespace

std::size_t render_timeseries_png(const std::string& path, const TimeSeriesFigure& fig) {
  check_figure(fig);
  const TimeAxis ta = time_axis(fig);
  const FigureLayout l = figure_layout(fig);
  cairo::Canvas canvas = cairo::make_canvas(fig.width, l.H, path);
  cairo_t* cr = canvas.cr.get();
  draw_figure_header(cr, fig, l);
  const double t_target = (ta.hi - ta.lo) / std::max(2.0, l.plot_w / (4.0 * l.font));
  const double t_step = ta.days ? nice_step(t_target) : hour_step(t_target);
  for (std::size_t i = 0; i < l.shown; ++i) {
    const TimeSeriesPanel& p = fig.panels[i];
    const PanelBox b = panel_box(p, i, l, ta);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, p.title, b.px, b.cy + 1.15 * l.font, 1.0 * l.font, true, 0.0);
    draw_panel_plot(cr, fig, p, l, ta, b, t_step);
    draw_panel_axes(cr, p, l, ta, b, t_step);
  }
  draw_figure_captions(cr, fig, l, ta);
  cairo::write_png_atomically(canvas.surface.get(), cr, path);
  return l.shown;
}

} // namespace bsgen::draw
