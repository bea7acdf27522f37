// adapt_grid's density steps (adaptation.hpp): the interior by density before masking (step 1), the active interior
// again after fitting, and the vertices with only masked triangles by mean ratio (step 4).
#include "bsgen/adapt/adaptation.hpp"
#include "bsgen/adapt/coarse_level_start.hpp"

namespace bsgen::adapt_detail {

void Adaptation::density_pass() {
  for (int v = 0; v < nv; ++v)
    (rings.kind[v] == OneRings::Closed ? interior : outer).push_back(v);
  interior_solver.emplace(rings, interior);
  step("density", [&] {
    rep.density_coarse =
        start_from_coarse_levels(grid, rings, options.density.coarse_levels, options.density.coarse, density_in);
    if (progress) progress->update(0.3);
    ProgressRange part(progress, 0.3, 1.0);
    DmoParams params = options.density.first;
    params.progress = part.get();
    rep.density_before_mask = interior_solver->optimize(std::span<Vec2>(xy), density_in, params);
  });
}

void Adaptation::density_final() {
  step("density_final", [&] {
    ProgressRange part(progress, 0.0, 0.8);
    DmoParams params = options.density.final_pass;
    params.progress = part.get();
    rep.density_final = active_solver->optimize(std::span<Vec2>(xy), density, params);
    active_solver->optimize(std::span<Vec2>(xy), dmo::MeanRatio{}, options.density.wiggle);
  });
}

void Adaptation::masked_part() {
  if (masked_only.empty()) return;
  step("masked", [&] {
    const DmoSolver masked_solver(rings, masked_only);
    rep.masked = masked_solver.optimize(std::span<Vec2>(xy), dmo::MeanRatio{}, options.density.masked);
  });
}

} // namespace bsgen::adapt_detail
