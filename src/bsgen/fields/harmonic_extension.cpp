#include "bsgen/fields/harmonic_extension.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "bsgen/core/error.hpp"

namespace bsgen {
namespace {

// The discrete problem on one grid: the graph Laplacian of the 4-neighbour grid, A = D − W (D = number of existing
// neighbours: 4 inside, 3 on a border, 2 at a corner, i.e. zero flux through the box border), restricted to the free
// nodes. It is symmetric positive definite when every free region touches a fixed node, so the finest problem is
// solved by conjugate gradients preconditioned with a symmetric multigrid V-cycle (robust even where the coarse grids
// represent the fixed region poorly, e.g. thin strips of free nodes).
struct Level {
  int nx = 0, ny = 0;
  std::vector<std::uint8_t> fixed;
  std::size_t size() const { return static_cast<std::size_t>(nx) * ny; }
};

using Vec = std::vector<double>;

// Sum of the existing 4-neighbours of (i, j) and their number.
inline double neighbour_sum(const double* x, int nx, int ny, int i, int j, int* count) {
  const std::size_t k = static_cast<std::size_t>(i) * ny + j;
  if (i > 0 && i + 1 < nx && j > 0 && j + 1 < ny) {
    *count = 4;
    return x[k - ny] + x[k + ny] + x[k - 1] + x[k + 1];
  }
  double s = 0.0;
  int n = 0;
  if (i > 0) s += x[k - ny], ++n;
  if (i + 1 < nx) s += x[k + ny], ++n;
  if (j > 0) s += x[k - 1], ++n;
  if (j + 1 < ny) s += x[k + 1], ++n;
  *count = n;
  return s;
}

// y = A x on the free nodes (x is zero on fixed nodes), 0 on fixed nodes.
void apply(const Level& L, const Vec& x, Vec& y) {
  const int nx = L.nx, ny = L.ny;
  y.resize(L.size());
  const double* u = x.data();
  for (int i = 0; i < nx; ++i) {
    const std::size_t row = static_cast<std::size_t>(i) * ny;
    const bool inner_row = i > 0 && i + 1 < nx;
    for (int j = 0; j < ny; ++j) {
      const std::size_t k = row + j;
      if (inner_row && j > 0 && j + 1 < ny) {
        // Branch-free interior stencil; the mask multiplies so that this loop vectorises.
        y[k] = L.fixed[k] ? 0.0 : 4.0 * u[k] - (u[k - ny] + u[k + ny] + u[k - 1] + u[k + 1]);
        continue;
      }
      int n = 0;
      const double s = neighbour_sum(u, nx, ny, i, j, &n);
      y[k] = L.fixed[k] ? 0.0 : n * u[k] - s;
    }
  }
}

// One Gauss–Seidel (omega = 1) or SOR pass for A x = f over one colour of the red-black ordering.
void colour_pass(const Level& L, Vec& x, const Vec& f, int colour, double omega) {
  const int nx = L.nx, ny = L.ny;
  double* u = x.data();
  const double* rhs = f.data();
  const std::uint8_t* fx = L.fixed.data();
  for (int i = 0; i < nx; ++i) {
    const std::size_t row = static_cast<std::size_t>(i) * ny;
    int j = (i + colour) & 1;
    if (i > 0 && i + 1 < nx) {
      if (j == 0) { // left border node
        if (!fx[row]) {
          int n = 0;
          const double s = neighbour_sum(u, nx, ny, i, 0, &n);
          u[row] += omega * ((rhs[row] + s) / n - u[row]);
        }
        j = 2;
      }
      for (; j + 1 < ny; j += 2) {
        const std::size_t k = row + j;
        const double target = 0.25 * (rhs[k] + u[k - ny] + u[k + ny] + u[k - 1] + u[k + 1]);
        u[k] += fx[k] ? 0.0 : omega * (target - u[k]);
      }
      if (j == ny - 1 && !fx[row + j]) { // right border node
        int n = 0;
        const double s = neighbour_sum(u, nx, ny, i, j, &n);
        u[row + j] += omega * ((rhs[row + j] + s) / n - u[row + j]);
      }
      continue;
    }
    for (; j < ny; j += 2) {
      const std::size_t k = row + j;
      if (fx[k]) continue;
      int n = 0;
      const double s = neighbour_sum(u, nx, ny, i, j, &n);
      u[k] += omega * ((rhs[k] + s) / n - u[k]);
    }
  }
}

// Symmetric smoothing: red then black before the coarse correction, black then red after it.
void smooth(const Level& L, Vec& x, const Vec& f, int sweeps, bool forward, double omega = 1.0) {
  for (int s = 0; s < sweeps; ++s) {
    colour_pass(L, x, f, forward ? 0 : 1, omega);
    colour_pass(L, x, f, forward ? 1 : 0, omega);
  }
}

// Bilinear value of the coarse vector at fine node (i, j) of the nested grid (fine 2I ↔ coarse I).
inline double prolongated(const Level& c, const Vec& xc, int i, int j) {
  const int I = i / 2, J = j / 2;
  const bool oi = i & 1, oj = j & 1;
  const double* u = xc.data() + static_cast<std::size_t>(I) * c.ny + J;
  if (!oi && !oj) return u[0];
  if (oi && !oj) return 0.5 * (u[0] + u[c.ny]);
  if (!oi && oj) return 0.5 * (u[0] + u[1]);
  return 0.25 * (u[0] + u[1] + u[c.ny] + u[c.ny + 1]);
}

// fc = Pᵀ r: the transpose of bilinear prolongation (weights 1, ½, ¼), which with the coarse graph Laplacian
// approximates the Galerkin operator Pᵀ A P. Zero on fixed coarse nodes.
void restrict_transpose(const Level& f, const Vec& r, const Level& c, Vec& fc) {
  static constexpr double w[3] = {0.5, 1.0, 0.5};
  fc.assign(c.size(), 0.0);
  for (int I = 0; I < c.nx; ++I)
    for (int J = 0; J < c.ny; ++J) {
      const std::size_t kc = static_cast<std::size_t>(I) * c.ny + J;
      if (c.fixed[kc]) continue;
      double s = 0.0;
      for (int di = -1; di <= 1; ++di) {
        const int i = 2 * I + di;
        if (i < 0 || i >= f.nx) continue;
        for (int dj = -1; dj <= 1; ++dj) {
          const int j = 2 * J + dj;
          if (j < 0 || j >= f.ny) continue;
          s += w[di + 1] * w[dj + 1] * r[static_cast<std::size_t>(i) * f.ny + j];
        }
      }
      fc[kc] = s;
    }
}

// z = M r with M a symmetric V-cycle from level l down (zero initial guess). The coarsest grid gets a fixed number
// of symmetric SOR sweeps so that M stays a fixed symmetric linear operator (a requirement of CG).
void vcycle(const std::vector<Level>& levels, std::size_t l, const Vec& r, Vec& z, const HarmonicOptions& o,
            std::vector<Vec>& work) {
  const Level& L = levels[l];
  z.assign(L.size(), 0.0);
  if (l + 1 == levels.size()) {
    const double omega = 2.0 / (1.0 + std::sin(std::numbers::pi / std::max(L.nx, L.ny)));
    // A small coarsest grid is solved nearly exactly; a large one (node counts that do not halve) only smoothed.
    const int sweeps = L.size() <= 4096 ? 2 * std::max(L.nx, L.ny) : 4;
    smooth(L, z, r, sweeps, true, omega);
    smooth(L, z, r, sweeps, false, omega);
    return;
  }
  smooth(L, z, r, o.smoothing_sweeps, true);
  Vec& az = work[4 * l];
  Vec& res = work[4 * l + 1];
  Vec& fc = work[4 * l + 2];
  Vec& zc = work[4 * l + 3];
  apply(L, z, az);
  res.resize(L.size());
  for (std::size_t k = 0; k < L.size(); ++k)
    res[k] = r[k] - az[k];
  const Level& C = levels[l + 1];
  restrict_transpose(L, res, C, fc);
  vcycle(levels, l + 1, fc, zc, o, work);
  for (int i = 0; i < L.nx; ++i)
    for (int j = 0; j < L.ny; ++j) {
      const std::size_t k = static_cast<std::size_t>(i) * L.ny + j;
      if (!L.fixed[k]) z[k] += prolongated(C, zc, i, j);
    }
  smooth(L, z, r, o.smoothing_sweeps, false);
}

double dot(const Vec& a, const Vec& b) {
  double s = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k)
    s += a[k] * b[k];
  return s;
}

// Solves level `l` of the hierarchy for u (fixed entries kept) by V-cycle-preconditioned CG from the initial u.
// Stops when a step changes no node by more than tol. Returns the iterations and the last change.
int pcg(const std::vector<Level>& levels, std::size_t l, Vec& u, double tol, const HarmonicOptions& o,
        std::vector<Vec>& work, double* last_change) {
  const Level& L = levels[l];
  // r = −A u over the whole grid (the fixed values act as boundary data), kept on the free nodes.
  Vec r(L.size(), 0.0);
  for (int i = 0; i < L.nx; ++i)
    for (int j = 0; j < L.ny; ++j) {
      const std::size_t k = static_cast<std::size_t>(i) * L.ny + j;
      if (L.fixed[k]) continue;
      int n = 0;
      const double s = neighbour_sum(u.data(), L.nx, L.ny, i, j, &n);
      r[k] = s - n * u[k];
    }
  Vec z, p, ap;
  vcycle(levels, l, r, z, o, work);
  p = z;
  double rz = dot(r, z);
  double change = INFINITY;
  int it = 0;
  while (it < o.max_cycles && rz > 0.0) {
    apply(L, p, ap);
    const double pap = dot(p, ap);
    if (!(pap > 0.0)) break;
    const double alpha = rz / pap;
    change = 0.0;
    for (std::size_t k = 0; k < L.size(); ++k) {
      const double d = alpha * p[k];
      u[k] += d;
      change = std::max(change, std::abs(d));
      r[k] -= alpha * ap[k];
    }
    ++it;
    if (change <= tol) break;
    vcycle(levels, l, r, z, o, work);
    const double rz_new = dot(r, z);
    const double beta = rz_new / rz;
    rz = rz_new;
    for (std::size_t k = 0; k < L.size(); ++k)
      p[k] = z[k] + beta * p[k];
  }
  *last_change = it == 0 ? 0.0 : change;
  return it;
}

} // namespace

HarmonicReport harmonic_extension(ScalarGrid& grid, const std::vector<std::uint8_t>& fixed,
                                  const HarmonicOptions& options) {
  if (fixed.size() != grid.values().size()) throw OptionError("harmonic_extension: mask size differs from the grid");
  if (!(options.tolerance > 0.0) || options.max_cycles < 1 || options.smoothing_sweeps < 1)
    throw OptionError("harmonic_extension: tolerance, max_cycles and smoothing_sweeps must be positive");
  double lo = INFINITY, hi = -INFINITY, sum = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < fixed.size(); ++k)
    if (fixed[k]) {
      const double v = grid.values()[k];
      lo = std::min(lo, v), hi = std::max(hi, v), sum += v, ++count;
    }
  if (count == 0) throw OptionError("harmonic_extension: no fixed node");
  const double scale = std::max(std::abs(lo), std::abs(hi));
  const double tol = options.tolerance * (scale > 0.0 ? scale : 1.0);

  // The hierarchy: halve while both node counts minus one are even (nested grids) and the shorter side stays at
  // least coarsest_nodes. A coarse node is fixed where its fine node is (injection); solution values u[l] likewise.
  std::vector<Level> levels(1);
  std::vector<Vec> u(1, grid.values());
  levels[0] = {grid.nx(), grid.ny(), fixed};
  while (true) {
    const Level& f = levels.back();
    if ((f.nx - 1) % 2 || (f.ny - 1) % 2 || (std::min(f.nx, f.ny) - 1) / 2 + 1 < std::max(options.coarsest_nodes, 3))
      break;
    Level c{(f.nx - 1) / 2 + 1, (f.ny - 1) / 2 + 1, {}};
    c.fixed.assign(c.size(), 0);
    Vec uc(c.size(), 0.0);
    for (int I = 0; I < c.nx; ++I)
      for (int J = 0; J < c.ny; ++J) {
        const std::size_t kf = static_cast<std::size_t>(2 * I) * f.ny + 2 * J;
        const std::size_t kc = static_cast<std::size_t>(I) * c.ny + J;
        c.fixed[kc] = f.fixed[kf];
        if (f.fixed[kf]) uc[kc] = u.back()[kf];
      }
    levels.push_back(std::move(c));
    u.push_back(std::move(uc));
  }
  std::vector<Vec> work(4 * levels.size());

  // Nested iteration: the coarsest grid starts from the mean fixed value, every finer grid from the bilinear
  // interpolation of the coarser solution; each is solved by PCG with the grids below it.
  HarmonicReport report;
  report.levels = static_cast<int>(levels.size());
  report.converged = true;
  const double mean = sum / static_cast<double>(count);
  for (std::size_t l = levels.size(); l-- > 0;) {
    const Level& L = levels[l];
    for (int i = 0; i < L.nx; ++i)
      for (int j = 0; j < L.ny; ++j) {
        const std::size_t k = static_cast<std::size_t>(i) * L.ny + j;
        if (!L.fixed[k]) u[l][k] = (l + 1 == levels.size()) ? mean : prolongated(levels[l + 1], u[l + 1], i, j);
      }
    double change = 0.0;
    const int it = pcg(levels, l, u[l], tol, options, work, &change);
    if (change > tol) report.converged = false;
    if (l == 0) report.iterations = it, report.final_update = change;
  }

  auto& v = grid.values();
  v = std::move(u[0]);
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!fixed[k]) v[k] = std::clamp(v[k], lo, hi);
  return report;
}

} // namespace bsgen
