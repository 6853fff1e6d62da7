// Concurrent escapes (planner/concurrent_escape.hpp): which escapes are apart, and the joint path of
// several of them.
#include "certnav/planner/concurrent_escape.hpp"

#include <gtest/gtest.h>

namespace certnav {
namespace {

constexpr double kTau = 0.01;
const std::vector<double> kRadii{0.2, 0.2, 0.3};

TEST(SegmentDistance, CrossingTouchingParallelAndApart) {
  EXPECT_DOUBLE_EQ(segment_distance({0, 0}, {2, 2}, {0, 2}, {2, 0}), 0.0);   // crossing
  EXPECT_DOUBLE_EQ(segment_distance({0, 0}, {2, 0}, {1, 0}, {1, 3}), 0.0);   // touching
  EXPECT_DOUBLE_EQ(segment_distance({0, 0}, {2, 0}, {0, 1}, {2, 1}), 1.0);   // parallel
  EXPECT_DOUBLE_EQ(segment_distance({0, 0}, {1, 0}, {4, 4}, {4, 4}), 5.0);   // a point
  EXPECT_DOUBLE_EQ(segment_distance({0, 0}, {0, 0}, {0, 0}, {0, 0}), 0.0);
}

TEST(ConcurrentEscape, EscapesFarApartAreApartAndCrossingOnesAreNot) {
  const EscapePart west{{0}, {{{0, 0}}, {{0, 3}}, {{1, 3}}}};
  const EscapePart east{{1}, {{{5, 0}}, {{5, 3}}}};
  EXPECT_TRUE(apart(west, east, kRadii, kTau, 1e-6));
  EXPECT_TRUE(apart(east, west, kRadii, kTau, 1e-6));
  // Whatever the timing, paths that cross can meet.
  const EscapePart across{{1}, {{{-1, 1}}, {{2, 1}}}};
  EXPECT_FALSE(apart(west, across, kRadii, kTau, 1e-6));
  // Parallel paths 0.42 m apart: the pair clearance is 0.2 + 0.2 + 2τ = 0.42 m, so not with the slack,
  // and apart 1 mm further off.
  const EscapePart beside{{1}, {{{0.42, 0}}, {{0.42, 2.5}}}};
  EXPECT_FALSE(apart(west, beside, kRadii, kTau, 1e-6));
  const EscapePart further{{1}, {{{0.421, 0}}, {{0.421, 2.5}}}};
  EXPECT_TRUE(apart(west, further, kRadii, kTau, 1e-6));
  // Every robot of a joint escape counts, with its own radius: robot 2 (0.3 m) passes 0.447 m from
  // west's end, less than 0.2 + 0.3 + 2τ = 0.52 m; a 0.2 m robot there would be apart (0.42 m).
  const EscapePart pair{{1, 2}, {{{5, 0}, {1.2, 3.4}}, {{5, 3}, {1.2, 4}}}};
  EXPECT_FALSE(apart(west, pair, kRadii, kTau, 1e-6));
  EXPECT_TRUE(apart(west, pair, {0.2, 0.2, 0.2}, kTau, 1e-6));
  // Before planning: a robot standing within reach of a path cannot escape apart from it.
  EXPECT_FALSE(clear_of(west, 1, {0.3, 1.5}, kRadii, kTau, 1e-6));
  EXPECT_TRUE(clear_of(west, 1, {0.5, 1.5}, kRadii, kTau, 1e-6));
}

TEST(ConcurrentEscape, JoinedPartsMoveAtOnceAndAShorterOneHoldsItsEnd) {
  const EscapePart a{{3}, {{{0, 0}}, {{0, 1}}, {{0, 2}}, {{1, 2}}}};
  const EscapePart b{{0, 5}, {{{9, 0}, {9, 5}}, {{8, 0}, {8, 5}}}};
  const EscapePart joint = join({a, b});
  EXPECT_EQ(joint.moving, (std::vector<int>{3, 0, 5}));
  ASSERT_EQ(joint.path.size(), 4U);
  for (std::size_t k = 0; k < 4; ++k) {
    ASSERT_EQ(joint.path[k].size(), 3U);
    EXPECT_EQ(joint.path[k][0], a.path[k][0]);
    EXPECT_EQ(joint.path[k][1], b.path[std::min<std::size_t>(k, 1)][0]);  // b moves on the first segment, then holds
    EXPECT_EQ(joint.path[k][2], b.path[std::min<std::size_t>(k, 1)][1]);
  }
}

}  // namespace
}  // namespace certnav
