#pragma once
// 2D shallow-water equations, cell-centred first order (piecewise-constant DG ≙ finite volume) on triangles.
//
// State per cell: free surface η (m above the datum) and the discharge q = (qx, qy) (m²/s). With depth d below the
// datum (positive in water) the water column is h = η + d.
//  - Nonlinear: ∂t h + ∇·q = 0, ∂t q + ∇·(q⊗q/h + g h²/2 I) = g h ∇d + S. HLL flux on the hydrostatically
//    reconstructed states of Audusse et al. (2004): z* = max(zL, zR), h*_{L,R} = max(0, h + z − z*), plus the
//    correction g/2 (h² − h*²) n per side, so a lake at rest (η constant, q = 0) is an exact steady state
//    (the fluxes of a cell then sum to g/2 h² Σ n |e| = 0) and h stays ≥ 0 under the CFL condition.
//  - Linear (`linear`, fort.15 NOLIFA = NOLICA = 0): ∂t η + ∇·q = 0, ∂t q + g d ∇η = S with q = d u. The edge values
//    are the exact Riemann solution of this acoustic system with c = √(g d̄) (d̄ the mean of the two cells' depths);
//    the pressure term g d_i ∇η is the Gauss sum of the edge η* of each cell.
//  - Sources S: bottom friction (ADCIRC fort.15 NOLIBF: 0 linear −τ q; 1 quadratic −C_f |u| q / h; 2 hybrid with
//    C_f (1 + (H_break/h)^θ)^{γ/θ}), semi-implicit (q / (1 + Δt τ_eff)) so it never reverses the flow; Coriolis
//    f (qy, −qx) (f constant, or 2Ω sin φ per cell when latitudes are known and variable_coriolis).
//  - Boundaries (ghost states, same depth): Land/Island/River/Barrier/Other walls mirror the normal discharge (no
//    normal mass flux); OpenSea holds η = tide(t) with the interior discharge (the Riemann flux then lets outgoing
//    waves leave); Radiation copies the interior state.
//  - Time: forward Euler or SSP-RK2 (Heun); Δt = cfl · min_i A_i / (P_i λ_i) with λ_i the largest |u·n| + √(g h) of
//    the cell and its neighbours (the positivity bound of first-order FV on triangles for cfl ≤ 1), or fixed.
// Dry cells (h below `dry_depth`) carry no velocity.

#include <vector>

#include "bsgen/solve/distribution.hpp"
#include "bsgen/solve/sw_mesh.hpp"
#include "bsgen/solve/tidal_forcing.hpp"

namespace bsgen {

class LatticeKernel;

enum class FrictionLaw { None, Linear, Quadratic, Hybrid };

struct SolverOptions {
  bool linear = false;
  double g = 9.81;
  FrictionLaw friction = FrictionLaw::Quadratic;
  double tau = 0.0;                                       ///< linear friction coefficient (1/s)
  double cf = 0.0025;                                     ///< quadratic friction coefficient
  double hbreak = 2.0, ftheta = 10.0, fgamma = 1.0 / 3.0; ///< hybrid law
  double coriolis = 0.0;                                  ///< f (1/s), when not variable
  bool variable_coriolis = false;                         ///< f = 2Ω sin φ from SwMesh::latitude_deg
  int rk_stages = 2;                                      ///< 1 forward Euler, 2 SSP-RK2
  double cfl = 0.9;                                       ///< fraction of the stable step
  double fixed_dt = 0.0;   ///< > 0: this step instead of the CFL step (still capped by output times)
  double min_depth = 0.1;  ///< floor of the depth in the friction term and in linear mode (fort.15 H0)
  double dry_depth = 1e-6; ///< h below this: no velocity
};

struct SwState {
  std::vector<double> eta, qx, qy; ///< per cell (full length; only owned and halo entries are meaningful)
};

class ShallowWaterSolver {
public:
  /// Cold start: η = 0 where the cell is wet at the datum, else η = −d (dry); q = 0. `tide` gives the open-boundary
  /// elevation. `dist` (may be null: serial) splits the cells. `lattice` (may be null: the general kernel): the
  /// block lattice of a generated grid over `mesh` for the same `dist`, whose kernel then computes every stage (same
  /// scheme, results equal to round-off). mesh, tide, dist and lattice must outlive the solver.
  /// Throws OptionError for cfl ∉ (0, 1], rk_stages ∉ {1, 2}, g ≤ 0, negative friction coefficients, or linear mode
  /// with variable_coriolis but no latitudes.
  ShallowWaterSolver(const SwMesh& mesh, const EdgeTide& tide, const SolverOptions& options,
                     const Distribution* dist = nullptr, const LatticeKernel* lattice = nullptr);

  /// The CFL time step for the current state (global minimum over all processes).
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

private:
  const SwMesh& mesh_;
  const EdgeTide& tide_;
  SolverOptions opt_;
  Distribution own_dist_;
  const Distribution* dist_;
  SwState u_, u1_, u2_;          ///< state, and the two RK stages
  std::vector<double> depth_;    ///< per cell: the depth used (linear mode: ≥ min_depth)
  std::vector<double> coriolis_; ///< per cell f
  std::vector<double> flux_;     ///< per edge 5 values: mass, fx, fy, pL, pR
  std::vector<double> tide_eta_; ///< per open slot, at the stage time
  std::vector<double> speed_;    ///< per cell, for the CFL step
  std::vector<int> near_;        ///< owned cells and their neighbours, ascending
  double time_ = 0.0;
  bool parallel_ = false; ///< OpenMP loops only for large meshes (thread start-up dominates below)

  const LatticeKernel* lattice_ = nullptr;

  void euler_stage(const SwState& in, double t, double dt, SwState& out);
  void lattice_stage(const SwState& in, double t, double dt, SwState& out);
  void edge_fluxes(const SwState& s, double t);
  /// The flux of solver edge e (5 values, as flux_) for state s; tide_eta_ must hold the stage's tide.
  void edge_flux(const SwState& s, int e, double* f) const;
};

} // namespace bsgen
