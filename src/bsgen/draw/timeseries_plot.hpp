#pragma once
// PNG figure of station time series (like the paper's Fig. 8), drawn with Cairo: a grid of small
// panels, one per station, each with the same series (e.g. the run on the input mesh and on the grid) in distinct
// colours, a legend naming the series, a shared time axis (hours, or days when the span exceeds two days), elevation
// ticks per panel, and a note per panel (e.g. its RMS difference). Panels beyond max_panels are not drawn; the figure
// says which were left out.
// Output goes through AtomicFile (the PNG appears whole or not at all). Determinism: same input, same bytes.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace bsgen::draw {

/// One curve: value[k] at time_s[k]; time strictly increasing, both spans of equal length (non-finite values leave a
/// gap). The spans must stay valid while the figure is drawn.
struct TimeSeriesCurve {
  std::span<const double> time_s;
  std::span<const double> value;
};

struct TimeSeriesPanel {
  std::string title;                   ///< drawn above the panel (station name)
  std::vector<TimeSeriesCurve> curves; ///< curve i belongs to series i of the figure (fewer: the rest absent)
  std::string note;                    ///< drawn in the panel's top right corner ("" : none)
};

struct TimeSeriesFigure {
  std::string title;                      ///< above everything ("" : none)
  std::string subtitle;                   ///< a smaller line below the title ("" : none)
  std::vector<std::string> series_labels; ///< legend, one per series (at most 6 series)
  std::vector<TimeSeriesPanel> panels;    ///< at least one
  /// The time window that counts (e.g. the compared one); outside it, panels are shaded light grey.
  std::optional<std::pair<double, double>> window_s;
  std::string value_label = "elevation (m)";
  std::size_t max_panels = 12; ///< 1 … 64; later panels are omitted and named in a footnote
  int width = 1600;            ///< pixels, 320 … 8000; the height follows from the panel grid
};

/// Draws the figure into `path` (PNG). Panels sit in a grid of ⌈√n⌉ columns (at most 4); the time axis spans the
/// curves' common hull in all panels so they align; each panel's value axis fits its own curves (padded, nice ticks).
/// Returns the number of panels drawn (min(panels, max_panels)).
/// Throws std::invalid_argument for no panels, more than 6 series, a curve with spans of different lengths, no finite
/// sample at all, or width / max_panels out of range; std::runtime_error when Cairo fails or the file cannot be
/// written.
std::size_t render_timeseries_png(const std::string& path, const TimeSeriesFigure& figure);

} // namespace bsgen::draw
