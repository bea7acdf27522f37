#include "bsgen/simplify/channel_closing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <utility>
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

/// Per face index: the centroid, the longest edge and r = max_width/2 at the centroid (all zero for deleted faces).
struct FaceDiscs {
  std::vector<Vec2> centroid;
  std::vector<double> longest, radius;
};

FaceDiscs face_discs(const HalfedgeMesh& hm, const ChannelClosingOptions& options) {
  const TriHalfedge& m = hm.mesh;
  const int nf = static_cast<int>(m.n_faces());
  FaceDiscs d{std::vector<Vec2>(nf), std::vector<double>(nf, 0.0), std::vector<double>(nf, 0.0)};
  for (auto f : m.faces()) {
    if (!f.is_valid() || m.status(f).deleted()) continue;
    const auto p = face_points(hm, f);
    d.centroid[f.idx()] = (p[0] + p[1] + p[2]) / 3.0;
    for (int i = 0; i < 3; ++i)
      d.longest[f.idx()] = std::max(d.longest[f.idx()], distance(p[i], p[(i + 1) % 3]));
    d.radius[f.idx()] = 0.5 * options.max_width(d.centroid[f.idx()]);
  }
  return d;
}

/// Step 1 (see the header): per face index 1 for a narrow live face, 0 otherwise; empty when no sample is deep
/// enough to count as wide water (then nothing is a dead end).
std::vector<std::uint8_t> narrow_faces(const HalfedgeMesh& hm, const Coastline& coast,
                                       const ChannelClosingOptions& options) {
  const TriHalfedge& m = hm.mesh;
  const int nf = static_cast<int>(m.n_faces()), nv = static_cast<int>(m.n_vertices());
  const FaceDiscs discs = face_discs(hm, options);
  const std::vector<Vec2>& centroid = discs.centroid;
  const std::vector<double>& longest = discs.longest;
  const std::vector<double>& radius = discs.radius;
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
    const OpenMesh::FaceHandle fh(f);
    if (!fh.is_valid() || m.status(fh).deleted() || !(radius[f] > 0.0)) continue;
    if (fd[f].distance < radius[f]) {
      narrow[f] = 1;
    } else {
      deep.pts.push_back(centroid[f]);
      deep.depth.push_back(fd[f].distance);
    }
  }
  if (deep.pts.empty()) return {};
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
  return narrow;
}

/// Steps 2 and 3 (see the header): the components of narrow faces, by seed face index, and the peeling of those
/// that are dead ends.
class DeadEndPeeler {
public:
  DeadEndPeeler(HalfedgeMesh& hm, std::vector<std::uint8_t> narrow, const ChannelClosingOptions& options)
      : hm_(hm), m_(hm.mesh), options_(options), narrow_(std::move(narrow)), component_(narrow_.size(), -1),
        chains_(m_.n_vertices()) {}

  void run(ChannelClosingResult& st) {
    const int nf = static_cast<int>(narrow_.size());
    for (int seed = 0; seed < nf; ++seed) {
      if (!narrow_[seed] || component_[seed] >= 0) continue;
      std::vector<OpenMesh::EdgeHandle> interface;
      const bool walls_only = gather_component(seed, interface);
      if (!walls_only || interface.empty()) continue;
      if (!one_mouth(interface)) continue; // a strait: it joins two stretches of wide water
      peel(seed, st);
    }
  }

private:
  bool live(OpenMesh::FaceHandle f) const { return f.is_valid() && !m_.status(f).deleted(); }
  bool is_wall_edge(OpenMesh::HalfedgeHandle h) const { return m_.is_boundary(m_.opposite_halfedge_handle(h)); }
  int walls_of(OpenMesh::FaceHandle f) const {
    int n = 0;
    for (auto h : m_.fh_range(f))
      n += is_wall_edge(h);
    return n;
  }

  /// Collects the component of `seed` into faces_ (marking it in component_) and its edges to wide water into
  /// `interface`; true when all of its walls are Land/Island.
  bool gather_component(int seed, std::vector<OpenMesh::EdgeHandle>& interface) {
    faces_.assign(1, OpenMesh::FaceHandle(seed));
    component_[seed] = seed;
    bool walls_only = true;
    for (std::size_t i = 0; i < faces_.size(); ++i) {
      for (auto h : m_.fh_range(faces_[i])) {
        if (is_wall_edge(h)) {
          walls_only = walls_only && is_wall(m_.property(hm_.kind, m_.edge_handle(h)));
          continue;
        }
        const OpenMesh::FaceHandle g = m_.face_handle(m_.opposite_halfedge_handle(h));
        if (!narrow_[g.idx()]) {
          interface.push_back(m_.edge_handle(h));
        } else if (component_[g.idx()] < 0) {
          component_[g.idx()] = seed;
          faces_.push_back(g);
        }
      }
    }
    return walls_only;
  }

  /// Whether the interface is one mouth: its chains (edges joined through shared vertices) lie pairwise within the
  /// merge distance.
  bool one_mouth(const std::vector<OpenMesh::EdgeHandle>& interface) {
    // Interface chains: edges joined through shared vertices.
    for (const auto e : interface)
      for (int s = 0; s < 2; ++s)
        chains_.reset(m_.to_vertex_handle(m_.halfedge_handle(e, s)).idx());
    for (const auto e : interface)
      chains_.unite(m_.to_vertex_handle(m_.halfedge_handle(e, 0)).idx(),
                    m_.to_vertex_handle(m_.halfedge_handle(e, 1)).idx());
    // Chains closer than the merge distance are one mouth (split by a mole or a bar smaller than a block).
    std::vector<int> roots;
    std::vector<std::vector<Vec2>> chain_points;
    for (const auto e : interface)
      for (int s = 0; s < 2; ++s) {
        const auto v = m_.to_vertex_handle(m_.halfedge_handle(e, s));
        const int r = chains_.find(v.idx());
        const auto it = std::find(roots.begin(), roots.end(), r);
        const std::size_t c = static_cast<std::size_t>(it - roots.begin());
        if (it == roots.end()) {
          roots.push_back(r);
          chain_points.emplace_back();
        }
        chain_points[c].push_back(hm_.point(v));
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
        one_chain = options_.merge_distance && best < options_.merge_distance(where);
      }
    return one_chain;
  }

  /// Removes the faces of the dead end gathered in faces_ that can go, from its walls inwards, by face index.
  void peel(int seed, ChannelClosingResult& st) {
    std::sort(faces_.begin(), faces_.end());
    queue_.assign(faces_.begin(), faces_.end());
    std::size_t removed = 0;
    while (!queue_.empty()) {
      const OpenMesh::FaceHandle f = queue_.front();
      queue_.pop_front();
      if (live(f) && remove_if_peelable(f, seed, st)) ++removed;
    }
    st.triangles_removed += removed;
    st.triangles_kept += faces_.size() - removed;
    st.channels += removed > 0;
  }

  /// Deletes face f when it has a wall and its removal keeps every vertex at one boundary gap and leaves no lone
  /// triangle; the new walls get the kind of the removed ones, and f's neighbours in the component are queued.
  bool remove_if_peelable(OpenMesh::FaceHandle f, int seed, ChannelClosingResult& st) {
    std::array<OpenMesh::HalfedgeHandle, 3> hs;
    int k = 0, walls = 0;
    BoundaryKind kind = BoundaryKind::Island;
    for (auto h : m_.fh_range(f)) {
      hs[k++] = h;
      if (is_wall_edge(h)) {
        ++walls;
        kind = merged_wall_kind(kind, m_.property(hm_.kind, m_.edge_handle(h)));
      }
    }
    if (walls == 0 || walls == 3) return false;
    bool ok = true;
    for (const auto h : hs) {
      if (is_wall_edge(h)) {
        // One wall: the opposite vertex must be interior, or it would get a second boundary gap.
        if (walls == 1 && m_.is_boundary(m_.to_vertex_handle(m_.next_halfedge_handle(h)))) ok = false;
        continue;
      }
      // The triangle across must not end up with three walls (a lone triangle).
      if (walls_of(m_.face_handle(m_.opposite_halfedge_handle(h))) >= 2) ok = false;
    }
    if (!ok) return false;
    std::array<OpenMesh::FaceHandle, 3> next;
    int n_next = 0;
    double area2 = 0.0;
    {
      std::array<Vec2, 3> p;
      for (int i = 0; i < 3; ++i)
        p[i] = hm_.point(m_.from_vertex_handle(hs[i]));
      area2 = std::fabs(orient2d(p[0], p[1], p[2]));
    }
    for (const auto h : hs) {
      if (is_wall_edge(h)) continue;
      m_.property(hm_.kind, m_.edge_handle(h)) = kind;
      next[n_next++] = m_.face_handle(m_.opposite_halfedge_handle(h));
    }
    m_.delete_face(f, true); // walls that lose their last face and a vertex left without one go with it
    st.area_removed += 0.5 * area2;
    for (int i = 0; i < n_next; ++i)
      if (component_[next[i].idx()] == seed) queue_.push_back(next[i]);
    return true;
  }

  HalfedgeMesh& hm_;
  TriHalfedge& m_;
  const ChannelClosingOptions& options_;
  std::vector<std::uint8_t> narrow_;
  std::vector<int> component_; ///< per face: the seed of its component, −1 before it is reached
  UnionFind chains_;           ///< over the interface vertices of the component at hand
  std::vector<OpenMesh::FaceHandle> faces_;
  std::deque<OpenMesh::FaceHandle> queue_;
};

} // namespace

ChannelClosingResult close_dead_end_channels(HalfedgeMesh& hm, const Coastline& coast,
                                            const ChannelClosingOptions& options) {
  if (!options.max_width) throw OptionError("channel closing needs a maximum width");
  ChannelClosingResult st;
  if (coast.empty()) return st;
  // 1. Wide and narrow triangles.
  std::vector<std::uint8_t> narrow = narrow_faces(hm, coast, options);
  if (narrow.empty()) return st;
  // 2. Components of narrow triangles; 3. peel the dead ends.
  DeadEndPeeler(hm, std::move(narrow), options).run(st);
  return st;
}

} // namespace bsgen
