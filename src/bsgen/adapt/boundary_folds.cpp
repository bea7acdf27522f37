#include "bsgen/adapt/boundary_folds.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "bsgen/geometry/box_grid.hpp"
#include "bsgen/geometry/predicates.hpp"
#include "bsgen/metrics/quality.hpp"

namespace bsgen {
namespace {

/// Closed segments pq and rs meet (exact signs; shared endpoints are excluded by the caller).
bool segments_meet_exact(Vec2 p, Vec2 q, Vec2 r, Vec2 s) {
  const int o1 = orient2d_sign(p, q, r), o2 = orient2d_sign(p, q, s);
  const int o3 = orient2d_sign(r, s, p), o4 = orient2d_sign(r, s, q);
  if (o1 == 0 && o2 == 0) { // collinear: overlapping projections
    const Vec2 d = q - p;
    const double a = dot(r - p, d), b = dot(s - p, d), l = dot(d, d);
    return std::max(a, b) >= 0.0 && std::min(a, b) <= l;
  }
  return o1 * o2 <= 0 && o3 * o4 <= 0;
}

/// The fan of an open vertex, its spokes in counter-clockwise order, turns through 2π or more: the spoke directions,
/// each step positive and below π, pass the first spoke's direction again (exact signs). False when a step is not
/// positive (another test handles inverted triangles).
bool fan_wraps(const std::vector<Vec2>& pos, int v, std::span<const int> fan) {
  if (fan.size() < 3) return false;
  const Vec2 o = pos[v], d0 = pos[fan[0]];
  int prev = 0;
  for (std::size_t k = 1; k < fan.size(); ++k) {
    if (orient2d_sign(o, pos[fan[k - 1]], pos[fan[k]]) <= 0) return false;
    const int now = orient2d_sign(o, d0, pos[fan[k]]);
    if (prev < 0 && now >= 0) return true;
    if (now != 0 || dot(pos[fan[k]] - o, d0 - o) > 0.0) prev = now;
  }
  return false;
}

} // namespace

BoundaryFoldGuard::BoundaryFoldGuard(const OneRings& rings) : rings_(&rings) {
  const int nv = rings.n_vertices();
  for (int v = 0; v < nv; ++v) {
    if (rings.kind[v] != OneRings::Open) continue;
    const auto fan = rings.fan(v);
    if (fan.empty()) continue;
    open_.push_back(v);
    for (const int w : {fan.front(), fan.back()})
      edges_.push_back({std::min(v, w), std::max(v, w)});
  }
  std::sort(edges_.begin(), edges_.end());
  edges_.erase(std::unique(edges_.begin(), edges_.end()), edges_.end());
}

int BoundaryFoldGuard::revert(std::vector<Vec2>& pos, std::span<const Vec2> before) const {
  const OneRings& rings = *rings_;
  const auto moved = [&](int v) { return pos[v].x != before[v].x || pos[v].y != before[v].y; };
  int returned = 0;
  std::vector<int> back;
  std::vector<Box2> boxes;
  std::vector<Vec2> after; // the positions given, kept at the first return
  for (;;) {
    back.clear();
    // Open fans that now turn through 2π, then the boundary edges with a moved end against the boundary edges near
    // them; in parallel, each thread's finds appended in turn (`back` is sorted below, so the order does not matter).
    bool edge_moved = false;
    const int n_open = static_cast<int>(open_.size());
#pragma omp parallel
    {
      std::vector<int> mine;
#pragma omp for schedule(dynamic, 1024) reduction(|| : edge_moved)
      for (int i = 0; i < n_open; ++i) {
        const int v = open_[i];
        const auto fan = rings.fan(v);
        bool touched = moved(v);
        edge_moved = edge_moved || touched;
        for (const int w : fan)
          touched = touched || moved(w);
        if (!touched || !fan_wraps(pos, v, fan)) continue;
        if (moved(v)) mine.push_back(v);
        for (const int w : fan)
          if (moved(w)) mine.push_back(w);
      }
#pragma omp critical
      back.insert(back.end(), mine.begin(), mine.end());
    }
    if (edge_moved) {
      const int ne = static_cast<int>(edges_.size());
      boxes.resize(edges_.size());
#pragma omp parallel for schedule(static)
      for (int e = 0; e < ne; ++e)
        boxes[e] = segment_box(pos[edges_[e][0]], pos[edges_[e][1]]);
      const BoxGrid grid(boxes, 2.0 * mean_box_extent(boxes), 4 * edges_.size() + 16);
#pragma omp parallel
      {
        std::vector<int> mine, cand;
#pragma omp for schedule(dynamic, 1024)
        for (int e = 0; e < ne; ++e) {
          const int a = edges_[e][0], b = edges_[e][1];
          if (!moved(a) && !moved(b)) continue;
          grid.query(boxes[e], cand);
          for (const int f : cand) {
            const int c = edges_[f][0], d = edges_[f][1];
            if (f == e || c == a || c == b || d == a || d == b) continue;
            if (!boxes_meet(boxes[e], boxes[f]) || !segments_meet_exact(pos[a], pos[b], pos[c], pos[d])) continue;
            for (const int u : {a, b, c, d})
              if (moved(u)) mine.push_back(u);
          }
        }
#pragma omp critical
        back.insert(back.end(), mine.begin(), mine.end());
      }
    }
    if (back.empty()) return returned;
    std::sort(back.begin(), back.end());
    back.erase(std::unique(back.begin(), back.end()), back.end());
    // Return them, and every moved vertex of a triangle the return leaves non-positive or spoilt: with a tenth of the
    // mean ratio it has at both the old and the new positions (a vertex returned beside a neighbour that stays moved
    // can leave a sliver that neither state has).
    if (after.empty()) after.assign(pos.begin(), pos.end());
    while (!back.empty()) {
      for (const int v : back)
        if (moved(v)) {
          pos[v] = before[v];
          ++returned;
        }
      std::vector<int> next;
      for (const int v : back) {
        const auto fan = rings.fan(v);
        for (std::size_t k = 0; k + 1 < fan.size(); ++k) {
          const int a = fan[k], b = fan[k + 1];
          if (!moved(a) && !moved(b)) continue;
          const bool spoilt =
              orient2d_sign(pos[v], pos[a], pos[b]) <= 0 ||
              mean_ratio(pos[v], pos[a], pos[b]) <
                  0.1 * std::min(mean_ratio(before[v], before[a], before[b]), mean_ratio(after[v], after[a], after[b]));
          if (spoilt)
            for (const int w : {a, b})
              if (moved(w)) next.push_back(w);
        }
      }
      std::sort(next.begin(), next.end());
      next.erase(std::unique(next.begin(), next.end()), next.end());
      back.swap(next);
    }
  }
}

int revert_boundary_folds(std::vector<Vec2>& positions, std::span<const Vec2> before, const OneRings& rings) {
  return BoundaryFoldGuard(rings).revert(positions, before);
}

} // namespace bsgen
