// `bsgen compare A.csv B.csv`: station time series of two runs, per-station RMS / max difference against A's tidal
// range (report/station_comparison), optionally a PNG of the series (draw/timeseries_plot).

#include <filesystem>
#include <iostream>
#include <memory>

#include "bsgen/draw/timeseries_plot.hpp"
#include "bsgen/report/station_comparison.hpp"
#include "commands.hpp"

namespace bsgen::cli {

namespace {

/// A legend label for a station file: the path as given, or its last two components when long (both runs usually
/// write a file called stations.csv, so the folder is what tells them apart).
std::string short_label(const std::string& path) {
  if (path.size() <= 48) return path;
  const std::filesystem::path p(path);
  const std::string parent = p.parent_path().filename().string();
  return (parent.empty() ? "" : "…/" + parent + "/") + p.filename().string();
}

} // namespace

Action add_compare_command(CLI::App& app, const Common& common) {
  struct State {
    std::string a, b, plot, labels;
    bool json = false;
    double skip_hours = 0.0;
    std::size_t max_panels = 12;
    int width = 1600;
  };
  auto s = std::make_shared<State>();
  auto* cmd = app.add_subcommand(
      "compare", "compare two station time series (bsgen simulate's stations.csv): RMS and max difference per "
                 "station relative to the tidal range, optional PNG plot");
  cmd->add_option("a", s->a, "reference stations.csv (A; its times are used, its tidal range is the scale)")
      ->required();
  cmd->add_option("b", s->b, "stations.csv to compare (B; interpolated linearly onto A's times)")->required();
  cmd->add_option("-o,--output", s->plot, "write a PNG of the time series (one panel per station)");
  cmd->add_flag("--json", s->json, "print one JSON object instead of the table");
  cmd->add_option("--skip-hours", s->skip_hours, "leave out the spin-up: compare only times ≥ H hours");
  cmd->add_option("--labels", s->labels, "legend names of A and B, comma-separated (default: the file paths)");
  cmd->add_option("--max-panels", s->max_panels, "stations drawn in the PNG (the rest are named), 1 … 64")
      ->check(between(1, 64));
  cmd->add_option("--width", s->width, "PNG width in pixels, 320 … 8000")->check(between(320, 8000));
  cmd->footer("Example:\n  bsgen compare mesh_run/stations.csv grid_run/stations.csv --skip-hours 24 "
              "--labels mesh,grid -o compare.png");
  return [s, &common] {
    if (!s->plot.empty()) {
      const std::string e = lower_ext(s->plot);
      if (e != ".png") throw OptionError("-o " + s->plot + ": the plot is a PNG (use a .png name)");
    }
    std::string label_a = short_label(s->a), label_b = short_label(s->b);
    if (!s->labels.empty()) {
      const auto comma = s->labels.find(',');
      if (comma == std::string::npos || s->labels.find(',', comma + 1) != std::string::npos || comma == 0 ||
          comma + 1 == s->labels.size())
        throw OptionError("--labels '" + s->labels + "': expected two names separated by one comma");
      label_a = s->labels.substr(0, comma);
      label_b = s->labels.substr(comma + 1);
    }
    check_readable_file(s->a, "station series");
    check_readable_file(s->b, "station series");
    const StationSeries a = read_station_series(s->a);
    const StationSeries b = read_station_series(s->b);
    const StationComparison c = compare_stations(a, b, {.skip_hours = s->skip_hours});
    if (s->json)
      std::cout << to_json(c).dump(2) << "\n";
    else
      std::cout << to_text(c);
    if (!s->plot.empty()) {
      draw::TimeSeriesFigure fig = comparison_figure(a, b, c, label_a, label_b);
      fig.max_panels = s->max_panels;
      fig.width = s->width;
      const std::filesystem::path out(s->plot);
      if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
      const std::size_t drawn = draw::render_timeseries_png(s->plot, fig);
      if (!common.quiet && !s->json)
        std::cout << "plot: " << s->plot << " (" << drawn << " of " << fig.panels.size() << " stations)\n";
    }
    return 0;
  };
}

} // namespace bsgen::cli
