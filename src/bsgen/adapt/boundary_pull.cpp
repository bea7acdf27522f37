#include "bsgen/adapt/boundary_pull.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "bsgen/adapt/occupied_points.hpp"
#include "bsgen/fields/signed_distance.hpp"
#include "bsgen/geometry/predicates.hpp"
#include "bsgen/metrics/quality.hpp"

namespace bsgen {

bool crosses_coast(const Coastline& coast, Vec2 a, Vec2 b) {
  if (coast.empty()) return false;
  const CoastGrid& g = coast.grid();
  const int ca = g.cell_of(a), cb = g.cell_of(b);
  const int i0 = std::min(ca % g.nx, cb % g.nx), i1 = std::max(ca % g.nx, cb % g.nx);
  const int j0 = std::min(ca / g.nx, cb / g.nx), j1 = std::max(ca / g.nx, cb / g.nx);
  const auto& segs = coast.segments();
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const int c = j * g.nx + i;
      for (int k = g.start[c]; k < g.start[c + 1]; ++k) {
        const CoastSegment& s = segs[g.items[k]];
        const int o1 = orient2d_sign(a, b, s.a), o2 = orient2d_sign(a, b, s.b);
        if (o1 * o2 >= 0) continue;
        if (orient2d_sign(s.a, s.b, a) * orient2d_sign(s.a, s.b, b) < 0) return true;
      }
    }
  return false;
}

BoundaryPullResult pull_boundary_to_coast(std::vector<Vec2>& xy, const OneRings& rings, std::span<const int> boundary,
                                         const Coastline& coast, const BoundaryPullOptions& options) {
  BoundaryPullResult st;
  if (coast.empty()) return st;
  // Minimum mean ratio of v's fan with v at x (an inverted triangle gives a negative value).
  const auto fan_quality = [&](int v, Vec2 x) {
    const auto f = rings.fan(v);
    double q = 1.0;
    for (std::size_t k = 0; k + 1 < f.size(); ++k)
      q = std::min(q, mean_ratio(x, xy[f[k]], xy[f[k + 1]]));
    return q;
  };
  // Two vertices pulled onto one coast point (a bay's tip, seen from two sides) would coincide.
  std::vector<int> held;
  for (const int v : boundary)
    if (v >= 0 && v < rings.n_vertices()) held.push_back(v);
  OccupiedPoints occupied(xy, held);
  const auto candidate = [&](int v) {
    return v >= 0 && v < rings.n_vertices() && rings.kind[v] == OneRings::Open && rings.fan(v).size() >= 2;
  };
  // Each vertex moves only on its own turn, so the signed nearest coast points are found for all up front, in
  // parallel (exact, so the same hits); a vertex listed twice queries again once it has moved.
  std::vector<SignedHit> hits(boundary.size());
#pragma omp parallel
  {
    int seed = -1; // the thread's previous nearest segment (speed only)
#pragma omp for schedule(dynamic, 256)
    for (std::size_t i = 0; i < boundary.size(); ++i) {
      if (!candidate(boundary[i])) continue;
      hits[i] = signed_nearest(coast, xy[boundary[i]], seed);
      seed = hits[i].hit.segment;
    }
  }
  std::vector<std::uint8_t> has_moved(xy.size(), 0);
  for (std::size_t i = 0; i < boundary.size(); ++i) {
    const int v = boundary[i];
    if (!candidate(v)) continue;
    const auto f = rings.fan(v);
    const Vec2 x = xy[v];
    const SignedHit sh = has_moved[v] ? signed_nearest(coast, x, hits[i].hit.segment) : hits[i];
    if (!(sh.sdf > 0.0) || !std::isfinite(sh.sdf)) continue;
    ++st.candidates;
    st.before_m += sh.sdf;
    const double q0 = fan_quality(v, x);
    const double floor = std::min(options.min_quality, q0);
    const Vec2 p = sh.hit.point;
    double moved = 0.0;
    const Vec2 d = p - x;
    const double eps = kCoincident * min_incident_edge(xy, rings, v);
    for (const double t : {1.0, 0.75, 0.5, 0.25}) {
      const Vec2 y = t == 1.0 ? p : x + t * d;
      if (occupied.taken(y, x, eps)) continue;
      // The water ahead (direction d) must lie inside the fan's sector: else the vertex is heading for another part
      // of the grid's coast (across a spit or a hole narrower than the margin) and its fan would overlap that part.
      const Vec2 a = xy[f.front()] - y, b = xy[f.back()] - y;
      const bool convex = cross(a, b) >= 0.0; // sector from a CCW to b is less than π
      const bool after_a = cross(a, d) > 0.0, before_b = cross(d, b) > 0.0;
      if (convex ? !(after_a && before_b) : !(after_a || before_b)) continue;
      const double q = fan_quality(v, y);
      if (!(q > 0.0) || q < floor) continue;
      // The open fan's first and last neighbours are v's boundary neighbours.
      if (crosses_coast(coast, xy[f.front()], y) || crosses_coast(coast, y, xy[f.back()])) continue;
      occupied.move(x, y);
      xy[v] = y;
      has_moved[v] = 1;
      moved = t;
      break;
    }
    if (moved > 0.0) {
      ++st.pulled;
      st.reached += moved == 1.0;
    }
    st.after_m += (1.0 - moved) * sh.sdf;
  }
  return st;
}

} // namespace bsgen
