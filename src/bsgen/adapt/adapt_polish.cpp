// adapt_grid's polish step (adaptation.hpp, step 5): the mean ratio alone around the worst active triangles.
#include "bsgen/adapt/adaptation.hpp"

#include <algorithm>

namespace bsgen::adapt_detail {

void Adaptation::polish() {
  if (options.polish.quality > 0.0 && options.polish.rounds > 0) step("polish", [&] { run_polish(nullptr); });
}

void Adaptation::run_polish(const std::vector<std::uint8_t>* region) {
  std::vector<std::uint8_t> polished(nv, 0), mark(nv, 0);
  DmoParams slide = options.polish.dmo;
  slide.grid_size = options.slide.dmo.grid_size;
  const ActiveFanMeanRatio active_metric{rings.ring.data(), slot_active.data()};
  std::vector<std::uint8_t> low(tris.size());
  const auto interior_ok = [&](int v) {
    if (rings.kind[v] != OneRings::Closed || on_chain[v]) return false;
    for (int k = rings.offsets[v]; k + 1 < rings.offsets[v + 1]; ++k)
      if (!slot_active[k]) return false;
    return true;
  };
  for (int r = 0; r < options.polish.rounds; ++r) {
    if (progress && !region) progress->update(double(r) / options.polish.rounds);
    std::vector<int> inner, edge;
    std::fill(mark.begin(), mark.end(), 0);
#pragma omp parallel for schedule(static)
    for (std::size_t t = 0; t < tris.size(); ++t)
      low[t] = (!region || (*region)[t]) && active_below(t, options.polish.quality);
    for (std::size_t t = 0; t < tris.size(); ++t) {
      if (!low[t]) continue;
      for (const int v : tris[t]) {
        mark[v] = 1;
        for (const int w : rings.fan(v))
          mark[w] = 1;
      }
    }
    for (int v = 0; v < nv; ++v) {
      if (!mark[v]) continue;
      if (interior_ok(v))
        inner.push_back(v);
      else if (on_chain[v] && !coast.empty())
        edge.push_back(v);
      else
        continue;
      polished[v] = 1;
    }
    if (inner.empty() && edge.empty()) break;
    ++rep.polish_rounds;
    std::int64_t moves = 0;
    if (!inner.empty())
      moves += DmoSolver(rings, inner).optimize(std::span<Vec2>(xy), dmo::MeanRatio{}, options.polish.dmo).moves;
    if (!edge.empty()) {
      const std::vector<Vec2> before = xy;
      refresh_contour_seeds(edge);
      moves += DmoSolver(rings, edge)
                   .optimize(std::span<Vec2>(xy), active_metric, slide,
                             ContourProjection{&coast, contour_seed.data(), allowed})
                   .moves;
      rep.slide_returned += separate_coincident_vertices(xy, before, rings, chains);
      rep.fold_returned += fold_guard.revert(xy, before);
    }
    if (moves == 0) break;
  }
  rep.polish_vertices += static_cast<int>(std::count(polished.begin(), polished.end(), 1));
}

} // namespace bsgen::adapt_detail
