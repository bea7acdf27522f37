#include "bsgen/adapt/adaptation.hpp"

#include <algorithm>

#include "bsgen/adapt/land_multiplier.hpp"

namespace bsgen::adapt_detail {

Adaptation::Adaptation(BlockGrid& grid, const Coastline& coast, const ScalarGrid& size, const AdaptOptions& options,
                       Progress* progress, const InputWater* water)
    : grid(grid), coast(coast), size(size), options(options), progress(progress), water(water), tris(grid.triangles()),
      nv(grid.num_nodes()), rings(build_one_rings(nv, tris)), slots(build_fan_triangles(rings, tris)),
      fold_guard(rings), xy(grid.xy), h{&size}, density{h, options.density.q_hat}, h_in{&size, &multiplier},
      density_in{h_in, options.density.q_hat} {
  // The land multiplier lives on its own grid of about 4 nodes per grid vertex (adapt/land_multiplier.hpp).
  if (options.density.outside_size_factor > 1.0 && !coast.empty())
    multiplier =
        land_multiplier(size, coast, options.density.outside_size_factor, options.density.spared_island_area, 4.0 * nv);
}

std::vector<double> Adaptation::fit_reach(std::span<const int> verts) const {
  std::vector<double> reach(verts.size());
  for (std::size_t i = 0; i < verts.size(); ++i) {
    double longest = 0.0;
    for (const int w : rings.fan(verts[i]))
      longest = std::max(longest, distance(xy[verts[i]], xy[w]));
    reach[i] = options.fit.reach * longest;
  }
  return reach;
}

void Adaptation::refresh_contour_seeds(std::span<const int> verts) {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < verts.size(); ++i)
    contour_seed[verts[i]] = coast.nearest(xy[verts[i]], contour_seed[verts[i]]).segment;
}

AdaptResult Adaptation::finish() {
  const BoundaryFitResult fin =
      res.mask.counts.slivers_clipped > 0 || res.mask.counts.closure_repaired > 0
          ? boundary_distance_stats(xy, rings, trace_active_boundary(nv, tris, res.active), coast, options.fit.mapping)
          : boundary_distance_stats(xy, rings, chains, coast, options.fit.mapping);
  rep.boundary_vertices = fin.boundary_vertices;
  rep.boundary_on_contour = fin.on_contour;
  rep.boundary_max_distance = fin.max_distance;
  rep.boundary_max_relative = fin.max_relative;
  return std::move(res);
}

} // namespace bsgen::adapt_detail
