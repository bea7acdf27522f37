#include "bsgen/solve/shallow_water.hpp"

// The general kernel of the shallow-water solver: over the solver's edge table, every local edge's flux, then every
// owned cell's update from the sums of its edges' fluxes; and the reconstruction of the owned cells from the cell
// neighbour table.

#include "bsgen/solve/shallow_water_detail.hpp"

namespace bsgen {

void ShallowWaterSolver::edge_fluxes(const SwState& s) {
  sw::for_each_parallel(dist_->local_edges(), parallel_,
                        [&](int e) { edge_flux(s, e, &flux_[5 * static_cast<std::size_t>(e)]); });
}

void ShallowWaterSolver::reconstruct(const SwState& in) {
  sw::for_each_parallel(dist_->owned_cells(), parallel_,
                        [&](int c) { reconstruct_cell(in, c, &neighbours_[3 * static_cast<std::size_t>(c)]); });
}

void ShallowWaterSolver::general_update(const SwState& in, double dt, SwState& out) {
  edge_fluxes(in);
  sw::for_each_parallel(dist_->owned_cells(), parallel_, [&](int c) {
    double r0 = 0.0, r1 = 0.0, r2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const int e = mesh_.cell_edges[c][k];
      const SwEdge& ed = mesh_.edges[e];
      const double* f = &flux_[5 * static_cast<std::size_t>(e)];
      const double len = ed.length;
      if (ed.left == c) {
        r0 += len * f[0];
        r1 += len * (f[1] + f[3] * ed.normal.x);
        r2 += len * (f[2] + f[3] * ed.normal.y);
      } else {
        r0 -= len * f[0];
        r1 -= len * (f[1] + f[4] * ed.normal.x);
        r2 -= len * (f[2] + f[4] * ed.normal.y);
      }
    }
    if (has_src_) {
      r1 += src_[2 * static_cast<std::size_t>(c)];
      r2 += src_[2 * static_cast<std::size_t>(c) + 1];
    }
    sw::update_cell(opt_, hybrid_, depth_[c], coriolis_[c], in.eta[c], in.qx[c], in.qy[c], r0, r1, r2,
                    dt / mesh_.area[c], dt, out.eta[c], out.qx[c], out.qy[c]);
  });
}

} // namespace bsgen
