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

double duration(const std::vector<std::vector<Vec2>>& path) {  // TimedPath's, at v = 15/8 m/s
  double t = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    double longest = 0.0;
    for (std::size_t m = 0; m < path[k].size(); ++m) longest = std::max(longest, (path[k][m] - path[k - 1][m]).norm());
    t += longest;
  }
  return t;
}

TEST(ConcurrentEscape, JoinedPartsKeepTheirOwnTimingAndAShorterOneHoldsItsEnd) {
  // a: 1 m, 1 m, 1 m (waypoints at clock 0, 1, 2, 3); b: two robots, one 2 m segment (longest 2 m,
  // robot 5 moves 1 m), so b is split at clock 1 (halfway) and ends at 2.
  const EscapePart a{{3}, {{{0, 0}}, {{0, 1}}, {{0, 2}}, {{1, 2}}}};
  const EscapePart b{{0, 5}, {{{9, 0}, {9, 5}}, {{7, 0}, {8, 5}}}};
  const EscapePart joint = join({a, b});
  EXPECT_EQ(joint.moving, (std::vector<int>{3, 0, 5}));
  const std::vector<std::vector<Vec2>> expected{
      {{0, 0}, {9, 0}, {9, 5}}, {{0, 1}, {8, 0}, {8.5, 5}}, {{0, 2}, {7, 0}, {8, 5}}, {{1, 2}, {7, 0}, {8, 5}}};
  ASSERT_EQ(joint.path.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    ASSERT_EQ(joint.path[k].size(), 3U);
    for (std::size_t m = 0; m < 3; ++m) EXPECT_NEAR((joint.path[k][m] - expected[k][m]).norm(), 0.0, 1e-12) << k << " " << m;
  }
  // As long as the longest part, not the sum of the segments' maxima; the ends are the parts' own points.
  EXPECT_NEAR(duration(joint.path), std::max(duration(a.path), duration(b.path)), 1e-12);
  EXPECT_EQ(joint.path.back()[1], b.path.back()[0]);
  EXPECT_EQ(joint.path.front()[0], a.path.front()[0]);
}

TEST(ConcurrentEscape, WaypointsAtTheSameTimeAreOneJointWaypoint) {
  const EscapePart a{{0}, {{{0, 0}}, {{1, 0}}, {{2, 0}}}};
  const EscapePart b{{1}, {{{5, 0}}, {{5, 1}}, {{5, 2}}}};
  const EscapePart joint = join({a, b});
  ASSERT_EQ(joint.path.size(), 3U);
  EXPECT_EQ(joint.path[1][0], Vec2(1, 0));
  EXPECT_EQ(joint.path[1][1], Vec2(5, 1));
}

}  // namespace
}  // namespace certnav
