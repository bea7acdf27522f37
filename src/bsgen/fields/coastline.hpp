#pragma once
// The contour of an ocean domain ("the true coastline"): every boundary loop of the input mesh as a closed polyline
// of segments with their BoundaryKind, plus two spatial indices:
//  - a static AABB tree (BVH) over the segments for exact nearest-segment and radius queries (its bound is the
//    segment's own box, so long segments are handled exactly, unlike a kd-tree over midpoints);
//  - a uniform bucket grid (cell → segments touching the closed cell) with one reference point per cell whose
//    inside/outside status is known; the inside test of signed_distance.hpp counts crossings from that point.
// Segments are oriented with the water domain on their left, whatever the orientation of the input.
//
// Replaces the authors' Contour::Shape / brute-force SDF (notes §7.3, §7.5): queries are O(log E) instead of O(E),
// and the sign does not depend on which segment is nearest nor on the input being counter-clockwise.

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "bsgen/geometry/vec2.hpp"
#include "bsgen/mesh/boundary.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen {

/// One contour segment a → b, the water domain on its left.
struct CoastSegment {
  Vec2 a;
  Vec2 b;
  BoundaryKind kind = BoundaryKind::Land;
  int loop = -1;   ///< index into Coastline::loops()
  int prev = -1;   ///< segment ending at a (same loop)
  int next = -1;   ///< segment starting at b (same loop)
  int node_a = -1; ///< mesh node of a (−1 for polyline input)
  int node_b = -1; ///< mesh node of b
};

/// One closed loop: segments [first, first + count) in order along the loop.
struct CoastLoop {
  int first = 0;
  int count = 0;
  double signed_area = 0.0; ///< > 0: outer boundary of a water component (CCW); < 0: an island (a hole, CW)
  bool is_island() const { return signed_area < 0.0; }
};

/// Result of a nearest-segment query.
struct NearestHit {
  double distance = std::numeric_limits<double>::infinity();
  Vec2 point;       ///< closest contour point
  int segment = -1; ///< −1 only for an empty coastline
  double t = 0.0;   ///< parameter of `point` on the segment, in [0, 1]
  BoundaryKind kind = BoundaryKind::Interior;
};

/// A polyline loop for Coastline::from_loops: edge i joins points[i] and points[(i + 1) % n].
struct PolylineLoop {
  std::vector<Vec2> points;
  std::vector<BoundaryKind> kinds; ///< one per edge, or empty: Land on outer loops and Island on holes
};

/// The uniform bucket grid of the inside test. Cells are [origin + (i, j)·cell, origin + (i+1, j+1)·cell]; the grid
/// covers the coastline's bounding box with one empty cell of margin on every side. Cell c = j·nx + i.
struct CoastGrid {
  Vec2 origin;
  Vec2 cell;  ///< cell width and height (> 0)
  int nx = 0; ///< cells per row
  int ny = 0;
  std::vector<int> start; ///< CSR offsets, size nx·ny + 1
  std::vector<int> items; ///< segment ids per cell, ascending; every segment touching the closed cell is listed
  std::vector<Vec2> ref;  ///< reference point per cell: in the cell, on no segment
  std::vector<std::uint8_t> ref_inside; ///< 1 if ref lies in the water domain
  /// The cell of p clamped to the grid (p must be finite).
  int cell_of(Vec2 p) const;
  /// True when p lies in the closed grid box.
  bool covers(Vec2 p) const;
};

class Coastline {
public:
  /// An empty coastline: nearest() returns an infinite distance and no point is inside.
  Coastline() = default;

  /// From explicit closed polylines (tests, analytic domains). Loops must be simple, pairwise disjoint, with at
  /// least 3 points; any orientation: each loop is reoriented so that the domain (inside an even number of loops)
  /// lies on the left of its segments. Cost O(points × loops) for the nesting test.
  /// Throws OptionError for a loop with < 3 points, non-finite points or a kinds size other than 0 or points.size().
  static Coastline from_loops(const std::vector<PolylineLoop>& loops);

  const std::vector<CoastSegment>& segments() const { return segments_; }
  const std::vector<CoastLoop>& loops() const { return loops_; }
  std::size_t size() const { return segments_.size(); }
  bool empty() const { return segments_.empty(); }
  /// Bounding box of all segment endpoints (empty for an empty coastline).
  const BBox& bbox() const { return bbox_; }
  const CoastGrid& grid() const { return grid_; }

  /// The exact nearest contour point of p: the minimum over all segments of the squared distance as computed by
  /// project_to_segment, ties broken by the smaller segment id (so the result equals brute force bit for bit and does
  /// not depend on the traversal). Works for any finite p, also far outside the bounding box; a non-finite p gives
  /// distance NaN and segment −1.
  NearestHit nearest(Vec2 p) const;
  /// Same result as nearest(p); the search starts from segment `seed` (e.g. the answer of a neighbouring point),
  /// which only speeds it up. seed < 0 or out of range is ignored.
  NearestHit nearest(Vec2 p, int seed) const;
  /// nearest() for many points, OpenMP-parallel (each thread seeds with its previous answer); deterministic.
  std::vector<NearestHit> nearest(std::span<const Vec2> points) const;
  /// The nearest contour points of a cluster of points (e.g. one DMO level's candidates): out[i].point and
  /// out[i].segment equal nearest(points[i]) bit for bit (distance, t and kind are filled too). One radius query
  /// gathers every segment that can be nearest to a point of the cluster (within D + 2·max|p − c| of the cluster's
  /// centre c, by the triangle inequality, where D ≥ d(c) is the distance from c to the seed segment, or without a
  /// seed to the nearest one, found by one nearest() query); the points are then matched against those only. A
  /// cluster too spread for that (more than 64 such segments) falls back to one query per point. Sequential; `seed`
  /// only speeds it up (a segment near the cluster). Precondition: out.size() == points.size(), every point finite.
  void nearest_cluster(std::span<const Vec2> points, std::span<NearestHit> out, int seed = -1) const;

  /// nearest(p) with the vertex tie rule applied: when the closest point is a vertex shared by two segments, the
  /// hit is reported on the segment whose direction away from the vertex makes the smaller angle with p − vertex
  /// (equivalently the larger unclamped projection parameter measured in length units; p is on that segment's side
  /// of the angle bisector at the vertex); an exact tie keeps the smaller segment id. The hit's segment, t and kind
  /// follow the chosen segment (t = 1 on the previous segment, 0 on the next).
  NearestHit classify(Vec2 p) const;
  /// classify(p).kind: the boundary type of the contour nearest to p (Interior for an empty coastline).
  BoundaryKind kind_at(Vec2 p) const { return classify(p).kind; }

  /// Every segment at distance ≤ r from p (closed), sorted by (distance, segment id). r < 0 (or NaN) or a
  /// non-finite p gives none.
  std::vector<NearestHit> within(Vec2 p, double r) const;

private:
  friend Coastline build_coastline(const OceanMesh& mesh);
  struct Node {
    Vec2 lo, hi;
    int first = 0; ///< leaf: first index into order_; inner: index of the right child (left child = self + 1)
    int count = 0; ///< > 0 for a leaf
  };
  void finish(); ///< bbox, BVH and bucket grid from segments_
  /// Calls f(k) for each leaf slot k (into order_, leaf_a_, leaf_b_) of the BVH nodes whose box lies within
  /// √box_limit2 of p; f returns false to stop the walk. The radius queries' shared traversal.
  template <class F> void visit_near(Vec2 p, double box_limit2, F&& f) const;
  void build_tree();
  void build_grid();

  std::vector<CoastSegment> segments_;
  std::vector<CoastLoop> loops_;
  BBox bbox_;
  double tol_ = 0.0; ///< absolute rounding slack of distances at the coastline's coordinate scale
  std::vector<Node> nodes_;
  std::vector<int> order_;            ///< segment ids in leaf order
  std::vector<Vec2> leaf_a_, leaf_b_; ///< endpoints in leaf order (cache-friendly leaves)
  CoastGrid grid_;
};

/// The contour of a mesh: all boundary loops (boundary_loops) with the kinds of boundary_edges; edges no file
/// segment names get Land on outer loops and Island on holes (decided after orientation, so also for clockwise
/// triangles). A loop whose triangles are clockwise is reversed so that the domain is on the left.
/// Precondition: the OceanMesh invariants except the CCW orientation (edge- and vertex-manifold, valid indices).
Coastline build_coastline(const OceanMesh& mesh);

} // namespace bsgen
