#include "bsgen/solve/shallow_water.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bsgen/core/error.hpp"

namespace bsgen {

namespace {

constexpr double kOmega = 7.2921159e-5; // earth's rotation (rad/s)

struct Cell {
  double eta, qx, qy, d;
};

} // namespace

ShallowWaterSolver::ShallowWaterSolver(const SwMesh& mesh, const EdgeTide& tide, const SolverOptions& options,
                                       const Distribution* dist)
    : mesh_(mesh), tide_(tide), opt_(options), own_dist_(mesh), dist_(dist ? dist : &own_dist_) {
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
  flux_.assign(5 * mesh.edges.size(), 0.0);
  speed_.assign(n, 0.0);
  int slots = 0;
  for (int s : tide_.slot_of_edge())
    slots = std::max(slots, s + 1);
  tide_eta_.assign(slots, 0.0);
  parallel_ = dist_->owned_cells().size() >= 20000;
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
  for (int e : dist_->local_edges()) {
    const SwEdge& ed = mesh_.edges[e];
    for (int c : {ed.left, ed.right}) {
      if (c < 0) continue;
      const double h = opt_.linear ? depth_[c] : std::max(0.0, u_.eta[c] + depth_[c]);
      const double hv = opt_.linear ? depth_[c] : h;
      const double vel = hv > opt_.dry_depth ? std::hypot(u_.qx[c], u_.qy[c]) / hv : 0.0;
      speed_[c] = vel + std::sqrt(g * h);
    }
  }
  double dt = INFINITY;
  for (int c : dist_->owned_cells()) {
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

void ShallowWaterSolver::edge_fluxes(const SwState& s, double t) {
  tide_.elevations(t, tide_eta_);
  const double g = opt_.g;
  const double dry = opt_.dry_depth;
  const auto& slot = tide_.slot_of_edge();
  const auto& edges = dist_->local_edges();
  const long ne = static_cast<long>(edges.size());
#pragma omp parallel for schedule(static) if (parallel_)
  for (long i = 0; i < ne; ++i) {
    const int e = edges[i];
    const SwEdge& ed = mesh_.edges[e];
    const double nx = ed.normal.x, ny = ed.normal.y;
    const int l = ed.left;
    Cell L{s.eta[l], s.qx[l], s.qy[l], depth_[l]};
    Cell R;
    if (ed.right >= 0) {
      const int r = ed.right;
      R = {s.eta[r], s.qx[r], s.qy[r], depth_[r]};
    } else {
      R = L;
      switch (ed.kind) {
      case BoundaryKind::OpenSea: R.eta = slot[e] >= 0 ? tide_eta_[slot[e]] : 0.0; break;
      case BoundaryKind::Radiation: break;
      default: { // wall: mirror the normal discharge
        const double qn = L.qx * nx + L.qy * ny;
        R.qx = L.qx - 2.0 * qn * nx;
        R.qy = L.qy - 2.0 * qn * ny;
      }
      }
    }
    double* f = &flux_[5 * static_cast<std::size_t>(e)];
    if (opt_.linear) {
      const double c = std::sqrt(g * 0.5 * (L.d + R.d));
      const double qnl = L.qx * nx + L.qy * ny, qnr = R.qx * nx + R.qy * ny;
      const double eta_s = 0.5 * (L.eta + R.eta) - (qnr - qnl) / (2.0 * c);
      const double qn_s = 0.5 * (qnl + qnr) - 0.5 * c * (R.eta - L.eta);
      f[0] = qn_s;
      f[1] = 0.0;
      f[2] = 0.0;
      f[3] = g * L.d * eta_s;
      f[4] = g * R.d * eta_s;
      continue;
    }
    // Hydrostatic reconstruction (Audusse et al. 2004): bottom z = −d.
    const double hl = std::max(0.0, L.eta + L.d), hr = std::max(0.0, R.eta + R.d);
    const double zs = std::max(-L.d, -R.d);
    const double hls = std::max(0.0, hl - L.d - zs), hrs = std::max(0.0, hr - R.d - zs);
    const double ul = hl > dry ? L.qx / hl : 0.0, vl = hl > dry ? L.qy / hl : 0.0;
    const double ur = hr > dry ? R.qx / hr : 0.0, vr = hr > dry ? R.qy / hr : 0.0;
    const double unl = ul * nx + vl * ny, unr = ur * nx + vr * ny;
    const double cl = std::sqrt(g * hls), cr = std::sqrt(g * hrs);
    const double sl = std::min(unl - cl, unr - cr), sr = std::max(unl + cl, unr + cr);
    const double pl = 0.5 * g * hls * hls, pr = 0.5 * g * hrs * hrs;
    const double fl[3] = {hls * unl, hls * ul * unl + pl * nx, hls * vl * unl + pl * ny};
    const double fr[3] = {hrs * unr, hrs * ur * unr + pr * nx, hrs * vr * unr + pr * ny};
    if (sl >= 0.0) {
      f[0] = fl[0], f[1] = fl[1], f[2] = fl[2];
    } else if (sr <= 0.0) {
      f[0] = fr[0], f[1] = fr[1], f[2] = fr[2];
    } else {
      const double ql[3] = {hls, hls * ul, hls * vl}, qr[3] = {hrs, hrs * ur, hrs * vr};
      const double inv = 1.0 / (sr - sl);
      for (int k = 0; k < 3; ++k)
        f[k] = (sr * fl[k] - sl * fr[k] + sl * sr * (qr[k] - ql[k])) * inv;
    }
    f[3] = 0.5 * g * (hl * hl - hls * hls);
    f[4] = 0.5 * g * (hr * hr - hrs * hrs);
  }
}

void ShallowWaterSolver::euler_stage(const SwState& in, double t, double dt, SwState& out) {
  edge_fluxes(in, t);
  const auto& cells = dist_->owned_cells();
  const long nc = static_cast<long>(cells.size());
  const double g = opt_.g;
  (void)g;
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
    const double s = dt / mesh_.area[c];
    double eta = in.eta[c] - s * r0;
    double qx = in.qx[c] - s * r1, qy = in.qy[c] - s * r2;
    // Coriolis (explicit, from the stage's input state).
    const double fc = coriolis_[c];
    if (fc != 0.0) {
      qx += dt * fc * in.qy[c];
      qy -= dt * fc * in.qx[c];
    }
    double h = opt_.linear ? depth_[c] : eta + depth_[c];
    if (!opt_.linear && h <= opt_.dry_depth) {
      if (h < 0.0) eta = -depth_[c];
      out.eta[c] = eta;
      out.qx[c] = 0.0;
      out.qy[c] = 0.0;
      continue;
    }
    // Semi-implicit friction with the stage's input velocity.
    double tau = 0.0;
    const double hf = std::max(h, opt_.min_depth);
    switch (opt_.friction) {
    case FrictionLaw::None: break;
    case FrictionLaw::Linear: tau = opt_.tau; break;
    case FrictionLaw::Quadratic:
    case FrictionLaw::Hybrid: {
      const double hin = opt_.linear ? depth_[c] : std::max(in.eta[c] + depth_[c], opt_.dry_depth);
      const double speed = std::hypot(in.qx[c], in.qy[c]) / std::max(hin, opt_.min_depth);
      double cf = opt_.cf;
      if (opt_.friction == FrictionLaw::Hybrid)
        cf *= std::pow(1.0 + std::pow(opt_.hbreak / hf, opt_.ftheta), opt_.fgamma / opt_.ftheta);
      tau = cf * speed / hf;
    }
    }
    const double damp = 1.0 / (1.0 + dt * tau);
    out.eta[c] = eta;
    out.qx[c] = qx * damp;
    out.qy[c] = qy * damp;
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
    // Second stage writes in place into u1_ only for owned cells, after all its fluxes are computed.
    euler_stage(u1_, time_ + dt, dt, u1_);
    const auto& cells = dist_->owned_cells();
    const long nc = static_cast<long>(cells.size());
#pragma omp parallel for schedule(static) if (parallel_)
    for (long i = 0; i < nc; ++i) {
      const int c = cells[i];
      u_.eta[c] = 0.5 * (u_.eta[c] + u1_.eta[c]);
      u_.qx[c] = 0.5 * (u_.qx[c] + u1_.qx[c]);
      u_.qy[c] = 0.5 * (u_.qy[c] + u1_.qy[c]);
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
