#pragma once
// Point location in the input triangulation: which triangle contains a point, with barycentric coordinates (depth
// interpolation, station sampling, inside tests against the input mesh). A uniform bucket grid of triangles (by
// bounding box) and an exact closed containment test per candidate.

#include <array>
#include <span>
#include <vector>

#include "bsgen/geometry/vec2.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen {

struct TriangleLocation {
  int triangle = -1;                   ///< −1 when no triangle contains the point
  std::array<double, 3> bary{0, 0, 0}; ///< barycentric coordinates w.r.t. the triangle's nodes, ≥ 0, summing to 1
};

class TriangleLocator {
public:
  TriangleLocator() = default;
  /// Indexes the triangles of `mesh` (coordinates and connectivity are copied; the mesh may go away). Either
  /// orientation works; zero-area triangles are never reported. Precondition: indices valid, coordinates finite.
  /// About 2 cells per triangle; O(T) time and memory.
  explicit TriangleLocator(const OceanMesh& mesh);

  /// The smallest index of a triangle whose closed area contains p (exact predicates, so a point on a shared edge
  /// or vertex is always found), or −1 when p is outside the mesh.
  int locate(Vec2 p) const;
  /// The smallest index t of a triangle whose closed area contains p with pred(t) true, or −1: locate() restricted
  /// to a subset (e.g. the active triangles of a grid) without a second index over that subset.
  template <class Pred> int locate_if(Vec2 p, Pred&& pred) const {
    // The exact box of the nodes: origin + n·cell may round below its top.
    if (nx_ == 0 || !is_finite(p) || !box_.contains(p)) return -1;
    const std::size_t c = static_cast<std::size_t>(cell_index(p.y, origin_.y, cell_.y, ny_)) * nx_ +
                          cell_index(p.x, origin_.x, cell_.x, nx_);
    // Items are in ascending triangle order, so the first hit is the smallest such index.
    for (int k = start_[c]; k < start_[c + 1]; ++k)
      if (pred(items_[k]) && contains(items_[k], p)) return items_[k];
    return -1;
  }
  /// locate() plus barycentric coordinates (computed in double, clamped to ≥ 0 and renormalised).
  TriangleLocation locate_barycentric(Vec2 p) const;
  /// locate() for many points, OpenMP-parallel, deterministic.
  std::vector<int> locate(std::span<const Vec2> points) const;

  /// Linear interpolation of per-node `values` at p, or `fallback` when p is in no triangle.
  /// Precondition: values.size() == number of mesh nodes.
  double interpolate(const std::vector<double>& values, Vec2 p, double fallback) const;

  std::size_t num_triangles() const { return tris_.size(); }

private:
  std::vector<Vec2> xy_;
  std::vector<std::array<int, 3>> tris_;
  std::vector<signed char> sign_; ///< +1 CCW, −1 CW, 0 degenerate
  BBox box_;
  Vec2 origin_;
  Vec2 cell_{1, 1};
  int nx_ = 0, ny_ = 0;
  std::vector<int> start_, items_;
  bool contains(int t, Vec2 p) const;
  int cell_index(double v, double o, double c, int n) const;
};

} // namespace bsgen
