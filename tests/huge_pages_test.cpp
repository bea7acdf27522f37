// HugePageAllocator: big vectors are 2 MiB aligned and usable end to end, small ones come from operator new, and the
// allocator behaves as a std::vector allocator (copies, moves, growth).
#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <vector>

#include "bsgen/core/huge_pages.hpp"

namespace bsgen {
namespace {

TEST(HugePageAllocator, LargeVectorsAreAlignedAndUsable) {
  std::vector<double, HugePageAllocator<double>> big(3'000'000, 1.5); // 24 MB: the huge-page path
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(big.data()) % (std::uintptr_t{2} << 20), 0u);
  std::iota(big.begin(), big.end(), 0.0);
  EXPECT_EQ(big.front(), 0.0);
  EXPECT_EQ(big.back(), 2'999'999.0);
  auto copy = big;
  EXPECT_EQ(copy, big);
  big.resize(5'000'000, -1.0); // reallocation keeps the contents
  EXPECT_EQ(big[2'999'999], 2'999'999.0);
  EXPECT_EQ(big.back(), -1.0);
}

TEST(HugePageAllocator, SmallVectorsAndGrowthFromEmpty) {
  std::vector<int, HugePageAllocator<int>> v;
  for (int i = 0; i < 2'000'000; ++i) // crosses the 4 MiB threshold while growing
    v.push_back(i);
  long long sum = 0;
  for (int x : v)
    sum += x;
  EXPECT_EQ(sum, 2'000'000LL * 1'999'999LL / 2);
  std::vector<char, HugePageAllocator<char>> tiny(10, 'x');
  EXPECT_EQ(tiny[9], 'x');
}

} // namespace
} // namespace bsgen
