#pragma once
// Internal to the shallow-water solver (shallow_water*.cpp): the per-edge flux and the per-cell reconstruction that
// both kernels, the general one and the lattice one, call in their hot loops. They are inline here so that every
// kernel's translation unit sees them and the compiler can inline them into its loops, as in one file.

#include <cstring>
#include <vector>

#include "bsgen/solve/reconstruction.hpp"
#include "bsgen/solve/shallow_water.hpp"
#include "bsgen/solve/sw_physics.hpp"

namespace bsgen {

namespace sw {

/// Calls f(items[i]) for i = 0, 1, …: one OpenMP loop with a static schedule when `parallel`, else in order. The
/// iterations must be independent (each writes only its own item's entries).
template <class F> inline void for_each_parallel(const std::vector<int>& items, bool parallel, F&& f) {
  const long n = static_cast<long>(items.size());
#pragma omp parallel for schedule(static) if (parallel)
  for (long i = 0; i < n; ++i)
    f(items[i]);
}

} // namespace sw

inline void ShallowWaterSolver::edge_flux(const SwState& s, int e, double* f) const {
  const SwEdge& ed = mesh_.edges[e];
  sw::CellState L, R;
  edge_states(s, e, L, R);
  sw::riemann_flux(L, R, ed.normal.x, ed.normal.y, opt_, f);
}

inline void ShallowWaterSolver::edge_states(const SwState& s, int e, sw::CellState& L, sw::CellState& R) const {
  const SwEdge& ed = mesh_.edges[e];
  const double nx = ed.normal.x, ny = ed.normal.y;
  const int l = ed.left;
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
}

inline void ShallowWaterSolver::reconstruct_cell(const SwState& s, int c, const int* nb) {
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

} // namespace bsgen
