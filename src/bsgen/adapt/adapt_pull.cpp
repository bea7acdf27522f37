// adapt_grid's pull step (adaptation.hpp, step 1): the grid boundary towards the coast from outside.
#include "bsgen/adapt/adaptation.hpp"

#include <optional>

#include "bsgen/adapt/boundary_pull.hpp"
#include "bsgen/adapt/ring_band.hpp"

namespace bsgen::adapt_detail {

void Adaptation::pull_to_coast() {
  step("boundary", [&] {
    if (outer.empty() || coast.empty()) return;
    if (options.masks && options.pull.rounds > 0) {
      std::optional<DmoSolver> band; // with rings = −1 the band is the whole interior: its solver as it is
      const DmoSolver& pull_relax_solver =
          options.pull.relax_rings < 0
              ? *interior_solver
              : band.emplace(rings, ring_band(rings, outer, interior, options.pull.relax_rings));
      for (int r = 0; r < options.pull.rounds; ++r) {
        const std::vector<Vec2> before = xy;
        const BoundaryPullResult ps = pull_boundary_to_coast(xy, rings, outer, coast, options.pull.pull);
        rep.fold_returned += fold_guard.revert(xy, before);
        if (r == 0) {
          rep.pull.candidates = ps.candidates;
          rep.pull.before_m = ps.before_m;
        }
        rep.pull.pulled += ps.pulled;
        rep.pull.reached += ps.reached;
        rep.pull.after_m = ps.after_m; // vertices that reached the coast earlier are no longer candidates
        if (progress) progress->update(0.5 * (r + 1) / options.pull.rounds);
        if (ps.pulled == 0) break;
        pull_relax_solver.optimize(std::span<Vec2>(xy), density_in, options.pull.relax);
      }
    }
    const DmoSolver outer_solver(rings, outer);
    std::vector<double> d0(nv, 0.0), allowance(nv, 0.0);
    std::vector<int> seg0(nv, -1);
    DmoParams one = options.pull.boundary;
    one.max_iterations = 1;
    const TowardsCoast metric{&coast, d0.data(), seg0.data(), options.masks ? allowance.data() : nullptr,
                              options.density.q_hat};
    for (int it = 0; it < options.pull.boundary.max_iterations; ++it) {
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < outer.size(); ++i) {
        const int v = outer[i];
        const NearestHit hit = coast.nearest(xy[v], seg0[v]);
        d0[v] = hit.distance;
        seg0[v] = hit.segment;
        double sum = 0.0;
        const auto fan = rings.fan(v);
        for (const int w : fan)
          sum += distance(xy[v], xy[w]);
        allowance[v] = fan.empty() ? 0.0 : sum / static_cast<double>(fan.size());
      }
      const std::vector<Vec2> before = xy;
      const DmoResult st = outer_solver.optimize(std::span<Vec2>(xy), metric, one);
      rep.fold_returned += fold_guard.revert(xy, before);
      rep.boundary_before_mask.iterations += 1;
      rep.boundary_before_mask.updates += st.updates;
      rep.boundary_before_mask.moves += st.moves;
      if (progress) progress->update(0.5 + 0.5 * (it + 1) / options.pull.boundary.max_iterations);
      if (st.moves == 0) break;
    }
    // The mean ratio is improved per vertex; a wiggle sweep of the interior keeps both sides consistent.
    interior_solver->optimize(std::span<Vec2>(xy), dmo::MeanRatio{}, options.density.wiggle);
  });
}

} // namespace bsgen::adapt_detail
