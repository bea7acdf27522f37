#include "bsgen/adapt/land_multiplier.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "bsgen/fields/signed_distance.hpp"

namespace bsgen {

ScalarGrid land_multiplier(const ScalarGrid& size, const Coastline& coast, double factor, double spared_area,
                           double target_nodes) {
  if (size.empty()) throw std::invalid_argument("land_multiplier: empty size field");
  if (coast.empty()) throw std::invalid_argument("land_multiplier: empty coastline");
  if (!(factor >= 1.0) || !(spared_area >= 0.0))
    throw std::invalid_argument("land_multiplier: factor must be ≥ 1 and the spared area ≥ 0");
  const BBox box = size.box();
  const double w = box.hi.x - box.lo.x, hgt = box.hi.y - box.lo.y;
  const double target = std::clamp(target_nodes, 1024.0, double(size.nx()) * size.ny());
  const int mx = std::clamp(static_cast<int>(std::sqrt(target * w / std::max(hgt, 1e-300))), 2, size.nx());
  const int my = std::clamp(static_cast<int>(target / mx), 2, size.ny());
  ScalarGrid multiplier(box, mx, my, 1.0);
  const double f = factor - 1.0;
  const double kappa = std::max(1.0, std::sqrt(spared_area / std::numbers::pi));
#pragma omp parallel
  {
    int seed = -1; // the thread's previous query's nearest segment (speed only)
#pragma omp for schedule(dynamic, 4)
    for (int i = 0; i < mx; ++i) {
      double known = std::numeric_limits<double>::quiet_NaN(), walked = 0.0; // last queried sdf, distance since
      Vec2 previous = multiplier.node(i, 0);
      for (int j = 0; j < my; ++j) {
        const Vec2 p = multiplier.node(i, j);
        walked += distance(p, previous);
        previous = p;
        const double hv = size.value(p);
        if (!(hv > 0)) continue;
        // The margin covers the rounding of the computed distances.
        const double slack = walked * (1.0 + 1e-9) + 1e-9 * std::fabs(known);
        if (known + slack <= 0.0) continue;
        if (known - slack >= kappa * hv) {
          multiplier.at(i, j) = 1.0 + f;
          continue;
        }
        const SignedHit sh = signed_nearest(coast, p, seed);
        seed = sh.hit.segment;
        known = sh.sdf;
        walked = 0.0;
        if (!(sh.sdf > 0)) continue;
        // A land point's nearest coast is its own land's.
        const CoastLoop& loop = coast.loops()[coast.segments()[sh.hit.segment].loop];
        if (loop.is_island() && -loop.signed_area < spared_area * hv * hv) continue;
        multiplier.at(i, j) = 1.0 + f * std::min(1.0, sh.sdf / hv);
      }
    }
  }
  return multiplier;
}

} // namespace bsgen
