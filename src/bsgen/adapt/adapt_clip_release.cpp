// adapt_grid's clip and release steps (adaptation.hpp, step 6): sliver ears masked, then the boundary vertices of
// the triangles still below the release floor freed from the coast.
#include "bsgen/adapt/adaptation.hpp"

#include <algorithm>

#include "bsgen/adapt/sliver_clipping.hpp"
#include "bsgen/fields/signed_distance.hpp"

namespace bsgen::adapt_detail {

void Adaptation::clip() {
  if (!options.masks || coast.empty() || !(options.clip.quality > 0.0) || res.mask.active.empty()) return;
  step("clip", [&] {
    const int clipped = clip_sliver_ears(xy, tris, rings, slots, res.active, options.clip.quality);
    if (clipped > 0) {
      res.mask.counts.slivers_clipped = clipped;
      record_masked(clipped);
    }
  });
}

void Adaptation::release() {
  if (release_below() > 0.0 && !coast.empty() && !chains.vertices.empty()) step("release", [&] { run_release(); });
}

void Adaptation::run_release() {
  std::vector<std::uint8_t> mark(nv, 0);
  refresh_slot_active(); // clipping may have masked ears
  // A poor triangle's coast vertices; for one without any (its vertices are inside, hemmed in by fans that
  // reach the coast, as in a river delta), also its own vertices and the coast vertices of
  // their rings, since the polish could not lift it with the coast held.
  for (std::size_t t = 0; t < tris.size(); ++t) {
    if (!active_below(t, release_below())) continue;
    const auto& tr = tris[t];
    if (on_chain[tr[0]] || on_chain[tr[1]] || on_chain[tr[2]]) {
      for (const int v : tr)
        mark[v] = mark[v] || on_chain[v];
      continue;
    }
    for (const int v : tr) {
      mark[v] = mark[v] || rings.kind[v] == OneRings::Closed;
      for (const int w : rings.fan(v))
        mark[w] = mark[w] || on_chain[w];
    }
  }
  std::vector<int> free;
  for (int v = 0; v < nv; ++v)
    if (mark[v]) free.push_back(v);
  rep.released_vertices += static_cast<int>(free.size());
  if (free.empty()) return;
  const ActiveFanMeanRatio fan_metric{rings.ring.data(), slot_active.data()};
  const std::vector<Vec2> before = xy;
  // At most release.reach local element sizes from the coast, or as far as the vertex is now.
  std::vector<double> reach(nv, 0.0);
  for (const int v : free)
    reach[v] = std::max(coast.nearest(xy[v]).distance, options.release.reach * size.value(xy[v]));
  std::vector<std::uint8_t> stay;
  if (water && options.masks) {
    // Only vertices in the water or on the coast now: a vertex still on land keeps its position admissible.
    stay.assign(nv, 0);
    for (const int v : free)
      stay[v] = on_chain[v] && domain_side(coast, xy[v]) != DomainSide::Outside;
  }
  const OffLand<ActiveFanMeanRatio> metric{fan_metric, &coast, stay.empty() ? nullptr : stay.data(), reach.data()};
  DmoSolver(rings, free).optimize(std::span<Vec2>(xy), metric, options.release.dmo);
  rep.fold_returned += fold_guard.revert(xy, before);
}

} // namespace bsgen::adapt_detail
