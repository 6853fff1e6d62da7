// The x-sweep: its order is the sorted permutation by (x, index) whatever order it starts from, and
// its window queries return every pair the window holds (checked against the all-pairs loop).
#include "certnav/lib/sweep_order.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace certnav {
namespace {

std::vector<Vec2> random_points(std::mt19937_64& random, std::size_t n) {
  std::uniform_real_distribution<double> coordinate(0.0, 10.0);
  std::vector<Vec2> x(n);
  for (Vec2& p : x) p = {std::round(coordinate(random) * 4.0) / 4.0, coordinate(random)};  // (ties in x on purpose)
  return x;
}

TEST(SweepOrder, IsTheSortedPermutationFromAnyPreviousOrder) {
  std::mt19937_64 random(3);
  SweepOrder sweep;
  for (int round = 0; round < 50; ++round) {
    const std::vector<Vec2> x = random_points(random, 40);
    ASSERT_TRUE(sweep.sort(x));
    std::vector<int> expected(x.size());
    for (std::size_t k = 0; k < x.size(); ++k) expected[k] = static_cast<int>(k);
    std::sort(expected.begin(), expected.end(), [&](int a, int b) {
      const double xa = x[static_cast<std::size_t>(a)].x(), xb = x[static_cast<std::size_t>(b)].x();
      return xa < xb || (xa == xb && a < b);
    });
    ASSERT_EQ(sweep.order(), expected);
    for (std::size_t r = 0; r < expected.size(); ++r)
      ASSERT_EQ(sweep.rank()[static_cast<std::size_t>(expected[r])], static_cast<int>(r));
  }
}

TEST(SweepOrder, WindowQueriesMissNoPair) {
  std::mt19937_64 random(5);
  SweepOrder sweep;
  std::vector<std::pair<int, int>> pairs;
  std::vector<int> later;
  for (int round = 0; round < 50; ++round) {
    const std::vector<Vec2> x = random_points(random, 30);
    const double window = 0.1 * round;
    ASSERT_TRUE(sweep.sort(x));
    sweep.pairs_within(x, window, pairs);
    ASSERT_TRUE(std::is_sorted(pairs.begin(), pairs.end()));
    std::vector<std::pair<int, int>> expected;
    for (int i = 0; i < 30; ++i) {
      std::vector<int> expected_later;
      for (int j = i + 1; j < 30; ++j) {
        if (std::fabs(x[static_cast<std::size_t>(i)].x() - x[static_cast<std::size_t>(j)].x()) <= window) {
          expected.emplace_back(i, j);
          expected_later.push_back(j);
        }
      }
      sweep.later_within(x, i, window, later);
      ASSERT_EQ(later, expected_later) << "point " << i;
    }
    ASSERT_EQ(pairs, expected);
  }
}

TEST(SweepOrder, RefusesPositionsThatAreNotFinite) {
  SweepOrder sweep;
  EXPECT_TRUE(sweep.sort({{1.0, 0.0}, {0.0, 0.0}}));
  EXPECT_FALSE(sweep.sort({{1.0, 0.0}, {std::numeric_limits<double>::quiet_NaN(), 0.0}}));
  EXPECT_FALSE(sweep.sort({{std::numeric_limits<double>::infinity(), 0.0}, {0.0, 0.0}}));
}

}  // namespace
}  // namespace certnav
