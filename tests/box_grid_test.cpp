// BoxGrid: queries return every box that meets the query box, and the grid built by several threads (many items) is
// the grid one thread builds.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <random>

#include "bsgen/geometry/box_grid.hpp"

namespace bsgen {
namespace {

std::vector<Box2> random_boxes(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> at(0.0, 1000.0), size(0.0, 4.0);
  std::vector<Box2> boxes(static_cast<std::size_t>(n));
  for (Box2& b : boxes) {
    const Vec2 lo{at(rng), at(rng)};
    b = {lo, lo + Vec2{size(rng), size(rng)}};
  }
  return boxes;
}

TEST(BoxGrid, QueryFindsEveryMeetingBox) {
  const std::vector<Box2> boxes = random_boxes(5000, 1);
  const BoxGrid grid(boxes, median_cell_size(boxes), 4 * boxes.size());
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> at(-10.0, 1010.0), size(0.0, 30.0);
  std::vector<int> found;
  for (int q = 0; q < 200; ++q) {
    const Vec2 lo{at(rng), at(rng)};
    const Box2 box{lo, lo + Vec2{size(rng), size(rng)}};
    grid.query(box, found);
    EXPECT_TRUE(std::is_sorted(found.begin(), found.end()));
    for (int k = 0; k < static_cast<int>(boxes.size()); ++k) {
      if (boxes_meet(boxes[k], box)) {
        EXPECT_TRUE(std::binary_search(found.begin(), found.end(), k)) << q << " " << k;
      }
    }
  }
}

TEST(BoxGrid, ManyItemsGiveTheSameCellsWithAnyThreadCount) {
  const std::vector<Box2> boxes = random_boxes(100000, 3); // above the size where the build runs in parallel
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const BoxGrid one(boxes, median_cell_size(boxes), 4 * boxes.size());
  omp_set_num_threads(std::max(threads, 3));
  const BoxGrid many(boxes, median_cell_size(boxes), 4 * boxes.size());
  omp_set_num_threads(threads);
  // Every cell lists the same items in the same order: visit in cells over the whole domain in steps.
  for (double y = -5.0; y < 1010.0; y += 7.0)
    for (double x = -5.0; x < 1010.0; x += 7.0) {
      std::vector<int> a, b;
      const Box2 box{Vec2{x, y}, Vec2{x + 7.0, y + 7.0}};
      one.visit(box, [&](int k) { a.push_back(k); });
      many.visit(box, [&](int k) { b.push_back(k); });
      ASSERT_EQ(a, b) << x << " " << y;
    }
}

} // namespace
} // namespace bsgen
