#pragma once
// The DMO vertex metrics of the grid adaptation (dmo/dmo_metrics.hpp has the generic ones): over the active part of a
// fan (the masked triangles only kept from inverting), with the density term for sliding along the coast, towards the
// coast for pulling the grid boundary off the land, and off the land for released coast vertices.

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>

#include "bsgen/dmo/dmo.hpp"
#include "bsgen/fields/coastline.hpp"
#include "bsgen/fields/signed_distance.hpp"

namespace bsgen {

/// DMO vertex metric for vertices with masked triangles in their fan: the minimum signed mean ratio over the ACTIVE
/// fan triangles, masked ones only counting when inverted or degenerate (then their mean ratio, ≤ 0). Used to slide
/// boundary vertices along the contour (with a projection onto it) and never tangles the masked part.
struct ActiveFanMeanRatio {
  const int* ring_base = nullptr;            ///< rings.ring.data()
  const std::uint8_t* slot_active = nullptr; ///< per ring entry: 1 if that fan slot's triangle is active

  template <class T>
  BSGEN_DMO_INLINE void operator()(const dmo::FanView<T>& fan, const T* cx, const T* cy, int m, T* q) const {
    const std::size_t base = static_cast<std::size_t>(fan.ring - ring_base);
    for (int c = 0; c < m; ++c) {
      T acc = T(1);
      for (int t = 0; t + 1 < fan.n; ++t) {
        const T ax = fan.x[t], ay = fan.y[t], bx = fan.x[t + 1], by = fan.y[t + 1];
        const T dax = ax - cx[c], day = ay - cy[c], dbx = bx - cx[c], dby = by - cy[c];
        const T a2 = dax * dby - day * dbx;
        const T s =
            std::max(dax * dax + day * day + dbx * dbx + dby * dby + (bx - ax) * (bx - ax) + (by - ay) * (by - ay),
                     std::numeric_limits<T>::min());
        const T mr = a2 / s * T(3.4641016151377545870548926830117447);
        if (slot_active[base + t] || mr <= T(0)) acc = std::min(acc, mr);
      }
      q[c] = acc;
    }
  }
};

/// ActiveFanMeanRatio with the density term of §4.1 on top (for sliding boundary vertices along the contour): where
/// the active minimum mean ratio exceeds q̂, q = q̂ + 1/(r_max − r_min + 1) over the relative lengths r_k =
/// |x − v_k| / ((h(v) + h(v_k))/2) of the spokes to the neighbours of active fan triangles. Mapping squeezes pairs of
/// boundary vertices together at capes (short edges with a fine mean ratio but a tiny CFL quotient); this spreads
/// them along the coast by the size function. h(v) is taken at the current position (as DensityMeanRatio).
template <class SizeFn> struct ActiveFanDensity {
  ActiveFanMeanRatio active;
  SizeFn h;
  double q_hat = 0.3;

  /// scratch[i] = 1 / h̄_i in local units for the spokes of active fan triangles, 0 for the others.
  template <class T> BSGEN_DMO_INLINE void prepare(const dmo::FanView<T>& fan) const {
    const std::size_t base = static_cast<std::size_t>(fan.ring - active.ring_base);
    const double h0 = h(fan.origin);
    for (int i = 0; i < fan.spokes(); ++i) {
      // Spoke i borders fan triangles i−1 and i (cyclically for a closed fan).
      const int before = i > 0 ? i - 1 : (fan.closed ? fan.n - 2 : -1);
      const bool used =
          (i < fan.n - 1 && active.slot_active[base + i]) || (before >= 0 && active.slot_active[base + before]);
      fan.scratch[i] = used ? T(2.0 * fan.scale / (h0 + h(fan.points[fan.ring[i]]))) : T(0);
    }
  }

  template <class T>
  BSGEN_DMO_INLINE void operator()(const dmo::FanView<T>& fan, const T* cx, const T* cy, int m, T* q) const {
    active(fan, cx, cy, m, q);
    const int spokes = fan.spokes();
    if (!fan.prepared) prepare(fan);
    const T* w = fan.scratch;
    const T qh = T(q_hat);
    for (int c = 0; c < m; ++c) {
      if (!(q[c] > qh)) continue;
      T rmin = std::numeric_limits<T>::max(), rmax = T(0);
      for (int i = 0; i < spokes; ++i) {
        if (w[i] == T(0)) continue;
        const T dx = fan.x[i] - cx[c], dy = fan.y[i] - cy[c];
        const T r = std::sqrt(dx * dx + dy * dy) * w[i];
        rmin = std::min(rmin, r);
        rmax = std::max(rmax, r);
      }
      q[c] = rmax > T(0) ? qh + T(1) / (rmax - rmin + T(1)) : q[c];
    }
  }
};

/// The authors' SdfConstrainedMeanRatio: the fan's mean ratio where the candidate is not inside the water and not
/// farther from the coast than the vertex was at the start of the sweep; −∞ elsewhere. The coast is queried only for
/// the best candidates, from the top down until one is admissible (DMO keeps only the maximum), and not for those
/// that an earlier query already shows to be too far.
struct TowardsCoast {
  const Coastline* coast = nullptr;
  const double* start_distance = nullptr; ///< per vertex, refreshed before each sweep
  const int* start_segment = nullptr;     ///< per vertex: its nearest segment then (seeds the candidates' queries)
  /// Per vertex, refreshed before each sweep: how far onto land a vertex whose fan is below q_hat may go (its mean
  /// spoke length). A block squeezed into a channel narrower than itself (a canal, a lagoon inlet: the coarse mesh
  /// keeps such channels as one row of sliver quads) can only become shapely by spreading over land, which masking
  /// then cuts away; without this its triangles keep the channel's aspect ratio (Mediterranean N_B = 2000: q 0.13).
  const double* land_allowance = nullptr;
  double q_hat = 0.0;

  /// Whether x, whose nearest contour point `hit` is no farther than d0, is not inside the water. When that point is
  /// inside a segment, the side of that segment decides exactly; at a contour vertex the exact crossing test does.
  bool not_in_water(Vec2 x, const NearestHit& hit) const {
    if (hit.distance == 0.0) return true;
    if (hit.t > 0.0 && hit.t < 1.0) {
      const CoastSegment& sg = coast->segments()[hit.segment];
      return orient2d(sg.a, sg.b, x) <= 0.0;
    }
    return domain_side(*coast, x) != DomainSide::Inside;
  }

  template <class T>
  BSGEN_DMO_INLINE void operator()(const dmo::FanView<T>& fan, const T* cx, const T* cy, int m, T* q) const {
    dmo::fan_min_mean_ratio(fan, cx, cy, m, q);
    const T zero[1] = {T(0)};
    T q0[1];
    dmo::fan_min_mean_ratio(fan, zero, zero, 1, q0);
    const double d0 = q0[0] < T(q_hat) && land_allowance
                          ? std::max(start_distance[fan.vertex], land_allowance[fan.vertex])
                          : start_distance[fan.vertex];
    const int seed = start_segment ? start_segment[fan.vertex] : -1;
    // DMO takes the first maximum; check candidates from the best down (equal values by index, as that maximum)
    // until one is admissible; the rejected ones get −∞. The others keep their (unchecked) value but cannot win.
    // Sorted once: the former rescan of all candidates per rejection cost as much as the coast queries.
    int order[dmo::kMaxCandidates];
    int k = 0;
    for (int c = 0; c < m; ++c)
      if (q[c] > q0[0]) order[k++] = c;
    std::sort(order, order + k, [q](int a, int b) { return q[a] > q[b] || (q[a] == q[b] && a < b); });
    // Nearly all rejections are for the distance (the best shapes lie away from the coast). The distance to the coast
    // is 1-Lipschitz, so a candidate closer than D − d0 to a queried one at distance D > d0 is farther than d0 too:
    // rejected without a query, the same decision
    // (`slack` keeps it clear of rounding).
    struct Far {
      Vec2 x;
      double reach;
    };
    std::array<Far, 16> far;
    int n_far = 0;
    for (int i = 0; i < k; ++i) {
      const int c = order[i];
      const Vec2 x = fan.absolute(double(cx[c]), double(cy[c]));
      bool known_far = false;
      for (int j = 0; j < n_far && !known_far; ++j)
        known_far = distance(x, far[j].x) < far[j].reach;
      if (!known_far) {
        const NearestHit hit = coast->nearest(x, seed);
        if (!(hit.distance > d0)) {
          if (not_in_water(x, hit)) return;
        } else if (n_far < static_cast<int>(far.size())) {
          const double slack = 1e-12 * (std::fabs(x.x) + std::fabs(x.y) + hit.distance);
          far[n_far++] = {x, hit.distance - d0 - slack};
        }
      }
      q[c] = -std::numeric_limits<T>::infinity();
    }
  }
};

/// `inner`, with two limits on where a released vertex may go: for vertices flagged in `constrained` only candidates
/// not outside the water domain (released coast vertices may move into the water, not onto land, where their
/// triangles would lose their water; flag only vertices whose current position is not outside, so that staying put
/// remains admissible), and, where `reach` is given, only candidates within reach[v] of the coastline (a release
/// leaves the coast by a fraction of an element: on a coarse grid a fan's probes reach tens of kilometres, and a
/// released vertex that followed them made slivers and triangles over islands). Give reach[v] at least the vertex's
/// present distance, so that staying put remains admissible.
template <class M> struct OffLand {
  M inner;
  const Coastline* coast = nullptr;
  const std::uint8_t* constrained = nullptr;
  const double* reach = nullptr;

  template <class T>
  BSGEN_DMO_INLINE void operator()(const dmo::FanView<T>& fan, const T* cx, const T* cy, int m, T* q) const {
    inner(fan, cx, cy, m, q);
    const bool in_water = constrained && constrained[fan.vertex];
    if (!in_water && !reach) return;
    int seed = -1;
    for (int c = 0; c < m; ++c) {
      if (!(q[c] > -std::numeric_limits<T>::infinity())) continue;
      const Vec2 p = fan.absolute(double(cx[c]), double(cy[c]));
      if (in_water && domain_side(*coast, p) == DomainSide::Outside) {
        q[c] = -std::numeric_limits<T>::infinity();
        continue;
      }
      if (reach) {
        const NearestHit hit = coast->nearest(p, seed);
        seed = hit.segment;
        if (hit.distance > reach[fan.vertex]) q[c] = -std::numeric_limits<T>::infinity();
      }
    }
  }
};

} // namespace bsgen
