#pragma once
// The coarse quad block mesh (paper §3.3, Figure 1c): what Blossom-Quad + triangle merging produce and what the
// refinement into structured blocks (paper §3.4) consumes. Each quad is one block.
//
// Conventions (the next stages rely on them):
// - `quads[q]` lists four node indices counter-clockwise. Side k of quad q is the edge (quads[q][k], quads[q][(k+1)%4])
//   with the quad on its left. Corner k is node quads[q][k].
// - Every quad is simple and CCW: at least one diagonal splits it into two positive triangles (see
//   metrics/quad_quality.hpp, valid_diagonal). Quads need not be convex; strictly convex quads are the rule.
// - The mesh is edge-manifold (a side is shared by at most two quads, traversed in opposite directions) and
//   vertex-manifold (the quads around a node form one fan).
// - `boundary` lists every side that no other quad shares, oriented as in its quad (domain on the left), with the
//   boundary kind inherited from the triangle mesh. Nodes are the triangle mesh's nodes (same indices, coordinates,
//   depths), so fields sampled on the input stay valid.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "bsgen/geometry/vec2.hpp"
#include "bsgen/mesh/boundary.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen {

/// One boundary side of the quad mesh, oriented with the domain on its left.
struct QuadBoundaryEdge {
  int a = -1;
  int b = -1;
  BoundaryKind kind = BoundaryKind::Land;
  int quad = -1; ///< the quad that has (a, b) as a side
  int side = -1; ///< its side index: quads[quad][side] == a, quads[quad][(side+1)%4] == b
};

struct QuadMesh {
  std::string title;
  CoordinateSystem crs;
  std::vector<Vec2> xy;                   ///< node coordinates in `crs`
  std::vector<double> depth;              ///< per node, as in OceanMesh
  std::vector<std::array<int, 4>> quads;  ///< 0-based, counter-clockwise
  std::vector<QuadBoundaryEdge> boundary; ///< every unshared side, once

  std::size_t num_nodes() const { return xy.size(); }
  std::size_t num_quads() const { return quads.size(); }
  /// The four corner positions of quad q.
  std::array<Vec2, 4> corners(std::size_t q) const {
    const auto& v = quads[q];
    return {xy[v[0]], xy[v[1]], xy[v[2]], xy[v[3]]};
  }
};

/// Side-to-side adjacency of a quad mesh.
struct QuadAdjacency {
  /// neighbour[q][k]: the quad across side k of q, or −1 on the boundary.
  std::vector<std::array<int, 4>> neighbour;
  /// neighbour_side[q][k]: the side index of that quad which is the same edge (reversed), or −1 on the boundary.
  std::vector<std::array<int, 4>> neighbour_side;
};

/// Builds the adjacency of `mesh.quads`. Throws std::invalid_argument if a node index is out of range, a quad repeats
/// a node, or a side is traversed twice in the same direction or shared by more than two quads (not edge-manifold).
QuadAdjacency quad_adjacency(const QuadMesh& mesh);

/// The boundary sides (no neighbour) in quad order, with kind Land; callers assign the kinds.
/// Precondition: as for quad_adjacency (it throws the same errors).
std::vector<QuadBoundaryEdge> unshared_sides(const QuadMesh& mesh, const QuadAdjacency& adjacency);

/// Nodes whose incident quads do not form a single fan (bow-tie / non-manifold vertices), in increasing order. Nodes
/// used by no quad are not reported. Precondition: quad_adjacency(mesh) does not throw.
std::vector<int> non_manifold_nodes(const QuadMesh& mesh);

/// Signed area of quad q by the shoelace formula (positive for a CCW quad).
double quad_area(const QuadMesh& mesh, std::size_t q);

/// Checks every convention listed at the top of this file: node indices, depth size, simple CCW quads, edge and vertex
/// manifoldness, and that `boundary` lists exactly the unshared sides with correct quad/side. Returns an empty string
/// when all hold, else a description of the first problem found. Never throws.
std::string check_quad_mesh(const QuadMesh& mesh);

} // namespace bsgen
