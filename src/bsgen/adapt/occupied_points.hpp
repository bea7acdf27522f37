#pragma once
// Points of the coast already held by grid vertices: the boundary pull and the boundary fitting move vertices onto
// coast points and must not put two of them on one (adapt/boundary_pull, adapt/boundary_fitting).

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory_resource>
#include <set>
#include <span>
#include <utility>
#include <vector>

#include "bsgen/dmo/dmo.hpp"
#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

/// Positions held by the vertices that can sit on the coast (boundary fitting's chain and grid-boundary vertices, the
/// boundary pull's grid-boundary vertices). Two vertices that are not neighbours (either side of a narrow spike of the
/// coast) can have the same closest contour point, a contour vertex, or smooth onto the point the other holds: that
/// would pinch the grid boundary into one node (the sweep found both on fractal coasts, and a chain vertex meeting a
/// masked grid-boundary vertex the boundary step had put on the coast), so a move onto a held point is refused.
class OccupiedPoints {
public:
  OccupiedPoints(std::span<const Vec2> pos, const std::vector<int>& vertices) {
    // Sorted first and inserted at the end with a hint: linear instead of n log n comparisons, and the nodes come
    // from one arena (40,000 coast vertices per call, a dozen calls per run, all sequential).
    std::vector<std::pair<double, double>> points;
    points.reserve(vertices.size());
    for (const int v : vertices)
      points.emplace_back(pos[v].x, pos[v].y);
    std::sort(points.begin(), points.end());
    for (const auto& p : points)
      held_.emplace_hint(held_.end(), p);
  }
  OccupiedPoints(const OccupiedPoints&) = delete;
  OccupiedPoints& operator=(const OccupiedPoints&) = delete;
  /// Whether a held point other than `from` lies within eps of y.
  bool taken(Vec2 y, Vec2 from, double eps) const {
    for (auto it = held_.lower_bound({y.x - eps, -std::numeric_limits<double>::infinity()});
         it != held_.end() && it->first <= y.x + eps; ++it) {
      if (it->first == from.x && it->second == from.y) continue;
      if (distance(y, Vec2{it->first, it->second}) <= eps) return true;
    }
    return false;
  }
  void move(Vec2 from, Vec2 to) {
    held_.erase({from.x, from.y});
    held_.emplace(to.x, to.y);
  }

private:
  std::pmr::monotonic_buffer_resource arena_;
  std::pmr::set<std::pair<double, double>> held_{&arena_};
};

/// Points closer than this × a vertex's shortest incident edge count as one.
constexpr double kCoincident = 1e-6;

/// Shortest edge from v to its ring neighbours (0 for a vertex without neighbours): the scale of kCoincident.
inline double min_incident_edge(std::span<const Vec2> pos, const OneRings& rings, int v) {
  double s = std::numeric_limits<double>::infinity();
  for (const int u : rings.fan(v))
    s = std::min(s, norm(pos[u] - pos[v]));
  return std::isfinite(s) ? s : 0.0;
}

} // namespace bsgen
