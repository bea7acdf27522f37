#pragma once
// Meshes a polygonal ocean domain (outer coast + islands) into a quality triangle mesh with CGAL's 2D constrained
// Delaunay refinement, followed by a plain-code quality pass (mesh_improve.hpp). This header exposes no CGAL types, so
// only cgal_mesher.cpp pays CGAL's compile time.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "bsgen/geometry/vec2.hpp"
#include "bsgen/mesh/boundary.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen {

/// A simple closed polygon; edge i runs from points[i] to points[(i+1) % n] and has kind edge_kinds[i].
/// The closing point is not repeated.
struct DomainPolygon {
  std::vector<Vec2> points;
  std::vector<BoundaryKind> edge_kinds; ///< same size as points; Interior is not allowed
  /// Optional curved boundary: maps a point that refinement inserted on edge i (straight between its end points) onto
  /// the true curve, e.g. radially onto an arc. Called with the point and the edge index of the polygon as given
  /// (before orientation normalisation). Empty = the edges are the boundary.
  std::function<Vec2(Vec2, std::size_t)> curve;
};

/// The domain: water = inside `outer` and outside every island.
struct PolygonDomain {
  DomainPolygon outer;                ///< any orientation (normalised to CCW)
  std::vector<DomainPolygon> islands; ///< any orientation (normalised so that the water is on the left, i.e. CW)
  std::function<double(Vec2)> size;   ///< target edge length h(x) in metres, > 0 everywhere in the domain
  std::function<double(Vec2)> depth;  ///< depth H(x) in metres (positive below datum)
  std::string title;
};

struct MesherOptions {
  /// CGAL's shape bound B = sin²(smallest angle); 0.125 is the proven-termination bound (≈20.7°).
  double shape_bound = 0.125;
  /// Target minimum mean ratio q = 4√3·A/Σl² after the improvement pass.
  double min_quality = 0.5;
  /// Global smoothing + flip sweeps before the targeted repair of the remaining bad triangles.
  int smoothing_sweeps = 4;
  /// Refuse (OptionError) when refinement would exceed this many triangles.
  std::size_t max_triangles = 5'000'000;
};

/// What the mesher achieved (optional output).
struct MesherResult {
  std::size_t cgal_triangles = 0; ///< triangles after CGAL refinement
  double min_quality_cgal = 0.0;  ///< minimum mean ratio straight out of CGAL
  double min_quality = 0.0;       ///< minimum mean ratio of the returned mesh
  int flips = 0;                  ///< edge flips done by the improvement pass
  double seconds_cgal = 0.0;      ///< wall time of the CGAL refinement
  double seconds_improve = 0.0;   ///< wall time of the improvement pass
};

/// Meshes `domain`.
/// Output: CCW non-degenerate triangles, every node used, depth = H(node), crs Cartesian, title = domain.title.
/// Boundary edges lie on the input polygons (input vertices are kept; refinement only adds points on input edges, which
/// are mapped by `curve` where given; boundary nodes never move afterwards). Segments: one per maximal run of equal
/// kind along each loop, nodes ordered with the water on the left; OpenSea runs → SegmentSource::OpenList, other kinds
/// → LandList with IBTYPE code (Land 0, Island 1, River 2, Barrier 3, Radiation 30, Other 0); a loop of a single kind
/// becomes one closed segment. Order: open sea segments first, then land, then islands. Deterministic for identical
/// inputs. Throws OptionError when the domain is malformed (polygon with < 3 points, kinds size mismatch, non-finite or
/// repeated points, self-intersecting or mutually intersecting polygons, an island outside the outer polygon, missing
/// size/depth function, a non-positive or non-finite size) or when the mesh would exceed opt.max_triangles.
OceanMesh mesh_polygon_domain(const PolygonDomain& domain, const MesherOptions& opt = {}, MesherResult* stats = nullptr);

} // namespace bsgen
