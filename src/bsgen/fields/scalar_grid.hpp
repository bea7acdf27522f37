#pragma once
// A scalar field sampled on a regular grid of nodes over a box (the background size and depth fields, notes §2).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

/// nx × ny nodes spanning `box` including its bounds: node (i, j) is at lo + (i·hx, j·hy), hx = width/(nx−1).
/// Storage: index(i, j) = i·ny + j (i = x index, j = y index), as in the authors' cache files.
class ScalarGrid {
public:
  ScalarGrid() = default;
  /// Throws OptionError unless nx, ny ≥ 2 and the box has a positive finite extent in x and y.
  ScalarGrid(BBox box, int nx, int ny, double fill = 0.0);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  const BBox& box() const { return box_; }
  double hx() const { return hx_; }
  double hy() const { return hy_; }
  bool empty() const { return values_.empty(); }

  std::size_t index(int i, int j) const { return static_cast<std::size_t>(i) * ny_ + j; }
  Vec2 node(int i, int j) const { return {box_.lo.x + i * hx_, box_.lo.y + j * hy_}; }
  double& at(int i, int j) { return values_[index(i, j)]; }
  double at(int i, int j) const { return values_[index(i, j)]; }
  std::vector<double>& values() { return values_; }
  const std::vector<double>& values() const { return values_; }

  /// Bilinear interpolation at `p`, clamped to the box (points outside take the value at the nearest box point).
  /// NaN for a non-finite point. Precondition: !empty().
  /// Inline because it is hot in the simplifier, remesher and density metric (the arithmetic is unchanged, so values
  /// are bit-identical to the former out-of-line version).
  double value(Vec2 p) const {
    if (!(std::isfinite(p.x) && std::isfinite(p.y))) return std::numeric_limits<double>::quiet_NaN();
    // Clamp in index space; the cell index is capped so that the top/right bound uses the last cell with weight 1.
    const double tx = std::clamp((p.x - box_.lo.x) / hx_, 0.0, max_tx_);
    const double ty = std::clamp((p.y - box_.lo.y) / hy_, 0.0, max_ty_);
    const int i = std::min(static_cast<int>(tx), nx_ - 2);
    const int j = std::min(static_cast<int>(ty), ny_ - 2);
    const double fx = tx - i;
    const double fy = ty - j;
    const double* v = values_.data() + index(i, j);
    const double v00 = v[0], v01 = v[1], v10 = v[ny_], v11 = v[ny_ + 1];
    return (1.0 - fx) * ((1.0 - fy) * v00 + fy * v01) + fx * ((1.0 - fy) * v10 + fy * v11);
  }

  /// Mean of `samples` equally spaced values from p to q including both endpoints (≈ ∫h ds / |q−p|; notes §2).
  /// samples == 1 gives the value at the midpoint. Throws OptionError if samples < 1.
  double mean_along(Vec2 p, Vec2 q, int samples = 10) const;

private:
  BBox box_;
  int nx_ = 0;
  int ny_ = 0;
  double hx_ = 0.0;
  double hy_ = 0.0;
  double max_tx_ = 0.0, max_ty_ = 0.0; // nx−1, ny−1
  std::vector<double> values_;
};

} // namespace bsgen
