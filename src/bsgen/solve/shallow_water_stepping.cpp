#include "bsgen/solve/shallow_water.hpp"

// Time stepping of the shallow-water solver: the CFL step, one Euler stage (reconstruction, sources, the kernel's
// update), the SSP Runge-Kutta combinations of the stages, and stepping to a given time.

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bsgen/solve/shallow_water_detail.hpp"

namespace bsgen {

double ShallowWaterSolver::stable_dt() {
  dist_->exchange({&u_.eta, &u_.qx, &u_.qy});
  const double g = opt_.g;
  sw::for_each_parallel(near_, parallel_, [&](int c) {
    const double h = opt_.linear ? depth_[c] : std::max(0.0, u_.eta[c] + depth_[c]);
    const double q2 = u_.qx[c] * u_.qx[c] + u_.qy[c] * u_.qy[c];
    speed_[c] = (h > opt_.dry_depth ? std::sqrt(q2) / h : 0.0) + std::sqrt(g * h);
  });
  const auto& owned = dist_->owned_cells();
  const long no = static_cast<long>(owned.size());
  // The cell's bound: its area over the fastest signal through its perimeter (with its own and its neighbours'
  // speeds), viscosity added; infinite for still, dry water without viscosity.
  const auto bound = [&](int c) {
    double lam = speed_[c];
    for (int k = 0; k < 3; ++k)
      if (const int nb = neighbours_[3 * static_cast<std::size_t>(c) + k]; nb >= 0) lam = std::max(lam, speed_[nb]);
    if (!visc_sum_.empty()) return mesh_.area[c] / (mesh_.perimeter[c] * lam + visc_sum_[c]);
    return lam > 0.0 ? mesh_.area[c] / (mesh_.perimeter[c] * lam) : INFINITY;
  };
  double dt = INFINITY;
#pragma omp parallel for schedule(static) reduction(min : dt) if (parallel_)
  for (long i = 0; i < no; ++i)
    dt = std::min(dt, bound(owned[i]));
  dt = dist_->min(dt);
  if (dt < steps_.bound_s) {
    // A new smallest bound (rare after the first steps): the lowest cell that attains it, over all processes (cell
    // indices are exact in a double).
    double cell = INFINITY;
    for (const int c : owned)
      if (bound(c) == dt) {
        cell = c;
        break;
      }
    const double lowest = dist_->min(cell);
    steps_.bound_s = dt;
    steps_.limiting_cell = std::isfinite(lowest) ? static_cast<int>(lowest) : -1;
    steps_.at_s = time_;
  }
  if (opt_.fixed_dt > 0.0) return opt_.fixed_dt;
  return opt_.cfl * dt;
}

void ShallowWaterSolver::euler_stage(const SwState& in, double t, double dt, SwState& out) {
  tide_.elevations(t, tide_eta_);
  if (rows_) {
    lattice_prepare(in);
    if (opt_.order == 2) dist_->exchange({&face_}, 12);
    if (!visc_coef_.empty() || potential_) add_sources(in, t);
    lattice_update(in, dt, out);
    return;
  }
  if (opt_.order == 2) {
    if (lattice_)
      lattice_reconstruct(in);
    else
      reconstruct(in);
    dist_->exchange({&face_}, 12);
  }
  if (!visc_coef_.empty() || potential_) add_sources(in, t);
  if (lattice_)
    lattice_stage(in, dt, out);
  else
    general_update(in, dt, out);
}

void ShallowWaterSolver::step(double dt) {
  if (!(dt > 0.0)) throw std::invalid_argument("ShallowWaterSolver::step: dt must be positive");
  const auto& cells = dist_->owned_cells();
  const long nc = static_cast<long>(cells.size());
  // u = a u + b v on the owned cells, then the dry-cell rule.
  const auto combine = [&](SwState& u, double a, const SwState& v, double b) {
    sw::for_each_parallel(cells, parallel_, [&](int c) {
      u.eta[c] = a * u.eta[c] + b * v.eta[c];
      u.qx[c] = a * u.qx[c] + b * v.qx[c];
      u.qy[c] = a * u.qy[c] + b * v.qy[c];
      if (!opt_.linear && u.eta[c] + depth_[c] <= opt_.dry_depth) u.qx[c] = u.qy[c] = 0.0;
    });
  };
  dist_->exchange({&u_.eta, &u_.qx, &u_.qy});
  if (opt_.rk_stages == 1) {
    euler_stage(u_, time_, dt, u1_);
    for (int c : cells) {
      u_.eta[c] = u1_.eta[c];
      u_.qx[c] = u1_.qx[c];
      u_.qy[c] = u1_.qy[c];
    }
  } else if (opt_.rk_stages == 2) {
    euler_stage(u_, time_, dt, u1_);
    dist_->exchange({&u1_.eta, &u1_.qx, &u1_.qy});
    // Into its own buffer: the lattice kernel updates a fragment's cells while others still read theirs.
    euler_stage(u1_, time_ + dt, dt, u2_);
    combine(u_, 0.5, u2_, 0.5);
  } else {
    // Shu & Osher: u1 = E(u); u2 = ¾ u + ¼ E(u1); u = ⅓ u + ⅔ E(u2), E the Euler step; stage times t, t + dt,
    // t + dt/2.
    euler_stage(u_, time_, dt, u1_);
    dist_->exchange({&u1_.eta, &u1_.qx, &u1_.qy});
    euler_stage(u1_, time_ + dt, dt, u2_);
    for (long i = 0; i < nc; ++i) {
      const int c = cells[i];
      u1_.eta[c] = u_.eta[c], u1_.qx[c] = u_.qx[c], u1_.qy[c] = u_.qy[c];
    }
    combine(u1_, 0.75, u2_, 0.25);
    dist_->exchange({&u1_.eta, &u1_.qx, &u1_.qy});
    euler_stage(u1_, time_ + 0.5 * dt, dt, u2_);
    combine(u_, 1.0 / 3.0, u2_, 2.0 / 3.0);
  }
  time_ += dt;
}

long ShallowWaterSolver::advance_to(double t_end) {
  long steps = 0;
  while (time_ < t_end) {
    const double dt = stable_dt();
    if (!(dt > 0.0) || !std::isfinite(dt)) throw std::runtime_error("shallow water: no finite positive time step");
    steps_.min_s = steps_.steps == 0 ? dt : std::min(steps_.min_s, dt);
    steps_.max_s = std::max(steps_.max_s, dt);
    steps_.sum_s += dt;
    ++steps_.steps;
    if (time_ + dt >= t_end * (1.0 - 1e-14) || time_ + dt >= t_end) {
      step(t_end - time_);
      time_ = t_end;
    } else {
      step(dt);
    }
    ++steps;
  }
  return steps;
}

} // namespace bsgen
