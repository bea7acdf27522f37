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
/// and boundary edges may grow; the index tracks both (note_moved, note_edge_length) so that within() stays
/// conservative: it returns every indexed vertex that can be an endpoint of a boundary edge meeting the disc.
class BoundaryIndex {
public:
  BoundaryIndex();
  ~BoundaryIndex();
  BoundaryIndex(const BoundaryIndex&) = delete;
  BoundaryIndex& operator=(const BoundaryIndex&) = delete;

  /// Indexes every live boundary vertex at its current position; resets the slack to the longest boundary edge.
  void rebuild(const HalfedgeMesh& hm);
  /// Up to k indexed vertices nearest to p (by indexed position), nearest first; the caller re-checks liveness.
  std::vector<OpenMesh::VertexHandle> nearest(Vec2 p, int k) const;
  /// Indexed vertices within r + slack() of p (indexed positions), in index order unless `ordered` is false.
  std::vector<OpenMesh::VertexHandle> within(Vec2 p, double r, bool ordered = true) const;
  /// A vertex moved to `now`; a vertex that is not indexed makes the index stale.
  void note_moved(OpenMesh::VertexHandle v, Vec2 now);
  /// A boundary edge of this length was created.
  void note_edge_length(double length);
  /// Longest boundary edge at rebuild or since, plus the largest displacement of an indexed vertex since rebuild.
  double slack() const { return max_edge_ + max_displacement_; }
  bool stale() const { return stale_; }
  std::size_t size() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double max_edge_ = 0.0;
  double max_displacement_ = 0.0;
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
