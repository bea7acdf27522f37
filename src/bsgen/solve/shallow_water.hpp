#pragma once
// 2D shallow-water equations, cell-centred finite volumes on triangles, first or second order in space and time.
//
// State per cell: free surface η (m above the datum) and the discharge q = (qx, qy) (m²/s). With depth d below the
// datum (positive in water, piecewise constant: the cell mean of the node depths; bottom z = −d) the water column is
// h = η + d.
//  - Nonlinear: ∂t h + ∇·q = 0, ∂t q + ∇·(q⊗q/h + g h²/2 I) = −g h ∇z + S. HLL flux on the hydrostatically
//    reconstructed states of Audusse et al. (2004): z* = max(zL, zR), h*_{L,R} = max(0, η_{L,R} − z*). The
//    pressure is split as ∇(g h²/2) + g h ∇z = g h ∇η: per face the HLL flux minus g/2 h*² n of each side's own
//    (sw::riemann_flux arranges it so that only p_R − p_L enters), per cell + g h_c A ∇η.
//    First order (`order` 1): L, R are the cell states and ∇η = 0 — Audusse's scheme, whose per-side correction
//    g/2 (h² − h*²) n differs from −g/2 h*² n by g/2 h² n, which sums to zero over a triangle.
//    Second order (`order` 2, the default): L, R are face values of a limited linear reconstruction
//    (reconstruction.hpp; MC or minmod limiter) of η and q per cell and of the depth (static, once per run), ∇η the
//    limited gradient; a cell whose faces would fall dry that way stays first order.
//    At rest η is constant, its gradient exactly 0, both sides of a face have equal η and so equal h*, and every
//    term vanishes exactly: the lake at rest is exact over any bathymetry at both orders. At wet–dry fronts (a cell
//    or a neighbour with h ≤ min_depth) the cell falls back to first order, which keeps fronts at rest and h ≥ 0
//    under the CFL condition.
//  - Linear (`linear`, fort.15 NOLIFA = NOLICA = 0): ∂t η + ∇·q = 0, ∂t q + g d ∇η = S with q = d u. The edge values
//    are the exact Riemann solution of this acoustic system with c = √(g d̄) (d̄ the mean of the two cells' depths)
//    from the cell states (order 1) or the reconstructed face values of η and q (order 2); the pressure term
//    g d_i ∇η is the Gauss sum of the edge η* of each cell.
//  - Sources S: bottom friction (ADCIRC fort.15 NOLIBF: 0 linear −τ q; 1 quadratic −C_f |u| q / h; 2 hybrid with
//    C_f (1 + (H_break/h)^θ)^{γ/θ}, tabulated: hybrid_friction.hpp), never reversing the flow: order 1 semi-implicit
//    (q / (1 + Δt τ)); order 2 the rate τ of the stage's input applied to its discharge with 1 / (1 + a + a²), a =
//    Δt τ (= 1 − a + O(a³): SSP-RK stays second order), the semi-implicit form where a > ½; Coriolis f (qy, −qx) (f
//    constant, or 2Ω sin φ per cell when latitudes are known and variable_coriolis); lateral eddy viscosity ν ∇²q
//    (constant ν, fort.15 ESLM / ESL: per edge ν |e| ∂q/∂n from the mean least-squares gradient of the two cells,
//    corrected along their centroid line — exact for linear q — walls free slip through the mirrored ghost); the tidal
//    potential g h ∇Ψ (tidal_potential.hpp, fort.15 NTIP).
//  - Boundaries (ghost states, same depth): Land/Island/River/Barrier/Other walls mirror the normal discharge (no
//    normal mass flux); OpenSea holds η = tide(t) with the interior discharge at order 1 (the Riemann flux then lets
//    outgoing waves leave), at order 2 a characteristic ghost that keeps only the outgoing invariant of the interior
//    face (sw::ghost_state); Radiation copies the interior state. The reconstruction sees the walls' ghosts, the tide
//    through η's ghost 2·tide − η, and no ghost for the discharge at the open sea (shallow_water_detail.hpp).
//  - Time: forward Euler, SSP-RK2 (Heun, the default) or SSP-RK3 (Shu & Osher); Δt = cfl · min_i A_i / (P_i λ_i +
//    Σ_e ν |e| / δ_e) with λ_i the largest |u·n| + √(g h) of the cell and its neighbours (the positivity bound of
//    first-order FV on triangles for cfl ≤ 1), or fixed.
// Dry cells (h below `dry_depth`) carry no velocity.
//
// Formal order: 1 in space and time with `order` 1; 2 in space (exact for linear data away from limiter action)
// and 2 (RK2) or 3 (RK3) in time with `order` 2 — the limiter clips at extrema and the fronts are first order, as
// usual for MUSCL. Measured orders: docs/results.md.

#include <cmath>
#include <memory>
#include <vector>

#include "bsgen/solve/distribution.hpp"
#include "bsgen/solve/hybrid_friction.hpp"
#include "bsgen/solve/reconstruction.hpp"
#include "bsgen/solve/sw_mesh.hpp"
#include "bsgen/solve/tidal_forcing.hpp"
#include "bsgen/solve/tidal_potential.hpp"

namespace bsgen {

class LatticeKernel;
namespace sw {
struct CellState;
}

enum class FrictionLaw { None, Linear, Quadratic, Hybrid };

struct SolverOptions {
  bool linear = false;
  int order = 2;                 ///< 1: piecewise constant states; 2: limited linear reconstruction
  Limiter limiter = Limiter::MC; ///< of the reconstruction (order 2)
  double g = 9.81;
  FrictionLaw friction = FrictionLaw::Quadratic;
  double tau = 0.0;                                       ///< linear friction coefficient (1/s)
  double cf = 0.0025;                                     ///< quadratic friction coefficient
  double hbreak = 2.0, ftheta = 10.0, fgamma = 1.0 / 3.0; ///< hybrid law
  double coriolis = 0.0;                                  ///< f (1/s), when not variable
  bool variable_coriolis = false;                         ///< f = 2Ω sin φ from SwMesh::latitude_deg
  double viscosity = 0.0;                                 ///< lateral eddy viscosity ν (m²/s)
  int rk_stages = 2;                                      ///< 1 forward Euler, 2 SSP-RK2, 3 SSP-RK3
  double cfl = 0.9;                                       ///< fraction of the stable step
  double fixed_dt = 0.0;    ///< > 0: this step instead of the CFL step (still capped by output times)
  double min_depth = 0.1;   ///< floor of the depth in the friction term and in linear mode (fort.15 H0); the
                            ///< second-order reconstruction falls back to first order where h ≤ min_depth nearby
  double dry_depth = 1e-6;  ///< h below this: no velocity (fort.15 NOLIFA = 2: H0)
  bool floor_depth = false; ///< nonlinear: depths below min_depth raised to it, no drying (fort.15 NOLIFA = 1)
  /// The lattice kernel's vector rows: −1 the best this CPU has, 0 the generic build, 1 AVX2, 2 AVX-512 (tests
  /// compare them; a choice the CPU lacks falls back to the next lower one). Results do not depend on it.
  int simd = -1;
};

struct SwState {
  std::vector<double> eta, qx, qy; ///< per cell (full length; only owned and halo entries are meaningful)
};

class ShallowWaterSolver {
public:
  /// Cold start: η = 0 where the cell is wet at the datum, else η = −d (dry); q = 0. `tide` gives the open-boundary
  /// elevation. `dist` (may be null: serial) splits the cells. `lattice` (may be null: the general kernel): the
  /// block lattice of a generated grid over `mesh` for the same `dist`, whose kernel then computes every stage (same
  /// scheme, results equal to round-off). `potential` (may be null): tidal potential forcing. mesh, tide, dist,
  /// lattice and potential must outlive the solver.
  /// Throws OptionError for cfl ∉ (0, 1], rk_stages ∉ {1, 2, 3}, order ∉ {1, 2}, g ≤ 0, negative friction
  /// coefficients or viscosity, hybrid friction parameters out of range, or variable_coriolis without latitudes.
  ShallowWaterSolver(const SwMesh& mesh, const EdgeTide& tide, const SolverOptions& options,
                     const Distribution* dist = nullptr, const LatticeKernel* lattice = nullptr,
                     const TidalPotential* potential = nullptr);

  /// The CFL time step for the current state (global minimum over all processes). Keeps time_steps().limit current.
  double stable_dt();
  /// One step of length dt (> 0) from time() with the chosen scheme.
  void step(double dt);
  /// Steps until time() == t_end exactly (the last step is shortened); returns the number of steps.
  long advance_to(double t_end);

  double time() const { return time_; }
  const SwState& state() const { return u_; }
  /// Sets the state (same lengths as the mesh; owned cells are used) — for tests of steady states.
  void set_state(const SwState& s);
  /// Water column h = η + d of a cell (0 when dry).
  double column(int cell) const;
  const Distribution& distribution() const { return *dist_; }
  /// How the lattice kernel computes: "avx512", "avx2" or "generic" (its vector rows, and which build of them), or
  /// "scalar" (its loops over single edges and cells: the linear equations, hybrid friction at order 1); "" for the
  /// general kernel.
  const char* lattice_path() const;

  /// The steps advance_to took (their CFL step, before an interval's last step is shortened) and the cell that set the
  /// smallest CFL bound so far: the lowest cell index where the bound is attained, the same for any process count.
  struct TimeSteps {
    long steps = 0;
    double min_s = 0.0, max_s = 0.0, sum_s = 0.0;
    double bound_s = INFINITY; ///< the smallest bound area / (perimeter · λ) seen (s), before the CFL factor
    int limiting_cell = -1;    ///< where it was attained
    double at_s = 0.0;         ///< the time it was attained
  };
  const TimeSteps& time_steps() const { return steps_; }

private:
  const SwMesh& mesh_;
  const EdgeTide& tide_;
  SolverOptions opt_;
  Distribution own_dist_;
  const Distribution* dist_;
  SwState u_, u1_, u2_;          ///< state, and the RK stages
  std::vector<double> depth_;    ///< per cell: the depth used (linear mode, floor_depth: ≥ min_depth)
  std::vector<double> coriolis_; ///< per cell f
  std::vector<double> flux_;     ///< per edge 5 values: mass, fx, fy, pL, pR
  std::vector<double> tide_eta_; ///< per open slot, at the stage time
  std::vector<double> speed_;    ///< per cell, for the CFL step
  std::vector<int> near_;        ///< owned cells and their neighbours, ascending
  double time_ = 0.0;
  TimeSteps steps_;
  bool parallel_ = false; ///< OpenMP loops only for large meshes (thread start-up dominates below)

  const LatticeKernel* lattice_ = nullptr;
  /// The lattice kernel's vector rows (nonlinear; hybrid friction at order 2 only; else its scalar loops): the
  /// fragments' static fields in lattice order, built once, and per fragment the planes of its cells' states and
  /// sources and its slots' fluxes that lattice_prepare leaves for lattice_update (shallow_water_rows.cpp).
  struct LatticeRows;
  std::shared_ptr<const LatticeRows> rows_;
  std::vector<double> lattice_planes_;
  const TidalPotential* potential_ = nullptr;
  HybridFrictionFactor hybrid_;
  ReconstructionGeometry geo_;    ///< order 2
  std::vector<int> neighbours_;   ///< per cell its neighbour per side (−1: boundary)
  std::vector<double> face_;      ///< order 2: per cell 3 sides × (η, qx, qy, d) at the side midpoints
  std::vector<double> bottom_;    ///< order 2, nonlinear: per cell the limited depth at its 3 side midpoints
  std::vector<double> src_;       ///< per cell (x, y): momentum sources times area, added to the flux sums
  std::vector<double> visc_coef_; ///< per edge ν |e| / δ (viscosity > 0)
  std::vector<double> visc_sum_;  ///< per cell Σ of its edges' visc_coef_, for the time step
  std::vector<double> visc_flux_; ///< per edge (x, y): ν |e| ∂q/∂n out of `left`'s side into it
  std::vector<double> grad_q_;    ///< per cell ∇qx, ∇qy (viscosity)
  bool has_src_ = false;          ///< src_ is used (order 2 nonlinear, viscosity or potential)
  double wet_depth_ = 0.0;        ///< order 2: h at or below this (cell or neighbour) → first order

  void euler_stage(const SwState& in, double t, double dt, SwState& out);
  void general_update(const SwState& in, double dt, SwState& out);
  void lattice_stage(const SwState& in, double dt, SwState& out);
  void lattice_reconstruct(const SwState& in);
  /// The vector rows (rows_): lattice_setup builds them where they apply; lattice_prepare (before the face values'
  /// exchange) reconstructs the fragments' cells and computes their interior fluxes; lattice_update takes the
  /// special slots from their solver edges and updates every cell.
  void lattice_setup();
  void lattice_prepare(const SwState& in);
  void lattice_update(const SwState& in, double dt, SwState& out);
  void reconstruct(const SwState& in);
  /// Limited face values (face_) and the η-gradient source (src_) of owned cell c; nb: its neighbour per side (−1:
  /// boundary, the ghost from the side's edge). Inline, in shallow_water_detail.hpp: both kernels' hot loops call it.
  inline void reconstruct_cell(const SwState& s, int c, const int* nb);
  void add_sources(const SwState& in, double t);
  void viscous_fluxes(const SwState& in);
  void edge_fluxes(const SwState& s);
  /// The flux of solver edge e (5 values, as flux_) for state s; tide_eta_ (and face_ at order 2) must hold the
  /// stage's values. Inline, in shallow_water_detail.hpp: both kernels' hot loops call it.
  inline void edge_flux(const SwState& s, int e, double* f) const;
  /// The two states edge_flux gives the Riemann solver (left, right or ghost), for the normal of edge e.
  inline void edge_states(const SwState& s, int e, sw::CellState& L, sw::CellState& R) const;
};

} // namespace bsgen
