#pragma once
// The engine behind simplify_mesh (internal to simplify/): one heap of prioritised edge collapses and virtual
// contractions (bridges), with the closing of 3-edge holes. simplifier.cpp holds the heap and the collapses,
// simplifier_boundary.cpp the hole closing and the bridges.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <queue>
#include <utility>
#include <vector>

#include "bsgen/fields/scalar_grid.hpp"
#include "bsgen/geometry/vec2.hpp"
#include "bsgen/mesh/halfedge_mesh.hpp"
#include "bsgen/simplify/boundary_crossing.hpp"
#include "bsgen/simplify/collapse_rules.hpp"
#include "bsgen/simplify/edge_collapse_simplification.hpp"
#include "bsgen/simplify/virtual_contraction.hpp"

namespace bsgen::simplify_detail {

// One candidate operation in the heap. Lazy invalidation: an entry is live only while its version equals the
// current version of its edge (collapse) or vertex (virtual contraction). 16 bytes: the kind sits in the top bit of
// the key, so that the key orders collapses before bridges and then by handle index.
struct Entry {
  double cost;
  std::uint32_t key;
  std::uint32_t version;
  static constexpr std::uint32_t kVirtual = std::uint32_t{1} << 31;
  static Entry collapse(double cost, int edge, std::uint32_t version) {
    return {cost, static_cast<std::uint32_t>(edge), version};
  }
  static Entry bridge(double cost, int vertex, std::uint32_t version) {
    return {cost, static_cast<std::uint32_t>(vertex) | kVirtual, version};
  }
  bool is_virtual() const { return key & kVirtual; }
  std::uint32_t id() const { return key & ~kVirtual; }
};
static_assert(sizeof(Entry) == 16);
// Min-heap order with deterministic ties: cost, then collapses before bridges, then the handle index.
struct EntryAfter {
  bool operator()(const Entry& a, const Entry& b) const { return a.cost != b.cost ? a.cost > b.cost : a.key > b.key; }
};

/// How a Simplifier run fits into a partitioned simplification (simplify_mesh): a half with frozen cut vertices, or
/// the run that finishes the joined halves.
struct RunRole {
  const std::vector<std::uint8_t>* frozen = nullptr; ///< per vertex: never collapsed, moved, bridged or closed over
  std::vector<std::vector<Vec2>> vc;                 ///< initial V_c per vertex (empty: each vertex's own point)
  bool bridges_from_start = false; ///< queue bridges before the first collapse (continuing an earlier run)
  bool finish = true;              ///< garbage-collect and check the mesh at the end
};

/// Simplifies one mesh in place to opt.target_faces (see edge_collapse_simplification.hpp); `hm`, `size` and `opt`
/// must outlive it. One run() per object.
class Simplifier {
public:
  Simplifier(HalfedgeMesh& hm, const ScalarGrid& size, const SimplifyOptions& opt, RunRole role = {})
      : hm_(hm), m_(hm.mesh), size_(size), opt_(opt), role_(std::move(role)) {
    rules_.min_mean_ratio = opt.min_mean_ratio;
    rules_.convex_angle_deg = opt.convex_angle_deg;
    rules_.max_turn_sum_deg = opt.max_turn_sum_deg;
  }

  /// Runs the heap until the target or no operation is left; with role.finish, garbage-collects and checks the mesh.
  SimplifyStats run();

  /// V_c per vertex index (after run() with role.finish false, which keeps the indices).
  std::vector<std::vector<Vec2>> take_vc() { return std::move(vc_); }

private:
  // simplifier.cpp: costs, the collapse entries and their updates.
  /// The position error of merging a and b at x: ρ over V_c(a) ∪ V_c(b) (infinite where the size field is not > 0).
  double cost_at(OpenMesh::VertexHandle a, OpenMesh::VertexHandle b, Vec2 x) const;
  /// cost_at for a planned collapse of e, cached per edge.
  double plan_cost(OpenMesh::EdgeHandle e, const CollapsePlan& plan);
  /// Re-plans e and pushes its entry when it needs a new one.
  void evaluate_edge(OpenMesh::EdgeHandle e) {
    Entry entry;
    if (prepare_edge(e, entry)) heap_.push(entry);
  }
  /// evaluate_edge without the heap (safe for distinct edges concurrently).
  bool prepare_edge(OpenMesh::EdgeHandle e, Entry& entry);
  /// Takes a popped collapse entry if it is still current and valid.
  void pop_edge(const Entry& top);
  /// Re-evaluates what a change at v may have changed (v's edges, its 2-ring, its bridges).
  void update_around(OpenMesh::VertexHandle v);
  /// Sizes the per-edge arrays to the mesh's edge count after faces were added.
  void grow_edge_arrays();

  // simplifier_boundary.cpp: 3-edge holes and virtual contractions.
  /// Fills the 3-edge hole at v, if any; appends the vertices it changed to `touched`.
  bool close_hole_at(OpenMesh::VertexHandle v, std::vector<OpenMesh::VertexHandle>& touched);
  /// Flips one edge of the sliver face f when a flip gives two triangles above min_mean_ratio.
  bool repair_by_flip(OpenMesh::FaceHandle f, std::vector<OpenMesh::VertexHandle>& touched);
  /// close_hole_at on every boundary vertex of the input.
  void close_initial_holes();
  void rebuild_index();
  /// Queues v's cheapest valid bridge that undercuts its best collapse (or none).
  void evaluate_virtual(OpenMesh::VertexHandle v);
  /// Takes a popped bridge entry if it is still current, valid and no dearer.
  void pop_virtual(const Entry& top);

  bool frozen(OpenMesh::VertexHandle v) const { return role_.frozen && (*role_.frozen)[v.idx()]; }
  // A bridge's quad at a cut vertex would give it faces the other half does not know of.
  bool touches_frozen(const BridgePlan& plan) const {
    return std::any_of(plan.quad.begin(), plan.quad.end(), [this](OpenMesh::VertexHandle u) { return frozen(u); });
  }

  HalfedgeMesh& hm_;
  TriHalfedge& m_;
  const ScalarGrid& size_;
  const SimplifyOptions& opt_;
  RunRole role_;
  CollapseRules rules_;
  SimplifyStats stats_;
  std::size_t faces_ = 0;
  std::vector<std::vector<Vec2>> vc_; // V_c per vertex: the original points collapsed into it (Eq. 7)
  struct CostCache {
    double cost = 0.0;
    Vec2 x;
    int halfedge = -1;
    std::uint32_t vc_a = 0, vc_b = 0;
  };
  std::vector<CostCache> cache_;
  std::vector<std::uint32_t> vversion_, vcversion_, eversion_, estamp_;
  std::vector<int> vpartner_;
  std::vector<char> live_; // the edge has a heap entry with its current version
  std::uint32_t stamp_ = 0;
  std::priority_queue<Entry, std::vector<Entry>, EntryAfter> heap_;
  BoundaryIndex index_;
  BoundaryEdgeGrid bgrid_; ///< for the fold test of collapses (boundary_crossing.hpp)
  std::size_t since_rebuild_ = 0;
  std::size_t max_bridges_ = 0;
};

} // namespace bsgen::simplify_detail
