#pragma once
// The figures of a generated grid (report.json): sizes, masked fraction μ (paper Eq. 9), quality and CFL of
// the active triangles against the input's, boundary fitting and fidelity, timings.

#include <array>
#include <cstddef>
#include <vector>

#include <nlohmann/json.hpp>

#include "bsgen/metrics/cfl.hpp"
#include "bsgen/metrics/fidelity.hpp"
#include "bsgen/metrics/quality.hpp"
#include "bsgen/metrics/topology_audit.hpp"
#include "bsgen/pipeline/generate.hpp"

namespace bsgen {

struct GridReport {
  int blocks = 0;
  int elements_per_block = 0;   ///< U
  int nodes_per_block_edge = 0; ///< n
  bool exastencils_compatible = false;
  std::size_t triangles = 0;        ///< |T| = N_B·U
  std::size_t active_triangles = 0; ///< |F|
  double masked_fraction = 0.0;     ///< μ = (|T| − |F|)/|T|
  std::vector<double> quality;      ///< mean ratio per triangle (all, grid order)
  std::vector<double> cfl;          ///< CFL quotient per triangle (all; NaN where dry)
  QualityStats active_quality;      ///< over active triangles
  QualityStats all_quality;         ///< over all triangles (masked included: must have no inverted one)
  CflStats active_cfl;
  double active_cfl_p001 = 0.0; ///< the 0.1 % quantile of the active wet quotients (NaN without any)
  int active_cfl_argmin = -1;   ///< the active triangle with the smallest quotient (−1 without any)
  Vec2 active_cfl_min_at;       ///< its centroid (metres)
  int below_cfl_target = 0;     ///< active triangles under GeneratedGrid::cfl.target (0 without a target)
  std::size_t input_nodes = 0, input_triangles = 0;
  QualityStats input_quality;
  CflStats input_cfl;
  Fidelity fidelity;
  TopologyAudit topology; ///< the water topology against the input (metrics/topology_audit.hpp)
};

/// Measures `g` against the input mesh it was generated from (metres). Deterministic. With `fidelity` false the
/// coastline fidelity (by far the costliest measure) is left default, for a
/// caller that computes it with measure_grid_fidelity beside other work.
GridReport measure_grid(const GeneratedGrid& g, const OceanMesh& metric_input, bool fidelity = true);

/// GridReport::fidelity of `g`: its active boundary against the input's coastline, and the islands it shows.
Fidelity measure_grid_fidelity(const GeneratedGrid& g);

/// GridReport::topology of `g`: its water topology audited against the input (every figure from the grid's
/// triangles and flags and the input's triangles only).
TopologyAudit measure_grid_topology(const GeneratedGrid& g);

/// A place in report.json: {"x", "y"} in the grid's metres, with "lon" and "lat" when the input was geographic.
nlohmann::json place_json(Vec2 p, const GeneratedGrid& g);
/// The same for a point of a grid or mesh in `crs` (lon/lat only for projected lon/lat input).
nlohmann::json place_json(Vec2 p, const CoordinateSystem& crs);

/// report.json's `fidelity.topology` object: the audit's counts and example places (metres; lon/lat too for
/// geographic input), and `unrepresentable`, the features the grid cannot carry at this N_B·U.
nlohmann::json topology_json(const TopologyAudit& a, const GeneratedGrid& g);

/// report.json's `unrepresentable` object: barriers masked to stay closed, straits the grid closes, islands too small
/// for it, each with its place, size and the N_B·U that would resolve it.
nlohmann::json unrepresentable_json(const TopologyAudit& a, const GeneratedGrid& g);

/// report.json's `fidelity` object (below).
nlohmann::json fidelity_json(const Fidelity& f);

/// report.json: `blocks`, `elements_per_block`, `nodes_per_block_edge`, `exastencils_compatible`, `triangles`,
/// `active_triangles`, `masked_fraction`, `quality` {min, mean, histogram (10 bins of 0.1, active triangles),
/// inverted_all (over all triangles)}, `cfl` {min, max, dry}, `input` {nodes, triangles, quality {min, mean}, cfl {min,
/// max}}, `fidelity` {grid_to_coast, coast_to_grid: {max_m, mean_m, p95_m, max_rel, mean_rel, p95_rel}, hausdorff_m,
/// hausdorff_rel, islands {total, resolvable, visible, missing}}, `boundary` {vertices, on_coastline, max_distance_m,
/// max_distance_rel, mapped, partial, rejected, smoothed, edges_by_kind}, `forcing` {constituents, open_nodes},
/// `masking` {rule counts}, `components` {count, mode: single | shared_by_area | largest, bodies: [{area_km2,
/// input_triangles, blocks (0: left out)}]}, `refinement` {rotated, repaired, nonconvex}, `ranks`,
/// `fragments_per_rank`, `active_triangles_per_rank`, `rank_imbalance_active` (max/mean), `rank_shared_sides`,
/// `rank_split_ranks`, `rank_method`, `index_order` {the same for the authors' assignment}, `dmo` {density, boundary,
/// slide, density_final, masked: {iterations, updates, moves, converged}}, `timings_s` {stage: seconds, …, total}.
nlohmann::json report_json(const GridReport& r, const GeneratedGrid& g);

} // namespace bsgen
