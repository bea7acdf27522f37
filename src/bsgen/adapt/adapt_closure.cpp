// adapt_grid's closure step (adaptation.hpp, step 7): the local closure checked again at the fitted positions, a few
// rounds of masking what fitting moved onto land or across a barrier and fitting the boundary that this uncovers.
#include "bsgen/adapt/adaptation.hpp"

#include <algorithm>

#include "bsgen/adapt/closure_repair.hpp"
#include "bsgen/mesh/topology.hpp"

namespace bsgen::adapt_detail {

struct Adaptation::ClosureCheck {
  std::vector<std::array<int, 3>> nbrs; ///< triangle_neighbours of the grid
  /// Per triangle: looked at by this check; needs the exact water hint; the hint of what is known.
  std::vector<std::uint8_t> check, need_hint;
  std::vector<WaterHint> hint;
  std::vector<Vec2> last; ///< the positions at the last check (at masking before the first)
  ClosureRepairOptions copt;
  std::vector<int> masked_last; ///< what the last check masked
};

void Adaptation::closure() {
  if (!options.masks || !water || res.mask.pieces.piece_start.empty() || options.closure.rounds <= 0) return;
  step("closure", [&] {
    // Round 1 looks at the active triangles that moved since masking, later rounds at those the last round's
    // fitting moved and the neighbours of what it masked. A triangle that was all water at masking with a margin
    // larger than its vertices' moves still is; the others get the exact hint (water_hints).
    ClosureCheck c;
    c.nbrs = triangle_neighbours(nv, tris);
    c.check.assign(tris.size(), 0);
    c.need_hint.assign(tris.size(), 0);
    c.hint.assign(tris.size(), WaterHint::AllLand);
    c.last = xy_at_mask;
    c.copt.closure_distance = options.mask.closure_distance;
    c.copt.land_fraction = options.closure.land_fraction;
    for (int r = 0; r < options.closure.rounds; ++r) {
      WaterPieces now;
      const ClosureRepairResult cs = check_closure(c, now);
      if (cs.masked() == 0) break;
      ++rep.closure_rounds;
      fit_joined_boundary(c, now);
    }
    if (rep.closure_rounds > 0) {
      if (release_below() > 0.0 && !chains.vertices.empty()) run_release();
      // The release and the last round's fitting and polish are checked once more; what they moved onto land or
      // across a barrier is masked, its new boundary left where it is (no fitting follows).
      WaterPieces now;
      if (check_closure(c, now).masked() > 0) ++rep.closure_rounds;
      refresh_slot_active();
    }
    int masked_now = 0;
    for (std::size_t t = 0; t < tris.size(); ++t)
      masked_now += res.mask.active[t] && !res.active[t];
    if (masked_now > 0) {
      res.mask.counts.closure_repaired += masked_now;
      record_masked(masked_now);
    }
  });
}

ClosureRepairResult Adaptation::check_closure(ClosureCheck& c, WaterPieces& now) {
  const int nt = static_cast<int>(tris.size());
  std::vector<double> moved(nv), since_mask(nv);
#pragma omp parallel for schedule(static)
  for (int v = 0; v < nv; ++v) {
    moved[v] = distance(xy[v], c.last[v]);
    since_mask[v] = distance(xy[v], xy_at_mask[v]);
  }
#pragma omp parallel for schedule(static)
  for (int t = 0; t < nt; ++t) {
    c.need_hint[t] = 0;
    c.check[t] = res.active[t] && std::max({moved[tris[t][0]], moved[tris[t][1]], moved[tris[t][2]]}) > 0.0;
  }
  for (const int t : c.masked_last)
    for (const int n : c.nbrs[t])
      if (n >= 0 && res.active[n]) c.check[n] = 1;
#pragma omp parallel for schedule(static)
  for (int t = 0; t < nt; ++t) {
    bool look = res.active[t] && c.check[t];
    for (const int n : c.nbrs[t])
      look = look || (n >= 0 && c.check[n] && res.active[t]);
    if (!look) continue;
    const double m = std::max({since_mask[tris[t][0]], since_mask[tris[t][1]], since_mask[tris[t][2]]});
    if (res.mask.water_margin[t] >= 0.0 && m < res.mask.water_margin[t])
      c.hint[t] = WaterHint::AllWater;
    else
      c.need_hint[t] = 1;
  }
  {
    const std::vector<WaterHint> exact = water_hints(xy, tris, coast, c.need_hint, c.nbrs);
#pragma omp parallel for schedule(static)
    for (int t = 0; t < nt; ++t)
      if (c.need_hint[t]) c.hint[t] = exact[t];
  }
  const ClosureRepairResult cs =
      repair_closure(xy, tris, c.nbrs, res.active, *water, c.hint, c.check, c.copt, &now, &c.masked_last);
  rep.closure.bridges += cs.bridges;
  rep.closure.conflicts += cs.conflicts;
  rep.closure.land += cs.land;
  rep.closure.kept_land = cs.kept_land;
  rep.closure.manifold += cs.manifold;
  c.last = xy;
  return cs;
}

void Adaptation::fit_joined_boundary(const ClosureCheck& c, const WaterPieces& now) {
  // The new active boundary onto the coast of its own water: the vertices that joined it are fitted.
  refresh_slot_active();
  chains = trace_active_boundary(nv, tris, res.active, c.nbrs);
  BoundaryChains joined;
  for (const int v : chains.vertices)
    if (!on_chain[v]) joined.vertices.push_back(v);
  std::fill(on_chain.begin(), on_chain.end(), 0);
  for (const int v : chains.vertices)
    on_chain[v] = 1;
  if (joined.vertices.empty()) return;
  const std::vector<double> reach = fit_reach(joined.vertices);
  allowance = coast_allowance(xy, tris, res.active, joined.vertices, reach, now, *water, edge_segment,
                              allowed ? &allowance : nullptr);
  allowed = &allowance;
  const std::vector<Vec2> before = xy;
  map_boundary_to_contour(xy, rings, slots, res.active, chains, coast, options.fit.mapping, allowed, joined.vertices);
  rep.fold_returned += fold_guard.revert(xy, before);
  if (options.polish.quality > 0.0 && options.polish.rounds > 0) {
    // Around the vertices just fitted: the triangles of their 2-rings.
    std::vector<std::uint8_t> near(nv, 0), region(tris.size(), 0);
    for (const int v : joined.vertices) {
      near[v] = 1;
      for (const int w : rings.fan(v))
        near[w] = 1;
    }
    for (std::size_t t = 0; t < tris.size(); ++t)
      region[t] = near[tris[t][0]] || near[tris[t][1]] || near[tris[t][2]];
    run_polish(&region);
  }
}

} // namespace bsgen::adapt_detail
