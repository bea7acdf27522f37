#pragma once
// Count-controlled splits and collapses: the collapse pass of the remeshing loop (paper §3.2 step 2) and the final
// pass that forces exactly the target number of triangles (§3.2, last paragraph). Face arithmetic: an interior split
// adds 2 triangles, a boundary split 1; an interior collapse removes 2, a boundary collapse 1. Using the boundary
// variants for the last odd triangle hits every target exactly (the authors' code can end at F−1).

#include <cstddef>
#include <limits>

#include "bsgen/fields/scalar_grid.hpp"
#include "bsgen/mesh/halfedge_mesh.hpp"
#include "bsgen/simplify/collapse_rules.hpp"

namespace bsgen {

/// Number of live faces.
std::size_t live_faces(const HalfedgeMesh& hm);

/// Collapses edges with relative length r_e < `threshold`, relatively shortest first (ties: edge index), with the
/// §3.1 rules (plan_collapse: positioning of Fig. 2, link condition, no canal, features fixed, fan mean ratio ≥
/// rules.min_mean_ratio). Edges around a collapse are re-evaluated. At most `max_removed_faces` triangles are removed:
/// when only one may still go, only boundary edges are taken. Garbage-collects at the end. Returns the number of
/// collapses. A collapse whose survivor would get an edge with relative length > `max_new_length` is refused (the
/// guard of Botsch & Kobbelt's remeshing: without it, collapses create edges the next split pass cuts again and the
/// loop cycles). Throws OptionError if samples < 1.
std::size_t collapse_short_edges(HalfedgeMesh& hm, const ScalarGrid& size, double threshold, const CollapseRules& rules,
                                 std::size_t max_removed_faces = std::numeric_limits<std::size_t>::max(),
                                 int samples = 10, double max_new_length = std::numeric_limits<double>::infinity());

/// Splits relatively longest edges (midpoint, split_edge_midpoint; re-ranking the new edges after each split) until
/// exactly `added_faces` more triangles exist: any edge while ≥ 2 are missing, a boundary edge for the last one.
/// Returns the number of splits; stops early (fewer faces added) only when no edge qualifies.
std::size_t split_longest_edges(HalfedgeMesh& hm, const ScalarGrid& size, std::size_t added_faces, int samples = 10);

struct ExactCountResult {
  std::size_t splits = 0;
  std::size_t collapses = 0;
  int parity_fallbacks = 0; ///< an interior operation overshot by one because no boundary edge could take the last
};

/// Forces exactly `target_faces` triangles: splits of the relatively longest edges if there are too few,
/// collapses of the relatively shortest legal edges (collapse_short_edges without a length bound) if too many.
/// When the last odd triangle cannot be removed by a boundary collapse (or added by a boundary split), one interior
/// operation overshoots by one and the other direction fixes it. Garbage-collected on return.
/// Throws OptionError when target_faces < 1 or the count cannot be reached (no legal collapse left), naming the
/// nearest count that was reached.
ExactCountResult force_face_count(HalfedgeMesh& hm, const ScalarGrid& size, std::size_t target_faces,
                                 const CollapseRules& rules, int samples = 10);

} // namespace bsgen
