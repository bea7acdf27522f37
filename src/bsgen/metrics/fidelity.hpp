#pragma once
// How well the active grid represents the true coastline ("fidelity"): a Hausdorff-type distance measured
// both ways between the boundary of the active triangles and the input mesh's contour, absolute and relative to the
// local element size h of the input (its size field), and whether the input's islands are still holes.
//
//  - grid → coast: for sample points on every active-boundary edge (its two ends and its midpoint), the exact
//    distance to the contour (Coastline::nearest).
//  - coast → grid: for sample points on every contour segment (its ends and midpoint), the exact distance to the
//    active boundary (a Coastline built from the active triangles).
//  Each direction reports max, mean and 95th percentile, in metres and over h at the sample point; `hausdorff` is the
//  larger max. Features smaller than an element (islets, one-element inlets) are lost by design, so the coast → grid
//  maximum is dominated by them; the percentile and the relative figures are the ones to compare.
//  - Islands: an island loop of the input is "resolvable" when its area is at least `island_min_elements` grid
//    triangles (the area of the grid triangle at the island's sample points) and its mean width 2·area/perimeter at
//    least the edge of an equilateral triangle of that area (a barrier island thinner than one element cannot be a
//    hole of elements, however long it is); it is "visible" when at least half of
//    its area (sampled on a 32×32 lattice over its box, points inside the loop) is not covered by active triangles.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "bsgen/fields/coastline.hpp"
#include "bsgen/fields/scalar_grid.hpp"
#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

struct DistanceStats {
  double max = 0.0, mean = 0.0, p95 = 0.0;                            ///< metres
  double max_relative = 0.0, mean_relative = 0.0, p95_relative = 0.0; ///< over the input's h at the sample
  std::size_t samples = 0;
};

struct IslandFidelity {
  int islands = 0;                      ///< island loops of the input contour
  int resolvable = 0;                   ///< of them, at least island_min_elements grid triangles large
  int visible = 0;                      ///< resolvable islands that are holes of the active grid
  std::vector<int> missing;             ///< loop indices of resolvable islands that are not visible
  std::vector<double> missing_area;     ///< their areas (m²)
  std::vector<double> missing_elements; ///< their areas in grid triangles
  std::vector<double> missing_covered;  ///< fraction of their area under active triangles
};

struct Fidelity {
  DistanceStats grid_to_coast;
  DistanceStats coast_to_grid;
  double hausdorff = 0.0;          ///< max of both maxima, metres
  double hausdorff_relative = 0.0; ///< max of both relative maxima
  IslandFidelity islands;
};

/// Measures the fidelity of the active triangles of (nodes, triangles) against `coast`. `size` is the input's size
/// field (relative figures divide by size.value at the sample point). Preconditions: triangles CCW, the active
/// region edge- and vertex-manifold (as after masking), active.size() == triangles.size(). Throws
/// std::invalid_argument on size mismatches. Deterministic (OpenMP over samples, ordered reductions).
Fidelity measure_fidelity(std::span<const Vec2> nodes, std::span<const std::array<int, 3>> triangles,
                          std::span<const std::uint8_t> active, const Coastline& coast, const ScalarGrid& size,
                          double island_min_elements = 4.0);

} // namespace bsgen
