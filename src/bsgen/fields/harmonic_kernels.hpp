#pragma once
// The row kernels of the harmonic extension's solver (internal to fields/; harmonic_extension.cpp): the graph
// Laplacian of the 4-neighbour grid, red-black Gauss–Seidel / SOR, bilinear prolongation and its transpose, each on
// one grid row at a time so that the solver can chain them in one pass over the rows (wavefront).
//
// Speed: every kernel walks precomputed runs of free nodes per grid row (no per-node mask test, unit stride, the
// border nodes peeled), and the node value type T is either double (one field) or a pair of doubles (two fields
// sharing the mask, e.g. size and depth): one sweep then serves both right-hand sides with 2-wide SIMD. Each lane
// does exactly the arithmetic of the one-field solve, so a pair gives bit-identical fields to two single solves.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace bsgen::harmonic_detail {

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

} // namespace bsgen::harmonic_detail
