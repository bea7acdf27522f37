#pragma once
// Structured refinement of the coarse quad blocks (paper §3.3 end, Figure 1d): every quad becomes a fragment of n×n
// nodes and U = 2·(n−1)² triangles (block_grid.hpp), with the nodes shared along block sides and corners.
//
// Placement. A node with parameters u = j/(n−1), v = i/(n−1) (canonical frame of the quad, block_orientation.hpp)
// sits at the bilinear map of the quad's corners. Nodes on a coarse edge are computed once per edge, linearly between
// its end nodes (the bilinear map restricted to a side), so both blocks see the same nodes.
//
// Non-convex quads. The bilinear map of a non-convex quad folds near the reflex corner, so some triangles invert;
// strongly distorted convex quads give slivers. When neither orientation's bilinear triangles reach a minimum mean
// ratio of `repair_below` (inverted, degenerate or badly distorted), the block's interior nodes are re-placed for each
// orientation below it, the block's sides kept:
//   1. piecewise-affine map over the two triangles (SW, SE, NW) and (NE, NW, SE) of the quad's SE–NW diagonal. The
//      cells' split diagonals are parallel to that diagonal and the cells with i + j = n−2 have theirs on it, so every
//      fine triangle is an affine image of a right triangle inside one of two positive triangles: none is inverted.
//      This needs the SE–NW diagonal to split the quad into two positive triangles, which holds for one of the two
//      orientations of every simple CCW quad (the diagonal through the reflex corner of a non-convex one).
//   2. DMO (dmo/dmo.hpp) with the MeanRatio metric on the block's interior nodes: a move is accepted only if it
//      raises the vertex's fan minimum, so no triangle becomes inverted, and the thin affine triangles relax.
// The repaired placement replaces the bilinear one only if its quality is better. In the other orientation the
// reflex corner is a corner with a single triangle made of three fixed nodes, which no interior move can fix; the
// orientation choice then takes the repairable one. Depth stays bilinear in (u, v) in all cases.
//
// Orientation (block_orientation.hpp): per block, the rotation 0 or 1 whose final triangles have the higher minimum
// mean ratio (tie: higher mean), as the paper says; the authors' max-angle heuristic and a fixed rotation are options.

#include <stdexcept>
#include <vector>

#include "bsgen/dmo/dmo.hpp"
#include "bsgen/mesh/quad_mesh.hpp"
#include "bsgen/refine/block_grid.hpp"
#include "bsgen/refine/block_orientation.hpp"

namespace bsgen {

struct RefinementOptions {
  int n = 9; ///< nodes per fragment edge, ≥ 2 (U = 2·(n−1)²; ExaStencils needs exastencils_compatible(n))
  OrientationRule orientation = OrientationRule::MeanRatio;
  /// Repair blocks whose better bilinear orientation has a min mean ratio below this (see above). 0.2 costs little
  /// (on Bahamas, n = 9: one block) and lifts the worst triangle from 0.17 to 0.35; 0 keeps every bilinear
  /// placement that is not inverted.
  double repair_below = 0.2;
  DmoParams repair_dmo{}; ///< DMO settings of the repair (compute_stats is ignored)
};

/// What happened to one block (indexed like the quads / fragments).
struct BlockChoice {
  int rotation = 0;             ///< the chosen fragment rotation (0 or 1)
  TriangulationQuality chosen;  ///< of the block's final triangles
  TriangulationQuality other;   ///< of the best placement found for the other rotation
  bool repaired = false;        ///< the chosen placement is the piecewise-affine + DMO one, not the bilinear one
  bool convex = true;           ///< the quad is strictly convex
  bool rule_overridden = false; ///< MaxAngle/First picked an orientation with an inverted triangle; the other was used
};

struct RefinementResult {
  std::vector<BlockChoice> blocks;
  int nonconvex_blocks = 0;
  int repaired_blocks = 0;
  int rotated_blocks = 0; ///< blocks with rotation 1
  int overridden_blocks = 0;
  TriangulationQuality quality; ///< over all triangles (mean over blocks of equal size = mean over triangles)
  double seconds = 0.0;         ///< wall time of refine_blocks
};

/// Refines every quad of `mesh` into a fragment of `options.n`² nodes; fragment f refines quad f, and its boundary
/// sides carry the kinds of the corresponding mesh.boundary entries. Corner nodes are the used quad-mesh nodes
/// (source_node maps back); node numbering: corners in increasing quad-node order, then the n−2 inner nodes of each
/// coarse edge, then the (n−2)² interior nodes of each fragment (row-major in the fragment's frame). The result
/// satisfies check_block_grid, with no inverted triangle; blocks are processed in parallel (OpenMP) and the result
/// does not depend on the thread count.
/// Preconditions: the conventions of mesh/quad_mesh.hpp (check_quad_mesh(mesh) is empty).
/// Throws OptionError for n < 2 or a grid too large for int indices, and for invalid repair_dmo parameters;
/// std::invalid_argument when the mesh breaks the preconditions (as quad_adjacency does, a quad that is not simple
/// CCW, an unshared side missing from mesh.boundary, a depth array of the wrong size); InputError (no file) when some
/// block cannot be triangulated without an inverted triangle (only for quads so thin that rounding defeats the
/// piecewise-affine map).
BlockGrid refine_blocks(const QuadMesh& mesh, const RefinementOptions& options = {},
                        RefinementResult* report = nullptr);

} // namespace bsgen
