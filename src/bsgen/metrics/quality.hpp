#pragma once
// Element quality: the mean ratio metric of a triangle (paper Eq. 1) and its summary statistics.

#include <array>
#include <cstddef>
#include <vector>

#include "bsgen/geometry/vec2.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen {

/// Mean ratio q = 4√3·A / (l0² + l1² + l2²) of triangle (a, b, c), A the signed area: 1 for an equilateral
/// triangle, negative (same magnitude) when clockwise, 0 for a degenerate one (0/0, i.e. three equal points, is 0).
double mean_ratio(Vec2 a, Vec2 b, Vec2 c);

/// Mean ratio of every triangle of `mesh` in triangle order (OpenMP; the result does not depend on the thread count).
/// Units cancel, so any coordinate system works (degrees distort it by the cos φ aspect, so prefer metric input).
std::vector<double> triangle_quality(const OceanMesh& mesh);

/// Summary of a set of mean ratios.
struct QualityStats {
  double min = 0.0;                        ///< NaN when count == 0
  double mean = 0.0;                       ///< summed in index order (reproducible); NaN when count == 0
  std::size_t count = 0;                   ///< number of non-NaN values
  std::array<std::size_t, 10> histogram{}; ///< bins [0,0.1), …, [0.8,0.9), [0.9,1.0]; negatives in bin 0, > 1 in bin 9
  std::size_t inverted = 0;                ///< values < 0 (also counted in bin 0)
};

/// Statistics of `quality` (as from triangle_quality). NaN entries are skipped.
QualityStats quality_stats(const std::vector<double>& quality);

} // namespace bsgen
