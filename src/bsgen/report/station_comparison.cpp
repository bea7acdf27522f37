#include "bsgen/report/station_comparison.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <unordered_map>

#include <fmt/format.h>

#include "bsgen/core/error.hpp"
#include "bsgen/report/json_values.hpp"

namespace bsgen {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

/// Splits one CSV line into trimmed fields; a field may be double-quoted ("" is a quote inside).
std::vector<std::string> split_csv(std::string_view line, const std::string& file, std::size_t line_no) {
  std::vector<std::string> fields;
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t'))
      ++i;
    std::string field;
    if (i < line.size() && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          closed = true;
          break;
        }
        field += line[i++];
      }
      if (!closed) throw InputError(file, line_no, "unterminated quoted field");
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t'))
        ++i;
      if (i < line.size() && line[i] != ',')
        throw InputError(file, line_no, "unexpected text after the quoted field \"" + field + "\"");
    } else {
      const std::size_t end = std::min(line.find(',', i), line.size());
      field = std::string(trim(line.substr(i, end - i)));
      i = end;
    }
    fields.push_back(std::move(field));
    if (i >= line.size()) break;
    ++i; // the comma
  }
  return fields;
}

/// A field as a double; "file:line: column c (what): ..." on garbage or non-finite values.
double parse_number(const std::string& field, const std::string& file, std::size_t line_no, std::size_t column,
                    const std::string& what) {
  auto fail = [&](const std::string& problem) {
    throw InputError(file, line_no, fmt::format("column {} ({}): {}", column, what, problem));
  };
  if (field.empty()) fail("empty field");
  std::string_view s = field;
  if (s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range) fail("'" + field + "' is out of the range of a double");
  if (ec != std::errc() || ptr != s.data() + s.size()) fail("expected a number, found '" + field + "'");
  if (!std::isfinite(v)) fail("'" + field + "' is not a finite number (did the run blow up?)");
  return v;
}

bool near_or_below(double a, double b) { return a <= b + 1e-9 * std::max({1.0, std::abs(a), std::abs(b)}); }

/// Linear interpolation of (t, v) at x, t strictly increasing and x within [t.front(), t.back()] up to round-off
/// (clamped). `hint` is the segment found last; calls with increasing x cost O(1) amortised.
double interpolate(const std::vector<double>& t, const std::vector<double>& v, double x, std::size_t& hint) {
  if (t.size() == 1 || x <= t.front()) return v.front();
  if (x >= t.back()) return v.back();
  while (hint + 1 < t.size() && t[hint + 1] < x)
    ++hint;
  if (hint + 1 >= t.size()) return v.back();
  const double w = (x - t[hint]) / (t[hint + 1] - t[hint]);
  return v[hint] + w * (v[hint + 1] - v[hint]);
}

using detail::finite_or_null;

std::string percent(double rel) { return std::isfinite(rel) ? fmt::format("{:.2f}", 100.0 * rel) : std::string("-"); }

/// The names comma-separated; beyond `most` of them, "… (N in all)".
std::string join(const std::vector<std::string>& names, std::size_t most = static_cast<std::size_t>(-1)) {
  std::string s;
  for (std::size_t i = 0; i < names.size() && i < most; ++i)
    s += (i ? ", " : "") + names[i];
  if (names.size() > most) s += fmt::format(", … ({} in all)", names.size());
  return s;
}

} // namespace

StationSeries parse_station_series(std::string name, std::string_view text) {
  StationSeries out;
  out.file = std::move(name);
  const std::string& file = out.file;
  std::size_t pos = 0, line_no = 0;
  bool have_header = false;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view raw = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    std::vector<std::string> fields = split_csv(line, file, line_no);
    if (!have_header) {
      if (fields.front() != "time_s")
        throw InputError(file, line_no,
                         "header must start with 'time_s' (expected time_s,<station1>,<station2>,...), found '" +
                             fields.front() + "'");
      if (fields.size() < 2) throw InputError(file, line_no, "header names no station after time_s");
      std::unordered_map<std::string, std::size_t> seen;
      for (std::size_t c = 1; c < fields.size(); ++c) {
        if (fields[c].empty()) throw InputError(file, line_no, fmt::format("column {}: empty station name", c + 1));
        const auto [it, fresh] = seen.emplace(fields[c], c + 1);
        if (!fresh)
          throw InputError(file, line_no,
                           fmt::format("column {}: station '{}' repeats column {}", c + 1, fields[c], it->second));
        out.names.push_back(fields[c]);
      }
      out.values.assign(out.names.size(), {});
      have_header = true;
      continue;
    }
    const std::size_t expected = out.names.size() + 1;
    if (fields.size() != expected)
      throw InputError(file, line_no,
                       fmt::format("{} fields, expected {} (time_s and {} station{}); {}", fields.size(), expected,
                                   out.names.size(), out.names.size() == 1 ? "" : "s",
                                   fields.size() < expected ? "missing columns" : "extra columns"));
    const double t = parse_number(fields[0], file, line_no, 1, "time_s");
    if (!out.time_s.empty() && !(t > out.time_s.back()))
      throw InputError(file, line_no,
                       fmt::format("time_s {} does not increase (previous row: {})", fields[0], out.time_s.back()));
    out.time_s.push_back(t);
    for (std::size_t c = 1; c < fields.size(); ++c)
      out.values[c - 1].push_back(parse_number(fields[c], file, line_no, c + 1, "station '" + out.names[c - 1] + "'"));
  }
  if (!have_header) throw InputError(file, 0, "empty file: expected a header time_s,<station1>,<station2>,...");
  if (out.time_s.empty()) throw InputError(file, line_no, "no data rows after the header");
  return out;
}

StationSeries read_station_series(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open the station file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "cannot read the station file");
  return parse_station_series(path, ss.str());
}

StationComparison compare_stations(const StationSeries& a, const StationSeries& b, const CompareOptions& options) {
  if (!std::isfinite(options.skip_hours) || options.skip_hours < 0.0)
    throw OptionError(fmt::format("--skip-hours {} must be a finite number ≥ 0", options.skip_hours));
  StationComparison c;
  c.file_a = a.file;
  c.file_b = b.file;
  c.stations_a = a.names.size();
  c.stations_b = b.names.size();
  c.rows_a = a.time_s.size();
  c.rows_b = b.time_s.size();
  c.skip_hours = options.skip_hours;

  std::unordered_map<std::string, std::size_t> index_b;
  for (std::size_t s = 0; s < b.names.size(); ++s)
    index_b.emplace(b.names[s], s);
  std::unordered_map<std::string, std::size_t> index_a;
  for (std::size_t s = 0; s < a.names.size(); ++s)
    index_a.emplace(a.names[s], s);
  std::vector<std::pair<std::size_t, std::size_t>> pairs; // (station in A, station in B)
  for (std::size_t s = 0; s < a.names.size(); ++s) {
    const auto it = index_b.find(a.names[s]);
    if (it == index_b.end())
      c.only_in_a.push_back(a.names[s]);
    else
      pairs.emplace_back(s, it->second);
  }
  for (const std::string& n : b.names)
    if (!index_a.contains(n)) c.only_in_b.push_back(n);
  if (pairs.empty())
    throw InputError(
        a.file, 0,
        fmt::format("no station in common with {} (A has {}; B has {})", b.file, join(a.names, 10), join(b.names, 10)));

  const double lo = std::max(a.time_s.front(), b.time_s.front());
  const double hi = std::min(a.time_s.back(), b.time_s.back());
  if (!near_or_below(lo, hi))
    throw InputError(a.file, 0,
                     fmt::format("time range {} … {} s does not overlap {}'s {} … {} s", a.time_s.front(),
                                 a.time_s.back(), b.file, b.time_s.front(), b.time_s.back()));
  const double skip_s = options.skip_hours * 3600.0;
  std::vector<std::size_t> rows; // A's rows compared
  for (std::size_t k = 0; k < a.time_s.size(); ++k) {
    const double t = a.time_s[k];
    if (near_or_below(lo, t) && near_or_below(t, hi) && t >= skip_s) rows.push_back(k);
  }
  if (rows.empty())
    throw OptionError(fmt::format("--skip-hours {} leaves no time to compare: the files overlap from {} to {} s",
                                  options.skip_hours, lo, hi));
  c.samples = rows.size();
  c.t_begin_s = a.time_s[rows.front()];
  c.t_end_s = a.time_s[rows.back()];

  for (const auto& [sa, sb] : pairs) {
    StationDifference d;
    d.name = a.names[sa];
    const auto& va = a.values[sa];
    const auto& vb = b.values[sb];
    std::size_t hint = 0;
    double sum2 = 0.0, sum = 0.0, amin = INFINITY, amax = -INFINITY;
    d.max_abs_time_s = a.time_s[rows.front()];
    for (std::size_t k : rows) {
      const double diff = interpolate(b.time_s, vb, a.time_s[k], hint) - va[k];
      sum += diff;
      sum2 += diff * diff;
      if (std::abs(diff) > d.max_abs_m) {
        d.max_abs_m = std::abs(diff);
        d.max_abs_time_s = a.time_s[k];
      }
      amin = std::min(amin, va[k]);
      amax = std::max(amax, va[k]);
    }
    const double n = static_cast<double>(rows.size());
    d.rms_m = std::sqrt(sum2 / n);
    d.bias_m = sum / n;
    d.range_m = amax - amin;
    d.rms_rel = d.range_m > 0.0 ? d.rms_m / d.range_m : kNaN;
    d.max_rel = d.range_m > 0.0 ? d.max_abs_m / d.range_m : kNaN;
    c.stations.push_back(std::move(d));
  }

  double sum_rel = 0.0;
  std::size_t finite = 0;
  c.worst_rms_rel = kNaN;
  for (const StationDifference& d : c.stations) {
    if (!std::isfinite(d.rms_rel)) continue;
    sum_rel += d.rms_rel;
    ++finite;
    if (!(d.rms_rel <= c.worst_rms_rel)) { // also true while worst is NaN
      c.worst_rms_rel = d.rms_rel;
      c.worst_station = d.name;
    }
  }
  c.mean_rms_rel = finite > 0 ? sum_rel / static_cast<double>(finite) : kNaN;
  return c;
}

nlohmann::json to_json(const StationComparison& c) {
  nlohmann::json j;
  j["a"] = {{"file", c.file_a}, {"stations", c.stations_a}, {"rows", c.rows_a}};
  j["b"] = {{"file", c.file_b}, {"stations", c.stations_b}, {"rows", c.rows_b}};
  j["interpolation"] = "B linear onto A's times";
  j["skip_hours"] = c.skip_hours;
  j["window_s"] = {{"begin", c.t_begin_s}, {"end", c.t_end_s}};
  j["samples"] = c.samples;
  nlohmann::json st = nlohmann::json::array();
  for (const StationDifference& d : c.stations)
    st.push_back({{"name", d.name},
                  {"rms_m", d.rms_m},
                  {"max_abs_m", d.max_abs_m},
                  {"max_abs_time_s", d.max_abs_time_s},
                  {"bias_m", d.bias_m},
                  {"range_m", d.range_m},
                  {"rms_rel", finite_or_null(d.rms_rel)},
                  {"max_rel", finite_or_null(d.max_rel)}});
  j["stations"] = std::move(st);
  j["only_in_a"] = c.only_in_a;
  j["only_in_b"] = c.only_in_b;
  j["summary"] = {
      {"compared", c.stations.size()},
      {"mean_rms_rel", finite_or_null(c.mean_rms_rel)},
      {"worst_rms_rel", finite_or_null(c.worst_rms_rel)},
      {"worst_station", c.worst_station.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.worst_station)}};
  return j;
}

std::string to_text(const StationComparison& c) {
  std::string s;
  s += fmt::format("A: {} ({} stations, {} times)\n", c.file_a, c.stations_a, c.rows_a);
  s += fmt::format("B: {} ({} stations, {} times), interpolated linearly onto A's times\n", c.file_b, c.stations_b,
                   c.rows_b);
  s += fmt::format("compared: {} station{} at {} time{} from {:.6g} s to {:.6g} s ({:.4g} h to {:.4g} h)",
                   c.stations.size(), c.stations.size() == 1 ? "" : "s", c.samples, c.samples == 1 ? "" : "s",
                   c.t_begin_s, c.t_end_s, c.t_begin_s / 3600.0, c.t_end_s / 3600.0);
  if (c.skip_hours > 0.0) s += fmt::format(", first {:.4g} h skipped as spin-up", c.skip_hours);
  s += "\n";
  if (!c.only_in_a.empty()) s += "only in A (not compared): " + join(c.only_in_a) + "\n";
  if (!c.only_in_b.empty()) s += "only in B (not compared): " + join(c.only_in_b) + "\n";
  std::size_t w = 7;
  for (const StationDifference& d : c.stations)
    w = std::max(w, d.name.size());
  s += "\n";
  s += fmt::format("{:<{}}  {:>10}  {:>10}  {:>10}  {:>11}  {:>11}\n", "station", w, "RMS m", "max m", "range m",
                   "RMS/range %", "max/range %");
  for (const StationDifference& d : c.stations)
    s += fmt::format("{:<{}}  {:>10.4f}  {:>10.4f}  {:>10.4f}  {:>11}  {:>11}\n", d.name, w, d.rms_m, d.max_abs_m,
                     d.range_m, percent(d.rms_rel), percent(d.max_rel));
  s += "\n";
  if (std::isfinite(c.mean_rms_rel))
    s += fmt::format("RMS/range: mean {} %, worst {} % ({}) over {} station{}\n", percent(c.mean_rms_rel),
                     percent(c.worst_rms_rel), c.worst_station, c.stations.size(), c.stations.size() == 1 ? "" : "s");
  else
    s += "RMS/range: undefined (A's elevation is constant at every compared station)\n";
  return s;
}

draw::TimeSeriesFigure comparison_figure(const StationSeries& a, const StationSeries& b, const StationComparison& c,
                                         std::string label_a, std::string label_b) {
  draw::TimeSeriesFigure fig;
  fig.title = "Station elevation";
  fig.subtitle =
      fmt::format("compared {:.4g} h to {:.4g} h (outside shaded); RMS/range mean {} %, worst {} %",
                  c.t_begin_s / 3600.0, c.t_end_s / 3600.0, percent(c.mean_rms_rel), percent(c.worst_rms_rel));
  if (!c.only_in_a.empty()) fig.subtitle += "; only in A: " + join(c.only_in_a, 5);
  if (!c.only_in_b.empty()) fig.subtitle += "; only in B: " + join(c.only_in_b, 5);
  fig.series_labels = {std::move(label_a), std::move(label_b)};
  fig.window_s = std::make_pair(c.t_begin_s, c.t_end_s);
  std::unordered_map<std::string, std::size_t> ia, ib;
  for (std::size_t s = 0; s < a.names.size(); ++s)
    ia.emplace(a.names[s], s);
  for (std::size_t s = 0; s < b.names.size(); ++s)
    ib.emplace(b.names[s], s);
  for (const StationDifference& d : c.stations) {
    const auto sa = ia.at(d.name), sb = ib.at(d.name);
    draw::TimeSeriesPanel p;
    p.title = d.name;
    p.curves.push_back({a.time_s, a.values[sa]});
    p.curves.push_back({b.time_s, b.values[sb]});
    p.note = std::isfinite(d.rms_rel) ? fmt::format("RMS {:.3g} m ({} %)", d.rms_m, percent(d.rms_rel))
                                      : fmt::format("RMS {:.3g} m", d.rms_m);
    fig.panels.push_back(std::move(p));
  }
  return fig;
}

} // namespace bsgen
