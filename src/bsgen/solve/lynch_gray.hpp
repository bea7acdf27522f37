#pragma once
// Analytic M2 response of the Lynch & Gray (1979) quarter-annulus harbour (the `harbour` example) to the linearised
// shallow-water equations with linear friction, for validation.
//
// Derivation. Linear equations with friction τ: ∂t η + ∇·(h u) = 0, ∂t u + g ∇η + τ u = 0. Time-harmonic solutions
// η = Re(η̂(r) e^{iωt}), u = Re(û e^{iωt}) give û = −g ∇η̂ / (iω + τ), hence
//     ∇·(h ∇η̂) = k η̂,   k = iω (iω + τ) / g = (−ω² + iωτ) / g.
// The radial walls θ = 0, π/2 are no-flow and the forcing a·cos ωt on the outer arc is uniform in θ, so η̂ = η̂(r):
//     (1/r) d/dr (r h η̂') = k η̂.   With h = h₀ (r/r₁)² = α r² (α = h₀/r₁²):  α (r² η̂'' + 3 r η̂') = k η̂,
// an Euler equation: η̂ = r^s with s² + 2s − k/α = 0, s± = −1 ± √(1 + k/α) (complex). So η̂ = A r^{s+} + B r^{s−},
// with the wall condition η̂'(r₁) = 0 (no radial flow at the inner arc) and η̂(r₂) = a:
//     A s+ r₁^{s+−1} + B s− r₁^{s−−1} = 0,   A r₂^{s+} + B r₂^{s−} = a.
// The amplitude is |η̂(r)| and the phase lag (ADCIRC convention η = A cos(ωt − φ)) is φ = −arg η̂(r).

#include <complex>

namespace bsgen {

struct LynchGray {
  double r1 = 60960.0, r2 = 152400.0;  ///< inner and outer radius (m)
  double h0 = 3.048;                   ///< depth at r1 (m); h = h0 (r/r1)²
  double omega = 2.0 * M_PI / 44712.0; ///< M2 (rad/s)
  double tau = 0.0;                    ///< linear friction (1/s)
  double g = 9.81;
  double amplitude = 0.3048; ///< forcing at r2 (m)

  /// η̂(r), the complex elevation (η = Re(η̂ e^{iωt})). Precondition: r1 ≤ r ≤ r2 (evaluates anywhere r > 0).
  std::complex<double> elevation(double r) const;
};

} // namespace bsgen
