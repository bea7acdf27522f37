#pragma once
// Where the surviving vertex of one edge collapse goes and whether the collapse is allowed (paper §3.1, Figure 2).
// Shared by the simplification and the remeshing stage: the rules keep the mesh manifold, never cut it open, keep
// boundary-kind changes (features) fixed and place boundary vertices so that the coarse mesh covers the fine one.

#include <cstdint>

#include "bsgen/geometry/vec2.hpp"
#include "bsgen/mesh/halfedge_mesh.hpp"

namespace bsgen {

struct CollapseRules {
  /// Every triangle of the merged fan must keep a mean ratio ≥ this (it also excludes flipped triangles). The paper
  /// says 0.1; the authors' masked mode uses 0.01. We use the paper's 0.1: the coarse triangles are merged into quad
  /// blocks next, and 0.01 lets slivers through that no later stage can repair without moving the covered boundary.
  double min_mean_ratio = 0.1;
  /// A boundary vertex is convex when its exterior turn angle (domain on the left) exceeds this many degrees, i.e.
  /// its interior angle is < 180° − threshold; otherwise concave or straight. The authors' 3°: with 0° a nearly
  /// straight boundary would be "convex" and the intersection of two almost parallel lines would fly away.
  double convex_angle_deg = 3.0;
  /// Both-convex case: if the two turn angles sum to more than this the lines ab and cd meet far away (or behind)
  /// and the collapse is invalid (the authors' 170°; the paper only says "parallel").
  double max_turn_sum_deg = 170.0;
};

/// How the position of the surviving vertex was chosen.
enum class CollapsePositioning : std::uint8_t {
  Invalid,              ///< the collapse is not allowed (see CollapsePlan::reason)
  InteriorMidpoint,     ///< both endpoints interior: midpoint
  TowardsBoundary,      ///< interior–boundary: at the boundary vertex
  BoundaryMidpoint,     ///< boundary edge, both endpoints concave or straight (Fig. 2a)
  BoundaryIntersection, ///< boundary edge, both endpoints convex: intersection of lines ab and cd (Fig. 2b)
  BoundaryConvexVertex, ///< boundary edge, one convex and one concave endpoint: the convex one (Fig. 2c)
  Feature               ///< one endpoint is a feature (boundary-kind change): it stays where it is
};

/// One planned collapse: `halfedge` runs from the vertex that disappears to the survivor, which moves to `position`.
struct CollapsePlan {
  OpenMesh::HalfedgeHandle halfedge;
  Vec2 position;
  CollapsePositioning positioning = CollapsePositioning::Invalid;
  const char* reason = nullptr; ///< why it is invalid (static string), nullptr when valid
  bool valid() const { return positioning != CollapsePositioning::Invalid; }
};

/// Land and Island are both no-flow walls: a change between them is no feature (islands that join the coast through
/// a virtual contraction would otherwise freeze the junction). Any other change of kind is.
bool same_boundary_class(BoundaryKind a, BoundaryKind b);

/// A boundary vertex whose two boundary edges have kinds of different classes (e.g. open sea ↔ land). Features never
/// move and two features never merge. False for interior vertices. Precondition: `v` is manifold (one boundary gap).
bool is_feature_vertex(const HalfedgeMesh& hm, OpenMesh::VertexHandle v);

/// Exterior turn angle in radians at boundary vertex `v`, walking the boundary with the domain on the left:
/// > 0 convex (interior angle < 180°), < 0 concave. 0 for an interior vertex.
double boundary_turn_angle(const HalfedgeMesh& hm, OpenMesh::VertexHandle v);

/// Minimum mean ratio of the triangles that remain around the survivor when `h` (from → to) collapses and the
/// survivor moves to `x` (the ≤ 2 faces of the edge vanish and are skipped). −inf when no triangle would remain.
double collapse_fan_quality(const HalfedgeMesh& hm, OpenMesh::HalfedgeHandle h, Vec2 x);

/// Link condition of Dey et al. [29] for collapsing `h` in a 2-manifold triangle mesh with boundary: the common
/// neighbours of both endpoints are exactly the opposite vertices of the edge's faces, and an interior edge may not
/// join two boundary vertices (the boundary counts as a virtual vertex). Equivalent to OpenMesh's is_collapse_ok on
/// such meshes (tested), but without tagging both one-rings, which made it a third of the simplification time.
bool link_condition_ok(const HalfedgeMesh& hm, OpenMesh::HalfedgeHandle h);

/// Topological and quality test of collapsing `h` with the survivor at `x`: the link condition (link_condition_ok), no
/// interior edge between two boundary vertices, no merge of two features, a boundary loop keeps ≥ 3 edges, and
/// collapse_fan_quality ≥ rules.min_mean_ratio. Returns nullptr if allowed, else the reason. For stages that choose
/// their own position (remeshing); plan_collapse calls it.
const char* collapse_violation(const HalfedgeMesh& hm, OpenMesh::HalfedgeHandle h, Vec2 x, const CollapseRules& rules);

/// Plans the collapse of edge `e` with the positioning of §3.1 / Figure 2 (see CollapsePositioning): the direction
/// is chosen so that the boundary / convex / feature vertex survives; then collapse_violation decides. Both-convex
/// intersections that are parallel, behind the edge or beyond max_turn_sum_deg are invalid; a feature endpoint keeps
/// x at the feature and is refused when the other endpoint is convex (moving it would uncover the domain).
/// Precondition: `e` is a live edge of a manifold triangle mesh.
CollapsePlan plan_collapse(const HalfedgeMesh& hm, OpenMesh::EdgeHandle e, const CollapseRules& rules);

/// Executes a valid plan: moves the survivor to plan.position, collapses, and gives each edge that absorbs a
/// vanished edge the boundary kind of the pair (a boundary kind wins over Interior). Returns the survivor.
/// Elements are only marked deleted (call garbage_collection later). Precondition: plan.valid() for the current mesh.
OpenMesh::VertexHandle apply_collapse(HalfedgeMesh& hm, const CollapsePlan& plan);

} // namespace bsgen
