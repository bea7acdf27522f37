#pragma once
// Quality and validity of a quadrilateral given by its four corners in order (meant to be counter-clockwise).
//
// Used by Blossom-Quad (matching cost), by triangle merging (choice of the pentagon split) and for reporting. The
// corner angle α_k is the interior angle at corner k, measured counter-clockwise from the side towards corner k+1 to
// the side towards corner k−1, in [0, 2π): a convex CCW corner lies in (0, π), a reflex or inverted one in [π, 2π).

#include <array>
#include <cstddef>
#include <vector>

#include "bsgen/geometry/quad_shape.hpp" // valid_diagonal, is_simple_ccw_quad, is_convex
#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

struct QuadMesh;

/// Interior angle at corner k of `q` in [0, 2π) as described above (0 for a zero-length side).
double quad_corner_angle(const std::array<Vec2, 4>& q, int k);

/// The Blossom-Quad quality of Remacle et al. 2012: η = max(0, 1 − (2/π)·max_k |π/2 − α_k|). 1 for a rectangle, 0 for
/// a quad with a corner of 0 or ≥ π (degenerate, reflex or inverted).
double blossom_quality(const std::array<Vec2, 4>& q);

/// Condition-style corner measure: 2·min_k det(J_k)/(|e_k|² + |e_{k−1}|²), with e_k the side leaving corner k, e_{k−1}
/// the side entering it and det(J_k) = e_k × (−e_{k−1}). 1 for a square, ≤ 0 when some corner is reflex, degenerate
/// or inverted (scale-free, unlike the authors' code, which returns the raw determinant there). 0 if a side has zero
/// length.
double condition_quality(const std::array<Vec2, 4>& q);

/// Summary of the quads of a mesh.
struct QuadQualityStats {
  std::size_t count = 0;
  double min_blossom = 0.0;   ///< min η (NaN when count == 0)
  double mean_blossom = 0.0;  ///< mean η, summed in quad order
  double min_condition = 0.0; ///< min condition_quality
  double mean_condition = 0.0;
  std::size_t nonconvex = 0; ///< quads that are not strictly convex (includes invalid ones)
  std::size_t invalid = 0;   ///< quads that are not simple CCW
};

/// Per-quad η of `mesh`, in quad order.
std::vector<double> quad_blossom_quality(const QuadMesh& mesh);

/// Statistics over all quads of `mesh`.
QuadQualityStats quad_quality_stats(const QuadMesh& mesh);

} // namespace bsgen
