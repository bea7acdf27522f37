// The only translation unit that includes CGAL (it compiles slowly); everything it exposes is in cgal_mesher.hpp.
#include "bsgen/examples/cgal_mesher.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_criteria_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include "bsgen/core/error.hpp"
#include "bsgen/examples/mesh_improve.hpp"
#include "bsgen/geometry/point_in_polygon.hpp"

namespace bsgen {
namespace {

/// Per-vertex data: which input polygon vertex it is (−1 for Steiner points) and its output index.
struct VertexTag {
  int poly = -1;
  int index = -1;
  int id = -1;
};

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<K, CGAL::Triangulation_vertex_base_with_info_2<VertexTag, K>>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Point = CDT::Point;

/// Delaunay_mesh_size_criteria_2 with the constant size bound replaced by h(x) at the triangle centroid: a triangle is
/// imperatively bad when its longest edge exceeds h(centroid), and bad when its smallest angle's squared sine < B.
class SizeFieldCriteria : public CGAL::Delaunay_mesh_criteria_2<CDT> {
public:
  using Base = CGAL::Delaunay_mesh_criteria_2<CDT>;
  using SizeFn = std::function<double(Vec2)>;

  SizeFieldCriteria(double aspect_bound, const SizeFn* size) : Base(aspect_bound), size_(size) {}

  /// first: squared minimum sine; second: (longest edge / h)², > 1 means too big.
  struct Quality : public std::pair<double, double> {
    Quality() = default;
    Quality(double sine, double size) : std::pair<double, double>(sine, size) {}
    const double& size() const { return second; }
    const double& sine() const { return first; }
    // Same priority as CGAL's size criteria: too-big faces first (biggest first), then by smallest angle.
    bool operator<(const Quality& q) const {
      if (size() > 1) return q.size() > 1 ? size() > q.size() : true;
      if (q.size() > 1) return false;
      return sine() < q.sine();
    }
  };

  class Is_bad : public Base::Is_bad {
  public:
    using Point_2 = Base::Is_bad::Point_2;
    Is_bad(double aspect_bound, const SizeFn* size, const Geom_traits& traits)
        : Base::Is_bad(aspect_bound, traits), size_(size) {}

    CGAL::Mesh_2::Face_badness operator()(const Quality q) const {
      if (q.size() > 1) return CGAL::Mesh_2::IMPERATIVELY_BAD;
      return q.sine() < this->B ? CGAL::Mesh_2::BAD : CGAL::Mesh_2::NOT_BAD;
    }

    CGAL::Mesh_2::Face_badness operator()(const CDT::Face_handle& fh, Quality& q) const {
      const Point_2& pa = fh->vertex(0)->point();
      const Point_2& pb = fh->vertex(1)->point();
      const Point_2& pc = fh->vertex(2)->point();
      const double a = CGAL::to_double(CGAL::squared_distance(pb, pc));
      const double b = CGAL::to_double(CGAL::squared_distance(pc, pa));
      const double c = CGAL::to_double(CGAL::squared_distance(pa, pb));
      const double lmax = std::max({a, b, c});
      const double lmid = std::max(std::min(a, b), std::min(std::max(a, b), c));
      const Vec2 centroid{(pa.x() + pb.x() + pc.x()) / 3.0, (pa.y() + pb.y() + pc.y()) / 3.0};
      const double h = (*size_)(centroid);
      q.second = lmax / (h * h);
      if (q.size() > 1) {
        q.first = 1;
        return CGAL::Mesh_2::IMPERATIVELY_BAD;
      }
      const double area2 = 2.0 * CGAL::to_double(CGAL::area(pa, pb, pc));
      q.first = area2 * area2 / (lmax * lmid);
      return q.sine() < this->B ? CGAL::Mesh_2::BAD : CGAL::Mesh_2::NOT_BAD;
    }

  private:
    const SizeFn* size_;
  };

  Is_bad is_bad_object() const { return Is_bad(this->bound(), size_, this->traits); }

private:
  const SizeFn* size_;
};

double signed_area(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i)
    a += cross(p[i], p[(i + 1) % n]);
  return 0.5 * a;
}

/// Reverses the polygon in place, keeping each edge's kind with its edge.
void reverse_polygon(DomainPolygon& poly) {
  const std::size_t n = poly.points.size();
  std::vector<BoundaryKind> kinds(n);
  for (std::size_t k = 0; k < n; ++k)
    kinds[k] = poly.edge_kinds[(2 * n - 2 - k) % n];
  std::reverse(poly.points.begin(), poly.points.end());
  poly.edge_kinds = std::move(kinds);
}

/// Closed-segment intersection test (touching counts).
bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const double d1 = orient2d(a, b, c), d2 = orient2d(a, b, d), d3 = orient2d(c, d, a), d4 = orient2d(c, d, b);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  auto on = [](Vec2 p, Vec2 q, Vec2 r, double o) {
    return o == 0.0 && std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
           r.y <= std::max(p.y, q.y);
  };
  return on(a, b, c, d1) || on(a, b, d, d2) || on(c, d, a, d3) || on(c, d, b, d4);
}

/// Throws OptionError when any two polygon edges intersect other than adjacent edges at their shared vertex.
void check_no_intersections(const std::vector<DomainPolygon>& polys) {
  struct Edge {
    double xmin, xmax;
    int poly, index;
  };
  std::vector<Edge> edges;
  for (int p = 0; p < static_cast<int>(polys.size()); ++p)
    for (int i = 0, n = static_cast<int>(polys[p].points.size()); i < n; ++i) {
      const Vec2 a = polys[p].points[i], b = polys[p].points[(i + 1) % n];
      edges.push_back({std::min(a.x, b.x), std::max(a.x, b.x), p, i});
    }
  std::sort(edges.begin(), edges.end(), [](const Edge& l, const Edge& r) {
    return std::tie(l.xmin, l.poly, l.index) < std::tie(r.xmin, r.poly, r.index);
  });
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const auto& P = polys[edges[e].poly].points;
    const int n = static_cast<int>(P.size());
    const Vec2 a = P[edges[e].index], b = P[(edges[e].index + 1) % n];
    for (std::size_t f = e + 1; f < edges.size() && edges[f].xmin <= edges[e].xmax; ++f) {
      const auto& Q = polys[edges[f].poly].points;
      const int m = static_cast<int>(Q.size());
      const Vec2 c = Q[edges[f].index], d = Q[(edges[f].index + 1) % m];
      if (edges[e].poly == edges[f].poly) {
        const int i = edges[e].index, j = edges[f].index;
        const bool next = (i + 1) % n == j, prev = (j + 1) % n == i;
        if (next || prev) {
          // Adjacent edges share one vertex; they only conflict if they fold back onto each other.
          const Vec2 s = next ? a : c, t = next ? b : d, u = next ? d : b; // s–t–u consecutive
          if (orient2d(s, t, u) == 0.0 && dot(s - t, u - t) > 0.0 && n > 2)
            throw OptionError("mesh_polygon_domain: polygon " + std::to_string(edges[e].poly) +
                              " folds back on itself at vertex " + std::to_string(next ? j : i));
          continue;
        }
      }
      if (segments_intersect(a, b, c, d))
        throw OptionError("mesh_polygon_domain: edge " + std::to_string(edges[e].index) + " of polygon " +
                          std::to_string(edges[e].poly) + " intersects edge " + std::to_string(edges[f].index) +
                          " of polygon " + std::to_string(edges[f].poly) + " (polygon 0 is the outer one)");
    }
  }
}

void check_polygon(const DomainPolygon& poly, const std::string& what) {
  if (poly.points.size() < 3) throw OptionError("mesh_polygon_domain: " + what + " has fewer than 3 points");
  if (poly.edge_kinds.size() != poly.points.size())
    throw OptionError("mesh_polygon_domain: " + what + " has " + std::to_string(poly.edge_kinds.size()) +
                      " edge kinds for " + std::to_string(poly.points.size()) + " points");
  for (std::size_t i = 0; i < poly.points.size(); ++i) {
    if (!is_finite(poly.points[i]))
      throw OptionError("mesh_polygon_domain: " + what + " point " + std::to_string(i) + " is not finite");
    if (poly.points[i] == poly.points[(i + 1) % poly.points.size()])
      throw OptionError("mesh_polygon_domain: " + what + " repeats point " + std::to_string(i));
    if (poly.edge_kinds[i] == BoundaryKind::Interior)
      throw OptionError("mesh_polygon_domain: " + what + " edge " + std::to_string(i) + " has kind Interior");
  }
  if (!(std::fabs(signed_area(poly.points)) > 0.0))
    throw OptionError("mesh_polygon_domain: " + what + " has zero area");
}

const DomainPolygon& poly_in(const PolygonDomain& d, std::size_t p) { return p == 0 ? d.outer : d.islands[p - 1]; }

int ibtype_of(BoundaryKind k) {
  switch (k) {
  case BoundaryKind::Island: return 1;
  case BoundaryKind::River: return 2;
  case BoundaryKind::Barrier: return 3;
  case BoundaryKind::Radiation: return 30;
  default: return 0;
  }
}

/// Segments of one boundary loop given its nodes and the kind of edge (nodes[i], nodes[i+1]).
void loop_segments(const std::vector<int>& nodes, const std::vector<BoundaryKind>& kinds,
                   std::vector<BoundarySegment>& out) {
  const std::size_t m = nodes.size();
  auto make = [](BoundaryKind k) {
    BoundarySegment s;
    s.kind = k;
    s.source = k == BoundaryKind::OpenSea ? SegmentSource::OpenList : SegmentSource::LandList;
    s.code = ibtype_of(k);
    return s;
  };
  std::size_t start = m;
  for (std::size_t i = 0; i < m; ++i)
    if (kinds[i] != kinds[(i + m - 1) % m]) {
      start = i;
      break;
    }
  if (start == m) { // a single kind: one closed loop
    BoundarySegment s = make(kinds[0]);
    s.nodes = nodes;
    s.closed = true;
    out.push_back(std::move(s));
    return;
  }
  for (std::size_t k = 0; k < m;) {
    const std::size_t i = (start + k) % m;
    BoundarySegment s = make(kinds[i]);
    s.nodes.push_back(nodes[i]);
    while (k < m && kinds[(start + k) % m] == kinds[i]) {
      ++k;
      s.nodes.push_back(nodes[(start + k) % m]);
    }
    out.push_back(std::move(s));
  }
}

/// The polygons of `domain`, normalised: polygon 0 = outer (CCW), 1.. = islands (CW), so that the water is always on
/// the left. Throws OptionError for a malformed polygon or a size function that is not positive and finite at some
/// vertex.
std::vector<DomainPolygon> normalised_polygons(const PolygonDomain& domain) {
  std::vector<DomainPolygon> polys;
  polys.push_back(domain.outer);
  for (const auto& isl : domain.islands)
    polys.push_back(isl);
  for (std::size_t p = 0; p < polys.size(); ++p) {
    check_polygon(polys[p], p == 0 ? std::string("outer polygon") : "island " + std::to_string(p - 1));
    const bool ccw = signed_area(polys[p].points) > 0.0;
    if (ccw != (p == 0)) reverse_polygon(polys[p]);
    for (Vec2 x : polys[p].points) {
      const double h = domain.size(x);
      if (!(h > 0.0) || !std::isfinite(h))
        throw OptionError("mesh_polygon_domain: size function is " + std::to_string(h) + " at (" + std::to_string(x.x) +
                          ", " + std::to_string(x.y) + ")");
    }
  }
  return polys;
}

/// Throws OptionError unless every island (polygons 1..) lies inside the outer polygon and outside every other island.
void check_island_nesting(const std::vector<DomainPolygon>& polys) {
  for (std::size_t p = 1; p < polys.size(); ++p) {
    if (!point_in_polygon(polys[p].points[0], polys[0].points))
      throw OptionError("mesh_polygon_domain: island " + std::to_string(p - 1) + " lies outside the outer polygon");
    for (std::size_t q = 1; q < polys.size(); ++q)
      if (q != p && point_in_polygon(polys[p].points[0], polys[q].points))
        throw OptionError("mesh_polygon_domain: island " + std::to_string(p - 1) + " lies inside island " +
                          std::to_string(q - 1));
  }
}

/// Inserts the vertices of every polygon into `cdt`, tagged with their polygon and index, and its edges as
/// constraints. Returns the vertex handles per polygon. Throws OptionError for a vertex that two polygons share.
std::vector<std::vector<CDT::Vertex_handle>> insert_polygons(CDT& cdt, const std::vector<DomainPolygon>& polys) {
  std::vector<std::vector<CDT::Vertex_handle>> handles(polys.size());
  for (std::size_t p = 0; p < polys.size(); ++p) {
    for (std::size_t i = 0; i < polys[p].points.size(); ++i) {
      const Vec2 x = polys[p].points[i];
      auto v = cdt.insert(Point(x.x, x.y));
      if (v->info().poly >= 0)
        throw OptionError("mesh_polygon_domain: polygon " + std::to_string(p) + " point " + std::to_string(i) +
                          " duplicates another polygon point");
      v->info().poly = static_cast<int>(p);
      v->info().index = static_cast<int>(i);
      handles[p].push_back(v);
    }
    for (std::size_t i = 0, n = handles[p].size(); i < n; ++i)
      cdt.insert_constraint(handles[p][i], handles[p][(i + 1) % n]);
  }
  return handles;
}

/// One seed per island: the centroid of the face on the island side (the right) of its first edge.
std::vector<Point> island_seeds(const CDT& cdt, const std::vector<std::vector<CDT::Vertex_handle>>& handles) {
  std::vector<Point> seeds;
  for (std::size_t p = 1; p < handles.size(); ++p) {
    CDT::Face_handle f;
    int i = 0;
    if (!cdt.is_edge(handles[p][0], handles[p][1], f, i))
      throw std::logic_error("mesh_polygon_domain: island edge missing from the triangulation");
    if (f->vertex(CDT::ccw(i)) == handles[p][0]) f = f->neighbor(i); // f had the edge a→b CCW, i.e. on the water side
    seeds.push_back(CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()));
  }
  return seeds;
}

/// Delaunay refinement of `cdt` outside the islands marked by `seeds` to the size function `size` and the shape
/// bound. Throws OptionError when the mesh would exceed opt.max_triangles.
void refine_to_size(CDT& cdt, const std::vector<Point>& seeds, const std::function<double(Vec2)>& size,
                    const MesherOptions& opt) {
  SizeFieldCriteria criteria(opt.shape_bound, &size);
  CGAL::Delaunay_mesher_2<CDT, SizeFieldCriteria> mesher(cdt, criteria);
  mesher.set_seeds(seeds.begin(), seeds.end(), false);
  mesher.init();
  // Step by step so that an absurd size function is refused instead of exhausting memory (triangles ≈ 2·vertices).
  const std::size_t max_vertices = opt.max_triangles / 2 + 16;
  for (std::size_t step = 0; !mesher.is_refinement_done(); ++step) {
    mesher.step_by_step_refine_mesh();
    if ((step & 1023) == 0 && cdt.number_of_vertices() > max_vertices)
      throw OptionError("mesh_polygon_domain: the mesh would exceed " + std::to_string(opt.max_triangles) +
                        " triangles (size function too small)");
  }
}

/// The in-domain faces of `cdt` into mesh.xy and mesh.triangles, nodes numbered in the triangulation's
/// (deterministic) vertex order. `fixed`: per node, whether it is an input vertex; `input_node[p][i]`: the node of
/// vertex i of polygon p.
void extract_mesh(CDT& cdt, const std::vector<DomainPolygon>& polys, OceanMesh& mesh, std::vector<char>& fixed,
                  std::vector<std::vector<int>>& input_node) {
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->is_in_domain())
      for (int k = 0; k < 3; ++k)
        f->vertex(k)->info().id = 0; // mark used
  input_node.assign(polys.size(), {});
  for (std::size_t p = 0; p < polys.size(); ++p)
    input_node[p].assign(polys[p].points.size(), -1);
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    if (v->info().id < 0) continue;
    v->info().id = static_cast<int>(mesh.xy.size());
    mesh.xy.push_back({v->point().x(), v->point().y()});
    fixed.push_back(v->info().poly >= 0);
    if (v->info().poly >= 0) input_node[v->info().poly][v->info().index] = v->info().id;
  }
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->is_in_domain())
      mesh.triangles.push_back({f->vertex(0)->info().id, f->vertex(1)->info().id, f->vertex(2)->info().id});
}

/// The smallest mean ratio of the triangles of `mesh` (0 without triangles).
double min_mean_ratio(const OceanMesh& mesh) {
  double q = mesh.triangles.empty() ? 0.0 : 1.0;
  for (const auto& t : mesh.triangles)
    q = std::min(q, mean_ratio(mesh.xy[t[0]], mesh.xy[t[1]], mesh.xy[t[2]]));
  return q;
}

/// The boundary loop of each polygon: its mesh nodes from the polygon's first input vertex on, and per loop edge the
/// input edge (normalised order) it lies on.
struct BoundaryLoops {
  std::vector<std::vector<int>> nodes;
  std::vector<std::vector<int>> edge;
};

/// Walks each polygon's loop along the boundary edges with the water on the left (each boundary node has exactly one
/// outgoing one: the polygons are disjoint). The input vertices must come in order, and every node in between lies
/// on the input edge after the last input vertex seen; std::logic_error otherwise.
BoundaryLoops walk_boundary_loops(const OceanMesh& mesh, const std::vector<DomainPolygon>& polys,
                                  const std::vector<std::vector<int>>& input_node) {
  std::vector<std::pair<int, int>> half;
  half.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      half.emplace_back(t[k], t[(k + 1) % 3]);
  std::sort(half.begin(), half.end());
  std::vector<int> next(mesh.xy.size(), -1);
  for (const auto& [a, b] : half)
    if (!std::binary_search(half.begin(), half.end(), std::make_pair(b, a))) next[a] = b;

  BoundaryLoops loops;
  loops.nodes.resize(polys.size());
  loops.edge.resize(polys.size());
  for (std::size_t p = 0; p < polys.size(); ++p) {
    const std::size_t n = polys[p].points.size();
    const int start = input_node[p][0];
    std::size_t expect = 0;
    int v = start;
    do {
      if (v < 0 || loops.nodes[p].size() > mesh.xy.size())
        throw std::logic_error("mesh_polygon_domain: boundary loop of polygon " + std::to_string(p) + " is broken");
      if (expect < n && v == input_node[p][expect]) ++expect;
      loops.nodes[p].push_back(v);
      loops.edge[p].push_back(static_cast<int>(expect) - 1);
      v = next[v];
    } while (v != start);
    if (expect != n)
      throw std::logic_error("mesh_polygon_domain: boundary loop of polygon " + std::to_string(p) +
                             " does not follow its input vertices");
  }
  return loops;
}

/// Curved boundaries: moves the refinement points of each polygon with a `curve` onto it (the sagitta is tiny against
/// the element size), but never so far that a triangle inverts. `domain` gives the polygons as given, whose edge
/// indices `curve` takes.
void snap_to_curves(OceanMesh& mesh, const std::vector<char>& fixed, const std::vector<DomainPolygon>& polys,
                    const BoundaryLoops& loops, const PolygonDomain& domain) {
  std::vector<std::vector<int>> star(mesh.xy.size());
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t)
    for (int k : mesh.triangles[t])
      star[k].push_back(t);
  for (std::size_t p = 0; p < polys.size(); ++p) {
    if (!polys[p].curve) continue;
    const std::size_t n = polys[p].points.size();
    const bool reversed = (p == 0) != (signed_area(poly_in(domain, p).points) > 0.0);
    for (std::size_t k = 0; k < loops.nodes[p].size(); ++k) {
      const int v = loops.nodes[p][k];
      if (fixed[v]) continue; // an input vertex
      const std::size_t e = static_cast<std::size_t>(loops.edge[p][k]);
      const std::size_t e_in = reversed ? (2 * n - 2 - e) % n : e;
      const Vec2 old = mesh.xy[v];
      mesh.xy[v] = polys[p].curve(old, e_in);
      bool ok = is_finite(mesh.xy[v]);
      for (int t : star[v])
        ok = ok && orient2d(mesh.xy[mesh.triangles[t][0]], mesh.xy[mesh.triangles[t][1]],
                            mesh.xy[mesh.triangles[t][2]]) > 0.0;
      if (!ok) mesh.xy[v] = old;
    }
  }
}

/// The boundary segments of all loops (loop_segments), in ADCIRC order: open sea, then mainland (and other land
/// kinds), then islands; stable within each.
std::vector<BoundarySegment> boundary_segments(const std::vector<DomainPolygon>& polys, const BoundaryLoops& loops) {
  std::vector<BoundarySegment> segs;
  for (std::size_t p = 0; p < polys.size(); ++p) {
    std::vector<BoundaryKind> kinds;
    for (int e : loops.edge[p])
      kinds.push_back(polys[p].edge_kinds[e]);
    loop_segments(loops.nodes[p], kinds, segs);
  }
  auto rank = [](const BoundarySegment& s) {
    return s.kind == BoundaryKind::OpenSea ? 0 : s.kind == BoundaryKind::Island ? 2 : 1;
  };
  std::stable_sort(segs.begin(), segs.end(),
                   [&](const BoundarySegment& a, const BoundarySegment& b) { return rank(a) < rank(b); });
  return segs;
}

} // namespace

OceanMesh mesh_polygon_domain(const PolygonDomain& domain_in, const MesherOptions& opt, MesherResult* stats) {
  using Clock = std::chrono::steady_clock;
  if (!domain_in.size) throw OptionError("mesh_polygon_domain: no size function");
  if (!domain_in.depth) throw OptionError("mesh_polygon_domain: no depth function");
  if (!(opt.shape_bound >= 0.0 && opt.shape_bound <= 0.125))
    throw OptionError("mesh_polygon_domain: shape bound must lie in [0, 0.125] (CGAL's termination bound)");

  const std::vector<DomainPolygon> polys = normalised_polygons(domain_in);
  check_no_intersections(polys);
  check_island_nesting(polys);

  // Constrained Delaunay triangulation of the polygons, refined to the size function.
  const auto t0 = Clock::now();
  CDT cdt;
  const std::vector<std::vector<CDT::Vertex_handle>> handles = insert_polygons(cdt, polys);
  refine_to_size(cdt, island_seeds(cdt, handles), domain_in.size, opt);
  const auto t1 = Clock::now();

  OceanMesh mesh;
  mesh.title = domain_in.title;
  mesh.crs.kind = CoordinateKind::Cartesian;
  std::vector<char> fixed;
  std::vector<std::vector<int>> input_node;
  extract_mesh(cdt, polys, mesh, fixed, input_node);
  const double q_cgal = min_mean_ratio(mesh);

  const BoundaryLoops loops = walk_boundary_loops(mesh, polys, input_node);
  snap_to_curves(mesh, fixed, polys, loops, domain_in);

  ImproveOptions iopt;
  iopt.target_quality = opt.min_quality;
  iopt.sweeps = opt.smoothing_sweeps;
  const ImproveResult ires = improve_mesh(mesh.xy, mesh.triangles, fixed, iopt);
  const auto t2 = Clock::now();

  mesh.depth.resize(mesh.xy.size());
  for (std::size_t i = 0; i < mesh.xy.size(); ++i)
    mesh.depth[i] = domain_in.depth(mesh.xy[i]);
  mesh.segments = boundary_segments(polys, loops);

  if (stats) {
    stats->cgal_triangles = mesh.triangles.size();
    stats->min_quality_cgal = q_cgal;
    stats->min_quality = ires.min_quality;
    stats->flips = ires.flips;
    stats->seconds_cgal = std::chrono::duration<double>(t1 - t0).count();
    stats->seconds_improve = std::chrono::duration<double>(t2 - t1).count();
  }
  return mesh;
}

} // namespace bsgen
