#include "bsgen/fields/scalar_grid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "bsgen/core/error.hpp"

namespace bsgen {

ScalarGrid::ScalarGrid(BBox box, int nx, int ny, double fill) : box_(box), nx_(nx), ny_(ny) {
  const Vec2 span = box.size();
  if (nx < 2 || ny < 2)
    throw OptionError("a scalar grid needs at least 2x2 nodes (got " + std::to_string(nx) + "x" + std::to_string(ny) +
                      ")");
  if (!(span.x > 0.0 && span.y > 0.0 && std::isfinite(span.x) && std::isfinite(span.y)))
    throw OptionError("a scalar grid needs a box with positive finite extent");
  hx_ = span.x / (nx - 1);
  hy_ = span.y / (ny - 1);
  max_tx_ = nx - 1, max_ty_ = ny - 1;
  values_.assign(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), fill);
}

double ScalarGrid::mean_along(Vec2 p, Vec2 q, int samples) const {
  if (samples < 1) throw OptionError("mean_along needs at least one sample");
  if (samples == 1) return value(midpoint(p, q));
  double sum = 0.0;
  const Vec2 d = q - p;
  for (int k = 0; k < samples; ++k)
    sum += value(p + d * (static_cast<double>(k) / (samples - 1)));
  return sum / samples;
}

} // namespace bsgen
