#include "bsgen/solve/shallow_water.hpp"

// The lattice kernel of the shallow-water solver: on the blocks of a generated grid, neighbours and fluxes by index
// arithmetic within each fragment (the special slots from their solver edges), one fragment at a time.

#include <cstdint>
#include <vector>

#include "bsgen/solve/lattice.hpp"
#include "bsgen/solve/shallow_water_detail.hpp"

namespace bsgen {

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

} // namespace bsgen
