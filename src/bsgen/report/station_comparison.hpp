#pragma once
// `bsgen compare`: the free-surface elevation at recording stations from two runs (e.g. the solver
// on the input mesh and on a generated grid), compared station by station as in the paper's §5.2 / Fig. 8.
//
// Input: the solver's OUT/stations.csv, header `time_s,<station1>,<station2>,...`, one row per output time, elevation
// in metres. Stations are matched by name (order may differ; a station in one file only is reported, not fatal) and
// times by linear interpolation of B onto A's times over the common time range, so the two runs may use different
// output intervals. Figures: RMS and max |B − A| per station, and both relative to A's tidal range (max − min over the
// compared window), the scale on which the paper judges agreement.
// Determinism: pure functions of the input bytes.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "bsgen/draw/timeseries_plot.hpp"

namespace bsgen {

/// One station CSV as read: `values[s][k]` is station s (header order) at `time_s[k]`.
struct StationSeries {
  std::string file;                        ///< the path (or name) used in messages and labels
  std::vector<std::string> names;          ///< station names in header order, unique, non-empty
  std::vector<double> time_s;              ///< strictly increasing, finite, at least one row
  std::vector<std::vector<double>> values; ///< one finite series per station, each of time_s.size() values
};

/// Reads a station CSV from disk. Format: a header line whose first field is `time_s` followed by at least one
/// station name, then one row per time with exactly as many comma-separated fields; fields may be surrounded by
/// spaces and may be double-quoted ("" inside quotes is a quote); blank lines and lines starting with '#' are
/// ignored; CRLF line ends are accepted.
/// Throws InputError "file:line: problem" when the file cannot be opened or is empty, the header is not
/// `time_s,...`, a station name is empty or repeated, a row has missing or extra fields, a field is not a number or
/// not finite (NaN, inf: a run that blew up), time does not strictly increase, or there is no data row.
StationSeries read_station_series(const std::string& path);

/// The same for text already in memory; `name` stands for the file in messages.
StationSeries parse_station_series(std::string name, std::string_view text);

struct CompareOptions {
  /// Spin-up to leave out: only times t ≥ skip_hours · 3600 s (the solver's time since its cold start) count.
  double skip_hours = 0.0;
};

struct StationDifference {
  std::string name;
  double rms_m = 0.0;          ///< sqrt(mean((B − A)²)) over the compared times
  double max_abs_m = 0.0;      ///< max |B − A|
  double max_abs_time_s = 0.0; ///< the (first) time where it occurs
  double bias_m = 0.0;         ///< mean(B − A)
  double range_m = 0.0;        ///< tidal range of A over the compared times, max − min
  double rms_rel = 0.0;        ///< rms_m / range_m (a fraction); NaN when range_m = 0
  double max_rel = 0.0;        ///< max_abs_m / range_m; NaN when range_m = 0
};

struct StationComparison {
  std::string file_a, file_b;
  std::size_t stations_a = 0, stations_b = 0;    ///< station counts of the two files
  std::size_t rows_a = 0, rows_b = 0;            ///< time rows of the two files
  double skip_hours = 0.0;                       ///< as requested
  double t_begin_s = 0.0, t_end_s = 0.0;         ///< first and last compared time (A's times)
  std::size_t samples = 0;                       ///< A's times compared (≥ 1)
  std::vector<StationDifference> stations;       ///< the common stations, in A's order
  std::vector<std::string> only_in_a, only_in_b; ///< unmatched station names, in their file's order
  double mean_rms_rel = 0.0;                     ///< mean of the finite rms_rel (NaN if none)
  double worst_rms_rel = 0.0;                    ///< largest finite rms_rel (NaN if none)
  std::string worst_station;                     ///< the station with worst_rms_rel ("" if none)
};

/// Compares B against A: for every station in both (by name), B is interpolated linearly onto A's times that lie in
/// the common time range [max(a₀, b₀), min(a_end, b_end)] (with a 1e-9 relative tolerance at the ends, so equal
/// output times round-off apart still count) and are ≥ skip_hours · 3600 s.
/// Throws InputError (naming both files, line 0) when the files have no station in common or their time ranges do
/// not overlap; OptionError when skip_hours is negative or not finite, or leaves no time of the overlap.
StationComparison compare_stations(const StationSeries& a, const StationSeries& b, const CompareOptions& options);

/// The comparison as one JSON object: files, window, per-station figures (relative values as fractions, null when
/// the range is zero), unmatched names, summary.
nlohmann::json to_json(const StationComparison& c);

/// The comparison as a text table (station, RMS m, max m, range m, RMS/range %, max/range %) with a header naming
/// the files and window, and a summary line (mean and worst RMS/range).
std::string to_text(const StationComparison& c);

/// The figure of the compared stations for draw::render_timeseries_png: one panel per common station (A's order), A
/// then B as curves over the union of both time ranges, the compared window marked, each panel's RMS/range as its
/// note. `label_a` / `label_b` name the series in the legend. The curves point into `a` and `b`, which must outlive
/// the figure. Precondition: `c` was computed from `a` and `b`.
draw::TimeSeriesFigure comparison_figure(const StationSeries& a, const StationSeries& b, const StationComparison& c,
                                         std::string label_a, std::string label_b);

} // namespace bsgen
