#include "bsgen/mesh/halfedge_mesh.hpp"

#include <stdexcept>
#include <unordered_map>

#include "bsgen/mesh/topology.hpp"

namespace bsgen {

namespace {
void add_properties(HalfedgeMesh& hm) {
  hm.mesh.add_property(hm.depth, "bsgen:depth");
  hm.mesh.add_property(hm.origin, "bsgen:origin");
  hm.mesh.add_property(hm.kind, "bsgen:kind");
}
// Property handles are indices into the property container, which OpenMesh copies with the mesh, so a copy keeps
// the handles of the original valid.
void copy_handles(HalfedgeMesh& to, const HalfedgeMesh& from) {
  to.depth = from.depth;
  to.origin = from.origin;
  to.kind = from.kind;
}
} // namespace

HalfedgeMesh::HalfedgeMesh() { add_properties(*this); }

HalfedgeMesh::HalfedgeMesh(const HalfedgeMesh& other) : mesh(other.mesh), crs(other.crs), title(other.title) {
  copy_handles(*this, other);
}

HalfedgeMesh& HalfedgeMesh::operator=(const HalfedgeMesh& other) {
  if (this != &other) {
    mesh = other.mesh;
    crs = other.crs;
    title = other.title;
    copy_handles(*this, other);
  }
  return *this;
}

HalfedgeMesh to_halfedge(const OceanMesh& om) {
  HalfedgeMesh hm;
  hm.crs = om.crs;
  hm.title = om.title;
  auto& m = hm.mesh;
  m.reserve(om.num_nodes(), om.num_nodes() + om.num_triangles(), om.num_triangles());
  for (std::size_t i = 0; i < om.num_nodes(); ++i) {
    auto v = m.add_vertex({om.xy[i].x, om.xy[i].y, 0.0});
    m.property(hm.depth, v) = om.depth[i];
    m.property(hm.origin, v) = static_cast<int>(i);
  }
  for (std::size_t t = 0; t < om.num_triangles(); ++t) {
    const auto& tri = om.triangles[t];
    auto f = m.add_face(OpenMesh::VertexHandle(tri[0]), OpenMesh::VertexHandle(tri[1]), OpenMesh::VertexHandle(tri[2]));
    if (!f.is_valid())
      throw std::invalid_argument("OpenMesh rejected triangle " + std::to_string(t + 1) + " (non-manifold)");
  }
  for (auto e : m.edges())
    m.property(hm.kind, e) = BoundaryKind::Interior;
  for (const BoundaryEdge& be : boundary_edges(om)) {
    auto h = m.find_halfedge(OpenMesh::VertexHandle(be.a), OpenMesh::VertexHandle(be.b));
    if (h.is_valid()) m.property(hm.kind, m.edge_handle(h)) = be.kind;
  }
  return hm;
}

OceanMesh to_ocean_mesh(const HalfedgeMesh& hm) {
  const auto& m = hm.mesh;
  OceanMesh om;
  om.title = hm.title;
  om.crs = hm.crs;
  std::vector<int> index(m.n_vertices(), -1);
  for (auto v : m.vertices()) {
    if (m.status(v).deleted() || m.is_isolated(v)) continue;
    index[v.idx()] = static_cast<int>(om.xy.size());
    om.xy.push_back(hm.point(v));
    om.depth.push_back(m.property(hm.depth, v));
  }
  for (auto f : m.faces()) {
    if (m.status(f).deleted()) continue;
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : m.fv_range(f))
      t[k++] = index[v.idx()];
    om.triangles.push_back(t);
  }
  // Boundary kinds from the edge property, then runs of equal kind become segments.
  std::unordered_map<std::uint64_t, BoundaryKind> kinds;
  for (auto e : m.edges()) {
    if (m.status(e).deleted() || !m.is_boundary(e)) continue;
    auto h = m.halfedge_handle(e, 0);
    kinds[edge_key(index[m.from_vertex_handle(h).idx()], index[m.to_vertex_handle(h).idx()])] = m.property(hm.kind, e);
  }
  auto edges = boundary_edges(om);
  for (auto& be : edges)
    if (auto it = kinds.find(edge_key(be.a, be.b)); it != kinds.end() && it->second != BoundaryKind::Interior)
      be.kind = it->second;
  om.segments = segments_from_edges(om, edges);
  return om;
}

} // namespace bsgen
