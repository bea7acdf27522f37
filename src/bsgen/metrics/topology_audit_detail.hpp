#pragma once
// Internal to the topology audit (metrics/topology_audit*.cpp): the active grid as every part of the audit sees it,
// the input's island polygons, and the parts themselves. Each part fills its own fields of a TopologyAudit.

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "bsgen/fields/coastline.hpp"
#include "bsgen/fields/input_water.hpp"
#include "bsgen/fields/water_pieces.hpp"
#include "bsgen/geometry/box_grid.hpp"
#include "bsgen/geometry/vec2.hpp"
#include "bsgen/metrics/topology_audit.hpp"

namespace bsgen::detail {

using Tri = std::array<int, 3>;
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// The audited grid: its nodes, triangles and flags, and the active triangles numbered 0 … size()−1 in increasing
/// triangle order ("active index") with their centroids, mean edge lengths h and areas.
struct AuditGrid {
  std::span<const Vec2> nodes;
  std::span<const Tri> tris;
  std::span<const std::uint8_t> active;
  std::vector<int> act;        ///< the triangle of each active index
  std::vector<int> slot;       ///< the active index of each triangle, −1 where masked
  std::vector<Vec2> centre;    ///< per active index: the centroid
  std::vector<double> h;       ///< per active index: the mean edge length
  std::vector<double> area;    ///< per active index: the area
  std::vector<Tri> nbr;        ///< per triangle: triangle_neighbours (all triangles)
  std::vector<WaterHint> hint; ///< per triangle: water_hints of the active ones (masked: AllLand)
  int size() const { return static_cast<int>(act.size()); }
  /// The centroid of triangle t (any, active or not).
  Vec2 centroid(int t) const { return (nodes[tris[t][0]] + nodes[tris[t][1]] + nodes[tris[t][2]]) / 3.0; }
  /// The signed area of triangle t (positive when counter-clockwise).
  double triangle_area(int t) const { return 0.5 * orient2d(nodes[tris[t][0]], nodes[tris[t][1]], nodes[tris[t][2]]); }
  Box2 box(int t) const { return triangle_box(nodes[tris[t][0]], nodes[tris[t][1]], nodes[tris[t][2]]); }
};

/// An island of the input contour as a polygon (its coast loop's segment starts, in loop order).
struct IslandRing {
  int loop;
  std::vector<Vec2> ring;
  double area, perimeter; ///< area > 0 (absolute value of the ring's signed area)
  Box2 box;
};

/// The island loops of `coast` with at least 3 segments and a positive area, in loop order.
std::vector<IslandRing> island_rings(const Coastline& coast);

/// Area of a simple polygon (either orientation) inside the counter-clockwise triangle (a, b, c).
double polygon_in_triangle_area(const std::vector<Vec2>& poly, Vec2 a, Vec2 b, Vec2 c);

/// Fills shortcut_*, closed_strait_*, sources and path_ratio_min (the path searches; see topology_audit.hpp).
/// Precondition: grid.size() > 0 and !water.empty().
void audit_paths(const AuditGrid& grid, const InputWater& water, const Coastline& coast,
                 const TopologyAuditOptions& opt, TopologyAudit& res);

/// Fills grid_holes, spurious_holes and spurious_hole_examples (the bounded regions without active triangles).
void audit_holes(const AuditGrid& grid, const std::vector<IslandRing>& islands, const TopologyAuditOptions& opt,
                 TopologyAudit& res);

/// Fills resolvable_islands, covered_islands, covered_examples, unresolvable_islands and unresolvable.
/// Precondition: grid.size() > 0 and !islands.empty().
void audit_islands(const AuditGrid& grid, const std::vector<IslandRing>& islands, const TopologyAuditOptions& opt,
                   TopologyAudit& res);

} // namespace bsgen::detail
