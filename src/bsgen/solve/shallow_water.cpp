#include "bsgen/solve/shallow_water.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bsgen/core/error.hpp"
#include "bsgen/solve/lattice.hpp"
#include "bsgen/solve/sw_physics.hpp"

namespace bsgen {

namespace {

constexpr double kOmega = 7.2921159e-5; // earth's rotation (rad/s)

} // namespace

ShallowWaterSolver::ShallowWaterSolver(const SwMesh& mesh, const EdgeTide& tide, const SolverOptions& options,
                                       const Distribution* dist, const LatticeKernel* lattice)
    : mesh_(mesh), tide_(tide), opt_(options), own_dist_(mesh), dist_(dist ? dist : &own_dist_), lattice_(lattice) {
  if (!(opt_.cfl > 0.0 && opt_.cfl <= 1.0)) throw OptionError("--cfl must lie in (0, 1]");
  if (opt_.rk_stages != 1 && opt_.rk_stages != 2) throw OptionError("time stepping: 1 (Euler) or 2 (SSP-RK2) stages");
  if (!(opt_.g > 0.0)) throw OptionError("gravity must be positive");
  if (opt_.tau < 0.0 || opt_.cf < 0.0) throw OptionError("friction coefficients must be ≥ 0");
  if (opt_.variable_coriolis && mesh.latitude_deg.empty())
    throw OptionError("Coriolis varying in space (NCOR = 1) needs lon/lat input");
  const std::size_t n = mesh.num_cells();
  depth_ = mesh.depth;
  if (opt_.linear)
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
}

void ShallowWaterSolver::set_state(const SwState& s) {
  if (s.eta.size() != u_.eta.size() || s.qx.size() != u_.qx.size() || s.qy.size() != u_.qy.size())
    throw std::invalid_argument("set_state: one value per cell expected");
  u_ = s;
}

double ShallowWaterSolver::column(int cell) const {
  return opt_.linear ? depth_[cell] + u_.eta[cell] : std::max(0.0, u_.eta[cell] + depth_[cell]);
}

double ShallowWaterSolver::stable_dt() {
  dist_->exchange({&u_.eta, &u_.qx, &u_.qy});
  const double g = opt_.g;
  const long nn = static_cast<long>(near_.size());
#pragma omp parallel for schedule(static) if (parallel_)
  for (long i = 0; i < nn; ++i) {
    const int c = near_[i];
    const double h = opt_.linear ? depth_[c] : std::max(0.0, u_.eta[c] + depth_[c]);
    const double q2 = u_.qx[c] * u_.qx[c] + u_.qy[c] * u_.qy[c];
    speed_[c] = (h > opt_.dry_depth ? std::sqrt(q2) / h : 0.0) + std::sqrt(g * h);
  }
  const auto& owned = dist_->owned_cells();
  const long no = static_cast<long>(owned.size());
  double dt = INFINITY;
#pragma omp parallel for schedule(static) reduction(min : dt) if (parallel_)
  for (long i = 0; i < no; ++i) {
    const int c = owned[i];
    double lam = speed_[c];
    for (int k = 0; k < 3; ++k) {
      const int nb = mesh_.neighbour(c, mesh_.cell_edges[c][k]);
      if (nb >= 0) lam = std::max(lam, speed_[nb]);
    }
    if (lam > 0.0) dt = std::min(dt, mesh_.area[c] / (mesh_.perimeter[c] * lam));
  }
  dt = dist_->min(dt);
  if (opt_.fixed_dt > 0.0) return opt_.fixed_dt;
  return opt_.cfl * dt;
}

void ShallowWaterSolver::edge_flux(const SwState& s, int e, double* f) const {
  const SwEdge& ed = mesh_.edges[e];
  const double nx = ed.normal.x, ny = ed.normal.y;
  const int l = ed.left;
  const sw::CellState L{s.eta[l], s.qx[l], s.qy[l], depth_[l]};
  sw::CellState R;
  if (ed.right >= 0) {
    const int r = ed.right;
    R = {s.eta[r], s.qx[r], s.qy[r], depth_[r]};
  } else {
    const int slot = tide_.slot_of_edge()[e];
    R = sw::ghost_state(L, nx, ny, ed.kind, slot >= 0 ? tide_eta_[slot] : 0.0);
  }
  sw::riemann_flux(L, R, nx, ny, opt_, f);
}

void ShallowWaterSolver::edge_fluxes(const SwState& s, double t) {
  tide_.elevations(t, tide_eta_);
  const auto& edges = dist_->local_edges();
  const long ne = static_cast<long>(edges.size());
#pragma omp parallel for schedule(static) if (parallel_)
  for (long i = 0; i < ne; ++i)
    edge_flux(s, edges[i], &flux_[5 * static_cast<std::size_t>(edges[i])]);
}

void ShallowWaterSolver::euler_stage(const SwState& in, double t, double dt, SwState& out) {
  if (lattice_) {
    lattice_stage(in, t, dt, out);
    return;
  }
  edge_fluxes(in, t);
  const auto& cells = dist_->owned_cells();
  const long nc = static_cast<long>(cells.size());
#pragma omp parallel for schedule(static) if (parallel_)
  for (long i = 0; i < nc; ++i) {
    const int c = cells[i];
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
    sw::update_cell(opt_, depth_[c], coriolis_[c], in.eta[c], in.qx[c], in.qy[c], r0, r1, r2, dt / mesh_.area[c], dt,
                    out.eta[c], out.qx[c], out.qy[c]);
  }
}

void ShallowWaterSolver::lattice_stage(const SwState& in, double t, double dt, SwState& out) {
  tide_.elevations(t, tide_eta_);
  const LatticeKernel& lk = *lattice_;
  const int n = lk.n(), m = n - 1;
  const std::size_t faces = static_cast<std::size_t>(2 * m * m),
                    slots = static_cast<std::size_t>(lk.slots_per_fragment());
  const long nf = static_cast<long>(lk.fragments().size());
  // One fragment at a time: its fluxes (by index arithmetic, and the special slots from their solver edges) into a
  // buffer that stays in cache, then its cells. A fragment reads only `in`, so fragments are independent: dealt out
  // dynamically (masks make their work differ), the result does not depend on the thread count.
#pragma omp parallel if (parallel_)
  {
    std::vector<double> buffer(5 * slots);
    double* flux = buffer.data();
#pragma omp for schedule(dynamic)
    for (long k = 0; k < nf; ++k) {
      const int fr = lk.fragments()[k];
      const int* fc = lk.face_cell().data() + faces * fr;
      const double* geo = lk.geometry().data() + 3 * slots * fr;
      const std::uint8_t* interior = lk.interior().data() + slots * fr;
      // The flux of local slot g from its L-side cell a to its U-side cell b.
      const auto lattice_flux = [&](int g, int a, int b) {
        const sw::CellState A{in.eta[a], in.qx[a], in.qy[a], depth_[a]}, B{in.eta[b], in.qx[b], in.qy[b], depth_[b]};
        sw::riemann_flux(A, B, geo[3 * g], geo[3 * g + 1], opt_, flux + 5 * g);
      };
      // H(i, j) between L(i, j) and U(i−1, j); V(i, j) between L(i, j) and U(i, j−1); D(i, j) between L and U of (i,
      // j).
      for (int i = 1; i < m; ++i)
        for (int j = 0; j < m; ++j)
          if (const int g = lk.h(i, j); interior[g])
            lattice_flux(g, fc[2 * (i * m + j)], fc[2 * ((i - 1) * m + j) + 1]);
      for (int i = 0; i < m; ++i)
        for (int j = 1; j < m; ++j)
          if (const int g = lk.v(i, j); interior[g]) lattice_flux(g, fc[2 * (i * m + j)], fc[2 * (i * m + j - 1) + 1]);
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j)
          if (const int g = lk.d(i, j); interior[g]) lattice_flux(g, fc[2 * (i * m + j)], fc[2 * (i * m + j) + 1]);
      for (const LatticeKernel::Special& sp : lk.special()[k]) {
        double f[5];
        edge_flux(in, sp.edge, f);
        double* o = flux + 5 * static_cast<std::size_t>(sp.slot);
        if (sp.flip) {
          o[0] = -f[0], o[1] = -f[1], o[2] = -f[2], o[3] = f[4], o[4] = f[3];
        } else {
          o[0] = f[0], o[1] = f[1], o[2] = f[2], o[3] = f[3], o[4] = f[4];
        }
      }
      // The L side of a slot adds its flux, the U side subtracts it.
      const auto add = [&](int g, bool lower, double& r0, double& r1, double& r2) {
        const double* f = flux + 5 * g;
        const double nx = geo[3 * g], ny = geo[3 * g + 1], len = geo[3 * g + 2];
        if (lower) {
          r0 += len * f[0];
          r1 += len * (f[1] + f[3] * nx);
          r2 += len * (f[2] + f[3] * ny);
        } else {
          r0 -= len * f[0];
          r1 -= len * (f[1] + f[4] * nx);
          r2 -= len * (f[2] + f[4] * ny);
        }
      };
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) {
          if (const int c = fc[2 * (i * m + j)]; c >= 0) {
            double r0 = 0.0, r1 = 0.0, r2 = 0.0;
            add(lk.h(i, j), true, r0, r1, r2);
            add(lk.d(i, j), true, r0, r1, r2);
            add(lk.v(i, j), true, r0, r1, r2);
            sw::update_cell(opt_, depth_[c], coriolis_[c], in.eta[c], in.qx[c], in.qy[c], r0, r1, r2,
                            dt / mesh_.area[c], dt, out.eta[c], out.qx[c], out.qy[c]);
          }
          if (const int c = fc[2 * (i * m + j) + 1]; c >= 0) {
            double r0 = 0.0, r1 = 0.0, r2 = 0.0;
            add(lk.d(i, j), false, r0, r1, r2);
            add(lk.h(i + 1, j), false, r0, r1, r2);
            add(lk.v(i, j + 1), false, r0, r1, r2);
            sw::update_cell(opt_, depth_[c], coriolis_[c], in.eta[c], in.qx[c], in.qy[c], r0, r1, r2,
                            dt / mesh_.area[c], dt, out.eta[c], out.qx[c], out.qy[c]);
          }
        }
    }
  }
}

void ShallowWaterSolver::step(double dt) {
  if (!(dt > 0.0)) throw std::invalid_argument("ShallowWaterSolver::step: dt must be positive");
  dist_->exchange({&u_.eta, &u_.qx, &u_.qy});
  if (opt_.rk_stages == 1) {
    euler_stage(u_, time_, dt, u1_);
    for (int c : dist_->owned_cells()) {
      u_.eta[c] = u1_.eta[c];
      u_.qx[c] = u1_.qx[c];
      u_.qy[c] = u1_.qy[c];
    }
  } else {
    euler_stage(u_, time_, dt, u1_);
    dist_->exchange({&u1_.eta, &u1_.qx, &u1_.qy});
    // Into its own buffer: the lattice kernel updates a fragment's cells while others still read theirs.
    euler_stage(u1_, time_ + dt, dt, u2_);
    const auto& cells = dist_->owned_cells();
    const long nc = static_cast<long>(cells.size());
#pragma omp parallel for schedule(static) if (parallel_)
    for (long i = 0; i < nc; ++i) {
      const int c = cells[i];
      u_.eta[c] = 0.5 * (u_.eta[c] + u2_.eta[c]);
      u_.qx[c] = 0.5 * (u_.qx[c] + u2_.qx[c]);
      u_.qy[c] = 0.5 * (u_.qy[c] + u2_.qy[c]);
      if (!opt_.linear && u_.eta[c] + depth_[c] <= opt_.dry_depth) u_.qx[c] = u_.qy[c] = 0.0;
    }
  }
  time_ += dt;
}

long ShallowWaterSolver::advance_to(double t_end) {
  long steps = 0;
  while (time_ < t_end) {
    const double dt = stable_dt();
    if (!(dt > 0.0) || !std::isfinite(dt)) throw std::runtime_error("shallow water: no finite positive time step");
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
