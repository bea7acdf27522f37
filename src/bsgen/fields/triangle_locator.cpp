#include "bsgen/fields/triangle_locator.hpp"

#include <algorithm>
#include <cmath>

#include "bsgen/geometry/predicates.hpp"

namespace bsgen {

namespace {
// Exact sign of orient2d (geometry/predicates.hpp).
} // namespace

int TriangleLocator::cell_index(double v, double o, double c, int n) const {
  const double f = std::floor((v - o) / c);
  return f < 0 ? 0 : (f >= n ? n - 1 : static_cast<int>(f));
}

TriangleLocator::TriangleLocator(const OceanMesh& mesh) : xy_(mesh.xy), tris_(mesh.triangles) {
  const int nt = static_cast<int>(tris_.size());
  sign_.resize(nt);
  BBox box;
  for (int t = 0; t < nt; ++t) {
    const auto& tr = tris_[t];
    sign_[t] = static_cast<signed char>(orient2d_sign(xy_[tr[0]], xy_[tr[1]], xy_[tr[2]]));
    if (sign_[t] != 0)
      for (int v : tr)
        box.add(xy_[v]);
  }
  if (box.empty()) return;
  const Vec2 ext = box.size();
  const double target = std::clamp(2.0 * nt, 16.0, 8.0e6);
  double s = (ext.x > 0 && ext.y > 0) ? std::sqrt(ext.x * ext.y / target) : std::max(ext.x, ext.y) / target;
  if (!(s > 0)) s = 1.0;
  nx_ = std::clamp(static_cast<int>(std::ceil(ext.x / s)), 1, 1 << 14);
  ny_ = std::clamp(static_cast<int>(std::ceil(ext.y / s)), 1, 1 << 14);
  cell_ = {ext.x > 0 ? ext.x / nx_ : s, ext.y > 0 ? ext.y / ny_ : s};
  origin_ = box.lo;
  box_ = box;
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;
  // Registration by bounding box grown by a tiny margin, so that rounding in the cell computation of a query point
  // on a triangle's boundary cannot miss it.
  const double eps = 1e-9 * std::max(cell_.x, cell_.y);
  auto for_cells = [&](int t, auto&& f) {
    const auto& tr = tris_[t];
    BBox tb;
    for (int v : tr)
      tb.add(xy_[v]);
    const int i0 = cell_index(tb.lo.x - eps, origin_.x, cell_.x, nx_),
              i1 = cell_index(tb.hi.x + eps, origin_.x, cell_.x, nx_);
    const int j0 = cell_index(tb.lo.y - eps, origin_.y, cell_.y, ny_),
              j1 = cell_index(tb.hi.y + eps, origin_.y, cell_.y, ny_);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        f(static_cast<std::size_t>(j) * nx_ + i);
  };
  start_.assign(cells + 1, 0);
  for (int t = 0; t < nt; ++t)
    if (sign_[t] != 0) for_cells(t, [&](std::size_t c) { ++start_[c + 1]; });
  for (std::size_t c = 0; c < cells; ++c)
    start_[c + 1] += start_[c];
  items_.resize(start_[cells]);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (int t = 0; t < nt; ++t)
    if (sign_[t] != 0) for_cells(t, [&](std::size_t c) { items_[fill[c]++] = t; });
}

bool TriangleLocator::contains(int t, Vec2 p) const {
  const auto& tr = tris_[t];
  const int s = sign_[t];
  const Vec2 a = xy_[tr[0]], b = xy_[tr[1]], c = xy_[tr[2]];
  return orient2d_sign(a, b, p) * s >= 0 && orient2d_sign(b, c, p) * s >= 0 && orient2d_sign(c, a, p) * s >= 0;
}

int TriangleLocator::locate(Vec2 p) const {
  return locate_if(p, [](int) { return true; });
}

TriangleLocation TriangleLocator::locate_barycentric(Vec2 p) const {
  TriangleLocation loc;
  loc.triangle = locate(p);
  if (loc.triangle < 0) return loc;
  const auto& tr = tris_[loc.triangle];
  const Vec2 a = xy_[tr[0]], b = xy_[tr[1]], c = xy_[tr[2]];
  const double area2 = orient2d(a, b, c);
  double l0 = std::max(0.0, orient2d(p, b, c) / area2), l1 = std::max(0.0, orient2d(a, p, c) / area2),
         l2 = std::max(0.0, orient2d(a, b, p) / area2);
  const double sum = l0 + l1 + l2;
  if (sum > 0) {
    l0 /= sum;
    l1 /= sum;
    l2 /= sum;
  } else {
    l0 = l1 = l2 = 1.0 / 3.0;
  }
  loc.bary = {l0, l1, l2};
  return loc;
}

std::vector<int> TriangleLocator::locate(std::span<const Vec2> points) const {
  std::vector<int> out(points.size(), -1);
  const long n = static_cast<long>(points.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (long i = 0; i < n; ++i)
    out[i] = locate(points[i]);
  return out;
}

double TriangleLocator::interpolate(const std::vector<double>& values, Vec2 p, double fallback) const {
  const TriangleLocation loc = locate_barycentric(p);
  if (loc.triangle < 0) return fallback;
  const auto& tr = tris_[loc.triangle];
  return loc.bary[0] * values[tr[0]] + loc.bary[1] * values[tr[1]] + loc.bary[2] * values[tr[2]];
}

} // namespace bsgen
