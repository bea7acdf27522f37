// adapt_grid's slide step (adaptation.hpp, step 3): the chain vertices along the coast by DMO.
#include "bsgen/adapt/adaptation.hpp"

namespace bsgen::adapt_detail {

void Adaptation::slide() {
  if (coast.empty() || chains.vertices.empty()) return;
  step("slide", [&] {
    const DmoSolver slide_solver(rings, chains.vertices);
    const ActiveFanDensity<SizeAt> metric{{rings.ring.data(), slot_active.data()}, h, options.slide.q_hat};
    const std::vector<Vec2> before = xy;
    refresh_contour_seeds(chains.vertices);
    DmoParams params = options.slide.dmo;
    params.progress = progress;
    rep.slide = slide_solver.optimize(std::span<Vec2>(xy), metric, params,
                                      ContourProjection{&coast, contour_seed.data(), allowed});
    rep.slide_returned = separate_coincident_vertices(xy, before, rings, chains);
    rep.fold_returned += fold_guard.revert(xy, before);
  });
}

} // namespace bsgen::adapt_detail
