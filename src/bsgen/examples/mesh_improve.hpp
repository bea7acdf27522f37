#pragma once
// Quality improvement of a triangle mesh in plain indexed form: quality-guarded Laplacian smoothing of the free nodes
// and edge flips that raise the worse of the two triangles' mean ratio. Used after CGAL's refinement, whose 20.7° angle
// bound alone only guarantees a mean ratio of ≈0.42.

#include <array>
#include <vector>

#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

/// Mean ratio quality q = 4√3·A/(l₀²+l₁²+l₂²) of triangle (a, b, c): 1 for equilateral, ≤ 0 for clockwise/degenerate.
inline double mean_ratio(Vec2 a, Vec2 b, Vec2 c) {
  const double s = norm2(b - a) + norm2(c - b) + norm2(a - c);
  if (!(s > 0.0)) return 0.0;
  return 2.0 * 1.7320508075688772 * orient2d(a, b, c) / s;
}

struct ImproveOptions {
  double target_quality = 0.5; ///< stop the targeted repair once every triangle reaches this (plus a small margin)
  int sweeps = 4;              ///< global smoothing + flip sweeps over all nodes
  int repair_rounds = 20;      ///< targeted rounds on the neighbourhoods of triangles still below target
};

struct ImproveResult {
  double min_quality = 0.0;
  int flips = 0;
};

/// Improves `triangles` (CCW, edge-manifold) in place; nodes with fixed[i] != 0 never move, and edges with only one
/// triangle (the boundary) are never flipped, so the boundary is unchanged. Every accepted move or flip keeps all
/// triangles CCW and does not lower the minimum quality of the triangles it touches, so the global minimum never
/// decreases. Deterministic (nodes and edges are visited in index order).
/// Precondition: xy.size() == fixed.size(); all triangles CCW with valid indices.
ImproveResult improve_mesh(std::vector<Vec2>& xy, std::vector<std::array<int, 3>>& triangles,
                           const std::vector<char>& fixed, const ImproveOptions& opt = {});

} // namespace bsgen
