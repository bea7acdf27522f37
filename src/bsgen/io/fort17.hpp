#pragma once
// Reader for the UTBEST / DG-ADCIRC edge file fort.17 (layout verified on the shared bahamas.17):
//
//   n_edges
//   n_edges lines   id n1 n2 t1 t2      (1-based nodes and elements; t2 = 0 on the boundary)
//   NE lines        id e1 e2 e3         (no count line: NE = the largest element id of the edge list)
//   5 sections, in the order interior, land, radiation, river, open sea, each:
//     count
//     count lines   i edgeId            (i = 1..count, edgeId 1-based)
//   then, until the end of the file, groups of n_sea lines "emo efa", one group per forcing constituent,
//   in the order of the sea list.
//
// In bahamas.17 edge j of element t is the edge opposite its j-th vertex (element 1 = nodes 1 2 3 lists edges
// (2,3) (3,1) (1,2)), and land edges include the island edges (the file has no island section). '!' starts a
// comment. The reader checks that every element's edges name that element, that boundary lists hold boundary
// edges (t2 = 0) and the interior list interior ones, and that no edge is listed twice.

#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "bsgen/core/error.hpp"
#include "bsgen/mesh/boundary.hpp"

namespace bsgen::io {

struct Fort17Edge {
  std::array<int, 2> nodes{};    ///< 0-based node indices (n1, n2 as written)
  std::array<int, 2> elements{}; ///< 0-based elements (t1, t2); elements[1] = −1 for a boundary edge
};

/// One forcing constituent of the fort.17: values per open-sea edge, in the order of Fort17::sea.
struct Fort17Constituent {
  std::vector<double> emo; ///< amplitude
  std::vector<double> efa; ///< phase (degrees)
};

struct Fort17 {
  std::vector<Fort17Edge> edges;                 ///< indexed by edge id − 1
  std::vector<std::array<int, 3>> element_edges; ///< per element, its three 0-based edge indices
  std::vector<int> interior;                     ///< 0-based edge indices of each section, in file order
  std::vector<int> land;                         ///< land and island edges
  std::vector<int> radiation;
  std::vector<int> river;
  std::vector<int> sea;                        ///< open-sea edges; the forcing tables follow this order
  std::vector<Fort17Constituent> constituents; ///< EMO/EFA groups (possibly none)
};

/// Reads a fort.17. Throws InputError "file:line: problem" for a missing or truncated file, non-numeric or non-finite
/// fields, ids out of range or repeated, element/edge lists that disagree, edges in the wrong section or listed twice,
/// and a forcing group with fewer than n_sea lines. Warnings (ids out of order, section numbering, unlisted boundary
/// edges) go to `diag`.
Fort17 read_fort17(const std::string& path, Diagnostics& diag);

/// Same, from text in memory; `name` is used in messages.
Fort17 read_fort17_text(const std::string& name, const std::string& text, Diagnostics& diag);

/// The boundary edges listed by the fort.17 as (0-based node pair as written, kind): land → Land (islands included,
/// so a caller that knows an edge is an island from the fort.14 should keep Island), radiation → Radiation,
/// river → River, open sea → OpenSea. Order: land, radiation, river, sea lists, each in file order. For overriding the
/// fort.14 boundary kinds.
std::vector<std::pair<std::array<int, 2>, BoundaryKind>> fort17_boundary_edges(const Fort17& f);

} // namespace bsgen::io
