#pragma once
// The half-edge form of an ocean mesh (OpenMesh), for the stages that edit topology: collapses, splits, flips and
// the link condition. Depth, boundary kinds and the origin of each vertex travel as OpenMesh properties, so they
// survive every edit. Convert from/to the indexed OceanMesh at stage borders.

#include <array>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen {

struct OceanMeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d; // z stays 0: OpenMesh's geometry helpers expect 3D points
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::PrevHalfedge);
  FaceAttributes(OpenMesh::Attributes::Status);
};

using TriHalfedge = OpenMesh::TriMesh_ArrayKernelT<OceanMeshTraits>;

/// OpenMesh triangle mesh plus the ocean-domain properties.
struct HalfedgeMesh {
  TriHalfedge mesh;
  OpenMesh::VPropHandleT<double> depth;      ///< depth per vertex (ADCIRC sign convention)
  OpenMesh::VPropHandleT<int> origin;        ///< node index in the source OceanMesh, −1 for created vertices
  OpenMesh::EPropHandleT<BoundaryKind> kind; ///< boundary kind per edge; Interior for interior edges
  CoordinateSystem crs;
  std::string title;

  HalfedgeMesh();
  HalfedgeMesh(const HalfedgeMesh& other);
  HalfedgeMesh& operator=(const HalfedgeMesh& other);

  Vec2 point(OpenMesh::VertexHandle v) const {
    const auto& p = mesh.point(v);
    return {p[0], p[1]};
  }
  void set_point(OpenMesh::VertexHandle v, Vec2 p) { mesh.set_point(v, {p.x, p.y, 0.0}); }
};

/// Builds the half-edge mesh. Precondition: the OceanMesh invariants (validate.hpp); throws std::invalid_argument if
/// OpenMesh rejects a face (a non-manifold configuration the invariants exclude). Boundary kinds per edge as in
/// boundary_edges(); vertex i of the result is node i of `mesh`.
HalfedgeMesh to_halfedge(const OceanMesh& mesh);

/// Converts back to indexed form (deleted elements skipped, order of surviving vertices and faces kept), with one
/// Derived segment per run of equal boundary kind (segments_from_edges). Does not modify `hm`.
OceanMesh to_ocean_mesh(const HalfedgeMesh& hm);

/// The corners of triangle f in OpenMesh's order (counter-clockwise for the meshes here).
inline std::array<Vec2, 3> face_points(const HalfedgeMesh& hm, OpenMesh::FaceHandle f) {
  std::array<Vec2, 3> p;
  int k = 0;
  for (auto v : hm.mesh.fv_range(f))
    p[k++] = hm.point(v);
  return p;
}

/// A boundary halfedge leaving v (the one whose face is missing), or an invalid handle when v is interior.
inline OpenMesh::HalfedgeHandle boundary_out(const TriHalfedge& m, OpenMesh::VertexHandle v) {
  const OpenMesh::HalfedgeHandle h = m.halfedge_handle(v); // OpenMesh keeps a boundary halfedge here when there is one
  if (h.is_valid() && m.is_boundary(h)) return h;
  for (auto hh : m.voh_range(v))
    if (m.is_boundary(hh)) return hh;
  return OpenMesh::HalfedgeHandle();
}

} // namespace bsgen
