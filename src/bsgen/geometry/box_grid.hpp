#pragma once
// A uniform grid of axis-aligned boxes for box queries: item k is listed in every cell its box overlaps, items of a
// cell in ascending order. Built once, read concurrently. For candidates only: callers test the exact geometry.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include <omp.h>

#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

/// A box as {low corner, high corner}.
using Box2 = std::array<Vec2, 2>;

inline bool boxes_meet(const Box2& a, const Box2& b) {
  return a[0].x <= b[1].x && b[0].x <= a[1].x && a[0].y <= b[1].y && b[0].y <= a[1].y;
}

inline Box2 triangle_box(Vec2 a, Vec2 b, Vec2 c) {
  return {Vec2{std::min({a.x, b.x, c.x}), std::min({a.y, b.y, c.y})},
          Vec2{std::max({a.x, b.x, c.x}), std::max({a.y, b.y, c.y})}};
}

inline Box2 segment_box(Vec2 a, Vec2 b) {
  return {Vec2{std::min(a.x, b.x), std::min(a.y, b.y)}, Vec2{std::max(a.x, b.x), std::max(a.y, b.y)}};
}

/// Mean of max(width, height) over the boxes (1 for none): a natural cell size is about twice this.
inline double mean_box_extent(const std::vector<Box2>& boxes) {
  double s = 0.0;
  for (const Box2& b : boxes)
    s += std::max(b[1].x - b[0].x, b[1].y - b[0].y);
  return boxes.empty() ? 1.0 : s / static_cast<double>(boxes.size());
}

/// Twice the median of max(width, height) over the boxes (1 for none): a cell size for graded meshes, whose mean box
/// extent is set by a few large elements and would crowd the many small ones into a few cells.
inline double median_cell_size(const std::vector<Box2>& boxes) {
  if (boxes.empty()) return 1.0;
  std::vector<double> e(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i)
    e[i] = std::max(boxes[i][1].x - boxes[i][0].x, boxes[i][1].y - boxes[i][0].y);
  std::nth_element(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(e.size() / 2), e.end());
  return 2.0 * e[e.size() / 2];
}

class BoxGrid {
public:
  BoxGrid() = default;
  /// Cells of about `cell_size` (grown until there are at most `max_cells`) over the union of the boxes.
  BoxGrid(const std::vector<Box2>& boxes, double cell_size, std::size_t max_cells) {
    if (boxes.empty()) return;
    Vec2 lo = boxes[0][0], hi = boxes[0][1];
    for (const Box2& b : boxes) {
      lo = {std::min(lo.x, b[0].x), std::min(lo.y, b[0].y)};
      hi = {std::max(hi.x, b[1].x), std::max(hi.y, b[1].y)};
    }
    const double w = std::max(hi.x - lo.x, 0.0), h = std::max(hi.y - lo.y, 0.0);
    cell_ = std::max({cell_size, std::max(w, h) * 1e-7, 1e-300});
    while ((w / cell_ + 1) * (h / cell_ + 1) > static_cast<double>(std::max<std::size_t>(max_cells, 1)))
      cell_ *= 1.5;
    origin_ = lo;
    nx_ = static_cast<int>(w / cell_) + 1;
    ny_ = static_cast<int>(h / cell_) + 1;
    // Counting sort of the (item, cell) pairs. With many items, each thread counts and then fills its own contiguous
    // range of items, its entries of a cell after those of the threads before it: the same lists as one thread makes.
    const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;
    const int n = static_cast<int>(boxes.size());
    const int parts = n >= 32768 && !omp_in_parallel() ? std::max(1, std::min(omp_get_max_threads(), 8)) : 1;
    std::vector<std::vector<int>> count(static_cast<std::size_t>(parts));
    start_.assign(cells + 1, 0);
#pragma omp parallel num_threads(parts) if (parts > 1)
    {
      const int p = omp_get_thread_num(), np = omp_get_num_threads();
      const int lo_k = static_cast<int>(static_cast<long long>(n) * p / np);
      const int hi_k = static_cast<int>(static_cast<long long>(n) * (p + 1) / np);
      std::vector<int>& mine = count[static_cast<std::size_t>(p)];
      mine.assign(cells, 0);
      for (int k = lo_k; k < hi_k; ++k)
        for_cells(boxes[k], [&](std::size_t c) { ++mine[c]; });
#pragma omp barrier
#pragma omp single
      {
        // mine[c] becomes the first slot of thread p's entries of cell c.
        int total = 0;
        for (std::size_t c = 0; c < cells; ++c) {
          start_[c] = total;
          for (int q = 0; q < np; ++q) {
            const int k = count[static_cast<std::size_t>(q)][c];
            count[static_cast<std::size_t>(q)][c] = total;
            total += k;
          }
        }
        start_[cells] = total;
        items_.resize(static_cast<std::size_t>(total));
      }
      for (int k = lo_k; k < hi_k; ++k)
        for_cells(boxes[k], [&](std::size_t c) { items_[static_cast<std::size_t>(mine[c]++)] = k; });
    }
  }

  bool empty() const { return nx_ == 0; }

  /// Calls f(item) for the items of every cell that `box` overlaps; an item in several of them comes once per cell.
  template <class F> void visit(const Box2& box, F&& f) const {
    if (nx_ == 0) return;
    for_cells(box, [&](std::size_t c) {
      for (int k = start_[c]; k < start_[c + 1]; ++k)
        f(items_[static_cast<std::size_t>(k)]);
    });
  }

  /// The items whose cells `box` overlaps, ascending and without repeats (into `out`, cleared first).
  void query(const Box2& box, std::vector<int>& out) const {
    out.clear();
    visit(box, [&](int k) { out.push_back(k); });
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

private:
  int cx(double x) const { return std::clamp(static_cast<int>(std::floor((x - origin_.x) / cell_)), 0, nx_ - 1); }
  int cy(double y) const { return std::clamp(static_cast<int>(std::floor((y - origin_.y) / cell_)), 0, ny_ - 1); }
  template <class F> void for_cells(const Box2& b, F&& f) const {
    for (int j = cy(b[0].y); j <= cy(b[1].y); ++j)
      for (int i = cx(b[0].x); i <= cx(b[1].x); ++i)
        f(static_cast<std::size_t>(j) * nx_ + i);
  }

  Vec2 origin_;
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<int> start_, items_;
};

} // namespace bsgen
