#pragma once
// Virtual (non-edge) contractions of close boundary vertices (paper §3.1, after [30]), in a manifold form.
//
// The paper merges two close boundary vertices that share no edge at their midpoint. In 2D that makes a pinch
// vertex (two boundary gaps), and the authors' code splits such vertices into coincident copies at the end, so the
// intermediate meshes are not manifold. Here the gap is bridged instead: for a boundary halfedge u→u' at one vertex
// and w→w' at the other (both boundary halfedges, so the outside lies on their left), the quad (u, u', w, w') — which
// lies outside the domain — is filled with two triangles. The two boundary chains then run along the new short
// edges u'→w and w'→u, so the loops join (island + coast, two islands) or one loop splits (across a narrow land
// spit or a thin island). Every vertex keeps exactly one boundary gap; the next ordinary collapses shorten the new
// edges, which completes the merge the paper describes. Only no-flow walls (Land/Island) are bridged: across an open
// sea boundary there is no land to cover.

#include <array>
#include <memory>
#include <vector>

#include "bsgen/geometry/vec2.hpp"
#include "bsgen/mesh/halfedge_mesh.hpp"

namespace bsgen {

/// kd-tree (nanoflann) over the boundary vertices of a mesh, rebuilt on demand. Between rebuilds vertices may move
/// and boundary edges may grow; the index tracks both (note_moved, note_edge) so that it stays conservative: every
/// boundary edge meeting a disc either has an endpoint that within() returns for it, or is in long_edges().
class BoundaryIndex {
public:
  /// Boundary edges that count as long at a rebuild: the longest ones, up to this many. Their length would
  /// otherwise set every query's slack: on the Mediterranean one edge of 65 km made each query return about 450
  /// vertices.
  static constexpr std::size_t kLongEdges = 64;

  BoundaryIndex();
  ~BoundaryIndex();
  BoundaryIndex(const BoundaryIndex&) = delete;
  BoundaryIndex& operator=(const BoundaryIndex&) = delete;

  /// Indexes every live boundary vertex at its current position; lists the kLongEdges longest boundary edges as long
  /// and bounds the others by the next length (edge_bound()).
  void rebuild(const HalfedgeMesh& hm);
  /// Up to k indexed vertices nearest to p (by indexed position), nearest first; the caller re-checks liveness.
  std::vector<OpenMesh::VertexHandle> nearest(Vec2 p, int k) const;
  /// Indexed vertices within r + slack() of p (indexed positions), in the kd-tree's order (the same for the same
  /// index and query).
  std::vector<OpenMesh::VertexHandle> within(Vec2 p, double r) const;
  /// A vertex moved to `now`; a vertex that is not indexed makes the index stale.
  void note_moved(OpenMesh::VertexHandle v, Vec2 now);
  /// The boundary edge a–b now has this length (created, or an endpoint moved): listed as long beyond edge_bound().
  void note_edge(OpenMesh::VertexHandle a, OpenMesh::VertexHandle b, double length);
  /// Boundary edges longer than edge_bound() at rebuild or since, by their endpoints. An entry may have been
  /// collapsed, bridged or closed since: callers re-check that it is still a boundary edge.
  const std::vector<std::array<OpenMesh::VertexHandle, 2>>& long_edges() const { return long_; }
  /// No boundary edge outside long_edges() is longer.
  double edge_bound() const { return edge_bound_; }
  /// edge_bound() plus the largest displacement of an indexed vertex since rebuild.
  double slack() const { return edge_bound_ + max_displacement_; }
  bool stale() const { return stale_; }
  std::size_t size() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double edge_bound_ = 0.0;
  double max_displacement_ = 0.0;
  std::vector<std::array<OpenMesh::VertexHandle, 2>> long_;
  bool stale_ = true;
};

/// A planned bridge: quad[0]→quad[1] and quad[2]→quad[3] are existing boundary halfedges; the quad is CCW and is
/// split along quad[0]–quad[2] (diagonal02) or quad[1]–quad[3].
struct BridgePlan {
  std::array<OpenMesh::VertexHandle, 4> quad;
  bool diagonal02 = true;
  double quality = 0.0; ///< min mean ratio of the two new triangles
  bool valid = false;
};

/// Plans the bridge between boundary vertices v and w (v ≠ w, not adjacent): tries the four pairs of boundary
/// halfedges at v and w and both diagonals, and keeps the one with the best min mean ratio among those where the
/// four corners are distinct, the three new edges do not exist yet, both triangles are CCW with mean ratio ≥
/// min_mean_ratio, both bridged edges are Land/Island, and the quad lies outside the domain: no boundary vertex in
/// or on it (except its corners) and no boundary edge touching a new edge (checked against `index`, which must be
/// current up to its slack). Invalid plan if none qualifies.
BridgePlan plan_bridge(const HalfedgeMesh& hm, OpenMesh::VertexHandle v, OpenMesh::VertexHandle w,
                       const BoundaryIndex& index, double min_mean_ratio);

/// Adds the two triangles of a valid plan. The bridged edges become Interior, the two new boundary edges get Land if
/// either bridged edge is Land, else Island. Returns false (mesh unchanged) if the plan does not match the mesh or
/// OpenMesh rejects a face.
bool apply_bridge(HalfedgeMesh& hm, const BridgePlan& plan);

} // namespace bsgen
