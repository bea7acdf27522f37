#pragma once
// Harmonic extension of a grid field: the free nodes are set so that the field satisfies the discrete Laplace equation
// with the fixed nodes held (notes §2: the authors' Jacobi iteration), solved coarse-to-fine for speed.

#include <array>
#include <cstdint>
#include <vector>

#include "bsgen/fields/scalar_grid.hpp"

namespace bsgen {

struct HarmonicOptions {
  /// Converged when one iteration changes no node by more than tolerance · max|fixed value| (the authors' Jacobi
  /// criterion used 1e-5).
  double tolerance = 1e-5;
  /// Cap on conjugate-gradient iterations per grid.
  int max_cycles = 200;
  /// Gauss–Seidel sweeps (red + black) before and after each coarse-grid correction of the V-cycle.
  int smoothing_sweeps = 2;
  /// Coarsening stops before the shorter side drops below this many nodes.
  int coarsest_nodes = 9;
};

struct HarmonicResult {
  int levels = 0;            ///< grids in the hierarchy, the finest included
  int iterations = 0;        ///< preconditioned CG iterations on the finest grid
  double final_update = 0.0; ///< largest change of the last finest iteration
  bool converged = false;    ///< every grid met the tolerance
};

/// Overwrites every node of `grid` with fixed[k] == 0 so that it is the mean of its grid neighbours (4 inside, 3 on a
/// border, 2 at a corner: a zero-flux box border, as the authors do), keeping the nodes with fixed[k] != 0.
///
/// Method: the free values solve the graph-Laplacian system (symmetric positive definite) by conjugate gradients
/// preconditioned with a symmetric geometric-multigrid V-cycle (red-black Gauss–Seidel smoothing, bilinear
/// prolongation and its transpose, coarse grids = every second node while (nx−1) and (ny−1) are even, fixed by
/// injection), with nested iteration: the coarsest grid starts from the mean fixed value, each finer one from the
/// bilinear interpolation of the coarser solution. Grids whose node counts minus one have many factors of two solve
/// fastest (field_grid picks such counts); others still converge, with fewer or no coarse grids (then the
/// preconditioner is symmetric SOR). The kernels walk precomputed runs of free nodes per row. Serial and
/// bit-reproducible.
/// The free values are finally clamped to [min, max] of the fixed values (the maximum principle of the exact
/// solution), which only trims round-off and unconverged overshoot.
/// Throws OptionError if fixed.size() differs from the node count, no node is fixed, or an option is not positive.
HarmonicResult harmonic_extension(ScalarGrid& grid, const std::vector<std::uint8_t>& fixed,
                                  const HarmonicOptions& options = {});

/// harmonic_extension of two fields that share one mask (size and depth of a mesh) in one solve: every sweep updates
/// both with 2-wide SIMD, each field keeps its own CG coefficients and tolerance, and each stops (is frozen) once it
/// has converged, so every field comes out bit-identical to harmonic_extension on it alone. Returns the two reports.
/// Throws OptionError as harmonic_extension, or if the grids differ in node counts.
std::array<HarmonicResult, 2> harmonic_extension_pair(ScalarGrid& first, ScalarGrid& second,
                                                      const std::vector<std::uint8_t>& fixed,
                                                      const HarmonicOptions& options = {});

} // namespace bsgen
