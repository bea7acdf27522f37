#pragma once
// The unstructured triangle mesh of an ocean domain in plain indexed form: what the readers produce, what the writers
// take, and what fast loops run over. The half-edge form for topological editing is in halfedge_mesh.hpp.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "bsgen/geometry/coordinate_system.hpp"
#include "bsgen/geometry/vec2.hpp"
#include "bsgen/mesh/boundary.hpp"

namespace bsgen {

/// Where a boundary segment came from in the input file.
enum class SegmentSource : std::uint8_t {
  OpenList,    ///< fort.14 open boundary (NOPE/NETA)
  LandList,    ///< fort.14 land boundary (NBOU/NVEL with IBTYPE)
  GenericList, ///< fort.14 "generic boundary" tail
  PhysicalTag, ///< Gmsh physical line group
  Derived      ///< built from per-edge boundary kinds (a generated grid)
};

/// One boundary segment as the file gave it: a chain of nodes (consecutive nodes span boundary edges).
struct BoundarySegment {
  SegmentSource source = SegmentSource::LandList;
  BoundaryKind kind = BoundaryKind::Land;
  int code = 0;            ///< IBTYPE (land/generic), the optional flag of an open segment (0 or 100), or the Gmsh tag
  std::string name;        ///< Gmsh physical name, if any
  std::vector<int> nodes;  ///< 0-based node indices in file order
  std::vector<int> paired; ///< barriers and periodic boundaries: IBCONN / partner per node (0-based), else empty
  std::vector<double> extra; ///< barrier parameters, `extra_stride` values per node (row-major), else empty
  int extra_stride = 0;
  bool closed = false; ///< the last node connects back to the first (island loops)
};

/// The mesh: nodes (x, y, depth), counter-clockwise triangles, boundary segments.
/// Invariants after a reader returns (see validate.hpp): finite coordinates and depths, every triangle CCW and
/// non-degenerate, every node used, the mesh edge-manifold and vertex-manifold, segments naming boundary edges only.
struct OceanMesh {
  std::string title;
  CoordinateSystem crs;
  std::vector<Vec2> xy;                      ///< node coordinates in `crs`
  std::vector<double> depth;                 ///< positive below the datum (ADCIRC convention); negative = dry land
  std::vector<std::array<int, 3>> triangles; ///< 0-based, counter-clockwise
  std::vector<BoundarySegment> segments;     ///< in file order (open lists first for fort.14)

  std::size_t num_nodes() const { return xy.size(); }
  std::size_t num_triangles() const { return triangles.size(); }
};

/// One edge of the domain boundary, oriented with the domain on its left (as it appears in its triangle).
struct BoundaryEdge {
  int a = -1;
  int b = -1;
  int triangle = -1; ///< the triangle it belongs to
  BoundaryKind kind = BoundaryKind::Land;
  int segment = -1; ///< index into OceanMesh::segments, or −1 when no segment lists this edge
  int loop = -1;    ///< index of the boundary loop (see boundary_loops)
};

/// The boundary edges of `mesh` with their kinds. An edge named by several segments takes the last one (fort.17-style
/// overrides come later in the list); the back face of a barrier (consecutive paired nodes) takes its segment's kind
/// when no segment names it. Edges no segment names get Land on the outer loop and Island on inner loops,
/// the ADCIRC default of a no-flow wall. Edges are grouped by loop and follow each loop in order.
/// Precondition: the invariants of OceanMesh hold.
std::vector<BoundaryEdge> boundary_edges(const OceanMesh& mesh);

struct BoundaryLoop;
/// Same, with the loops already computed by boundary_loops(mesh).
std::vector<BoundaryEdge> boundary_edges(const OceanMesh& mesh, const std::vector<BoundaryLoop>& loops);

/// Builds segments from per-edge kinds, one per maximal run of equal kind along each loop, in ADCIRC order (open sea
/// and river first, then land, then islands); used by writers for generated meshes. `edges` as returned by
/// boundary_edges.
std::vector<BoundarySegment> segments_from_edges(const OceanMesh& mesh, const std::vector<BoundaryEdge>& edges);

} // namespace bsgen
