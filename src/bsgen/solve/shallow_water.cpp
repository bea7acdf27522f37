#include "bsgen/solve/shallow_water.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "bsgen/core/error.hpp"
#include "bsgen/solve/lattice.hpp"
#include "bsgen/solve/sw_physics.hpp"

namespace bsgen {

namespace {

constexpr double kOmega = 7.2921159e-5; // earth's rotation (rad/s)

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
  if (opt_.order == 2) {
    geo_ = reconstruction_geometry(mesh);
    neighbours_.resize(3 * n);
    for (std::size_t c = 0; c < n; ++c)
      for (int k = 0; k < 3; ++k)
        neighbours_[3 * c + k] = mesh.neighbour(static_cast<int>(c), mesh.cell_edges[c][k]);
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
  // The cell's bound: its area over the fastest signal through its perimeter (with its own and its neighbours'
  // speeds), viscosity added; infinite for still, dry water without viscosity.
  const auto bound = [&](int c) {
    double lam = speed_[c];
    for (int k = 0; k < 3; ++k) {
      const int nb = mesh_.neighbour(c, mesh_.cell_edges[c][k]);
      if (nb >= 0) lam = std::max(lam, speed_[nb]);
    }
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

void ShallowWaterSolver::edge_flux(const SwState& s, int e, double* f) const {
  const SwEdge& ed = mesh_.edges[e];
  const double nx = ed.normal.x, ny = ed.normal.y;
  const int l = ed.left;
  sw::CellState L, R;
  if (opt_.order == 2) {
    const double* a = &face_[12 * static_cast<std::size_t>(l) + 4 * ed.left_side];
    L = {a[0], a[1], a[2], a[3]};
  } else {
    L = {s.eta[l], s.qx[l], s.qy[l], depth_[l]};
  }
  if (ed.right >= 0) {
    const int r = ed.right;
    if (opt_.order == 2) {
      const double* b = &face_[12 * static_cast<std::size_t>(r) + 4 * ed.right_side];
      R = {b[0], b[1], b[2], b[3]};
    } else {
      R = {s.eta[r], s.qx[r], s.qy[r], depth_[r]};
    }
  } else {
    const int slot = tide_.slot_of_edge()[e];
    R = sw::ghost_state(L, nx, ny, ed.kind, slot >= 0 ? tide_eta_[slot] : 0.0, opt_.order == 2 ? &opt_ : nullptr);
  }
  sw::riemann_flux(L, R, nx, ny, opt_, f);
}

void ShallowWaterSolver::edge_fluxes(const SwState& s) {
  const auto& edges = dist_->local_edges();
  const long ne = static_cast<long>(edges.size());
#pragma omp parallel for schedule(static) if (parallel_)
  for (long i = 0; i < ne; ++i)
    edge_flux(s, edges[i], &flux_[5 * static_cast<std::size_t>(edges[i])]);
}

void ShallowWaterSolver::reconstruct_cell(const SwState& s, int c, const int* nb) {
  const std::size_t cs = static_cast<std::size_t>(c);
  const double eta = s.eta[c], qx = s.qx[c], qy = s.qy[c], d = depth_[c];
  double* face = &face_[12 * cs];
  const auto first_order = [&] {
    for (int k = 0; k < 3; ++k) {
      face[4 * k] = eta;
      face[4 * k + 1] = qx;
      face[4 * k + 2] = qy;
      face[4 * k + 3] = d;
    }
    if (has_src_) src_[2 * cs] = src_[2 * cs + 1] = 0.0;
  };
  const bool linear = opt_.linear;
  // A front (this cell or a neighbour with h ≤ wet_depth_): first order keeps it at rest and h ≥ 0.
  bool front = !linear && eta + d <= wet_depth_;
  // The neighbour values (η, qx, qy) per side; ghosts on the boundary.
  const sw::Q3 u = {{eta, qx}, {qy, 0.0}};
  sw::Q3 v[3];
  int open = -1;
  for (int k = 0; k < 3; ++k) {
    if (const int j = nb[k]; j >= 0) {
      v[k].a = sw::V2{s.eta[j], s.qx[j]};
      v[k].b = sw::V2{s.qy[j], 0.0};
      front |= !linear && s.eta[j] + depth_[j] <= wet_depth_;
      continue;
    }
    const int e = mesh_.cell_edges[c][k];
    const SwEdge& ed = mesh_.edges[e];
    v[k] = u;
    switch (ed.kind) {
    case BoundaryKind::OpenSea: {
      // η sees the tide through the ghost 2·tide − η, the line through the cell and the tide at the side (halfway
      // to the ghost's position). The discharge there is unknown: its gradient comes from the other sides
      // (weight_q), its ghost stays the cell's own value, so the limiter keeps a discharge that grows towards the
      // sea at the cell's value — extrapolated unlimited, seawards, the boundary closure is unstable. The tide then
      // enters the boundary flux through the characteristic ghost (sw::ghost_state).
      const int slot = tide_.slot_of_edge()[e];
      v[k].a[0] = 2.0 * (slot >= 0 ? tide_eta_[slot] : 0.0) - eta;
      open = k;
      break;
    }
    case BoundaryKind::Radiation: break;
    default: { // walls: the normal discharge mirrored
      const double qn = qx * ed.normal.x + qy * ed.normal.y;
      v[k].a[1] = qx - 2.0 * qn * ed.normal.x;
      v[k].b[0] = qy - 2.0 * qn * ed.normal.y;
    }
    }
  }
  if (front) {
    first_order();
    return;
  }
  const double* const w = &geo_.weight[6 * cs];
  const double* const wq = open >= 0 ? &geo_.weight_q[6 * cs] : w;
  sw::Q3 f[3];
  double grad[2];
  sw::reconstruct3(w, wq, &geo_.offset[6 * cs], u, v, limiter_beta(opt_.limiter), f, grad);
  // The face depths: the cell's own (linear), or its static limited reconstruction, which keeps the lake at rest
  // (η has no gradient there). A face left without water (steep bottom, little water) would invent some: first
  // order instead.
  double fd[3] = {d, d, d};
  if (!linear) {
    fd[0] = bottom_[3 * cs], fd[1] = bottom_[3 * cs + 1], fd[2] = bottom_[3 * cs + 2];
    if (f[0].a[0] + fd[0] < 0.0 || f[1].a[0] + fd[1] < 0.0 || f[2].a[0] + fd[2] < 0.0) {
      first_order();
      return;
    }
  }
  for (int k = 0; k < 3; ++k) {
    std::memcpy(face + 4 * k, &f[k].a, sizeof f[k].a);
    face[4 * k + 2] = f[k].b[0];
    face[4 * k + 3] = fd[k];
  }
  if (!has_src_) return;
  if (linear) {
    src_[2 * cs] = src_[2 * cs + 1] = 0.0;
    return;
  }
  // + g h A ∇η (the pressure's η form; shallow_water.hpp).
  const double a = opt_.g * (eta + d) * mesh_.area[c];
  src_[2 * cs] = a * grad[0];
  src_[2 * cs + 1] = a * grad[1];
}

void ShallowWaterSolver::reconstruct(const SwState& in) {
  const auto& cells = dist_->owned_cells();
  const long nc = static_cast<long>(cells.size());
#pragma omp parallel for schedule(static) if (parallel_)
  for (long i = 0; i < nc; ++i) {
    const int c = cells[i];
    reconstruct_cell(in, c, &neighbours_[3 * static_cast<std::size_t>(c)]);
  }
}

void ShallowWaterSolver::viscous_fluxes(const SwState& in) {
  const auto& cells = dist_->owned_cells();
  const long nc = static_cast<long>(cells.size());
  // Unlimited least-squares gradients of qx and qy (walls: the mirrored ghost; open sea, radiation: zero difference).
#pragma omp parallel for schedule(static) if (parallel_)
  for (long i = 0; i < nc; ++i) {
    const int c = cells[i];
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
  }
  dist_->exchange({&grad_q_}, 4);
  // Per edge ν |e| ∂q/∂n: the mean gradient's normal part, corrected along the centroid line so that it is exact for
  // linear q and reduces to the two-point difference (q_R − q_L) / δ when that line is normal to the edge.
  const auto& edges = dist_->local_edges();
  const long ne = static_cast<long>(edges.size());
#pragma omp parallel for schedule(static) if (parallel_)
  for (long i = 0; i < ne; ++i) {
    const int e = edges[i];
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
  }
}

void ShallowWaterSolver::add_sources(const SwState& in, double t) {
  if (!visc_coef_.empty()) viscous_fluxes(in);
  double c4[4] = {0.0, 0.0, 0.0, 0.0};
  if (potential_) potential_->coefficients(t, c4);
  const bool keep = opt_.order == 2 && !opt_.linear; // the reconstruction's η-gradient source is there already
  const auto& cells = dist_->owned_cells();
  const long nc = static_cast<long>(cells.size());
#pragma omp parallel for schedule(static) if (parallel_)
  for (long i = 0; i < nc; ++i) {
    const int c = cells[i];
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
  }
}

void ShallowWaterSolver::euler_stage(const SwState& in, double t, double dt, SwState& out) {
  tide_.elevations(t, tide_eta_);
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

void ShallowWaterSolver::general_update(const SwState& in, double dt, SwState& out) {
  edge_fluxes(in);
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
    if (has_src_) {
      r1 += src_[2 * static_cast<std::size_t>(c)];
      r2 += src_[2 * static_cast<std::size_t>(c) + 1];
    }
    sw::update_cell(opt_, hybrid_, depth_[c], coriolis_[c], in.eta[c], in.qx[c], in.qy[c], r0, r1, r2,
                    dt / mesh_.area[c], dt, out.eta[c], out.qx[c], out.qy[c]);
  }
}

namespace {

/// (k + r) mod 3 for k, r ∈ {0, 1, 2}: the solver cell side of a lattice face side.
constexpr int kCellSide[3][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}};

} // namespace

void ShallowWaterSolver::lattice_reconstruct(const SwState& in) {
  const LatticeKernel& lk = *lattice_;
  const int n = lk.n(), m = n - 1;
  const std::size_t faces = static_cast<std::size_t>(2 * m * m),
                    slots = static_cast<std::size_t>(lk.slots_per_fragment());
  const long nf = static_cast<long>(lk.fragments().size());
#pragma omp parallel for schedule(dynamic) if (parallel_)
  for (long k = 0; k < nf; ++k) {
    const int fr = lk.fragments()[k];
    const int* fc = lk.face_cell().data() + faces * fr;
    const std::uint8_t* rot = lk.rotation().data() + faces * fr;
    const std::uint8_t* interior = lk.interior().data() + slots * fr;
    // Neighbours by index arithmetic where the slot is interior to the fragment, else from the solver edge; in the
    // cell's side order, so the reconstruction's sums run as in the general kernel.
    const auto cell = [&](std::size_t face, const int(&slot)[3], const int(&other)[3]) {
      const int c = fc[face];
      int nb[3];
      for (int s = 0; s < 3; ++s) {
        const int cs = kCellSide[rot[face]][s];
        nb[cs] = interior[slot[s]] ? other[s] : mesh_.neighbour(c, mesh_.cell_edges[c][cs]);
      }
      reconstruct_cell(in, c, nb);
    };
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) {
        const std::size_t lo = 2 * static_cast<std::size_t>(i * m + j);
        if (fc[lo] >= 0) // L(i, j): H(i, j) → U(i−1, j), D(i, j) → U(i, j), V(i, j) → U(i, j−1)
          cell(lo, {lk.h(i, j), lk.d(i, j), lk.v(i, j)},
               {i > 0 ? fc[lo - 2 * m + 1] : -1, fc[lo + 1], j > 0 ? fc[lo - 1] : -1});
        if (fc[lo + 1] >= 0) // U(i, j): H(i+1, j) → L(i+1, j), D(i, j) → L(i, j), V(i, j+1) → L(i, j+1)
          cell(lo + 1, {lk.h(i + 1, j), lk.d(i, j), lk.v(i, j + 1)},
               {i + 1 < m ? fc[lo + 2 * m] : -1, fc[lo], j + 1 < m ? fc[lo + 2] : -1});
      }
  }
}

void ShallowWaterSolver::lattice_stage(const SwState& in, double dt, SwState& out) {
  const LatticeKernel& lk = *lattice_;
  const int n = lk.n(), m = n - 1;
  const std::size_t faces = static_cast<std::size_t>(2 * m * m),
                    slots = static_cast<std::size_t>(lk.slots_per_fragment());
  const long nf = static_cast<long>(lk.fragments().size());
  const bool second = opt_.order == 2;
  // One fragment at a time: its fluxes (by index arithmetic, and the special slots from their solver edges) into a
  // buffer that stays in cache, then its cells. A fragment reads only `in` (and the face values, complete before),
  // so fragments are independent: dealt out dynamically (masks make their work differ), the result does not depend
  // on the thread count.
#pragma omp parallel if (parallel_)
  {
    std::vector<double> buffer(5 * slots);
    double* flux = buffer.data();
#pragma omp for schedule(dynamic)
    for (long k = 0; k < nf; ++k) {
      const int fr = lk.fragments()[k];
      const int* fc = lk.face_cell().data() + faces * fr;
      const std::uint8_t* rot = lk.rotation().data() + faces * fr;
      const double* geo = lk.geometry().data() + 3 * slots * fr;
      const std::uint8_t* interior = lk.interior().data() + slots * fr;
      // The flux of local slot g from the L-side face fa (its side ka) to the U-side face fb (side kb).
      const auto lattice_flux = [&](int g, std::size_t fa, int ka, std::size_t fb, int kb) {
        const int a = fc[fa], b = fc[fb];
        if (second) {
          const double* x = &face_[12 * static_cast<std::size_t>(a) + 4 * kCellSide[rot[fa]][ka]];
          const double* y = &face_[12 * static_cast<std::size_t>(b) + 4 * kCellSide[rot[fb]][kb]];
          const sw::CellState A{x[0], x[1], x[2], x[3]}, B{y[0], y[1], y[2], y[3]};
          sw::riemann_flux(A, B, geo[3 * g], geo[3 * g + 1], opt_, flux + 5 * g);
        } else {
          const sw::CellState A{in.eta[a], in.qx[a], in.qy[a], depth_[a]}, B{in.eta[b], in.qx[b], in.qy[b], depth_[b]};
          sw::riemann_flux(A, B, geo[3 * g], geo[3 * g + 1], opt_, flux + 5 * g);
        }
      };
      // H(i, j) between L(i, j) (side 0) and U(i−1, j) (side 0); V(i, j) between L(i, j) (side 2) and U(i, j−1)
      // (side 2); D(i, j) between L (side 1) and U (side 1) of (i, j).
      for (int i = 1; i < m; ++i)
        for (int j = 0; j < m; ++j)
          if (const int g = lk.h(i, j); interior[g]) lattice_flux(g, 2 * (i * m + j), 0, 2 * ((i - 1) * m + j) + 1, 0);
      for (int i = 0; i < m; ++i)
        for (int j = 1; j < m; ++j)
          if (const int g = lk.v(i, j); interior[g]) lattice_flux(g, 2 * (i * m + j), 2, 2 * (i * m + j - 1) + 1, 2);
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j)
          if (const int g = lk.d(i, j); interior[g]) lattice_flux(g, 2 * (i * m + j), 1, 2 * (i * m + j) + 1, 1);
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
      const auto update = [&](int c, double r0, double r1, double r2) {
        if (has_src_) {
          r1 += src_[2 * static_cast<std::size_t>(c)];
          r2 += src_[2 * static_cast<std::size_t>(c) + 1];
        }
        sw::update_cell(opt_, hybrid_, depth_[c], coriolis_[c], in.eta[c], in.qx[c], in.qy[c], r0, r1, r2,
                        dt / mesh_.area[c], dt, out.eta[c], out.qx[c], out.qy[c]);
      };
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) {
          if (const int c = fc[2 * (i * m + j)]; c >= 0) {
            double r0 = 0.0, r1 = 0.0, r2 = 0.0;
            add(lk.h(i, j), true, r0, r1, r2);
            add(lk.d(i, j), true, r0, r1, r2);
            add(lk.v(i, j), true, r0, r1, r2);
            update(c, r0, r1, r2);
          }
          if (const int c = fc[2 * (i * m + j) + 1]; c >= 0) {
            double r0 = 0.0, r1 = 0.0, r2 = 0.0;
            add(lk.d(i, j), false, r0, r1, r2);
            add(lk.h(i + 1, j), false, r0, r1, r2);
            add(lk.v(i, j + 1), false, r0, r1, r2);
            update(c, r0, r1, r2);
          }
        }
    }
  }
}

void ShallowWaterSolver::step(double dt) {
  if (!(dt > 0.0)) throw std::invalid_argument("ShallowWaterSolver::step: dt must be positive");
  const auto& cells = dist_->owned_cells();
  const long nc = static_cast<long>(cells.size());
  // u = a u + b v on the owned cells, then the dry-cell rule.
  const auto combine = [&](SwState& u, double a, const SwState& v, double b) {
#pragma omp parallel for schedule(static) if (parallel_)
    for (long i = 0; i < nc; ++i) {
      const int c = cells[i];
      u.eta[c] = a * u.eta[c] + b * v.eta[c];
      u.qx[c] = a * u.qx[c] + b * v.qx[c];
      u.qy[c] = a * u.qy[c] + b * v.qy[c];
      if (!opt_.linear && u.eta[c] + depth_[c] <= opt_.dry_depth) u.qx[c] = u.qy[c] = 0.0;
    }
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
