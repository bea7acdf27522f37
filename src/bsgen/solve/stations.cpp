#include "bsgen/solve/stations.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "bsgen/fields/triangle_locator.hpp"
#include "bsgen/geometry/projection.hpp"
#include "bsgen/io/atomic_file.hpp"

namespace bsgen {

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (ch != '\r') {
      cur += ch;
    }
  }
  out.push_back(cur);
  for (auto& s : out) {
    const auto b = s.find_first_not_of(" \t\"");
    const auto e = s.find_last_not_of(" \t\"");
    s = b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  }
  return out;
}

bool parse_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && std::isfinite(v);
}

std::string lower(std::string s) {
  for (char& c : s)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

} // namespace

std::vector<StationPoint> read_station_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the station file");
  std::string line;
  std::size_t ln = 0;
  int col_name = 0, col_x = 1, col_y = 2;
  bool geographic = false, header_seen = false, have_lonlat_header = false;
  std::vector<StationPoint> out;
  while (std::getline(in, line)) {
    ++ln;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto f = split_csv(line);
    double dummy = 0.0;
    if (!header_seen && out.empty() && (f.size() < 2 || !parse_number(f[1], dummy))) {
      header_seen = true;
      col_name = col_x = col_y = -1;
      for (int i = 0; i < static_cast<int>(f.size()); ++i) {
        const std::string h = lower(f[i]);
        if (h == "name" || h == "station")
          col_name = i;
        else if (h == "x")
          col_x = i;
        else if (h == "y")
          col_y = i;
        else if (h == "lon" || h == "longitude")
          col_x = i, have_lonlat_header = true;
        else if (h == "lat" || h == "latitude")
          col_y = i, have_lonlat_header = true;
      }
      if (col_name < 0 || col_x < 0 || col_y < 0)
        throw InputError(path, ln, "header must name the columns name and x, y (or lon, lat)");
      geographic = have_lonlat_header;
      continue;
    }
    const int need = std::max({col_name, col_x, col_y}) + 1;
    if (static_cast<int>(f.size()) < need)
      throw InputError(path, ln, fmt::format("expected at least {} fields, found {}", need, f.size()));
    StationPoint s;
    s.name = f[col_name];
    if (!parse_number(f[col_x], s.xy.x) || !parse_number(f[col_y], s.xy.y))
      throw InputError(path, ln, "station coordinates must be finite numbers");
    s.geographic = geographic;
    out.push_back(std::move(s));
  }
  if (out.empty()) throw InputError(path, 0, "no station in the file");
  return out;
}

std::vector<StationPoint> stations_from_fort15(const io::Fort15& f15) {
  std::vector<StationPoint> out;
  for (const auto& s : f15.elevation_stations)
    out.push_back({s.name, Vec2{s.x, s.y}, f15.spherical()});
  return out;
}

std::vector<LocatedStation> locate_stations(const std::vector<StationPoint>& stations, const OceanMesh& metric,
                                            Diagnostics& diag) {
  const TriangleLocator locator(metric);
  std::vector<LocatedStation> out;
  for (const auto& s : stations) {
    LocatedStation l;
    l.name = s.name;
    l.xy_m = s.xy;
    if (s.geographic) {
      if (metric.crs.kind != CoordinateKind::ProjectedCpp)
        throw OptionError("station " + s.name + " is given in lon/lat but the mesh is in metres");
      l.xy_m = cpp_forward(metric.crs.projection, s.xy);
    }
    l.cell = locator.locate(l.xy_m);
    if (l.cell < 0) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t t = 0; t < metric.triangles.size(); ++t) {
        const auto& tr = metric.triangles[t];
        const double cx = (metric.xy[tr[0]].x + metric.xy[tr[1]].x + metric.xy[tr[2]].x) / 3.0;
        const double cy = (metric.xy[tr[0]].y + metric.xy[tr[1]].y + metric.xy[tr[2]].y) / 3.0;
        const double d = std::hypot(cx - l.xy_m.x, cy - l.xy_m.y);
        if (d < best) best = d, l.cell = static_cast<int>(t);
      }
      l.inside = false;
      l.distance_m = best;
      diag.warn(
          fmt::format("station {} lies outside the mesh: recorded in the nearest cell, {:.0f} m away", s.name, best));
    }
    out.push_back(std::move(l));
  }
  return out;
}

void write_station_csv(const std::filesystem::path& path, const std::vector<std::string>& names,
                       const std::vector<double>& times, const std::vector<std::vector<double>>& values) {
  if (values.size() != times.size()) throw std::invalid_argument("write_station_csv: one row per time expected");
  std::string text = "time_s";
  for (std::string n : names) {
    std::replace(n.begin(), n.end(), ',', '_');
    std::replace(n.begin(), n.end(), '"', '_');
    text += "," + n;
  }
  text += "\n";
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (values[i].size() != names.size()) throw std::invalid_argument("write_station_csv: row length");
    text += fmt::format("{:.17g}", times[i]);
    for (double v : values[i])
      text += fmt::format(",{:.17g}", v);
    text += "\n";
  }
  io::write_text_atomically(path, text);
}

} // namespace bsgen
