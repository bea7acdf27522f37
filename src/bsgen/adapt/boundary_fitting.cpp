#include "bsgen/adapt/boundary_fitting.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "bsgen/adapt/occupied_points.hpp"
#include "bsgen/metrics/quality.hpp"

namespace bsgen {

FanTriangles build_fan_triangles(const OneRings& rings, std::span<const std::array<int, 3>> triangles) {
  const int nv = rings.n_vertices();
  // vertex → triangles CSR, then each slot (v, a, b) is the incident triangle holding a and b.
  std::vector<int> off(static_cast<std::size_t>(nv) + 1, 0);
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k)
      ++off[static_cast<std::size_t>(t[k]) + 1];
  for (int v = 0; v < nv; ++v)
    off[v + 1] += off[v];
  std::vector<int> list(static_cast<std::size_t>(off[nv]));
  std::vector<int> fill(off.begin(), off.end() - 1);
  for (int t = 0; t < static_cast<int>(triangles.size()); ++t)
    for (int k = 0; k < 3; ++k)
      list[fill[triangles[t][k]]++] = t;

  FanTriangles ft;
  ft.slot_triangle.assign(rings.ring.size(), -1);
  for (int v = 0; v < nv; ++v) {
    const int first = rings.offsets[v], last = rings.offsets[v + 1];
    for (int k = first; k + 1 < last; ++k) {
      const int a = rings.ring[k], b = rings.ring[k + 1];
      int found = -1;
      for (int i = off[v]; i < off[v + 1] && found < 0; ++i) {
        const auto& t = triangles[list[i]];
        for (int j = 0; j < 3; ++j)
          if (t[j] == v && t[(j + 1) % 3] == a && t[(j + 2) % 3] == b) found = list[i];
      }
      if (found < 0)
        throw std::invalid_argument("build_fan_triangles: fan triangle of vertex " + std::to_string(v) +
                                    " is not in the triangle list");
      ft.slot_triangle[k] = found;
    }
  }
  return ft;
}

namespace {

/// Chains from the boundary edges a → b, given by `edges(visit)` calling visit(a, b) in ascending (a, b) order: a
/// vertex with two outgoing or two incoming boundary edges is non-manifold and left unchained.
template <class Edges> BoundaryChains link_boundary_edges(int num_nodes, Edges&& edges) {
  BoundaryChains c;
  c.prev.assign(num_nodes, -1);
  c.next.assign(num_nodes, -1);
  std::vector<std::uint8_t> bad(num_nodes, 0);
  edges([&](int a, int b) {
    if (c.next[a] >= 0 || c.prev[b] >= 0) {
      bad[c.next[a] >= 0 ? a : b] = 1;
      return;
    }
    c.next[a] = b;
    c.prev[b] = a;
  });
  for (int v = 0; v < num_nodes; ++v) {
    if (bad[v]) {
      ++c.non_manifold;
      c.next[v] = c.prev[v] = -1;
    }
  }
  for (int v = 0; v < num_nodes; ++v)
    if (c.next[v] >= 0 && c.prev[v] >= 0) c.vertices.push_back(v);
  return c;
}

} // namespace

BoundaryChains trace_active_boundary(int num_nodes, std::span<const std::array<int, 3>> triangles,
                                     std::span<const std::uint8_t> active) {
  if (active.size() != triangles.size()) throw std::invalid_argument("trace_active_boundary: active size mismatch");
  // Directed active edges bucketed by their tail (counting sort), each bucket sorted by head: the edges in (a, b)
  // order, as a global sort would give, at linear cost. A boundary edge a→b has no active b→a.
  std::vector<int> start(static_cast<std::size_t>(num_nodes) + 1, 0);
  for (std::size_t t = 0; t < triangles.size(); ++t)
    if (active[t])
      for (int k = 0; k < 3; ++k) {
        const int a = triangles[t][k];
        if (a < 0 || a >= num_nodes) throw std::invalid_argument("trace_active_boundary: node index out of range");
        ++start[a + 1];
      }
  for (int v = 0; v < num_nodes; ++v)
    start[v + 1] += start[v];
  std::vector<int> head(start[num_nodes]);
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < triangles.size(); ++t)
      if (active[t])
        for (int k = 0; k < 3; ++k)
          head[fill[triangles[t][k]]++] = triangles[t][(k + 1) % 3];
  }
#pragma omp parallel for schedule(dynamic, 4096)
  for (int v = 0; v < num_nodes; ++v)
    std::sort(head.begin() + start[v], head.begin() + start[v + 1]);
  // Every head is also a tail (a triangle's three corners all start an edge), so it was range-checked above.
  const auto has_edge = [&](int a, int b) {
    return std::binary_search(head.begin() + start[a], head.begin() + start[a + 1], b);
  };
  // The boundary edges (no active reverse edge) flagged in parallel, then linked in (a, b) order.
  std::vector<std::uint8_t> boundary(head.size(), 0);
#pragma omp parallel for schedule(dynamic, 4096)
  for (int a = 0; a < num_nodes; ++a)
    for (int e = start[a]; e < start[a + 1]; ++e)
      boundary[e] = !has_edge(head[e], a);
  return link_boundary_edges(num_nodes, [&](auto&& visit) {
    for (int a = 0; a < num_nodes; ++a)
      for (int e = start[a]; e < start[a + 1]; ++e)
        if (boundary[e]) visit(a, head[e]);
  });
}

BoundaryChains trace_active_boundary(int num_nodes, std::span<const std::array<int, 3>> triangles,
                                     std::span<const std::uint8_t> active,
                                     std::span<const std::array<int, 3>> neighbours) {
  if (active.size() != triangles.size() || neighbours.size() != triangles.size())
    throw std::invalid_argument("trace_active_boundary: active or neighbours size mismatch");
  const int nt = static_cast<int>(triangles.size());
  std::vector<std::array<int, 2>> edges;
  bool out_of_range = false;
#pragma omp parallel
  {
    std::vector<std::array<int, 2>> mine;
#pragma omp for schedule(static) reduction(|| : out_of_range) nowait
    for (int t = 0; t < nt; ++t) {
      if (!active[t]) continue;
      for (int k = 0; k < 3; ++k) {
        const int a = triangles[t][k], b = triangles[t][(k + 1) % 3], n = neighbours[t][k];
        out_of_range = out_of_range || a < 0 || a >= num_nodes;
        if (n < 0 || !active[n]) mine.push_back({a, b});
      }
    }
#pragma omp critical
    edges.insert(edges.end(), mine.begin(), mine.end());
  }
  if (out_of_range) throw std::invalid_argument("trace_active_boundary: node index out of range");
  std::sort(edges.begin(), edges.end());
  return link_boundary_edges(num_nodes, [&](auto&& visit) {
    for (const auto& [a, b] : edges)
      visit(a, b);
  });
}

namespace {

/// Quality of v's fan with v at x: the min mean ratio over active slots, and whether all masked slots stay
/// positively oriented (mean ratio above a tiny floor).
struct FanQuality {
  double min_active = 1.0;
  bool masked_ok = true;
};

FanQuality fan_quality(std::span<const Vec2> pos, const OneRings& rings, const FanTriangles& slots,
                       std::span<const std::uint8_t> active, int v, Vec2 x) {
  FanQuality f;
  const int first = rings.offsets[v], last = rings.offsets[v + 1];
  for (int k = first; k + 1 < last; ++k) {
    const double q = mean_ratio(x, pos[rings.ring[k]], pos[rings.ring[k + 1]]);
    if (active[slots.slot_triangle[k]])
      f.min_active = std::min(f.min_active, q);
    else if (!(q > 1e-6))
      f.masked_ok = false;
  }
  return f;
}

bool acceptable(const FanQuality& before, const FanQuality& after, double floor) {
  return after.masked_ok && after.min_active > 0.0 && after.min_active >= std::min(floor, before.min_active);
}

double mean_incident_edge(std::span<const Vec2> pos, const OneRings& rings, int v) {
  double s = 0;
  int n = 0;
  const auto fan = rings.fan(v);
  const int spokes =
      rings.kind[v] == OneRings::Closed ? static_cast<int>(fan.size()) - 1 : static_cast<int>(fan.size());
  for (int k = 0; k < spokes; ++k, ++n)
    s += norm(pos[fan[k]] - pos[v]);
  return n ? s / n : 0.0;
}

/// Arc-length parametrisation of the contour loops.
struct ArcLength {
  std::vector<double> start; ///< per segment: arc length at its start within its loop
  std::vector<double> loop_length;
  explicit ArcLength(const Coastline& coast) {
    start.assign(coast.size(), 0.0);
    loop_length.assign(coast.loops().size(), 0.0);
    for (std::size_t l = 0; l < coast.loops().size(); ++l) {
      const CoastLoop& L = coast.loops()[l];
      double s = 0;
      for (int i = L.first; i < L.first + L.count; ++i) {
        start[i] = s;
        s += norm(coast.segments()[i].b - coast.segments()[i].a);
      }
      loop_length[l] = s;
    }
  }
  double at(const Coastline& coast, const NearestHit& h) const {
    const CoastSegment& s = coast.segments()[h.segment];
    return start[h.segment] + h.t * norm(s.b - s.a);
  }
  Vec2 point(const Coastline& coast, int loop, double s) const {
    const CoastLoop& L = coast.loops()[loop];
    const double len = loop_length[loop];
    s = std::fmod(s, len);
    if (s < 0) s += len;
    // Last segment of the loop starting at or before s.
    const auto b = start.begin() + L.first, e = b + L.count;
    const auto it = std::upper_bound(b, e, s);
    const int i = static_cast<int>((it == b ? b : it - 1) - start.begin());
    const CoastSegment& seg = coast.segments()[i];
    const double sl = norm(seg.b - seg.a);
    const double t = sl > 0 ? std::clamp((s - start[i]) / sl, 0.0, 1.0) : 0.0;
    return seg.a + t * (seg.b - seg.a);
  }
};

bool on_contour(double distance, double min_edge, const BoundaryFitOptions& o) {
  return distance <= o.on_contour_tolerance * min_edge;
}

std::vector<Vec2> points_of(std::span<const Vec2> positions, const std::vector<int>& verts) {
  std::vector<Vec2> out(verts.size());
  for (std::size_t i = 0; i < verts.size(); ++i)
    out[i] = positions[verts[i]];
  return out;
}

} // namespace

BoundaryFitResult boundary_distance_stats(std::span<const Vec2> positions, const OneRings& rings,
                                         const BoundaryChains& chains, const Coastline& coast,
                                         const BoundaryFitOptions& options) {
  BoundaryFitResult st;
  st.boundary_vertices = static_cast<int>(chains.vertices.size());
  const std::vector<NearestHit> hits = coast.nearest(std::span<const Vec2>(points_of(positions, chains.vertices)));
  for (std::size_t i = 0; i < chains.vertices.size(); ++i) {
    const int v = chains.vertices[i];
    const double d = hits[i].distance;
    if (on_contour(d, min_incident_edge(positions, rings, v), options)) ++st.on_contour;
    st.max_distance = std::max(st.max_distance, d);
    const double h = mean_incident_edge(positions, rings, v);
    if (h > 0) st.max_relative = std::max(st.max_relative, d / h);
  }
  return st;
}

namespace {

/// `st` with the distance fields of boundary_distance_stats after the pass.
BoundaryFitResult with_distances(BoundaryFitResult st, std::span<const Vec2> positions, const OneRings& rings,
                                const BoundaryChains& chains, const Coastline& coast,
                                const BoundaryFitOptions& options) {
  const BoundaryFitResult d = boundary_distance_stats(positions, rings, chains, coast, options);
  st.boundary_vertices = d.boundary_vertices;
  st.on_contour = d.on_contour;
  st.max_distance = d.max_distance;
  st.max_relative = d.max_relative;
  return st;
}

/// The nearest coast points of the chain vertices at their starting positions, found up front with the coastline's
/// parallel batch query. The fitting passes move one vertex per turn, so a vertex's hit stays valid until it moves;
/// nearest() is exact, so a reused hit is the one a fresh query would give. Callers mark moves with moved().
class ChainHits {
public:
  ChainHits(const Coastline& coast, std::span<const Vec2> positions, const std::vector<int>& verts)
      : coast_(coast), positions_(positions), hits_(coast.nearest(std::span<const Vec2>(points_of(positions, verts)))),
        slot_(positions.size(), -1), moved_(positions.size(), 0) {
    for (std::size_t i = 0; i < verts.size(); ++i)
      slot_[verts[i]] = static_cast<int>(i);
  }
  /// The nearest coast point of vertex v now (`seed` speeds up a fresh query, needed for a moved or unlisted v).
  NearestHit at(int v, int seed) const { return unmoved(v) ? hits_[slot_[v]] : coast_.nearest(positions_[v], seed); }
  /// v is listed and has not moved since the start.
  bool unmoved(int v) const { return slot_[v] >= 0 && !moved_[v]; }
  void moved(int v) { moved_[v] = 1; }

private:
  const Coastline& coast_;
  std::span<const Vec2> positions_;
  std::vector<NearestHit> hits_;
  std::vector<int> slot_;
  std::vector<std::uint8_t> moved_;
};

/// The vertices that can sit on the coast: the chain vertices, and the grid's own boundary vertices (step 1 of the
/// adaptation moves them towards the coast, masked ones included). Ascending.
std::vector<int> coast_vertices(const OneRings& rings, const BoundaryChains& chains) {
  // Flags, not a sort of the 40,000 chain vertices: this runs once per fitting round and polish round.
  const int nv = rings.n_vertices();
  std::vector<std::uint8_t> is(nv, 0);
  for (const int v : chains.vertices)
    is[v] = 1;
  std::vector<int> out;
  for (int v = 0; v < nv; ++v)
    if (is[v] || rings.kind[v] == OneRings::Open) out.push_back(v);
  return out;
}

} // namespace

BoundaryFitResult map_boundary_to_contour(std::vector<Vec2>& positions, const OneRings& rings, const FanTriangles& slots,
                                         std::span<const std::uint8_t> active, const BoundaryChains& chains,
                                         const Coastline& coast, const BoundaryFitOptions& options,
                                         const CoastAllowance* allowance, std::span<const int> only) {
  BoundaryFitResult st;
  OccupiedPoints occupied(positions, coast_vertices(rings, chains));
  const std::vector<int> listed = only.empty() ? chains.vertices : std::vector<int>(only.begin(), only.end());
  ChainHits hits(coast, positions, listed);
  int seed = -1; // the previous vertex's nearest segment (speed only)
  for (const int v : listed) {
    const Vec2 x = positions[v];
    NearestHit hit = hits.at(v, seed);
    seed = hit.segment;
    if (allowance && hit.segment >= 0 && !allowance->allows(v, hit.segment))
      hit = nearest_on(coast, x, allowance->of(v));
    const double shortest = min_incident_edge(positions, rings, v);
    if (hit.segment < 0 || on_contour(hit.distance, shortest, options)) continue;
    const FanQuality before = fan_quality(positions, rings, slots, active, v, x);
    bool moved = false;
    for (const double step : {1.0, 0.5, 0.25, 0.125}) {
      const Vec2 y = step == 1.0 ? hit.point : x + step * (hit.point - x);
      if (occupied.taken(y, x, kCoincident * shortest)) continue;
      if (acceptable(before, fan_quality(positions, rings, slots, active, v, y), options.min_quality)) {
        occupied.move(x, y);
        positions[v] = y;
        hits.moved(v);
        ++(step == 1.0 ? st.mapped : st.partial);
        moved = true;
        break;
      }
    }
    if (!moved) ++st.rejected;
  }
  if (!only.empty()) return st; // a partial pass: the caller measures
  return with_distances(st, positions, rings, chains, coast, options);
}

BoundaryFitResult smooth_boundary_on_contour(std::vector<Vec2>& positions, const OneRings& rings,
                                            const FanTriangles& slots, std::span<const std::uint8_t> active,
                                            const BoundaryChains& chains, const Coastline& coast,
                                            const BoundaryFitOptions& options, const CoastAllowance* allowance) {
  BoundaryFitResult st;
  if (coast.empty()) return st;
  const ArcLength arc(coast);
  OccupiedPoints occupied(positions, coast_vertices(rings, chains));
  // The hits of the vertices, their chain neighbours and the neighbours' midpoints at the starting positions, up
  // front (ChainHits); a midpoint's hit is reused while neither neighbour has moved.
  ChainHits hits(coast, positions, chains.vertices);
  std::vector<Vec2> mids(chains.vertices.size());
  for (std::size_t i = 0; i < chains.vertices.size(); ++i) {
    const int v = chains.vertices[i];
    mids[i] = 0.5 * (positions[chains.prev[v]] + positions[chains.next[v]]);
  }
  const std::vector<NearestHit> mid_hits = coast.nearest(std::span<const Vec2>(mids));
  int seed = -1; // the previous vertex's nearest segment (speed only)
  for (std::size_t i = 0; i < chains.vertices.size(); ++i) {
    const int v = chains.vertices[i];
    const Vec2 x = positions[v];
    const NearestHit hv = hits.at(v, seed);
    seed = hv.segment;
    const double shortest = min_incident_edge(positions, rings, v);
    if (!on_contour(hv.distance, shortest, options)) continue;
    const int p = chains.prev[v], n = chains.next[v];
    const NearestHit hp = hits.at(p, hv.segment), hn = hits.at(n, hv.segment);
    const int loop = coast.segments()[hv.segment].loop;
    Vec2 target = hits.unmoved(p) && hits.unmoved(n)
                      ? mid_hits[i].point
                      : coast.nearest(0.5 * (positions[p] + positions[n]), hv.segment).point;
    if (coast.segments()[hp.segment].loop == loop && coast.segments()[hn.segment].loop == loop) {
      const double L = arc.loop_length[loop];
      const double sp = arc.at(coast, hp), sn = arc.at(coast, hn), sv = arc.at(coast, hv);
      const double d = std::fmod(sn - sp + 2 * L, L), dv = std::fmod(sv - sp + 2 * L, L);
      const double chain = norm(positions[p] - x) + norm(x - positions[n]);
      if (d > 0 && dv <= d && d <= options.max_path_ratio * chain) target = arc.point(coast, loop, sp + 0.5 * d);
    }
    if (norm(target - x) <= 1e-9 * norm(positions[n] - positions[p])) continue;
    if (allowance && allowance->restricted(v) &&
        norm(nearest_allowed(coast, allowance, v, target, hv.segment).point - target) >
            1e-9 * norm(positions[n] - positions[p]))
      continue; // the target lies on a coast this vertex may not use
    const FanQuality before = fan_quality(positions, rings, slots, active, v, x);
    for (const double step : {1.0, 0.5}) {
      // A half step stays on the contour only approximately; project it back.
      const Vec2 y =
          step == 1.0 ? target : nearest_allowed(coast, allowance, v, x + step * (target - x), hv.segment).point;
      if (occupied.taken(y, x, kCoincident * shortest)) continue;
      const FanQuality after = fan_quality(positions, rings, slots, active, v, y);
      if (acceptable(before, after, options.min_quality) &&
          (after.min_active >= options.min_quality || after.min_active >= before.min_active)) {
        occupied.move(x, y);
        positions[v] = y;
        hits.moved(v);
        ++st.smoothed;
        break;
      }
    }
  }
  return with_distances(st, positions, rings, chains, coast, options);
}

int separate_coincident_vertices(std::vector<Vec2>& positions, std::span<const Vec2> before, const OneRings& rings,
                                 const BoundaryChains& chains) {
  if (before.size() != positions.size())
    throw std::invalid_argument("separate_coincident_vertices: before and positions differ in size");
  const std::vector<int> cv = coast_vertices(rings, chains);
  std::vector<double> eps(cv.size());
  double eps_max = 0.0;
  for (std::size_t i = 0; i < cv.size(); ++i) {
    eps[i] = kCoincident * mean_incident_edge(before, rings, cv[i]);
    eps_max = std::max(eps_max, eps[i]);
  }
  const auto moved = [&](int v) { return positions[v].x != before[v].x || positions[v].y != before[v].y; };
  int returned = 0;
  std::vector<int> work, moved_index;
  for (;;) {
    // Coincident pairs with a moved vertex (a pair that did not move is left): the moved ones sorted along x (ties
    // by index), then every coast vertex looks for a moved one within eps_max in x. The search costs O(|cv|) plus
    // O(m log m) for m moved, instead of sorting every coast vertex, since the polish moves a few hundred of them.
    moved_index.clear();
    for (std::size_t i = 0; i < cv.size(); ++i)
      if (moved(cv[i])) moved_index.push_back(static_cast<int>(i));
    if (moved_index.empty()) return returned;
    const auto before_in_x = [&](int a, int b) {
      const Vec2 pa = positions[cv[a]], pb = positions[cv[b]];
      return pa.x != pb.x ? pa.x < pb.x : (pa.y != pb.y ? pa.y < pb.y : a < b);
    };
    std::sort(moved_index.begin(), moved_index.end(), before_in_x);
    work.clear();
    for (std::size_t a = 0; a < cv.size(); ++a) {
      const Vec2 pa = positions[cv[a]];
      auto it = std::partition_point(moved_index.begin(), moved_index.end(),
                                     [&](int m) { return positions[cv[m]].x < pa.x - eps_max; });
      for (; it != moved_index.end(); ++it) {
        const int b = *it;
        const Vec2 pb = positions[cv[b]];
        if (pb.x - pa.x > eps_max) break;
        if (b == static_cast<int>(a) || distance(pa, pb) > std::max(eps[a], eps[b])) continue;
        const int va = cv[a], vb = cv[b];
        const int back = moved(va) && moved(vb) ? std::max(va, vb) : (moved(vb) ? vb : (moved(va) ? va : -1));
        if (back >= 0) work.push_back(back);
      }
    }
    if (work.empty()) return returned;
    std::sort(work.begin(), work.end());
    work.erase(std::unique(work.begin(), work.end()), work.end());
    // Return the vertices; then every fan triangle of a returned vertex must be no worse than in both states.
    std::vector<Vec2> after(positions.begin(), positions.end());
    while (!work.empty()) {
      std::vector<int> next;
      for (const int v : work) {
        if (!moved(v)) continue;
        positions[v] = before[v];
        ++returned;
      }
      for (const int v : work) {
        const int first = rings.offsets[v], last = rings.offsets[v + 1];
        for (int k = first; k + 1 < last; ++k) {
          const int a = rings.ring[k], b = rings.ring[k + 1];
          const double q = mean_ratio(positions[v], positions[a], positions[b]);
          const double q_before = mean_ratio(before[v], before[a], before[b]);
          const double q_after = mean_ratio(after[v], after[a], after[b]);
          if (q >= std::min(q_before, q_after)) continue;
          for (const int w : {a, b})
            if (moved(w)) next.push_back(w);
        }
      }
      std::sort(next.begin(), next.end());
      next.erase(std::unique(next.begin(), next.end()), next.end());
      work.swap(next);
    }
  }
}

} // namespace bsgen
