#include "bsgen/adapt/masking_detail.hpp"

#include <algorithm>
#include <cstddef>

namespace bsgen::masking_detail {

bool Masker::gap_allowed(int v, const std::vector<int>& gap) const {
  for (const int g : gap)
    if (!may_unmask(g)) return false;
  if (!closure()) return true;
  for (const int g : gap) {
    const Tri& tv = (*tp.tri)[g];
    for (int k = 0; k < 3; ++k) {
      if (tv[k] != v && tv[(k + 1) % 3] != v) continue;
      const int n = tp.nbr[g][k];
      if (n < 0) continue;
      const bool other_active = active[n] || std::find(gap.begin(), gap.end(), n) != gap.end();
      if (other_active && !edge_ok(g, k)) return false;
    }
  }
  return true;
}

void Masker::manifold(MaskCounts& counts) {
  components_current = false; // it masks and unmasks on its own
  // Only a vertex with both active and masked triangles can be non-manifold, and only one whose triangles changed
  // since its last check can have become so: each pass visits those, in index order, and decides exactly as a full
  // scan would (a full scan of fans per pass costs as much as the rest of the masking).
  std::vector<std::uint8_t> dirty(tp.nv, 1);
  const auto touch = [&](const std::vector<int>& changed) {
    for (const int t : changed)
      for (const int u : (*tp.tri)[t])
        dirty[u] = 1;
  };
  for (int pass = 0;; ++pass) {
    const bool may_mask = pass < opt.manifold_passes;
    bool any = false;
    for (int v = 0; v < tp.nv; ++v) {
      if (!dirty[v]) continue;
      dirty[v] = 0;
      const auto inc = tp.tris_of(v);
      const auto n_active = std::count_if(inc.begin(), inc.end(), [&](int t) { return active[t] != 0; });
      if (n_active == 0 || n_active == static_cast<std::ptrdiff_t>(inc.size())) continue;
      const auto fans = fans_at(tp, v, active, true);
      if (fans.size() <= 1) continue;
      any = true;
      std::size_t keep = 0;
      for (std::size_t i = 1; i < fans.size(); ++i)
        if (fans[i].size() > fans[keep].size()) keep = i;
      const auto drop_fans = [&](bool check_connected) {
        std::vector<int> drop;
        bool has_locked = false;
        for (std::size_t i = 0; i < fans.size(); ++i)
          if (i != keep)
            for (int t : fans[i]) {
              drop.push_back(t);
              has_locked = has_locked || locked[t];
            }
        if (check_connected && has_locked) return false;
        for (int t : drop)
          active[t] = 0;
        if (check_connected && opt.keep_straits && !stays_connected(drop)) {
          for (int t : drop)
            active[t] = 1;
          return false;
        }
        if (!check_connected) { // masked for good: no gap may bring them back
          for (int t : drop) {
            forbidden[t] = 1;
            locked[t] = 0;
          }
          forced_total += static_cast<int>(drop.size());
        } else {
          counts.manifold_masked += static_cast<int>(drop.size());
        }
        touch(drop);
        return true;
      };
      if (may_mask && drop_fans(true)) continue;
      // Unmask the smallest masked gap at v that the closure allows: it joins two fans and never disconnects
      // anything.
      const auto gaps = fans_at(tp, v, active, false);
      std::size_t best = gaps.size();
      for (std::size_t i = 0; i < gaps.size(); ++i)
        if ((best == gaps.size() || gaps[i].size() < gaps[best].size()) && gap_allowed(v, gaps[i])) best = i;
      if (best == gaps.size()) {
        drop_fans(false);
        continue;
      }
      for (int t : gaps[best])
        active[t] = 1;
      touch(gaps[best]);
      counts.manifold_unmasked += static_cast<int>(gaps[best].size());
    }
    if (!any || pass > opt.manifold_passes + tp.nt) break;
  }
}

} // namespace bsgen::masking_detail
