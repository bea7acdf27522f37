#include "bsgen/solve/shallow_water.hpp"

// The lattice kernel's vector rows: the nonlinear scheme of both orders on the blocks of a generated grid, computed
// a whole fragment plane at a time so that the CPU's vector units take one edge or cell per lane.
//
// Per fragment, in lattice order (row i S→N, column j W→E), structure of arrays in padded planes of (m+2)² entries,
// index P(i, j) = (i+1)(m+2) + j+1: the cell states of its L and U triangles (the pads hold the state across the
// fragment's sides: the neighbouring fragment's cell or the wall's ghost), their static fields (depth, area,
// Coriolis, reconstruction weights and offsets, bottom), and per edge family (H, V, D) the slots' normals, lengths
// and fluxes, slot (i, j) at P(i, j). Every neighbour and every slot of a cell is then at a fixed offset, so a loop
// over the P of a plane's cells (the pad columns between rows included, their lanes unused) is one vector loop:
//  - lattice_prepare: the limited reconstruction of every regular cell from the neighbour plane, the few others (next
//    to a masked cell, or on open sea) by reconstruct_cell; the face values of the cells on the fragment's sides to
//    face_ (the special slots and the other processes read them there); the HLL fluxes of the H, V and D slots;
//  - lattice_update: the special slots' fluxes from their solver edges' states (edge_states, in one vector batch),
//    then every cell's update (viscosity and tidal potential: their sources from add_sources, between the two).
// The vector units' dividers are the limit, so the limiter takes one division where at most one of its two clipping
// branches applies; the few cells where both do are reconstructed again by reconstruct_cell, and the few lanes with
// stiff friction (Δt τ > ½) are updated again in scalar code. Masked cells are lanes whose results are not stored.
// Every lane evaluates the scalar kernel's expressions in the same order (sw_physics.hpp, reconstruction.hpp), selects
// instead of branches, and this file is built without contraction into fused multiply-adds: a lane gives the bits the
// scalar code gives, so the result does not depend on the vector width, the thread or process count, and equals the
// general kernel's (to the bit where the cells' sides are in lattice order, as in the grids bsgen writes; else to
// round-off: the reconstruction sums its three sides in lattice order).
//
// The plane functions are compiled three times (AVX-512, AVX2, generic x86-64) and chosen at run time, like the
// DMO's sweeps.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "bsgen/core/cpu_features.hpp"
#include "bsgen/solve/lattice.hpp"
#include "bsgen/solve/shallow_water_detail.hpp"

namespace bsgen {

namespace {

namespace rows {

/// (s + r) mod 3: the solver cell side of lattice side s of a face with rotation r.
constexpr int kSide[3][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}};

/// The static planes of a fragment, per triangle kind t (0 L, 1 U): t · kPerKind + field.
enum Field { kDepth, kArea, kCoriolis, kWeight, kOffset = kWeight + 6, kBottom = kOffset + 6, kPerKind = kBottom + 3 };
/// Then per edge family F (0 H, 1 V, 2 D): 2 kPerKind + 3 F + (0 nx, 1 ny, 2 length).
constexpr int kStatic = 2 * kPerKind + 9;

// std::max and std::min, and the vector comparisons of reconstruct3, as lane expressions (the same operand order,
// so the same result for equal values and signed zeros).
[[gnu::always_inline]] inline double max_of(double a, double b) { return a < b ? b : a; }
[[gnu::always_inline]] inline double min_of(double a, double b) { return b < a ? b : a; }
[[gnu::always_inline]] inline double vmax(double x, double y) { return x > y ? x : y; }
[[gnu::always_inline]] inline double vmin(double x, double y) { return x < y ? x : y; }

/// The limiter factor φ of one variable as reconstruct3 computes it (d the differences to the three neighbours, a the
/// increments to the three side midpoints), with one division: right where at most one of its two clipping branches
/// is taken; `both` where both are (then φ needs the smaller quotient: reconstruct_cell computes those cells).
struct Limited {
  double p, both; ///< both: 1 or 0 (a double: as a bool, GCC 12 does not vectorise the reconstruction)
};
[[gnu::always_inline]] inline Limited limiter_factor1(double beta, bool limit, double d0, double d1, double d2,
                                                      double a0, double a1, double a2) {
  const double up = beta * vmax(vmax(0.0, d0), vmax(d1, d2)), dn = beta * vmin(vmin(0.0, d0), vmin(d1, d2));
  const double amax = vmax(a0, vmax(a1, a2)), amin = vmin(a0, vmin(a1, a2));
  const bool over = limit & (amax > up), under = limit & (amin < dn);
  // Only `under`: min_of(1, dn / amin) is dn / amin, which lies in [0, 1] (dn, amin ≤ 0, |dn| < |amin|).
  const double q = (over ? up : dn) / (over ? amax : amin);
  return {over | under ? q : 1.0, over & under ? 1.0 : 0.0};
}

/// One fragment's planes for the plane functions (all of `plane` entries, index P).
struct Frag {
  int m = 0, stride = 0, plane = 0;
  double* st = nullptr;           ///< state: (t · 4 + v) plane, v = η, qx, qy, h (front test; +∞ for a ghost)
  double* face = nullptr;         ///< order 2: ((t · 3 + s) · 4 + v) plane, v = η, qx, qy, d at lattice side s
  double* src = nullptr;          ///< (t · 2 + xy) plane
  double* out = nullptr;          ///< (t · 3 + v) plane
  const double* hyb = nullptr;    ///< t · plane: hybrid friction factors (order 2, hybrid friction), else null
  const double* fields = nullptr; ///< the static planes (Field, kStatic)
  double* flux = nullptr;         ///< (F · 5 + v) plane, v = 0 … 4 (sw::riemann_flux's f)
  double* clip = nullptr;         ///< t · plane: flags (scratch)
  const SolverOptions* o = nullptr;
  double beta = 0.0, wet = 0.0, dt = 0.0;
  const int* cell = nullptr; ///< t · plane: the solver cell, −1 masked or pad
  const double *eta = nullptr, *qx = nullptr, *qy = nullptr, *depth = nullptr; ///< input state, depths, per cell
  double *eta_out = nullptr, *qx_out = nullptr, *qy_out = nullptr;             ///< output state, per cell
  const double* field(int k) const { return fields + static_cast<std::size_t>(k) * plane; }
  int first() const { return stride + 1; }           ///< P(0, 0)
  int count() const { return (m - 1) * stride + m; } ///< P(0, 0) … P(m−1, m−1)
};

/// The limited reconstruction (reconstruct_cell for a cell with three neighbours, the limiter by limiter_factor1) of
/// the cells of plane t, into the face planes and the source plane; 1 in the clip plane where a variable's limiter
/// took both branches (lattice_prepare reconstructs those cells by reconstruct_cell).
template <int t> [[gnu::always_inline]] inline void reconstruct(const Frag& f) {
  const int S = f.stride, Q = f.plane, P0 = f.first(), count = f.count();
  // Neighbour offsets per lattice side: L(i, j) sees U(i−1, j), U(i, j), U(i, j−1); U(i, j) sees L(i+1, j),
  // L(i, j), L(i, j+1).
  const double* nbp = f.st + (1 - t) * 4 * Q + P0;
  const double* own = f.st + t * 4 * Q + P0;
  const double* n0 = nbp + (t == 0 ? -S : S);
  const double* n1 = nbp;
  const double* n2 = nbp + (t == 0 ? -1 : 1);
  const int k0 = t * kPerKind;
  const double* depth = f.field(k0 + kDepth) + P0;
  const double* area = f.field(k0 + kArea) + P0;
  const double *w0p = f.field(k0 + kWeight) + P0, *w1p = f.field(k0 + kWeight + 1) + P0,
               *w2p = f.field(k0 + kWeight + 2) + P0, *w3p = f.field(k0 + kWeight + 3) + P0,
               *w4p = f.field(k0 + kWeight + 4) + P0, *w5p = f.field(k0 + kWeight + 5) + P0;
  const double *r0p = f.field(k0 + kOffset) + P0, *r1p = f.field(k0 + kOffset + 1) + P0,
               *r2p = f.field(k0 + kOffset + 2) + P0, *r3p = f.field(k0 + kOffset + 3) + P0,
               *r4p = f.field(k0 + kOffset + 4) + P0, *r5p = f.field(k0 + kOffset + 5) + P0;
  const double *b0p = f.field(k0 + kBottom) + P0, *b1p = f.field(k0 + kBottom + 1) + P0,
               *b2p = f.field(k0 + kBottom + 2) + P0;
  double* face = f.face + t * 12 * Q + P0;
  double* sx = f.src + t * 2 * Q + P0;
  double* sy = sx + Q;
  double* clip = f.clip + t * Q + P0;
  const double beta = f.beta, wet = f.wet, g = f.o->g;
  const bool limit = beta != INFINITY;
#pragma omp simd
  for (int j = 0; j < count; ++j) {
    const double e = own[j], x = own[Q + j], y = own[2 * Q + j], d = depth[j];
    const bool front = (e + d <= wet) | (n0[3 * Q + j] <= wet) | (n1[3 * Q + j] <= wet) | (n2[3 * Q + j] <= wet);
    const double de0 = n0[j] - e, de1 = n1[j] - e, de2 = n2[j] - e;
    const double dx0 = n0[Q + j] - x, dx1 = n1[Q + j] - x, dx2 = n2[Q + j] - x;
    const double dy0 = n0[2 * Q + j] - y, dy1 = n1[2 * Q + j] - y, dy2 = n2[2 * Q + j] - y;
    // G = Σ_s W_s Δ_s, then the increments to the side midpoints.
    const double w0 = w0p[j], w1 = w1p[j], w2 = w2p[j], w3 = w3p[j], w4 = w4p[j], w5 = w5p[j];
    const double gex = w0 * de0 + w2 * de1 + w4 * de2, gey = w1 * de0 + w3 * de1 + w5 * de2;
    const double gxx = w0 * dx0 + w2 * dx1 + w4 * dx2, gxy = w1 * dx0 + w3 * dx1 + w5 * dx2;
    const double gyx = w0 * dy0 + w2 * dy1 + w4 * dy2, gyy = w1 * dy0 + w3 * dy1 + w5 * dy2;
    const double r0 = r0p[j], r1 = r1p[j], r2 = r2p[j], r3 = r3p[j], r4 = r4p[j], r5 = r5p[j];
    const double ae0 = gex * r0 + gey * r1, ae1 = gex * r2 + gey * r3, ae2 = gex * r4 + gey * r5;
    const double ax0 = gxx * r0 + gxy * r1, ax1 = gxx * r2 + gxy * r3, ax2 = gxx * r4 + gxy * r5;
    const double ay0 = gyx * r0 + gyy * r1, ay1 = gyx * r2 + gyy * r3, ay2 = gyx * r4 + gyy * r5;
    const Limited le = limiter_factor1(beta, limit, de0, de1, de2, ae0, ae1, ae2);
    const Limited lx = limiter_factor1(beta, limit, dx0, dx1, dx2, ax0, ax1, ax2);
    const Limited ly = limiter_factor1(beta, limit, dy0, dy1, dy2, ay0, ay1, ay2);
    const double pe = le.p, px = lx.p, py = ly.p;
    const double fe0 = e + pe * ae0, fe1 = e + pe * ae1, fe2 = e + pe * ae2;
    const double fx0 = x + px * ax0, fx1 = x + px * ax1, fx2 = x + px * ax2;
    const double fy0 = y + py * ay0, fy1 = y + py * ay1, fy2 = y + py * ay2;
    const double fd0 = b0p[j], fd1 = b1p[j], fd2 = b2p[j];
    // A front, or a face left without water: first order (reconstruct_cell).
    const bool first = front | (fe0 + fd0 < 0.0) | (fe1 + fd1 < 0.0) | (fe2 + fd2 < 0.0);
    face[j] = first ? e : fe0, face[Q + j] = first ? x : fx0, face[2 * Q + j] = first ? y : fy0;
    face[3 * Q + j] = first ? d : fd0;
    face[4 * Q + j] = first ? e : fe1, face[5 * Q + j] = first ? x : fx1, face[6 * Q + j] = first ? y : fy1;
    face[7 * Q + j] = first ? d : fd1;
    face[8 * Q + j] = first ? e : fe2, face[9 * Q + j] = first ? x : fx2, face[10 * Q + j] = first ? y : fy2;
    face[11 * Q + j] = first ? d : fd2;
    const double a = g * (e + d) * area[j];
    sx[j] = first ? 0.0 : a * (pe * gex);
    sy[j] = first ? 0.0 : a * (pe * gey);
    clip[j] = le.both + lx.both + ly.both;
  }
}

/// sw::riemann_flux (nonlinear) of `count` edges: the L and R states (η, qx, qy, d) and the normals from arrays, the
/// five values to out + v · stride.
[[gnu::always_inline]] inline void riemann_rows(const SolverOptions& o, int count, const double* const (&a)[4],
                                                const double* const (&b)[4], const double* nxp, const double* nyp,
                                                double* out, int stride) {
  const double g = o.g, dry = o.dry_depth;
  const double *le = a[0], *lqx = a[1], *lqy = a[2], *ld = a[3];
  const double *re = b[0], *rqx = b[1], *rqy = b[2], *rd = b[3];
#pragma omp simd
  for (int j = 0; j < count; ++j) {
    const double Le = le[j], Ld = ld[j], Re = re[j], Rd = rd[j], nx = nxp[j], ny = nyp[j];
    const double hl = max_of(0.0, Le + Ld), hr = max_of(0.0, Re + Rd);
    const double zs = max_of(-Ld, -Rd);
    const double hls = hl > 0.0 ? max_of(0.0, Le - zs) : 0.0, hrs = hr > 0.0 ? max_of(0.0, Re - zs) : 0.0;
    const double il = hl > dry ? 1.0 / hl : 0.0, ir = hr > dry ? 1.0 / hr : 0.0;
    const double ul = lqx[j] * il, vl = lqy[j] * il, ur = rqx[j] * ir, vr = rqy[j] * ir;
    const double unl = ul * nx + vl * ny, unr = ur * nx + vr * ny;
    const double cl = std::sqrt(g * hls), cr = std::sqrt(g * hrs);
    const double sl = min_of(unl - cl, unr - cr), sr = max_of(unl + cl, unr + cr);
    const double dp = 0.5 * g * (hrs * hrs - hls * hls);
    const double fl0 = hls * unl, fl1 = hls * ul * unl, fl2 = hls * vl * unl;
    const double fr0 = hrs * unr, fr1 = hrs * ur * unr, fr2 = hrs * vr * unr;
    const double ql1 = hls * ul, ql2 = hls * vl, qr1 = hrs * ur, qr2 = hrs * vr;
    const double inv = 1.0 / (sr - sl);
    const double h0 = (sr * fl0 - sl * fr0 + sl * sr * (hrs - hls)) * inv;
    const double h1 = (sr * fl1 - sl * fr1 + sl * sr * (qr1 - ql1)) * inv;
    const double h2 = (sr * fl2 - sl * fr2 + sl * sr * (qr2 - ql2)) * inv;
    const double h3 = -sl * dp * inv, h4 = -sr * dp * inv;
    const bool left = sl >= 0.0, right = sr <= 0.0;
    out[j] = left ? fl0 : right ? fr0 : h0;
    out[stride + j] = left ? fl1 : right ? fr1 : h1;
    out[2 * stride + j] = left ? fl2 : right ? fr2 : h2;
    out[3 * stride + j] = left ? 0.0 : right ? dp : h3;
    out[4 * stride + j] = left ? -dp : right ? 0.0 : h4;
  }
}

/// The fluxes of edge family F between lattice side s of the L cell at P and of the U cell at P + du, for the n
/// slots from P on: from the face planes (order 2) or the cell states (order 1).
template <bool second>
[[gnu::always_inline]] inline void family_fluxes(const Frag& f, int F, int s, int du, int P, int n) {
  const int Q = f.plane;
  const double *a[4], *b[4];
  for (int k = 0; k < 4; ++k) {
    a[k] = (second ? f.face + ((0 * 3 + s) * 4 + k) * Q : f.st + (0 * 4 + k) * Q) + P;
    b[k] = (second ? f.face + ((1 * 3 + s) * 4 + k) * Q : f.st + (1 * 4 + k) * Q) + P + du;
  }
  if (!second) {
    a[3] = f.field(kDepth) + P;
    b[3] = f.field(kPerKind + kDepth) + P + du;
  }
  const int geo = 2 * kPerKind + 3 * F;
  riemann_rows(*f.o, n, a, b, f.field(geo) + P, f.field(geo + 1) + P, f.flux + 5 * F * Q + P, Q);
}

/// The slots' fluxes of a fragment: H (rows i ≥ 1), V and D. Lanes of slots that are not interior compute values
/// nobody reads or lattice_update overwrites.
template <bool second> [[gnu::always_inline]] inline void fluxes(const Frag& f) {
  const int S = f.stride, P0 = f.first(), count = f.count();
  if (f.m > 1) family_fluxes<second>(f, 0, 0, -S, P0 + S, count - S); // H(i, j), i ≥ 1: L side 0, U(i−1, j) side 0
  family_fluxes<second>(f, 1, 2, -1, P0, count);                      // V(i, j): L side 2, U(i, j−1) side 2
  family_fluxes<second>(f, 2, 1, 0, P0, count);                       // D(i, j): L side 1, U(i, j) side 1
}

/// The inputs and outputs of the update of one plane, from its first cell on.
struct UpdatePlane {
  int Q;
  const double* fl[3][5]; ///< the fluxes of the cells' three slots
  const double *nx[3], *ny[3], *len[3];
  const double *st, *sx, *sy, *hyb, *depth, *area, *cor;
  double* out;
  double* stiff; ///< 1 on lanes whose friction is stiff (Δt τ > ½, order 2)
  double dt, dry, hmin, cf, tau;
};

/// sw::update_cell (nonlinear) of lane j from its three slots' fluxes. `full`: both friction forms of order 2; else
/// the non-stiff one, returning whether the lane is stiff.
template <int t, bool second, bool sources, FrictionLaw law, bool full>
[[gnu::always_inline]] inline bool update_lane(const UpdatePlane c, int j) {
  const int Q = c.Q;
  double r0 = 0.0, r1 = 0.0, r2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double l = c.len[k][j], f0 = c.fl[k][0][j], f1 = c.fl[k][1][j], f2 = c.fl[k][2][j];
    if constexpr (t == 0) {
      const double p = c.fl[k][3][j];
      r0 += l * f0;
      r1 += l * (f1 + p * c.nx[k][j]);
      r2 += l * (f2 + p * c.ny[k][j]);
    } else {
      const double p = c.fl[k][4][j];
      r0 -= l * f0;
      r1 -= l * (f1 + p * c.nx[k][j]);
      r2 -= l * (f2 + p * c.ny[k][j]);
    }
  }
  if constexpr (sources) {
    r1 += c.sx[j];
    r2 += c.sy[j];
  }
  const double dt = c.dt, hmin = c.hmin;
  const double ein = c.st[j], xin = c.st[Q + j], yin = c.st[2 * Q + j], d = c.depth[j], fc = c.cor[j];
  const double s = dt / c.area[j];
  const double eta = ein - s * r0;
  double qx = xin - s * r1, qy = yin - s * r2;
  qx = fc != 0.0 ? qx + dt * fc * yin : qx;
  qy = fc != 0.0 ? qy - dt * fc * xin : qy;
  const double h = eta + d;
  double ox, oy;
  bool stiff = false;
  if constexpr (second) {
    double tau = 0.0;
    const double hin = max_of(ein + d, hmin);
    if constexpr (law == FrictionLaw::Linear) tau = c.tau;
    if constexpr (law == FrictionLaw::Quadratic || law == FrictionLaw::Hybrid) {
      const double hf = max_of(hin, hmin);
      double cf = c.cf;
      if constexpr (law == FrictionLaw::Hybrid) cf = c.cf * c.hyb[j];
      tau = cf * std::sqrt(xin * xin + yin * yin) / (hf * hf);
    }
    const double a = dt * tau;
    stiff = !(a <= 0.5);
    if (full && stiff) {
      ox = qx / (1.0 + a);
      oy = qy / (1.0 + a);
    } else {
      const double b = a * (1.0 + a), shed = b / (1.0 + b);
      ox = qx - shed * xin;
      oy = qy - shed * yin;
    }
  } else {
    double tau = 0.0;
    const double hf = max_of(h, hmin);
    if constexpr (law == FrictionLaw::Linear) tau = c.tau;
    if constexpr (law == FrictionLaw::Quadratic) {
      const double hin = max_of(ein + d, c.dry);
      const double speed = std::sqrt(xin * xin + yin * yin) / max_of(hin, hmin);
      tau = c.cf * speed / hf;
    }
    const double damp = 1.0 / (1.0 + dt * tau);
    ox = qx * damp;
    oy = qy * damp;
  }
  // Dry: no velocity, and no negative column (update_cell).
  const bool is_dry = h <= c.dry;
  c.out[j] = is_dry & (h < 0.0) ? -d : eta;
  c.out[Q + j] = is_dry ? 0.0 : ox;
  c.out[2 * Q + j] = is_dry ? 0.0 : oy;
  return stiff;
}

/// sw::update_cell (nonlinear) of the cells of plane t from their three slots' fluxes: one vector loop, then the
/// stiff lanes again.
template <int t, bool second, bool sources, FrictionLaw law> [[gnu::always_inline]] inline void update(const Frag& f) {
  const int S = f.stride, Q = f.plane, P0 = f.first(), count = f.count();
  // The slots of L(i, j): H(i, j), D(i, j), V(i, j); of U(i, j): D(i, j), H(i+1, j), V(i, j+1); in that order.
  const int fam[3] = {t == 0 ? 0 : 2, t == 0 ? 2 : 0, 1};
  const int at[3] = {0, t == 0 ? 0 : S, t == 0 ? 0 : 1};
  const SolverOptions& o = *f.o;
  const int k0 = t * kPerKind;
  UpdatePlane c{Q,
                {},
                {},
                {},
                {},
                f.st + t * 4 * Q + P0,
                f.src + t * 2 * Q + P0,
                f.src + (t * 2 + 1) * Q + P0,
                f.hyb ? f.hyb + t * Q + P0 : nullptr,
                f.field(k0 + kDepth) + P0,
                f.field(k0 + kArea) + P0,
                f.field(k0 + kCoriolis) + P0,
                f.out + t * 3 * Q + P0,
                f.clip + P0,
                f.dt,
                o.dry_depth,
                o.min_depth,
                o.cf,
                o.tau};
  for (int k = 0; k < 3; ++k) {
    for (int v = 0; v < 5; ++v)
      c.fl[k][v] = f.flux + (5 * fam[k] + v) * Q + P0 + at[k];
    const int geo = 2 * kPerKind + 3 * fam[k];
    c.nx[k] = f.field(geo) + P0 + at[k];
    c.ny[k] = f.field(geo + 1) + P0 + at[k];
    c.len[k] = f.field(geo + 2) + P0 + at[k];
  }
  double* stiff = c.stiff;
#pragma omp simd
  for (int j = 0; j < count; ++j)
    stiff[j] = update_lane<t, second, sources, law, false>(c, j) ? 1.0 : 0.0;
  if constexpr (second)
    for (int j = 0; j < count; ++j)
      if (stiff[j] != 0.0) update_lane<t, second, sources, law, true>(c, j);
}

template <bool second, bool sources, FrictionLaw law> [[gnu::always_inline]] inline void update_law(const Frag& f) {
  update<0, second, sources, law>(f);
  update<1, second, sources, law>(f);
}

/// Every cell's update, with the friction law a constant of the loops.
template <bool second, bool sources> [[gnu::always_inline]] inline void update_all(const Frag& f) {
  switch (f.o->friction) {
  case FrictionLaw::None: update_law<second, sources, FrictionLaw::None>(f); break;
  case FrictionLaw::Linear: update_law<second, sources, FrictionLaw::Linear>(f); break;
  case FrictionLaw::Quadratic: update_law<second, sources, FrictionLaw::Quadratic>(f); break;
  case FrictionLaw::Hybrid: update_law<second, sources, FrictionLaw::Hybrid>(f); break;
  }
}

/// A batch of edges for riemann_rows: states (η, qx, qy, d) of both sides, normals, and the fluxes.
struct Batch {
  int count;
  const double* a[4];
  const double* b[4];
  const double *nx, *ny;
  double* out;
};

/// The state planes from the solver's arrays (masked cells and pads: at rest, h = +∞; the pads are set after).
[[gnu::always_inline]] inline void gather(const Frag& f) {
  const int Q = f.plane;
  for (int t = 0; t < 2; ++t) {
    const int* cell = f.cell + t * Q;
    double* st = f.st + t * 4 * Q;
#pragma omp simd
    for (int P = 0; P < Q; ++P) {
      const bool ok = cell[P] >= 0;
      const int c = ok ? cell[P] : 0;
      const double e = f.eta[c];
      st[P] = ok ? e : 0.0;
      st[Q + P] = ok ? f.qx[c] : 0.0;
      st[2 * Q + P] = ok ? f.qy[c] : 0.0;
      st[3 * Q + P] = ok ? e + f.depth[c] : INFINITY;
    }
  }
}

/// The output planes into the solver's arrays.
[[gnu::always_inline]] inline void scatter(const Frag& f) {
  const int Q = f.plane;
  for (int t = 0; t < 2; ++t) {
    const int* cell = f.cell + t * Q;
    const double* out = f.out + t * 3 * Q;
#pragma omp simd
    for (int P = 0; P < Q; ++P)
      if (const int c = cell[P]; c >= 0) {
        f.eta_out[c] = out[P];
        f.qx_out[c] = out[Q + P];
        f.qy_out[c] = out[2 * Q + P];
      }
  }
}

enum class Op { Gather, Reconstruct, Fluxes1, Fluxes2, Update1, Update1S, Update2, Scatter };

[[gnu::always_inline]] inline void run(Op op, const Frag& f) {
  switch (op) {
  case Op::Gather: gather(f); break;
  case Op::Scatter: scatter(f); break;
  case Op::Reconstruct:
    reconstruct<0>(f);
    reconstruct<1>(f);
    break;
  case Op::Fluxes1: fluxes<false>(f); break;
  case Op::Fluxes2: fluxes<true>(f); break;
  case Op::Update1: update_all<false, false>(f); break;
  case Op::Update1S: update_all<false, true>(f); break;
  case Op::Update2: update_all<true, true>(f); break;
  }
}

[[gnu::always_inline]] inline void run_batch(const SolverOptions& o, const Batch& b) {
  riemann_rows(o, b.count, b.a, b.b, b.nx, b.ny, b.out, b.count);
}

[[gnu::target("avx512f,avx512vl,avx512bw,avx512dq")]] void run_avx512(Op op, const Frag& f) { run(op, f); }
[[gnu::target("avx2")]] void run_avx2(Op op, const Frag& f) { run(op, f); }
void run_generic(Op op, const Frag& f) { run(op, f); }
[[gnu::target("avx512f,avx512vl,avx512bw,avx512dq")]] void batch_avx512(const SolverOptions& o, const Batch& b) {
  run_batch(o, b);
}
[[gnu::target("avx2")]] void batch_avx2(const SolverOptions& o, const Batch& b) { run_batch(o, b); }
void batch_generic(const SolverOptions& o, const Batch& b) { run_batch(o, b); }

void run_isa(int isa, Op op, const Frag& f) { (isa == 2 ? run_avx512 : isa == 1 ? run_avx2 : run_generic)(op, f); }
void batch_isa(int isa, const SolverOptions& o, const Batch& b) {
  (isa == 2 ? batch_avx512 : isa == 1 ? batch_avx2 : batch_generic)(o, b);
}

} // namespace rows

/// A thread's planes for one fragment at a time.
struct RowBuffers {
  std::vector<double> face, out, hyb, batch;
  std::vector<double> clip;
  RowBuffers(int plane, bool second, bool hybrid, std::size_t specials)
      : face(second ? 24 * static_cast<std::size_t>(plane) : 0, 0.0), out(6 * static_cast<std::size_t>(plane), 0.0),
        hyb(hybrid ? 2 * static_cast<std::size_t>(plane) : 0, 1.0), batch(15 * specials, 0.0),
        clip(2 * static_cast<std::size_t>(plane), 0.0) {}
};

/// Per fragment, the planes lattice_prepare leaves for lattice_update: state (8), source (4), fluxes (15).
constexpr std::size_t kDynamic = 27;

} // namespace

struct ShallowWaterSolver::LatticeRows {
  int m = 0, stride = 0, plane = 0, isa = 0;
  std::size_t max_special = 0;
  /// Per owned fragment k: the static planes (rows::Field), kStatic · plane from k · kStatic · plane on.
  std::vector<double> fields;
  /// Per owned fragment k, triangle kind t and position p = i m + j: index (2k + t) m² + p; −1 masked.
  std::vector<int> cell;
  std::vector<std::uint8_t> regular, rot;
  /// Per owned fragment k: the solver cell at t · plane + P, −1 masked or pad; from 2 k plane on.
  std::vector<int> cell_plane;
  /// A pad of the state planes: the state across a fragment side of cell `cell` (its side's solver edge `edge`),
  /// the neighbour `nb`'s or, where nb < 0, the wall's or radiation ghost's; at: t · plane + P.
  struct Pad {
    int at, cell, nb, edge;
  };
  /// A cell reconstructed by reconstruct_cell (irregular) or whose face values go to face_ (side): at t · plane + P.
  struct Ref {
    int cell, at;
    std::uint8_t rot;
  };
  /// A special slot's flux: at 5 F · plane + P in the flux planes, its solver edge, reversed or not.
  struct Special {
    int at, edge;
    bool flip;
  };
  std::vector<std::vector<Pad>> pads;
  std::vector<std::vector<Ref>> irregular, side;
  std::vector<std::vector<Special>> special;
};

void ShallowWaterSolver::lattice_setup() {
  if (opt_.linear || (opt_.order == 1 && opt_.friction == FrictionLaw::Hybrid))
    return; // the scalar loops (shallow_water_lattice.cpp)
  const LatticeKernel& lk = *lattice_;
  auto rp = std::make_shared<LatticeRows>();
  LatticeRows& R = *rp;
  const int n = lk.n(), m = n - 1, mm = m * m;
  const int S = m + 2, Q = S * S;
  R.m = m, R.stride = S, R.plane = Q;
  const int best = cpu_has_avx512() ? 2 : cpu_has_avx2() ? 1 : 0;
  R.isa = opt_.simd < 0 ? best : std::min(opt_.simd, best);
  const std::size_t nf = lk.fragments().size(), faces = static_cast<std::size_t>(2 * mm),
                    slots = static_cast<std::size_t>(lk.slots_per_fragment());
  R.fields.assign(nf * rows::kStatic * Q, 0.0);
  R.cell.assign(nf * faces, -1);
  R.regular.assign(nf * faces, 0);
  R.rot.assign(nf * faces, 0);
  R.cell_plane.assign(nf * 2 * Q, -1);
  R.pads.resize(nf);
  R.irregular.resize(nf);
  R.side.resize(nf);
  R.special.resize(nf);
  const bool second = opt_.order == 2;
  const auto P = [&](int i, int j) { return (i + 1) * S + j + 1; };
  // Slot g's family and position.
  const auto slot_at = [&](int g, int& F, int& at) {
    if (g < n * m) {
      F = 0, at = P(g / m, g % m);
    } else if (g < 2 * n * m) {
      F = 1, at = P((g - n * m) / n, (g - n * m) % n);
    } else {
      F = 2, at = P((g - 2 * n * m) / m, (g - 2 * n * m) % m);
    }
  };
  for (std::size_t k = 0; k < nf; ++k) {
    const int fr = lk.fragments()[k];
    const int* fc = lk.face_cell().data() + faces * fr;
    const std::uint8_t* rot = lk.rotation().data() + faces * fr;
    const std::uint8_t* interior = lk.interior().data() + slots * fr;
    const double* geo = lk.geometry().data() + 3 * slots * fr;
    double* fields = R.fields.data() + k * rows::kStatic * Q;
    const auto field = [&](int f, int at) -> double& { return fields[static_cast<std::size_t>(f) * Q + at]; };
    for (int t = 0; t < 2; ++t)
      for (int at = 0; at < Q; ++at)
        field(t * rows::kPerKind + rows::kArea, at) = 1.0; // pads and masked cells: finite lanes
    for (std::size_t g = 0; g < slots; ++g) {
      int F, at;
      slot_at(static_cast<int>(g), F, at);
      for (int v = 0; v < 3; ++v)
        field(2 * rows::kPerKind + 3 * F + v, at) = geo[3 * g + v];
    }
    for (const LatticeKernel::Special& sp : lk.special()[k]) {
      int F, at;
      slot_at(sp.slot, F, at);
      R.special[k].push_back({5 * F * Q + at, sp.edge, sp.flip});
    }
    R.max_special = std::max(R.max_special, R.special[k].size());
    const auto on_side = [&](int g) { // a slot on the fragment's sides: H row 0 or m, V column 0 or m
      if (g < n * m) return g < m || g >= m * m;
      if (g < 2 * n * m) return (g - n * m) % n == 0 || (g - n * m) % n == m;
      return false;
    };
    for (int t = 0; t < 2; ++t)
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) {
          const int p = i * m + j, at = P(i, j);
          const std::size_t face = 2 * static_cast<std::size_t>(p) + t, ci = (2 * k + t) * mm + p;
          const int c = fc[face];
          if (c < 0) continue;
          const std::size_t cs = static_cast<std::size_t>(c);
          const int r = rot[face], k0 = t * rows::kPerKind;
          R.cell[ci] = c;
          R.cell_plane[2 * k * Q + t * Q + at] = c;
          R.rot[ci] = static_cast<std::uint8_t>(r);
          field(k0 + rows::kDepth, at) = depth_[c];
          field(k0 + rows::kArea, at) = mesh_.area[c];
          field(k0 + rows::kCoriolis, at) = coriolis_[c];
          // Lattice sides 0, 1, 2: L(i, j) H(i, j), D(i, j), V(i, j); U(i, j) H(i+1, j), D(i, j), V(i, j+1).
          const int slot[3] = {t == 0 ? lk.h(i, j) : lk.h(i + 1, j), lk.d(i, j), t == 0 ? lk.v(i, j) : lk.v(i, j + 1)};
          bool regular = true, side = false;
          for (int s = 0; s < 3; ++s) {
            const int csd = rows::kSide[r][s];
            if (second) {
              field(k0 + rows::kWeight + 2 * s, at) = geo_.weight[6 * cs + 2 * csd];
              field(k0 + rows::kWeight + 2 * s + 1, at) = geo_.weight[6 * cs + 2 * csd + 1];
              field(k0 + rows::kOffset + 2 * s, at) = geo_.offset[6 * cs + 2 * csd];
              field(k0 + rows::kOffset + 2 * s + 1, at) = geo_.offset[6 * cs + 2 * csd + 1];
              field(k0 + rows::kBottom + s, at) = bottom_[3 * cs + csd];
            }
            if (interior[slot[s]]) continue;
            side = true;
            const int e = mesh_.cell_edges[c][csd];
            const int nb = mesh_.neighbour(c, e);
            if (!on_side(slot[s]) || (nb < 0 && mesh_.edges[e].kind == BoundaryKind::OpenSea)) {
              regular = false;
              continue;
            }
            // The pad across lattice side s, in the other kind's plane: L(0, j) → U(−1, j), L(i, 0) → U(i, −1),
            // U(m−1, j) → L(m, j), U(i, m−1) → L(i, m).
            const int pi = s == 0 ? (t == 0 ? i - 1 : i + 1) : i, pj = s == 2 ? (t == 0 ? j - 1 : j + 1) : j;
            R.pads[k].push_back({(1 - t) * Q + P(pi, pj), c, nb, e});
          }
          R.regular[ci] = regular;
          const LatticeRows::Ref ref{c, t * Q + at, static_cast<std::uint8_t>(r)};
          if (!regular)
            R.irregular[k].push_back(ref);
          else if (side)
            R.side[k].push_back(ref);
        }
  }
  lattice_planes_.assign(nf * kDynamic * Q, 0.0);
  rows_ = std::move(rp);
}

const char* ShallowWaterSolver::lattice_path() const {
  if (!lattice_) return "";
  if (!rows_) return "scalar";
  return rows_->isa == 2 ? "avx512" : rows_->isa == 1 ? "avx2" : "generic";
}

void ShallowWaterSolver::lattice_prepare(const SwState& in) {
  const LatticeRows& R = *rows_;
  const long nf = static_cast<long>(R.pads.size());
  const int m = R.m, S = R.stride, Q = R.plane, mm = m * m;
  const bool second = opt_.order == 2, extra = !visc_coef_.empty() || potential_;
#pragma omp parallel if (parallel_)
  {
    RowBuffers b(Q, second, false, 0);
#pragma omp for schedule(dynamic)
    for (long k = 0; k < nf; ++k) {
      const std::size_t base = 2 * static_cast<std::size_t>(k) * mm;
      double* planes = lattice_planes_.data() + static_cast<std::size_t>(k) * kDynamic * Q;
      const rows::Frag f{.m = m,
                         .stride = S,
                         .plane = Q,
                         .st = planes,
                         .face = b.face.data(),
                         .src = planes + 8 * Q,
                         .out = b.out.data(),
                         .fields = R.fields.data() + static_cast<std::size_t>(k) * rows::kStatic * Q,
                         .flux = planes + 12 * Q,
                         .clip = b.clip.data(),
                         .o = &opt_,
                         .beta = limiter_beta(opt_.limiter),
                         .wet = wet_depth_,
                         .cell = R.cell_plane.data() + 2 * static_cast<std::size_t>(k) * Q,
                         .eta = in.eta.data(),
                         .qx = in.qx.data(),
                         .qy = in.qy.data(),
                         .depth = depth_.data()};
      // The cells' states into the planes (h for the neighbours' front test), then the pads.
      rows::run_isa(R.isa, rows::Op::Gather, f);
      if (second) {
        for (const LatticeRows::Pad& pd : R.pads[k]) {
          double* st = planes + (pd.at / Q) * 4 * Q + pd.at % Q;
          if (pd.nb >= 0) {
            st[0] = in.eta[pd.nb], st[Q] = in.qx[pd.nb], st[2 * Q] = in.qy[pd.nb];
            st[3 * Q] = in.eta[pd.nb] + depth_[pd.nb];
            continue;
          }
          // A wall's or radiation ghost (never open sea: those cells are not regular), as reconstruct_cell sees it.
          const SwEdge& ed = mesh_.edges[pd.edge];
          const sw::CellState g = sw::ghost_state({in.eta[pd.cell], in.qx[pd.cell], in.qy[pd.cell], depth_[pd.cell]},
                                                  ed.normal.x, ed.normal.y, ed.kind, 0.0);
          st[0] = g.eta, st[Q] = g.qx, st[2 * Q] = g.qy, st[3 * Q] = INFINITY;
        }
        rows::run_isa(R.isa, rows::Op::Reconstruct, f);
        // The cells the planes cannot reconstruct, and those whose limiter took both branches, by reconstruct_cell.
        const auto face_plane = [&](int at, int s, int v) -> double& {
          return b.face[((at / Q * 3 + s) * 4 + v) * static_cast<std::size_t>(Q) + at % Q];
        };
        const auto by_cell = [&](int cell, int at, int rot) {
          const std::size_t c = static_cast<std::size_t>(cell);
          reconstruct_cell(in, cell, &neighbours_[3 * c]);
          for (int s = 0; s < 3; ++s)
            for (int v = 0; v < 4; ++v)
              face_plane(at, s, v) = face_[12 * c + 4 * rows::kSide[rot][s] + v];
          double* src = planes + 8 * Q + (at / Q) * 2 * Q + at % Q;
          src[0] = src_[2 * c], src[Q] = src_[2 * c + 1];
        };
        for (const LatticeRows::Ref& rf : R.irregular[k])
          by_cell(rf.cell, rf.at, rf.rot);
        for (int t = 0; t < 2; ++t)
          for (int i = 0; i < m; ++i)
            for (int j = 0; j < m; ++j) {
              const std::size_t ci = base + t * mm + i * m + j;
              const int at = (i + 1) * S + j + 1;
              if (b.clip[t * Q + at] != 0.0 && R.cell[ci] >= 0 && R.regular[ci])
                by_cell(R.cell[ci], t * Q + at, R.rot[ci]);
            }
        // Viscosity and tidal potential add to the sources in src_ (add_sources): the rows' sources go there first.
        if (extra)
          for (int t = 0; t < 2; ++t)
            for (int i = 0; i < m; ++i)
              for (int j = 0; j < m; ++j) {
                const std::size_t ci = base + t * mm + i * m + j;
                if (R.cell[ci] < 0 || !R.regular[ci] || b.clip[t * Q + (i + 1) * S + j + 1] != 0.0) continue;
                const std::size_t c = static_cast<std::size_t>(R.cell[ci]), at = t * 2 * Q + (i + 1) * S + j + 1;
                src_[2 * c] = planes[8 * Q + at], src_[2 * c + 1] = planes[9 * Q + at];
              }
        // The face values the special slots read, here and on other processes.
        for (const LatticeRows::Ref& rf : R.side[k])
          for (int s = 0; s < 3; ++s)
            for (int v = 0; v < 4; ++v)
              face_[12 * static_cast<std::size_t>(rf.cell) + 4 * rows::kSide[rf.rot][s] + v] = face_plane(rf.at, s, v);
      }
      rows::run_isa(R.isa, second ? rows::Op::Fluxes2 : rows::Op::Fluxes1, f);
    }
  }
}

void ShallowWaterSolver::lattice_update(const SwState& in, double dt, SwState& out) {
  const LatticeRows& R = *rows_;
  const long nf = static_cast<long>(R.pads.size());
  const int m = R.m, S = R.stride, Q = R.plane, mm = m * m;
  const bool second = opt_.order == 2, hybrid = second && opt_.friction == FrictionLaw::Hybrid,
             extra = !visc_coef_.empty() || potential_;
#pragma omp parallel if (parallel_)
  {
    RowBuffers b(Q, false, hybrid, R.max_special);
#pragma omp for schedule(dynamic)
    for (long k = 0; k < nf; ++k) {
      const std::size_t base = 2 * static_cast<std::size_t>(k) * mm;
      double* planes = lattice_planes_.data() + static_cast<std::size_t>(k) * kDynamic * Q;
      double* flux = planes + 12 * Q;
      // The special slots: their edges' states (edge_states) in a batch through the same Riemann solver, each
      // flux into its slot in the lattice's orientation.
      const auto& specials = R.special[k];
      const int ns = static_cast<int>(specials.size());
      double* bt = b.batch.data();
      for (int q = 0; q < ns; ++q) {
        const int e = specials[q].edge;
        sw::CellState A, B;
        edge_states(in, e, A, B);
        bt[q] = A.eta, bt[ns + q] = A.qx, bt[2 * ns + q] = A.qy, bt[3 * ns + q] = A.d;
        bt[4 * ns + q] = B.eta, bt[5 * ns + q] = B.qx, bt[6 * ns + q] = B.qy, bt[7 * ns + q] = B.d;
        bt[8 * ns + q] = mesh_.edges[e].normal.x, bt[9 * ns + q] = mesh_.edges[e].normal.y;
      }
      const rows::Batch batch{ns,
                              {bt, bt + ns, bt + 2 * ns, bt + 3 * ns},
                              {bt + 4 * ns, bt + 5 * ns, bt + 6 * ns, bt + 7 * ns},
                              bt + 8 * ns,
                              bt + 9 * ns,
                              bt + 10 * ns};
      rows::batch_isa(R.isa, opt_, batch);
      for (int q = 0; q < ns; ++q) {
        const double* fe = bt + 10 * ns + q;
        double* o = flux + specials[q].at;
        if (specials[q].flip) {
          o[0] = -fe[0], o[Q] = -fe[ns], o[2 * Q] = -fe[2 * ns], o[3 * Q] = fe[4 * ns], o[4 * Q] = fe[3 * ns];
        } else {
          o[0] = fe[0], o[Q] = fe[ns], o[2 * Q] = fe[2 * ns], o[3 * Q] = fe[3 * ns], o[4 * Q] = fe[4 * ns];
        }
      }
      if (extra) // the sources with viscosity and tidal potential (add_sources)
        for (int t = 0; t < 2; ++t)
          for (int i = 0; i < m; ++i)
            for (int j = 0; j < m; ++j)
              if (const int c = R.cell[base + t * mm + i * m + j]; c >= 0) {
                double* src = planes + 8 * Q + t * 2 * Q + (i + 1) * S + j + 1;
                src[0] = src_[2 * static_cast<std::size_t>(c)], src[Q] = src_[2 * static_cast<std::size_t>(c) + 1];
              }
      if (hybrid)
        for (int t = 0; t < 2; ++t)
          for (int i = 0; i < m; ++i)
            for (int j = 0; j < m; ++j) {
              const int c = R.cell[base + t * mm + i * m + j];
              if (c >= 0)
                b.hyb[t * Q + (i + 1) * S + j + 1] =
                    hybrid_(std::max(std::max(in.eta[c] + depth_[c], opt_.min_depth), opt_.min_depth));
            }
      const rows::Frag f{.m = m,
                         .stride = S,
                         .plane = Q,
                         .st = planes,
                         .src = planes + 8 * Q,
                         .out = b.out.data(),
                         .hyb = hybrid ? b.hyb.data() : nullptr,
                         .fields = R.fields.data() + static_cast<std::size_t>(k) * rows::kStatic * Q,
                         .flux = flux,
                         .clip = b.clip.data(),
                         .o = &opt_,
                         .dt = dt,
                         .cell = R.cell_plane.data() + 2 * static_cast<std::size_t>(k) * Q,
                         .eta = in.eta.data(),
                         .qx = in.qx.data(),
                         .qy = in.qy.data(),
                         .depth = depth_.data(),
                         .eta_out = out.eta.data(),
                         .qx_out = out.qx.data(),
                         .qy_out = out.qy.data()};
      rows::run_isa(R.isa, second ? rows::Op::Update2 : has_src_ ? rows::Op::Update1S : rows::Op::Update1, f);
      rows::run_isa(R.isa, rows::Op::Scatter, f);
    }
  }
}

} // namespace bsgen
