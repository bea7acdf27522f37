#pragma once
// Elevation recording stations: reading them (fort.15 or CSV), locating them in the solver mesh and writing the
// recorded series as CSV.

#include <filesystem>
#include <string>
#include <vector>

#include "bsgen/core/error.hpp"
#include "bsgen/geometry/vec2.hpp"
#include "bsgen/io/fort15.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen {

struct StationPoint {
  std::string name;
  Vec2 xy; ///< in the coordinates given (metres, or lon/lat degrees when `geographic`)
  bool geographic = false;
};

/// Reads a station CSV: one station per line, `name,x,y`; an optional header line names the columns: `name` and
/// either x/y or lon/lat (also longitude/latitude, in any order; extra columns are ignored). Without a header the
/// columns are name, x, y and their meaning follows the mesh (lon/lat for geographic input). Blank lines and lines
/// starting with '#' are skipped. Throws InputError "file:line: problem" for a missing file, a line with too few
/// fields or a non-numeric or non-finite coordinate, or no station at all.
std::vector<StationPoint> read_station_csv(const std::string& path);

/// The fort.15 elevation stations (coordinates in ICS units: lon/lat for ICS 2).
std::vector<StationPoint> stations_from_fort15(const io::Fort15& f15);

struct LocatedStation {
  std::string name;
  Vec2 xy_m;          ///< metres (projected when given in lon/lat)
  int cell = -1;      ///< the containing triangle of the metric mesh (smallest index); nearest centroid when outside
  bool inside = true; ///< false: outside the mesh, moved to the nearest cell
  double distance_m = 0.0; ///< distance to that cell's centroid when outside
};

/// Locates each station in `metric` (metres). Stations in lon/lat are projected with metric.crs.projection (the mesh
/// must be ProjectedCpp); a station in lon/lat on a Cartesian mesh throws OptionError. A station outside every
/// triangle takes the cell with the nearest centroid and a warning in `diag`.
std::vector<LocatedStation> locate_stations(const std::vector<StationPoint>& stations, const OceanMesh& metric,
                                            Diagnostics& diag);

/// Writes the series as CSV through an AtomicFile: header `time_s,<name>,…` (names in input order, commas and quotes
/// replaced by '_'), then one row per time with values in %.17g (round trips exactly). Throws
/// std::invalid_argument when a row's length differs from names.size(); std::runtime_error on I/O failure.
void write_station_csv(const std::filesystem::path& path, const std::vector<std::string>& names,
                       const std::vector<double>& times, const std::vector<std::vector<double>>& values);

} // namespace bsgen
