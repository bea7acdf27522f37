#pragma once
// The water topology of a grid audited against its input mesh (report.json `fidelity.topology`, `bsgen audit`). It
// uses nothing of the generator's bookkeeping: only the grid's nodes, triangles and active flags, and the input
// mesh's triangles (InputWater) and contour. h below is the local grid edge length: the mean edge length of the
// active grid triangle at a place.
//
//  - Folds: pairs of triangles whose interiors overlap (mesh/embedding.hpp), among the active ones and among all.
//  - Land triangles: active triangles with less than `land_fraction` of their area in the input's water (exact
//    clipping against the input triangles, fields/water_pieces.hpp).
//  - Shortcuts: places where the active grid opens a water path the input does not have. Dual graphs (triangles,
//    adjacency across shared edges, steps weighted by centroid distance) of the active grid and of the input. About
//    `sources` points, chosen deterministically on the input's water near the coast (every k-th coast edge's midpoint
//    moved 0.3 of its length into the water, for two thirds of them; centroids of input triangles 0.5 to 2 h off the
//    coast for the rest), each located in both meshes; Dijkstra from each, in the grid up to `radius`·h and in the
//    input up to twice that plus 4 h. Targets: input triangle centroids inside active grid triangles. A pair is a
//    shortcut when its grid path is below `ratio` × its input path and more than `excess`·h shorter (h the larger of
//    the source's and the target's; an input path beyond its search radius counts as that radius, so water the input
//    does not connect at all counts too). Its place is the step of the grid path where input minus grid distance
//    rises the most (where it crosses land); places closer than 2 h are one shortcut.
//  - Closed straits, the converse: input paths that the active grid makes more than 1/`ratio` times longer and more
//    than `excess`·h longer (or cuts), from the same searches; the place is where the input path first leaves the
//    active grid. Places closer than 2 h are one.
//  - Holes: the bounded regions of the plane without active triangles. A hole is SPURIOUS when no input island
//    overlaps it by more than 1 % of the hole's or the island's area (a peninsula cut off, or water masked inside the
//    grid); a hole of the block structure itself always holds an island (the coarse mesh keeps islands as holes).
//  - Islands: an input island is RESOLVABLE when its area is at least 4 × the mean area of the active triangles near
//    it (centroids within 3 h of its coast or inside it) and its mean width 2·area/perimeter at least their mean edge;
//    it is COVERED when active triangles cover half of its area or more. Unresolvable islands are listed with the
//    N_B·U that would resolve them (the element area scales as 1/(N_B·U)).

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "bsgen/fields/coastline.hpp"
#include "bsgen/fields/input_water.hpp"
#include "bsgen/geometry/vec2.hpp"
#include "bsgen/mesh/embedding.hpp"

namespace bsgen {

struct TopologyAuditOptions {
  int sources = 300;
  double radius = 30.0;
  double ratio = 0.5;
  double excess = 3.0;
  double land_fraction = 0.1;
  int examples = 5;        ///< places listed per finding
  int listed_islands = 50; ///< unresolvable islands listed (the largest first)
  bool shortcuts = true;   ///< the path searches (the costly part)
};

/// A place found by the audit, in the grid's coordinates (metres).
struct AuditPlace {
  Vec2 at;
  double strength = 0.0; ///< shortcuts / straits: the largest excess in units of h; holes: area (m²)
  int pairs = 0;         ///< shortcuts / straits: the point pairs that support it
  double h = 0.0;        ///< the local grid edge length there
};

struct AuditIsland {
  int loop = -1;              ///< Coastline loop index
  Vec2 at;                    ///< a point on its coast
  double area = 0.0;          ///< m²
  double width = 0.0;         ///< 2·area/perimeter, m
  double covered = 0.0;       ///< fraction under active triangles
  double elements = 0.0;      ///< its area in nearby active triangles
  double needed_factor = 1.0; ///< N_B·U would have to grow by this to make it resolvable (1 when it is)
};

struct TopologyAudit {
  int overlapping_pairs = 0;     ///< both active
  int overlapping_pairs_all = 0; ///< any
  std::vector<AuditPlace> overlap_examples;
  int land_triangles = 0;
  std::vector<AuditPlace> land_examples;
  int shortcuts = 0;
  int shortcut_pairs = 0;
  int sources = 0;
  double path_ratio_min = 1.0; ///< smallest grid/input path ratio among pairs more than `excess`·h apart
  std::vector<AuditPlace> shortcut_examples;
  int closed_straits = 0;
  int closed_strait_pairs = 0;
  std::vector<AuditPlace> closed_strait_examples;
  int grid_holes = 0;
  int input_islands = 0;
  int spurious_holes = 0;
  std::vector<AuditPlace> spurious_hole_examples;
  int resolvable_islands = 0;
  int covered_islands = 0; ///< resolvable ones covered
  std::vector<AuditIsland> covered_examples;
  int unresolvable_islands = 0;
  std::vector<AuditIsland> unresolvable; ///< the largest `listed_islands` of them
  double seconds = 0.0;
  /// Zero folds, land triangles, shortcuts, spurious holes and covered resolvable islands.
  bool clean() const {
    return overlapping_pairs_all == 0 && land_triangles == 0 && shortcuts == 0 && spurious_holes == 0 &&
           covered_islands == 0;
  }
};

/// Audits the grid (nodes, counter-clockwise triangles, active flags per triangle) against the input water and its
/// contour (`coast` built from the same mesh as `water`, in the grid's coordinates). Parallel (OpenMP) and
/// deterministic. Precondition: active.size() == triangles.size(). `embedding`, when given, is check_embedding(nodes,
/// triangles), already made by the caller (the folds are taken from it).
TopologyAudit audit_topology(std::span<const Vec2> nodes, std::span<const std::array<int, 3>> triangles,
                             std::span<const std::uint8_t> active, const InputWater& water, const Coastline& coast,
                             const TopologyAuditOptions& options = {}, const EmbeddingCheck* embedding = nullptr);

} // namespace bsgen
