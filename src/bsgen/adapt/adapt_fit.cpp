// adapt_grid's fitting steps (adaptation.hpp, step 3): the active boundary's chains and vertex sets, then the rounds
// of mapping, smoothing and relaxing.
#include "bsgen/adapt/adaptation.hpp"

#include <algorithm>
#include <optional>

#include "bsgen/adapt/ring_band.hpp"

namespace bsgen::adapt_detail {
namespace {

/// Sums the counts of one fitting pass into `total`; the figures of the boundary as it is now replace the old ones.
void accumulate_fit_stats(BoundaryFitResult& total, const BoundaryFitResult& s) {
  total.mapped += s.mapped;
  total.partial += s.partial;
  total.rejected += s.rejected;
  total.smoothed += s.smoothed;
  total.boundary_vertices = s.boundary_vertices;
  total.on_contour = s.on_contour;
  total.max_distance = s.max_distance;
  total.max_relative = s.max_relative;
}

} // namespace

void Adaptation::prepare_fitting() {
  chains = trace_active_boundary(nv, tris, res.active);
  if (water) xy_at_mask = xy;
  slot_active.assign(rings.ring.size(), 0);
  refresh_slot_active();
  on_chain.assign(nv, 0);
  for (const int v : chains.vertices)
    on_chain[v] = 1;
  for (int v = 0; v < nv; ++v) {
    if (rings.kind[v] != OneRings::Closed || on_chain[v]) continue;
    bool any = false, all = true;
    for (int k = rings.offsets[v]; k + 1 < rings.offsets[v + 1]; ++k) {
      any = any || slot_active[k];
      all = all && slot_active[k];
    }
    if (all)
      active_interior.push_back(v);
    else if (!any)
      masked_only.push_back(v);
  }
  contour_seed.assign(nv, -1);
  // The coast each active-boundary vertex may be fitted to: that of the water its active triangles hold.
  if (water && !res.mask.pieces.piece_start.empty()) edge_segment = coast_segments_of_edges(*water, coast);
  if (water && !res.mask.pieces.piece_start.empty() && !chains.vertices.empty()) {
    const std::vector<double> reach = fit_reach(chains.vertices);
    allowance = coast_allowance(xy, tris, res.active, chains.vertices, reach, res.mask.pieces, *water, edge_segment);
    allowed = &allowance;
  }
  active_solver.emplace(rings, active_interior);
  relax = options.density.wiggle;
  relax.max_iterations = options.fit.relax_iterations;
}

void Adaptation::fit() {
  if (coast.empty() || chains.vertices.empty()) return;
  step("fit", [&] {
    BoundaryFitOptions fit = options.fit.mapping;
    if (!options.masks) fit.min_quality = std::min(fit.min_quality, options.fit.unmasked_min_quality);
    const int rounds = options.masks ? options.fit.rounds : options.fit.max_rounds;
    std::optional<DmoSolver> band; // with rings = −1 the band is the whole active interior: its solver as it is
    const DmoSolver& fit_relax_solver =
        options.fit.relax_rings < 0
            ? *active_solver
            : band.emplace(rings, ring_band(rings, chains.vertices, active_interior, options.fit.relax_rings));
    for (int r = 0; r < rounds; ++r) {
      std::vector<Vec2> before = xy;
      const BoundaryFitResult m = map_boundary_to_contour(xy, rings, slots, res.active, chains, coast, fit, allowed);
      rep.fold_returned += fold_guard.revert(xy, before);
      accumulate_fit_stats(rep.fit, m);
      before = xy;
      accumulate_fit_stats(rep.fit,
                           smooth_boundary_on_contour(xy, rings, slots, res.active, chains, coast, fit, allowed));
      rep.fold_returned += fold_guard.revert(xy, before);
      if (relax.max_iterations > 0) fit_relax_solver.optimize(std::span<Vec2>(xy), dmo::MeanRatio{}, relax);
      if (progress) progress->update(double(r + 1) / rounds);
      if (r + 1 >= options.fit.rounds && (m.on_contour == m.boundary_vertices || m.mapped + m.partial == 0)) break;
    }
  });
}

} // namespace bsgen::adapt_detail
