#pragma once
// Attributes of the final (masked, adapted) grid that the writers need: the boundary kind of every
// active-boundary edge and node, the ExaStencils mask codes, the kind of each fragment side, depth interpolated from
// the input mesh, and the tidal forcing interpolated onto the new open-boundary nodes.
//
// Edge classification is robust against a single unlucky lookup (the authors classify by the contour nearest to the
// edge midpoint only, which flips at kind changes and where the active boundary runs between two contours): an edge
// is sampled at kEdgeSamples interior points, each sample takes the kind of Coastline::classify, and the edge takes
// the majority. The end points are excluded because they are shared with the neighbouring edges and are exactly
// where the contour kind changes (an open/land corner); interior samples see only the contour the edge follows.
//
// Priority (tie rule of every vote and the kind of a node on edges of different kinds), highest first:
//   OpenSea, River, Radiation, Island, Land, Barrier, Other, Interior.
// Open and flux boundaries come first because they carry forcing that a wall would silently drop; a node at an
// open/land junction is therefore an open-boundary node (it gets forcing, as in ADCIRC where the open list includes
// the end nodes shared with land).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "bsgen/fields/coastline.hpp"
#include "bsgen/fields/scalar_grid.hpp"
#include "bsgen/fields/triangle_locator.hpp"
#include "bsgen/geometry/vec2.hpp"
#include "bsgen/io/fort15.hpp"
#include "bsgen/io/fort17.hpp"
#include "bsgen/mesh/boundary.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"
#include "bsgen/refine/block_grid.hpp"

namespace bsgen {

/// Interior samples per edge for classify_edge: at parameters (2i + 1)/(2·kEdgeSamples), i = 0 … kEdgeSamples−1.
inline constexpr int kEdgeSamples = 5;

/// Rank of a kind in the priority above: 0 for OpenSea … 7 for Interior (smaller = preferred).
int boundary_kind_rank(BoundaryKind kind);

/// The kind with the most votes (votes indexed by the BoundaryKind value), ties broken by boundary_kind_rank.
/// Interior votes count like any other kind. All-zero votes give Interior.
BoundaryKind majority_kind(const std::array<int, kBoundaryKindCount>& votes);

/// The contour kind that edge a → b follows: majority of Coastline::classify at the kEdgeSamples interior sample
/// points (tie rule above). An empty coastline gives Land (the no-flow default of ADCIRC). a, b must be finite.
BoundaryKind classify_edge(Vec2 a, Vec2 b, const Coastline& coast);

/// One edge of the active boundary, oriented as in its active triangle (active domain on its left).
struct ActiveBoundaryEdge {
  int a = -1;
  int b = -1;
  int triangle = -1; ///< the active triangle it belongs to
  int local = -1;    ///< its local edge k: (a, b) = (t[k], t[(k+1)%3])
  BoundaryKind kind = BoundaryKind::Land;
};

struct ActiveBoundary {
  /// Per triangle, per local edge k = (t[k], t[(k+1)%3]): the kind of an active-boundary edge, Interior otherwise
  /// (always Interior for masked triangles).
  std::vector<std::array<BoundaryKind, 3>> edge_kind;
  /// Per node: the highest-priority kind of its active-boundary edges, Interior for nodes on none.
  std::vector<BoundaryKind> node_kind;
  /// Active-boundary edges per kind (entry Interior is 0).
  std::array<int, kBoundaryKindCount> edge_counts{};
  /// Nodes per node kind (entry Interior counts all nodes off the active boundary, also unused ones).
  std::array<int, kBoundaryKindCount> node_counts{};
  /// All active-boundary edges in increasing (triangle, local) order.
  std::vector<ActiveBoundaryEdge> edges;
};

/// The active boundary of a masked grid and its kinds. An edge of an active triangle is an active-boundary edge when
/// no other active triangle has it (masked neighbours and the grid boundary alike); it takes classify_edge of its end
/// positions. Deterministic (per-edge work in parallel, results stored by index).
/// Preconditions: triangles index `nodes`; positions finite. Throws std::invalid_argument when active.size() !=
/// triangles.size() or a triangle names a node outside `nodes`.
ActiveBoundary classify_active_boundary(const std::vector<Vec2>& nodes,
                                        const std::vector<std::array<int, 3>>& triangles,
                                        const std::vector<std::uint8_t>& active, const Coastline& coast);

/// ExaStencils mask code per triangle (docs/exastencils-format.md): 0 for an active triangle, kExastencilsMasked for
/// a masked one, and for a masked triangle sharing an edge with an active one the exastencils_code of that edge's
/// kind in `boundary` (several such edges: the highest-priority kind). `boundary` must come from
/// classify_active_boundary on the same triangles and flags. Throws std::invalid_argument on size mismatches
/// (active or boundary.edge_kind vs. triangles).
std::vector<int> exastencils_mask_codes(const std::vector<std::array<int, 3>>& triangles,
                                        const std::vector<std::uint8_t>& active, const ActiveBoundary& boundary);

/// Per fragment, per side (S, E, N, W): for a side on the grid boundary (sides[s].neighbour < 0) the majority kind of
/// its n−1 edges, each classified by classify_edge at the grid's current positions (tie rule above); Interior on
/// shared sides. Unlike FragmentSide::kind (inherited from the coarse quad mesh) this follows the moved nodes.
/// Precondition: grid sizes consistent (check_block_grid); throws std::invalid_argument when fragment_nodes has the
/// wrong size or names a node outside xy.
std::vector<std::array<BoundaryKind, 4>> fragment_side_kinds(const BlockGrid& grid, const Coastline& coast);

/// Depth at each point: linear (barycentric) interpolation in the input triangle containing it (TriangleLocator
/// rule: smallest triangle index on shared edges, so the value is continuous anyway); outside the input mesh
/// `fallback->value(p)` when a fallback grid is given (e.g. MeshFields::depth, harmonically extended), else the depth
/// of the nearest input node (kd-tree). Non-finite points give NaN. OpenMP-parallel, deterministic.
/// Preconditions: `locator` was built from `metric_input`; the points are in its coordinates. Throws
/// std::invalid_argument when depth.size() != xy.size() or the locator's triangle count differs from the mesh's.
/// The depth at one point as interpolate_depth takes it: linear in the input triangle that holds p, else the
/// fallback field; NaN outside the input without a fallback (interpolate_depth then takes the nearest node).
double interpolate_depth_at(Vec2 p, const OceanMesh& metric_input, const TriangleLocator& locator,
                            const ScalarGrid* fallback);

std::vector<double> interpolate_depth(const std::vector<Vec2>& points, const OceanMesh& metric_input,
                                      const TriangleLocator& locator, const ScalarGrid* fallback);

/// Tidal elevation forcing on the grid's open-boundary nodes.
struct NodeForcing {
  std::vector<std::string> names; ///< per constituent
  std::vector<double> frequency;  ///< per constituent (rad/s); 0 when only a fort.17 named none
  /// [constituent][node] over all grid nodes; 0 off the open boundary. Phase in [0, 360) degrees.
  std::vector<std::vector<double>> amplitude, phase_deg;
  std::vector<int> open_nodes; ///< nodes with node kind OpenSea, ascending
};

/// The input's open-boundary forcing interpolated onto the grid's open nodes (node_kind OpenSea in `boundary`).
/// Each open node p takes the nearest point of the OpenSea contour segments of `coast` (linear scan; ties: smaller
/// segment id) and the linear interpolation, at that point's parameter t, of the complex values A·e^{iφ} of the
/// segment's two input nodes (so 350° and 10° give 0° halfway); the result is |z| and arg z in [0, 360).
/// Values per input node:
///  - fort.15 tables (f15 with EMO/EFA tables): the table rows map, in fort.14 NETA order, to the nodes of the
///    metric_input segments with source OpenList concatenated in file order (as load_mesh counts NETA); a node listed
///    twice takes the complex mean.
///  - else fort.17 forcing (f17 with constituents): each sea edge's value goes to both of its nodes, nodes on two
///    edges take the complex mean.
/// A segment end without a value (no table row, or node_a/node_b = −1 as for Coastline::from_loops) is left out of
/// the interpolation and the other end's value used; neither end: 0. Names and frequencies come from the fort.15
/// constituents when it has tables, or when it has exactly as many constituents as the fort.17; otherwise "c0", "c1",
/// … with frequency 0. No source (no tables and no fort.17 constituents): no constituents, open_nodes still filled.
/// Deterministic, OpenMP-parallel over the open nodes.
/// Throws std::invalid_argument when nodes.size() != boundary.node_kind.size(), a fort.15 table's length differs from
/// the number of OpenList nodes or some constituents have tables and others not, amplitude and phase sizes differ, a
/// fort.17 group's size differs from its sea list, or a sea edge / segment node lies outside metric_input.
NodeForcing interpolate_open_forcing(const std::vector<Vec2>& nodes, const ActiveBoundary& boundary,
                                     const OceanMesh& metric_input, const Coastline& coast, const io::Fort15* f15,
                                     const io::Fort17* f17);

} // namespace bsgen
