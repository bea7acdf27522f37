#include "bsgen/fields/harmonic_extension.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "bsgen/core/error.hpp"
#include "bsgen/core/huge_pages.hpp"
#include "bsgen/fields/harmonic_kernels.hpp"

namespace bsgen {

// The discrete problem on one grid: the graph Laplacian of the 4-neighbour grid, A = D − W (D = number of existing
// neighbours: 4 inside, 3 on a border, 2 at a corner, i.e. zero flux through the box border), restricted to the free
// nodes. It is symmetric positive definite when every free region touches a fixed node, so the finest problem is
// solved by conjugate gradients preconditioned with a symmetric multigrid V-cycle (robust even where the coarse grids
// represent the fixed region poorly, e.g. thin strips of free nodes). The row kernels are in harmonic_kernels.hpp.
namespace harmonic_detail {

// Scratch arrays of a few to tens of MB, touched for the first time here: huge pages (core/huge_pages.hpp).
template <class T> using Scratch = std::vector<T, HugePageAllocator<T>>;

template <class T> struct Work {
  Scratch<T> z, res, fc, zc; // per level: V-cycle correction, residual, coarse rhs, coarse correction
};

// The step of CG that precedes a V-cycle: u += alpha p, r −= alpha ap row by row, fused into the V-cycle's first pass
// (`change` collects max |alpha p|).
template <class T> struct CgUpdate {
  T* u;
  T* r;
  const T* p;
  const T* ap;
  T alpha;
  T change;
  void row(const Level& L, int i) {
    const std::size_t row = static_cast<std::size_t>(i) * L.ny;
    for_row(L, i, [&](int j0, int j1) {
      T* uu = u + row;
      T* rr = r + row;
      const T* pp = p + row;
      const T* aa = ap + row;
      T c = change;
      for (int j = j0; j < j1; ++j) {
        const T d = alpha * pp[j];
        uu[j] += d;
        c = vmax(c, vabs(d));
        rr[j] -= alpha * aa[j];
      }
      change = c;
    });
  }
};

// z = M r with M a symmetric V-cycle from level l down (zero initial guess). The coarsest grid gets a fixed number
// of symmetric SOR sweeps so that M stays a fixed symmetric linear operator (a requirement of CG). With `update`, its
// rows are applied (producing r) in the first pass; with `rz`, Σ r·z is returned there.
template <class T>
void vcycle(const std::vector<Level>& levels, std::size_t l, const T* r, T* z, const HarmonicOptions& o,
            std::vector<Work<T>>& work, CgUpdate<T>* update = nullptr, T* rz = nullptr) {
  const Level& L = levels[l];
  auto zero_row = [&](int i) {
    const std::size_t row = static_cast<std::size_t>(i) * L.ny;
    for_row(L, i, [&](int j0, int j1) { std::fill(z + row + j0, z + row + j1, splat<T>(0.0)); });
  };
  auto rz_row = [&](int i) {
    const std::size_t row = static_cast<std::size_t>(i) * L.ny;
    T s = *rz;
    for_row(L, i, [&](int j0, int j1) {
      for (int j = j0; j < j1; ++j)
        s += r[row + j] * z[row + j];
    });
    *rz = s;
  };
  if (l + 1 == levels.size()) {
    for (int i = 0; i < L.nx; ++i) {
      if (update) update->row(L, i);
      zero_row(i);
    }
    const double omega = 2.0 / (1.0 + std::sin(std::numbers::pi / std::max(L.nx, L.ny)));
    // A small coarsest grid is solved nearly exactly; a large one (node counts that do not halve) only smoothed.
    const int sweeps = L.size() <= 4096 ? 2 * std::max(L.nx, L.ny) : 4;
    smooth(L, z, r, sweeps, true, omega);
    smooth(L, z, r, sweeps, false, omega);
    if (rz)
      for (int i = 0; i < L.nx; ++i)
        rz_row(i);
    return;
  }
  const Level& C = levels[l + 1];
  Work<T>& wc = work[l + 1];
  T* res = work[l].res.data();
  T* fc = wc.fc.data();
  const int S = 2 * o.smoothing_sweeps; // colour passes per smoothing
  // Pass 1: [CG update], zero z, presmoothing (red first), residual, restriction (coarse row I after fine row 2I+1).
  wavefront(L.nx, S + 4, [&](int s, int i) {
    if (s == 0) {
      if (update) update->row(L, i);
    } else if (s == 1) {
      zero_row(i);
    } else if (s < S + 2) {
      colour_row(L, z, r, i, (s - 2) & 1, 1.0);
    } else if (s == S + 2) {
      residual_row(L, r, z, res, i);
    } else if ((i & 1) == 0) {
      restrict_row(L, res, C, fc, i / 2);
    }
  });
  vcycle(levels, l + 1, fc, wc.zc.data(), o, work);
  // Pass 2: prolongation, postsmoothing (black first), [Σ r·z].
  const T* zc = wc.zc.data();
  wavefront(L.nx, S + 2, [&](int s, int i) {
    if (s == 0)
      prolongate_add_row(L, C, zc, z, i);
    else if (s <= S)
      colour_row(L, z, r, i, ((s - 1) & 1) ^ 1, 1.0);
    else if (rz)
      rz_row(i);
  });
}

// Solves level `l` of the hierarchy for u (fixed entries kept) by V-cycle-preconditioned CG from the initial u.
// Each lane stops (is frozen: no further change) after the first step that changes none of its nodes by more than
// its tolerance. Returns per lane the iterations and the last change.
template <class T>
void pcg(const std::vector<Level>& levels, std::size_t l, T* u, const std::array<double, 2>& tol,
         const HarmonicOptions& o, std::vector<Work<T>>& work, std::array<int, 2>& iterations,
         std::array<double, 2>& last_change) {
  constexpr int K = lanes<T>;
  const Level& L = levels[l];
  const int nx = L.nx, ny = L.ny;
  // r = −A u over the whole grid (the fixed values act as boundary data), kept on the free nodes.
  Scratch<T> r(L.size(), splat<T>(0.0)), p(L.size(), splat<T>(0.0)), ap(L.size(), splat<T>(0.0));
  T* z = work[l].z.data();
  L.for_runs([&](int i, int j0, int j1) {
    for (int j = j0; j < j1; ++j) {
      const std::size_t k = static_cast<std::size_t>(i) * ny + j;
      int n = 0;
      const T s = neighbour_sum(u, nx, ny, i, j, &n);
      r[k] = s - static_cast<double>(n) * u[k];
    }
  });
  T rz = splat<T>(0.0);
  vcycle<T>(levels, l, r.data(), z, o, work, nullptr, &rz);
  std::array<bool, 2> active{};
  for (int k = 0; k < K; ++k) {
    active[k] = lane(rz, k) > 0.0;
    iterations[k] = 0;
    last_change[k] = 0.0;
  }
  T beta = splat<T>(0.0), keep = splat<T>(1.0);
  CgUpdate<T> update{u, r.data(), p.data(), ap.data(), splat<T>(0.0), splat<T>(0.0)};
  for (int it = 0; it < o.max_cycles; ++it) {
    bool any = false;
    for (int k = 0; k < K; ++k)
      any |= active[k];
    if (!any) break;
    // p = z + beta p (frozen lanes get p = 0, so alpha stays 0 for them) and ap = A p with Σ p·ap, in one pass.
    T pap = splat<T>(0.0);
    wavefront(nx, 2, [&](int s, int i) {
      if (s == 0) {
        const std::size_t row = static_cast<std::size_t>(i) * ny;
        T* pp = p.data() + row;
        const T* zz = z + row;
        for_row(L, i, [&](int j0, int j1) {
          for (int j = j0; j < j1; ++j)
            pp[j] = keep * (zz[j] + beta * pp[j]);
        });
      } else {
        pap += apply_row(L, p.data(), ap.data(), i);
      }
    });
    T alpha = splat<T>(0.0);
    for (int k = 0; k < K; ++k) {
      if (active[k] && !(lane(pap, k) > 0.0)) active[k] = false;
      if (active[k]) set_lane(alpha, k, lane(rz, k) / lane(pap, k));
    }
    update.alpha = alpha;
    update.change = splat<T>(0.0);
    // The update of u and r is the first stage of the next V-cycle's pass; the V-cycle result is only needed if a
    // lane goes on, which the change decides after the pass (z is then unused).
    T rz_new = splat<T>(0.0);
    vcycle(levels, l, r.data(), z, o, work, &update, &rz_new);
    bool any_left = false;
    for (int k = 0; k < K; ++k) {
      if (!active[k]) continue;
      ++iterations[k];
      last_change[k] = lane(update.change, k);
      if (last_change[k] <= tol[k]) active[k] = false;
      if (active[k] && !(lane(rz_new, k) > 0.0)) active[k] = false;
      if (active[k]) set_lane(beta, k, lane(rz_new, k) / lane(rz, k));
      any_left |= active[k];
    }
    if (!any_left) break;
    rz = rz_new;
    for (int k = 0; k < K; ++k)
      set_lane(keep, k, active[k] ? 1.0 : 0.0);
  }
}

// Solves all lanes of `values` (fixed nodes hold their data) in place.
template <class T>
std::array<HarmonicResult, 2> solve(std::vector<T>& values, int nx, int ny, const std::vector<std::uint8_t>& fixed,
                                    const HarmonicOptions& options) {
  constexpr int K = lanes<T>;
  T lo = splat<T>(INFINITY), hi = splat<T>(-INFINITY), sum = splat<T>(0.0);
  std::size_t count = 0;
  for (std::size_t k = 0; k < fixed.size(); ++k)
    if (fixed[k]) {
      const T v = values[k];
      lo = -vmax(-lo, -v), hi = vmax(hi, v), sum += v, ++count;
    }
  if (count == 0) throw OptionError("harmonic_extension: no fixed node");
  std::array<double, 2> tol{};
  for (int k = 0; k < K; ++k) {
    const double scale = std::max(std::abs(lane(lo, k)), std::abs(lane(hi, k)));
    tol[k] = options.tolerance * (scale > 0.0 ? scale : 1.0);
  }

  // The hierarchy: halve while both node counts minus one are even (nested grids) and the shorter side stays at
  // least coarsest_nodes. A coarse node is fixed where its fine node is (injection); solution values u[l] likewise.
  std::vector<Level> levels(1);
  std::vector<std::vector<T>> u(1);
  u[0] = std::move(values);
  levels[0].nx = nx, levels[0].ny = ny, levels[0].fixed = fixed;
  levels[0].build_runs();
  while (true) {
    const Level& f = levels.back();
    if ((f.nx - 1) % 2 || (f.ny - 1) % 2 || (std::min(f.nx, f.ny) - 1) / 2 + 1 < std::max(options.coarsest_nodes, 3))
      break;
    Level c;
    c.nx = (f.nx - 1) / 2 + 1, c.ny = (f.ny - 1) / 2 + 1;
    c.fixed.assign(c.size(), 0);
    std::vector<T> uc(c.size(), splat<T>(0.0));
    const std::vector<T>& uf = u.back();
    for (int I = 0; I < c.nx; ++I)
      for (int J = 0; J < c.ny; ++J) {
        const std::size_t kf = static_cast<std::size_t>(2 * I) * f.ny + 2 * J;
        const std::size_t kc = static_cast<std::size_t>(I) * c.ny + J;
        c.fixed[kc] = f.fixed[kf];
        if (f.fixed[kf]) uc[kc] = uf[kf];
      }
    c.build_runs();
    levels.push_back(std::move(c));
    u.push_back(std::move(uc));
  }
  // Work vectors are zero on fixed nodes for good: the kernels only write free nodes. Only what a level uses is
  // allocated (first touch of these pages is a noticeable part of the run time).
  std::vector<Work<T>> work(levels.size());
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const std::size_t n = levels[l].size();
    work[l].z.assign(n, splat<T>(0.0));
    if (l + 1 < levels.size()) work[l].res.assign(n, splat<T>(0.0));
    if (l > 0) work[l].fc.assign(n, splat<T>(0.0)), work[l].zc.assign(n, splat<T>(0.0));
  }

  // Nested iteration: the coarsest grid starts from the mean fixed value, every finer grid from the bilinear
  // interpolation of the coarser solution; each is solved by PCG with the grids below it.
  std::array<HarmonicResult, 2> report{};
  for (int k = 0; k < K; ++k)
    report[k].levels = static_cast<int>(levels.size()), report[k].converged = true;
  const T mean = sum / static_cast<double>(count);
  for (std::size_t l = levels.size(); l-- > 0;) {
    const Level& L = levels[l];
    T* ul = u[l].data();
    L.for_runs([&](int i, int j0, int j1) {
      for (int j = j0; j < j1; ++j)
        ul[static_cast<std::size_t>(i) * L.ny + j] =
            (l + 1 == levels.size()) ? mean : prolongated(levels[l + 1], u[l + 1].data(), i, j);
    });
    std::array<int, 2> it{};
    std::array<double, 2> change{};
    pcg(levels, l, ul, tol, options, work, it, change);
    for (int k = 0; k < K; ++k) {
      if (change[k] > tol[k]) report[k].converged = false;
      if (l == 0) report[k].iterations = it[k], report[k].final_update = change[k];
    }
    if (l + 1 < levels.size()) u[l + 1] = {}; // the coarser solution has served its purpose
  }

  values = std::move(u[0]);
  for (std::size_t k = 0; k < values.size(); ++k)
    if (!fixed[k])
      for (int q = 0; q < K; ++q)
        set_lane(values[k], q, std::clamp(lane(values[k], q), lane(lo, q), lane(hi, q)));
  return report;
}

} // namespace harmonic_detail

namespace {

void check_options(const HarmonicOptions& options) {
  if (!(options.tolerance > 0.0) || options.max_cycles < 1 || options.smoothing_sweeps < 1)
    throw OptionError("harmonic_extension: tolerance, max_cycles and smoothing_sweeps must be positive");
}

} // namespace

HarmonicResult harmonic_extension(ScalarGrid& grid, const std::vector<std::uint8_t>& fixed,
                                  const HarmonicOptions& options) {
  if (fixed.size() != grid.values().size()) throw OptionError("harmonic_extension: mask size differs from the grid");
  check_options(options);
  return harmonic_detail::solve(grid.values(), grid.nx(), grid.ny(), fixed, options)[0];
}

std::array<HarmonicResult, 2> harmonic_extension_pair(ScalarGrid& first, ScalarGrid& second,
                                                      const std::vector<std::uint8_t>& fixed,
                                                      const HarmonicOptions& options) {
  if (first.nx() != second.nx() || first.ny() != second.ny())
    throw OptionError("harmonic_extension_pair: the grids differ in size");
  if (fixed.size() != first.values().size()) throw OptionError("harmonic_extension: mask size differs from the grid");
  check_options(options);
  const std::size_t n = fixed.size();
  std::vector<harmonic_detail::v2d> both(n);
  const double* a = first.values().data();
  const double* b = second.values().data();
  for (std::size_t k = 0; k < n; ++k)
    both[k] = harmonic_detail::v2d{a[k], b[k]};
  const auto reports = harmonic_detail::solve(both, first.nx(), first.ny(), fixed, options);
  double* oa = first.values().data();
  double* ob = second.values().data();
  for (std::size_t k = 0; k < n; ++k)
    oa[k] = both[k][0], ob[k] = both[k][1];
  return reports;
}

} // namespace bsgen
