#include "bsgen/fields/harmonic_extension.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "bsgen/core/error.hpp"
#include "bsgen/core/huge_pages.hpp"

namespace bsgen {
namespace {

// The discrete problem on one grid: the graph Laplacian of the 4-neighbour grid, A = D − W (D = number of existing
// neighbours: 4 inside, 3 on a border, 2 at a corner, i.e. zero flux through the box border), restricted to the free
// nodes. It is symmetric positive definite when every free region touches a fixed node, so the finest problem is
// solved by conjugate gradients preconditioned with a symmetric multigrid V-cycle (robust even where the coarse grids
// represent the fixed region poorly, e.g. thin strips of free nodes).
//
// Speed: every kernel walks precomputed runs of free nodes per grid row (no per-node mask test, unit stride, the
// border nodes peeled), and the node value type T is either double (one field) or a pair of doubles (two fields
// sharing the mask, e.g. size and depth): one sweep then serves both right-hand sides with 2-wide SIMD. Each lane
// does exactly the arithmetic of the one-field solve, so a pair gives bit-identical fields to two single solves.

using v2d = double __attribute__((vector_size(16)));

inline double vmax(double a, double b) { return a > b ? a : b; }
inline v2d vmax(v2d a, v2d b) { return a > b ? a : b; }
inline double vabs(double a) { return std::abs(a); }
inline v2d vabs(v2d a) { return a < 0.0 ? -a : a; }

template <class T> constexpr int lanes = sizeof(T) / sizeof(double);
template <class T> double lane(const T& x, int k) {
  if constexpr (lanes<T> == 1)
    return (void)k, x;
  else
    return x[k];
}
template <class T> void set_lane(T& x, int k, double v) {
  if constexpr (lanes<T> == 1)
    (void)k, x = v;
  else
    x[k] = v;
}
template <class T> T splat(double v) {
  T x;
  for (int k = 0; k < lanes<T>; ++k)
    set_lane(x, k, v);
  return x;
}

struct Run {
  int j0, j1; // free nodes j0 ≤ j < j1 of one row
};

struct Level {
  int nx = 0, ny = 0;
  std::vector<std::uint8_t> fixed;
  std::vector<int> row_runs; // runs of row i: runs[row_runs[i] .. row_runs[i+1])
  std::vector<Run> runs;
  std::size_t size() const { return static_cast<std::size_t>(nx) * ny; }

  void build_runs() {
    row_runs.assign(static_cast<std::size_t>(nx) + 1, 0);
    runs.clear();
    for (int i = 0; i < nx; ++i) {
      const std::uint8_t* f = fixed.data() + static_cast<std::size_t>(i) * ny;
      for (int j = 0; j < ny;) {
        if (f[j]) {
          ++j;
          continue;
        }
        const int j0 = j;
        while (j < ny && !f[j])
          ++j;
        runs.push_back({j0, j});
      }
      row_runs[static_cast<std::size_t>(i) + 1] = static_cast<int>(runs.size());
    }
  }

  // Calls fn(i, j0, j1) for every free run, rows in order.
  template <class Fn> void for_runs(Fn&& fn) const {
    for (int i = 0; i < nx; ++i)
      for (int r = row_runs[i]; r < row_runs[i + 1]; ++r)
        fn(i, runs[r].j0, runs[r].j1);
  }
};

// Sum of the existing 4-neighbours of (i, j) and their number (the border and corner nodes).
template <class T> inline T neighbour_sum(const T* x, int nx, int ny, int i, int j, int* count) {
  const std::size_t k = static_cast<std::size_t>(i) * ny + j;
  T s = splat<T>(0.0);
  int n = 0;
  if (i > 0) s += x[k - ny], ++n;
  if (i + 1 < nx) s += x[k + ny], ++n;
  if (j > 0) s += x[k - 1], ++n;
  if (j + 1 < ny) s += x[k + 1], ++n;
  *count = n;
  return s;
}

// Calls fn(j0, j1) for every free run of row i.
template <class Fn> inline void for_row(const Level& L, int i, Fn&& fn) {
  for (int r = L.row_runs[i]; r < L.row_runs[i + 1]; ++r)
    fn(L.runs[r].j0, L.runs[r].j1);
}

// Runs `stages` row kernels as one pass over the rows: at step w, stage s works on row w − s. A stage that reads rows
// i−1..i+1 of what the stage before it wrote therefore sees them finished, so the result is that of running the
// stages one after another over the whole grid, with one trip through memory instead of `stages`.
template <class Fn> inline void wavefront(int nx, int stages, Fn&& fn) {
  for (int w = 0; w < nx + stages - 1; ++w)
    for (int s = 0; s < stages; ++s) {
      const int i = w - s;
      if (i >= 0 && i < nx) fn(s, i);
    }
}

// y = A x on the free nodes of row i (x is zero on fixed nodes; y is not written there: callers keep it zero).
// Returns Σ x·y over them (per lane), which PCG needs next.
template <class T> T apply_row(const Level& L, const T* x, T* y, int i) {
  const int nx = L.nx, ny = L.ny;
  T dot = splat<T>(0.0);
  const std::size_t row = static_cast<std::size_t>(i) * ny;
  for_row(L, i, [&](int j0, int j1) {
    if (i == 0 || i + 1 == nx) {
      for (int j = j0; j < j1; ++j) {
        int n = 0;
        const T s = neighbour_sum(x, nx, ny, i, j, &n);
        y[row + j] = static_cast<double>(n) * x[row + j] - s;
        dot += x[row + j] * y[row + j];
      }
      return;
    }
    const T* u = x + row;
    T* v = y + row;
    int j = j0;
    if (j == 0) {
      v[0] = 3.0 * u[0] - (u[-ny] + u[ny] + u[1]);
      dot += u[0] * v[0];
      ++j;
    }
    const int je = j1 == ny ? ny - 1 : j1;
    for (; j < je; ++j) {
      v[j] = 4.0 * u[j] - (u[j - ny] + u[j + ny] + u[j - 1] + u[j + 1]);
      dot += u[j] * v[j];
    }
    if (je < j1) {
      v[j] = 3.0 * u[j] - (u[j - ny] + u[j + ny] + u[j - 1]);
      dot += u[j] * v[j];
    }
  });
  return dot;
}

// res = r − A z on the free nodes of row i.
template <class T> void residual_row(const Level& L, const T* r, const T* z, T* res, int i) {
  apply_row(L, z, res, i);
  const std::size_t row = static_cast<std::size_t>(i) * L.ny;
  for_row(L, i, [&](int j0, int j1) {
    for (int j = j0; j < j1; ++j)
      res[row + j] = r[row + j] - res[row + j];
  });
}

// One Gauss–Seidel (omega = 1) or SOR update for A x = f of the nodes of row i with (i + j) % 2 == colour.
template <class T> void colour_row(const Level& L, T* x, const T* f, int i, int colour, double omega) {
  const int nx = L.nx, ny = L.ny;
  const std::size_t row = static_cast<std::size_t>(i) * ny;
  for_row(L, i, [&](int j0, int j1) {
    int j = j0 + ((i + j0 + colour) & 1);
    if (i == 0 || i + 1 == nx) {
      for (; j < j1; j += 2) {
        int n = 0;
        const T s = neighbour_sum(x, nx, ny, i, j, &n);
        x[row + j] += omega * ((f[row + j] + s) / static_cast<double>(n) - x[row + j]);
      }
      return;
    }
    T* u = x + row;
    const T* rhs = f + row;
    if (j == 0) {
      u[0] += omega * ((rhs[0] + u[-ny] + u[ny] + u[1]) / 3.0 - u[0]);
      j = 2;
    }
    const int je = j1 == ny ? ny - 1 : j1;
    for (; j < je; j += 2)
      u[j] += omega * (0.25 * (rhs[j] + u[j - ny] + u[j + ny] + u[j - 1] + u[j + 1]) - u[j]);
    if (j == ny - 1 && j1 == ny) u[j] += omega * ((rhs[j] + u[j - ny] + u[j + ny] + u[j - 1]) / 3.0 - u[j]);
  });
}

// Symmetric SOR smoothing as plain passes (the coarsest grid, where sweeps outnumber rows): red then black when
// forward, black then red otherwise.
template <class T> void smooth(const Level& L, T* x, const T* f, int sweeps, bool forward, double omega) {
  for (int s = 0; s < 2 * sweeps; ++s) {
    const int colour = (s & 1) ^ (forward ? 0 : 1);
    for (int i = 0; i < L.nx; ++i)
      colour_row(L, x, f, i, colour, omega);
  }
}

// Bilinear value of the coarse vector at fine node (i, j) of the nested grid (fine 2I ↔ coarse I).
template <class T> inline T prolongated(const Level& c, const T* xc, int i, int j) {
  const int I = i / 2, J = j / 2;
  const bool oi = i & 1, oj = j & 1;
  const T* u = xc + static_cast<std::size_t>(I) * c.ny + J;
  if (!oi && !oj) return u[0];
  if (oi && !oj) return 0.5 * (u[0] + u[c.ny]);
  if (!oi && oj) return 0.5 * (u[0] + u[1]);
  return 0.25 * (u[0] + u[1] + u[c.ny] + u[c.ny + 1]);
}

// z += P zc on the free fine nodes of row i (bilinear prolongation) without per-node parity branches.
template <class T> void prolongate_add_row(const Level& f, const Level& c, const T* zc, T* z, int i) {
  const int cny = c.ny;
  T* out = z + static_cast<std::size_t>(i) * f.ny;
  const T* a = zc + static_cast<std::size_t>(i / 2) * cny;
  for_row(f, i, [&](int j0, int j1) {
    if ((i & 1) == 0) {
      int j = j0;
      if (j & 1) {
        out[j] += 0.5 * (a[j / 2] + a[j / 2 + 1]);
        ++j;
      }
      for (; j + 1 < j1; j += 2) {
        const int J = j / 2;
        out[j] += a[J];
        out[j + 1] += 0.5 * (a[J] + a[J + 1]);
      }
      if (j < j1) out[j] += a[j / 2];
    } else {
      const T* b = a + cny;
      int j = j0;
      if (j & 1) {
        out[j] += 0.25 * (a[j / 2] + a[j / 2 + 1] + b[j / 2] + b[j / 2 + 1]);
        ++j;
      }
      for (; j + 1 < j1; j += 2) {
        const int J = j / 2;
        out[j] += 0.5 * (a[J] + b[J]);
        out[j + 1] += 0.25 * (a[J] + a[J + 1] + b[J] + b[J + 1]);
      }
      if (j < j1) out[j] += 0.5 * (a[j / 2] + b[j / 2]);
    }
  });
}

// fc = Pᵀ r on the free nodes of coarse row I: the transpose of bilinear prolongation (weights 1, ½, ¼), which with
// the coarse graph Laplacian approximates the Galerkin operator Pᵀ A P. fc is not written on fixed coarse nodes (kept
// zero). Reads fine rows 2I−1 .. 2I+1.
template <class T> void restrict_row(const Level& f, const T* r, const Level& c, T* fc, int I) {
  const int fny = f.ny, fnx = f.nx;
  T* out = fc + static_cast<std::size_t>(I) * c.ny;
  // Fine rows 2I−1, 2I, 2I+1 with weights ½, 1, ½ (missing rows beyond the border contribute nothing).
  const T* rows[3];
  double wr[3];
  int nr = 0;
  for (int di = -1; di <= 1; ++di) {
    const int i = 2 * I + di;
    if (i < 0 || i >= fnx) continue;
    rows[nr] = r + static_cast<std::size_t>(i) * fny;
    wr[nr++] = di == 0 ? 1.0 : 0.5;
  }
  auto column = [&](int j) { // Σ over the rows of weight · r[i][j]
    T s = wr[0] * rows[0][j];
    for (int q = 1; q < nr; ++q)
      s += wr[q] * rows[q][j];
    return s;
  };
  for_row(c, I, [&](int J0, int J1) {
    int J = J0;
    if (J == 0) {
      out[0] = column(0) + 0.5 * column(1);
      J = 1;
    }
    const int Je = J1 == c.ny ? c.ny - 1 : J1;
    if (nr == 3) {
      const T *r0 = rows[0], *r1 = rows[1], *r2 = rows[2];
      for (; J < Je; ++J) {
        const int j = 2 * J;
        const T left = 0.5 * r0[j - 1] + r1[j - 1] + 0.5 * r2[j - 1];
        const T mid = 0.5 * r0[j] + r1[j] + 0.5 * r2[j];
        const T right = 0.5 * r0[j + 1] + r1[j + 1] + 0.5 * r2[j + 1];
        out[J] = 0.5 * left + mid + 0.5 * right;
      }
    } else {
      for (; J < Je; ++J)
        out[J] = 0.5 * column(2 * J - 1) + column(2 * J) + 0.5 * column(2 * J + 1);
    }
    if (J < J1) out[J] = 0.5 * column(2 * J - 1) + column(2 * J);
  });
}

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
std::array<HarmonicReport, 2> solve(std::vector<T>& values, int nx, int ny, const std::vector<std::uint8_t>& fixed,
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
  std::array<HarmonicReport, 2> report{};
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

void check_options(const HarmonicOptions& options) {
  if (!(options.tolerance > 0.0) || options.max_cycles < 1 || options.smoothing_sweeps < 1)
    throw OptionError("harmonic_extension: tolerance, max_cycles and smoothing_sweeps must be positive");
}

} // namespace

HarmonicReport harmonic_extension(ScalarGrid& grid, const std::vector<std::uint8_t>& fixed,
                                  const HarmonicOptions& options) {
  if (fixed.size() != grid.values().size()) throw OptionError("harmonic_extension: mask size differs from the grid");
  check_options(options);
  return solve(grid.values(), grid.nx(), grid.ny(), fixed, options)[0];
}

std::array<HarmonicReport, 2> harmonic_extension_pair(ScalarGrid& first, ScalarGrid& second,
                                                      const std::vector<std::uint8_t>& fixed,
                                                      const HarmonicOptions& options) {
  if (first.nx() != second.nx() || first.ny() != second.ny())
    throw OptionError("harmonic_extension_pair: the grids differ in size");
  if (fixed.size() != first.values().size()) throw OptionError("harmonic_extension: mask size differs from the grid");
  check_options(options);
  const std::size_t n = fixed.size();
  std::vector<v2d> both(n);
  const double* a = first.values().data();
  const double* b = second.values().data();
  for (std::size_t k = 0; k < n; ++k)
    both[k] = v2d{a[k], b[k]};
  const auto reports = solve(both, first.nx(), first.ny(), fixed, options);
  double* oa = first.values().data();
  double* ob = second.values().data();
  for (std::size_t k = 0; k < n; ++k)
    oa[k] = both[k][0], ob[k] = both[k][1];
  return reports;
}

} // namespace bsgen
