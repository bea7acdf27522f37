#include "bsgen/solve/shallow_water.hpp"

// The solver's construction (options checked, depths, Coriolis, the static reconstruction of the bottom, the viscous
// coefficients) and its state. The time stepping: shallow_water_stepping.cpp; the kernels: shallow_water_general.cpp,
// shallow_water_lattice.cpp; the sources: shallow_water_sources.cpp.

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bsgen/core/error.hpp"

namespace bsgen {

namespace {

constexpr double kOmega = 7.2921159e-5; // earth's rotation (rad/s)

} // namespace

ShallowWaterSolver::ShallowWaterSolver(const SwMesh& mesh, const EdgeTide& tide, const SolverOptions& options,
                                       const Distribution* dist, const LatticeKernel* lattice,
                                       const TidalPotential* potential)
    : mesh_(mesh), tide_(tide), opt_(options), own_dist_(mesh), dist_(dist ? dist : &own_dist_), lattice_(lattice),
      potential_(potential && !potential->empty() ? potential : nullptr) {
  if (!(opt_.cfl > 0.0 && opt_.cfl <= 1.0)) throw OptionError("--cfl must lie in (0, 1]");
  if (opt_.rk_stages < 1 || opt_.rk_stages > 3)
    throw OptionError("time stepping: 1 (Euler), 2 (SSP-RK2) or 3 (SSP-RK3) stages");
  if (opt_.order != 1 && opt_.order != 2) throw OptionError("--order must be 1 or 2");
  if (!(opt_.g > 0.0)) throw OptionError("gravity must be positive");
  if (opt_.tau < 0.0 || opt_.cf < 0.0) throw OptionError("friction coefficients must be ≥ 0");
  if (!(opt_.viscosity >= 0.0) || !std::isfinite(opt_.viscosity))
    throw OptionError("the lateral viscosity must be ≥ 0");
  if (opt_.variable_coriolis && mesh.latitude_deg.empty())
    throw OptionError("Coriolis varying in space (NCOR = 1) needs lon/lat input");
  if (opt_.friction == FrictionLaw::Hybrid)
    hybrid_ = HybridFrictionFactor(opt_.hbreak, opt_.ftheta, opt_.fgamma, std::max(opt_.min_depth, 1e-6));
  const std::size_t n = mesh.num_cells();
  depth_ = mesh.depth;
  if (opt_.linear || opt_.floor_depth)
    for (double& d : depth_)
      d = std::max(d, opt_.min_depth);
  coriolis_.assign(n, opt_.coriolis);
  if (opt_.variable_coriolis)
    for (std::size_t c = 0; c < n; ++c)
      coriolis_[c] = 2.0 * kOmega * std::sin(mesh.latitude_deg[c] * M_PI / 180.0);
  u_.eta.assign(n, 0.0);
  u_.qx.assign(n, 0.0);
  u_.qy.assign(n, 0.0);
  if (!opt_.linear)
    for (std::size_t c = 0; c < n; ++c)
      if (depth_[c] < 0.0) u_.eta[c] = -depth_[c];
  u1_ = u_;
  u2_ = u_;
  flux_.assign(5 * mesh.edges.size(), 0.0);
  speed_.assign(n, 0.0);
  int slots = 0;
  for (int s : tide_.slot_of_edge())
    slots = std::max(slots, s + 1);
  tide_eta_.assign(slots, 0.0);
  parallel_ = dist_->owned_cells().size() >= 20000;
  // The owned cells and their neighbours (the halo), for the CFL step.
  for (int e : dist_->local_edges())
    for (int c : {mesh.edges[e].left, mesh.edges[e].right})
      if (c >= 0) near_.push_back(c);
  std::sort(near_.begin(), near_.end());
  near_.erase(std::unique(near_.begin(), near_.end()), near_.end());
  neighbours_.resize(3 * n);
  for (std::size_t c = 0; c < n; ++c)
    for (int k = 0; k < 3; ++k)
      neighbours_[3 * c + k] = mesh.neighbour(static_cast<int>(c), mesh.cell_edges[c][k]);
  if (opt_.order == 2) {
    geo_ = reconstruction_geometry(mesh);
    face_.assign(12 * n, 0.0);
    wet_depth_ = std::max(opt_.dry_depth, opt_.min_depth);
    if (!opt_.linear) {
      // The bottom's limited reconstruction, once: the depth at each side midpoint (ghosts: the cell's depth).
      bottom_.assign(3 * n, 0.0);
      const double beta = limiter_beta(opt_.limiter);
      for (std::size_t c = 0; c < n; ++c) {
        const double u[1] = {depth_[c]};
        double v[3][1], f[3][1], grad[2];
        for (int k = 0; k < 3; ++k) {
          const int j = mesh.neighbour(static_cast<int>(c), mesh.cell_edges[c][k]);
          v[k][0] = j >= 0 ? depth_[j] : depth_[c];
        }
        const double* const wv[1] = {&geo_.weight[6 * c]};
        sw::reconstruct<1>(wv, &geo_.offset[6 * c], u, v, beta, f, grad);
        for (int k = 0; k < 3; ++k)
          bottom_[3 * c + k] = f[k][0];
      }
    }
  }
  has_src_ = (opt_.order == 2 && !opt_.linear) || opt_.viscosity > 0.0 || potential_;
  if (has_src_) src_.assign(2 * n, 0.0);
  if (opt_.viscosity > 0.0) {
    // ν |e| / δ with δ the distance of the two centroids along the normal (> 0: a centroid lies inside its
    // triangle), on the boundary twice the centroid's distance to the side (the mirrored ghost).
    if (geo_.weight.empty()) geo_ = reconstruction_geometry(mesh);
    visc_coef_.assign(mesh.edges.size(), 0.0);
    visc_sum_.assign(n, 0.0);
    visc_flux_.assign(2 * mesh.edges.size(), 0.0);
    grad_q_.assign(4 * n, 0.0);
    for (std::size_t e = 0; e < mesh.edges.size(); ++e) {
      const SwEdge& ed = mesh.edges[e];
      const Vec2 cl = mesh.centroid[ed.left];
      double delta;
      if (ed.right >= 0) {
        const Vec2 cr = mesh.centroid[ed.right];
        delta = (cr.x - cl.x) * ed.normal.x + (cr.y - cl.y) * ed.normal.y;
      } else {
        const Vec2 a = mesh.nodes[ed.node_a];
        delta = 2.0 * ((a.x - cl.x) * ed.normal.x + (a.y - cl.y) * ed.normal.y);
      }
      visc_coef_[e] = opt_.viscosity * ed.length / std::max(delta, 1e-9 * ed.length);
      visc_sum_[ed.left] += visc_coef_[e];
      if (ed.right >= 0) visc_sum_[ed.right] += visc_coef_[e];
    }
  }
  if (lattice_) lattice_setup();
}

void ShallowWaterSolver::set_state(const SwState& s) {
  if (s.eta.size() != u_.eta.size() || s.qx.size() != u_.qx.size() || s.qy.size() != u_.qy.size())
    throw std::invalid_argument("set_state: one value per cell expected");
  u_ = s;
}

double ShallowWaterSolver::column(int cell) const {
  return opt_.linear ? depth_[cell] + u_.eta[cell] : std::max(0.0, u_.eta[cell] + depth_[cell]);
}

} // namespace bsgen
