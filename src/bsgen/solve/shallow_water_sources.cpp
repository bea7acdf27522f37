#include "bsgen/solve/shallow_water.hpp"

// The cell sources of the shallow-water solver besides friction and Coriolis: the lateral eddy viscosity (per edge
// ν |e| ∂q/∂n from least-squares gradients) and the tidal potential, summed per cell into src_.

#include <algorithm>

#include "bsgen/solve/shallow_water_detail.hpp"

namespace bsgen {

namespace {

/// At a wall side (neither open sea nor radiation) the ghost's discharge is the cell's q with its normal part
/// mirrored; ghost − cell = −2 (q·n) n, written to (dx, dy). Other boundary sides: no difference (false).
bool wall_ghost_difference(const SwEdge& ed, double qx, double qy, double& dx, double& dy) {
  if (ed.kind == BoundaryKind::OpenSea || ed.kind == BoundaryKind::Radiation) return false;
  const double qn = qx * ed.normal.x + qy * ed.normal.y;
  dx = -2.0 * qn * ed.normal.x;
  dy = -2.0 * qn * ed.normal.y;
  return true;
}

} // namespace

void ShallowWaterSolver::viscous_fluxes(const SwState& in) {
  // Unlimited least-squares gradients of qx and qy (walls: the mirrored ghost; open sea, radiation: zero difference).
  sw::for_each_parallel(dist_->owned_cells(), parallel_, [&](int c) {
    const std::size_t cs = static_cast<std::size_t>(c);
    const double* w = &geo_.weight[6 * cs];
    double g[4] = {0.0, 0.0, 0.0, 0.0};
    for (int k = 0; k < 3; ++k) {
      const int e = mesh_.cell_edges[c][k];
      const SwEdge& ed = mesh_.edges[e];
      const int j = mesh_.neighbour(c, e);
      double dx = 0.0, dy = 0.0;
      if (j >= 0) {
        dx = in.qx[j] - in.qx[c];
        dy = in.qy[j] - in.qy[c];
      } else {
        wall_ghost_difference(ed, in.qx[c], in.qy[c], dx, dy);
      }
      g[0] += w[2 * k] * dx, g[1] += w[2 * k + 1] * dx;
      g[2] += w[2 * k] * dy, g[3] += w[2 * k + 1] * dy;
    }
    for (int k = 0; k < 4; ++k)
      grad_q_[4 * cs + k] = g[k];
  });
  dist_->exchange({&grad_q_}, 4);
  // Per edge ν |e| ∂q/∂n: the mean gradient's normal part, corrected along the centroid line so that it is exact for
  // linear q and reduces to the two-point difference (q_R − q_L) / δ when that line is normal to the edge.
  sw::for_each_parallel(dist_->local_edges(), parallel_, [&](int e) {
    const SwEdge& ed = mesh_.edges[e];
    const int l = ed.left, r = ed.right;
    double fx = 0.0, fy = 0.0;
    if (r >= 0) {
      const double* gl = &grad_q_[4 * static_cast<std::size_t>(l)];
      const double* gr = &grad_q_[4 * static_cast<std::size_t>(r)];
      const double dx = mesh_.centroid[r].x - mesh_.centroid[l].x, dy = mesh_.centroid[r].y - mesh_.centroid[l].y;
      const double nx = ed.normal.x, ny = ed.normal.y, nul = opt_.viscosity * ed.length;
      const double ax = 0.5 * (gl[0] + gr[0]), ay = 0.5 * (gl[1] + gr[1]);
      const double bx = 0.5 * (gl[2] + gr[2]), by = 0.5 * (gl[3] + gr[3]);
      fx = visc_coef_[e] * (in.qx[r] - in.qx[l] - (ax * dx + ay * dy)) + nul * (ax * nx + ay * ny);
      fy = visc_coef_[e] * (in.qy[r] - in.qy[l] - (bx * dx + by * dy)) + nul * (bx * nx + by * ny);
    } else if (double dx, dy; wall_ghost_difference(ed, in.qx[l], in.qy[l], dx, dy)) {
      fx = visc_coef_[e] * dx;
      fy = visc_coef_[e] * dy;
    }
    visc_flux_[2 * static_cast<std::size_t>(e)] = fx;
    visc_flux_[2 * static_cast<std::size_t>(e) + 1] = fy;
  });
}

void ShallowWaterSolver::add_sources(const SwState& in, double t) {
  if (!visc_coef_.empty()) viscous_fluxes(in);
  double c4[4] = {0.0, 0.0, 0.0, 0.0};
  if (potential_) potential_->coefficients(t, c4);
  const bool keep = opt_.order == 2 && !opt_.linear; // the reconstruction's η-gradient source is there already
  sw::for_each_parallel(dist_->owned_cells(), parallel_, [&](int c) {
    const std::size_t cs = static_cast<std::size_t>(c);
    double sx = keep ? src_[2 * cs] : 0.0, sy = keep ? src_[2 * cs + 1] : 0.0;
    if (!visc_coef_.empty())
      // The residual loses what the viscous flux brings in: − the flux into the cell.
      for (int k = 0; k < 3; ++k) {
        const int e = mesh_.cell_edges[c][k];
        const double* f = &visc_flux_[2 * static_cast<std::size_t>(e)];
        if (mesh_.edges[e].left == c) {
          sx -= f[0];
          sy -= f[1];
        } else {
          sx += f[0];
          sy += f[1];
        }
      }
    if (potential_) {
      const double h = opt_.linear ? depth_[c] : std::max(0.0, in.eta[c] + depth_[c]);
      double gx, gy;
      potential_->gradient(c, c4, gx, gy);
      const double a = opt_.g * h * mesh_.area[c];
      sx -= a * gx;
      sy -= a * gy;
    }
    src_[2 * cs] = sx;
    src_[2 * cs + 1] = sy;
  });
}

} // namespace bsgen
