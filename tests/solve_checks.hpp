#pragma once
// The shallow-water solver's checks, shared by its unit tests and its end-to-end tests on the shared meshes.

#include <algorithm>
#include <cmath>
#include <utility>

#include "bsgen/solve/shallow_water.hpp"
#include "bsgen/solve/sw_mesh.hpp"

namespace bsgen::test {

/// The M2 period in seconds.
inline constexpr double kM2Period = 44712.0;

/// max |η − η_rest| and max |q| over the cells (η_rest = 0 where wet at the datum, else the dry bottom).
inline std::pair<double, double> rest_error(const ShallowWaterSolver& s, const SwMesh& sw) {
  double max_eta = 0.0, max_q = 0.0;
  for (std::size_t c = 0; c < sw.num_cells(); ++c) {
    const double eta_rest = sw.depth[c] < 0.0 ? -sw.depth[c] : 0.0;
    max_eta = std::max(max_eta, std::abs(s.state().eta[c] - eta_rest));
    max_q = std::max(max_q, std::hypot(s.state().qx[c], s.state().qy[c]));
  }
  return {max_eta, max_q};
}

} // namespace bsgen::test
