#include "bsgen/simplify/channel_closing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <vector>

#include <nanoflann.hpp>

#include "bsgen/core/error.hpp"
#include "bsgen/core/union_find.hpp"

namespace bsgen {

namespace {

struct Samples {
  std::vector<Vec2> pts;
  std::vector<double> depth; ///< coast distance: the radius of the empty disc around the sample
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return dim == 0 ? pts[i].x : pts[i].y; }
  template <class B> bool kdtree_get_bbox(B&) const { return false; }
};
using SampleTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Samples>, Samples, 2, std::uint32_t>;

} // namespace

ChannelClosingStats close_dead_end_channels(HalfedgeMesh& hm, const Coastline& coast,
                                            const ChannelClosingOptions& options) {
  if (!options.max_width) throw OptionError("channel closing needs a maximum width");
  TriHalfedge& m = hm.mesh;
  ChannelClosingStats st;
  if (coast.empty()) return st;
  const int nf = static_cast<int>(m.n_faces()), nv = static_cast<int>(m.n_vertices());
  const auto live = [&m](OpenMesh::FaceHandle f) { return f.is_valid() && !m.status(f).deleted(); };

  // 1. Wide and narrow triangles.
  std::vector<Vec2> centroid(nf);
  std::vector<double> longest(nf, 0.0), radius(nf, 0.0);
  for (auto f : m.faces()) {
    if (!live(f)) continue;
    const auto p = face_points(hm, f);
    centroid[f.idx()] = (p[0] + p[1] + p[2]) / 3.0;
    for (int i = 0; i < 3; ++i)
      longest[f.idx()] = std::max(longest[f.idx()], distance(p[i], p[(i + 1) % 3]));
    radius[f.idx()] = 0.5 * options.max_width(centroid[f.idx()]);
  }
  std::vector<Vec2> vertex_points(nv);
  for (auto v : m.vertices())
    vertex_points[v.idx()] = hm.point(v);
  const std::vector<NearestHit> vd = coast.nearest(std::span<const Vec2>(vertex_points));
  const std::vector<NearestHit> fd = coast.nearest(std::span<const Vec2>(centroid));

  // Deep samples: the centres of empty discs at least as wide as the local limit.
  Samples deep;
  for (auto v : m.vertices())
    if (!m.status(v).deleted() && vd[v.idx()].distance >= 0.5 * options.max_width(vertex_points[v.idx()])) {
      deep.pts.push_back(vertex_points[v.idx()]);
      deep.depth.push_back(vd[v.idx()].distance);
    }
  std::vector<std::uint8_t> narrow(nf, 0);
  for (int f = 0; f < nf; ++f) {
    if (!live(OpenMesh::FaceHandle(f)) || !(radius[f] > 0.0)) continue;
    if (fd[f].distance < radius[f]) {
      narrow[f] = 1;
    } else {
      deep.pts.push_back(centroid[f]);
      deep.depth.push_back(fd[f].distance);
    }
  }
  if (deep.pts.empty()) return st;
  SampleTree tree(2, deep, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  // Each narrow triangle's test only reads the tree and writes its own flag: parallel, the same flags.
#pragma omp parallel
  {
    std::vector<std::pair<std::uint32_t, double>> found;
    nanoflann::SearchParams params;
    params.sorted = false;
#pragma omp for schedule(dynamic, 256)
    for (int f = 0; f < nf; ++f) {
      if (!narrow[f]) continue;
      // An empty disc of radius ≥ r around c has a radius-r disc inside it with c on its rim, centred within r of c.
      const double reach = 3.0 * radius[f] + longest[f];
      const double q[2] = {centroid[f].x, centroid[f].y};
      found.clear();
      tree.radiusSearch(q, reach * reach, found, params);
      for (const auto& [i, d2] : found)
        if (std::sqrt(d2) <= deep.depth[i] + longest[f]) {
          narrow[f] = 0;
          break;
        }
    }
  }

  // 2. Components of narrow triangles; 3. peel the dead ends.
  const auto is_wall_edge = [&m](OpenMesh::HalfedgeHandle h) { return m.is_boundary(m.opposite_halfedge_handle(h)); };
  const auto walls_of = [&](OpenMesh::FaceHandle f) {
    int n = 0;
    for (auto h : m.fh_range(f))
      n += is_wall_edge(h);
    return n;
  };
  std::vector<int> component(nf, -1);
  UnionFind chains(nv); // over the interface vertices of the component at hand
  std::vector<OpenMesh::FaceHandle> faces;
  std::deque<OpenMesh::FaceHandle> queue;
  for (int seed = 0; seed < nf; ++seed) {
    if (!narrow[seed] || component[seed] >= 0) continue;
    faces.assign(1, OpenMesh::FaceHandle(seed));
    component[seed] = seed;
    bool walls_only = true;
    std::vector<OpenMesh::EdgeHandle> interface;
    for (std::size_t i = 0; i < faces.size(); ++i) {
      for (auto h : m.fh_range(faces[i])) {
        if (is_wall_edge(h)) {
          walls_only = walls_only && is_wall(m.property(hm.kind, m.edge_handle(h)));
          continue;
        }
        const OpenMesh::FaceHandle g = m.face_handle(m.opposite_halfedge_handle(h));
        if (!narrow[g.idx()]) {
          interface.push_back(m.edge_handle(h));
        } else if (component[g.idx()] < 0) {
          component[g.idx()] = seed;
          faces.push_back(g);
        }
      }
    }
    if (!walls_only || interface.empty()) continue;
    // Interface chains: edges joined through shared vertices.
    for (const auto e : interface)
      for (int s = 0; s < 2; ++s)
        chains.reset(m.to_vertex_handle(m.halfedge_handle(e, s)).idx());
    for (const auto e : interface)
      chains.unite(m.to_vertex_handle(m.halfedge_handle(e, 0)).idx(),
                   m.to_vertex_handle(m.halfedge_handle(e, 1)).idx());
    // Chains closer than the merge distance are one mouth (split by a mole or a bar smaller than a block).
    std::vector<int> roots;
    std::vector<std::vector<Vec2>> chain_points;
    for (const auto e : interface)
      for (int s = 0; s < 2; ++s) {
        const auto v = m.to_vertex_handle(m.halfedge_handle(e, s));
        const int r = chains.find(v.idx());
        const auto it = std::find(roots.begin(), roots.end(), r);
        const std::size_t c = static_cast<std::size_t>(it - roots.begin());
        if (it == roots.end()) {
          roots.push_back(r);
          chain_points.emplace_back();
        }
        chain_points[c].push_back(hm.point(v));
      }
    const int n_chains = static_cast<int>(roots.size());
    // Every pair of chains within the merge distance: the openings lie within about one block of each other.
    bool one_chain = true;
    for (int a = 0; a < n_chains && one_chain; ++a)
      for (int b = a + 1; b < n_chains && one_chain; ++b) {
        double best = std::numeric_limits<double>::infinity();
        Vec2 where;
        for (const Vec2 p : chain_points[a])
          for (const Vec2 q : chain_points[b])
            if (distance(p, q) < best) {
              best = distance(p, q);
              where = 0.5 * (p + q);
            }
        one_chain = options.merge_distance && best < options.merge_distance(where);
      }
    if (!one_chain) continue; // a strait: it joins two stretches of wide water

    std::sort(faces.begin(), faces.end());
    queue.assign(faces.begin(), faces.end());
    std::size_t removed = 0;
    while (!queue.empty()) {
      const OpenMesh::FaceHandle f = queue.front();
      queue.pop_front();
      if (!live(f)) continue;
      std::array<OpenMesh::HalfedgeHandle, 3> hs;
      int k = 0, walls = 0;
      BoundaryKind kind = BoundaryKind::Island;
      for (auto h : m.fh_range(f)) {
        hs[k++] = h;
        if (is_wall_edge(h)) {
          ++walls;
          kind = merged_wall_kind(kind, m.property(hm.kind, m.edge_handle(h)));
        }
      }
      if (walls == 0 || walls == 3) continue;
      bool ok = true;
      for (const auto h : hs) {
        if (is_wall_edge(h)) {
          // One wall: the opposite vertex must be interior, or it would get a second boundary gap.
          if (walls == 1 && m.is_boundary(m.to_vertex_handle(m.next_halfedge_handle(h)))) ok = false;
          continue;
        }
        // The triangle across must not end up with three walls (a lone triangle).
        if (walls_of(m.face_handle(m.opposite_halfedge_handle(h))) >= 2) ok = false;
      }
      if (!ok) continue;
      std::array<OpenMesh::FaceHandle, 3> next;
      int n_next = 0;
      double area2 = 0.0;
      {
        std::array<Vec2, 3> p;
        for (int i = 0; i < 3; ++i)
          p[i] = hm.point(m.from_vertex_handle(hs[i]));
        area2 = std::fabs(orient2d(p[0], p[1], p[2]));
      }
      for (const auto h : hs) {
        if (is_wall_edge(h)) continue;
        m.property(hm.kind, m.edge_handle(h)) = kind;
        next[n_next++] = m.face_handle(m.opposite_halfedge_handle(h));
      }
      m.delete_face(f, true); // walls that lose their last face and a vertex left without one go with it
      st.area_removed += 0.5 * area2;
      ++removed;
      for (int i = 0; i < n_next; ++i)
        if (component[next[i].idx()] == seed) queue.push_back(next[i]);
    }
    st.triangles_removed += removed;
    st.triangles_kept += faces.size() - removed;
    st.channels += removed > 0;
  }
  return st;
}

} // namespace bsgen
