// Concurrent escapes (planner/concurrent_escape.hpp): which escapes are apart, and the joint path of
// several of them.
#include "certnav/planner/concurrent_escape.hpp"
#include "certnav/lib/obstacle_geometry.hpp"

#include <gtest/gtest.h>

namespace certnav {
namespace {

constexpr double kTau = 0.01;
const std::vector<double> kRadii{0.2, 0.2, 0.3};

// parts_keep_apart on the parts' own joint path.
bool keep_apart(const std::vector<EscapePart>& parts, const std::vector<double>& radii, double tau_m, double slack_m) {
  return parts_keep_apart(parts, join(parts), radii, tau_m, slack_m);
}

TEST(ConcurrentEscape, EscapesFarApartOrPassingAtOtherTimesKeepApartAndOnesThatMeetDoNot) {
  // west: robot 0 up 3 m, then 1 m east (on the joint clock, metres of the longest displacement: 0, 3, 4)
  const EscapePart west{{0}, {{{0, 0}}, {{0, 3}}, {{1, 3}}}};
  EXPECT_TRUE(keep_apart({west, {{1}, {{{5, 0}}, {{5, 3}}}}}, kRadii, kTau, 1e-6));
  // Robot 1 crossing west's way at the same time: both at (0, 1.5) at clock 1.5.
  EXPECT_FALSE(keep_apart({west, {{1}, {{{-1.5, 1.5}}, {{1.5, 1.5}}}}}, kRadii, kTau, 1e-6));
  // The same crossing line from 10 m back: robot 1 passes x = 0 at clock 10, when robot 0 holds (1, 3),
  // 1.5 m off its line: the same place, another time.
  EXPECT_TRUE(keep_apart({west, {{1}, {{{-10, 1.5}}, {{2, 1.5}}}}}, kRadii, kTau, 1e-6));
  // Following 0.5 m behind in a corridor, at the same pace (and resting 0.1 m on, where the joint path
  // splits the leader's segment too): 0.5 m apart throughout, more than 0.2 + 0.2 + 2τ = 0.42 m.
  const EscapePart up{{0}, {{{0, 0}}, {{0, 3}}}};
  EXPECT_TRUE(keep_apart({up, {{1}, {{{0, -0.5}}, {{0, -0.4}}, {{0, 2.5}}}}}, kRadii, kTau, 1e-6));
  // Robot 2 (0.3 m) 0.5 m behind is too close (0.52 m), and so is a follower that catches up.
  EXPECT_FALSE(keep_apart({up, {{2}, {{{0, -0.5}}, {{0, 2.5}}}}}, kRadii, kTau, 1e-6));
  EXPECT_FALSE(keep_apart({up, {{1}, {{{0, -0.5}}, {{0, 2.9}}}}}, kRadii, kTau, 1e-6));
  // At exactly the clearance, not with the slack; robots of one part are that part's own affair.
  EXPECT_FALSE(keep_apart({up, {{1}, {{{0.42, 0}}, {{0.42, 3}}}}}, kRadii, kTau, 1e-6));
  EXPECT_TRUE(keep_apart({up, {{1}, {{{0.421, 0}}, {{0.421, 3}}}}}, kRadii, kTau, 1e-6));
  EXPECT_TRUE(keep_apart({{{0, 1}, {{{0, 0}, {0.1, 0}}, {{0, 1}, {0.1, 1}}}}}, kRadii, kTau, 1e-6));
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
    for (std::size_t m = 0; m < 3; ++m)
      EXPECT_NEAR((joint.path[k][m] - expected[k][m]).norm(), 0.0, 1e-12) << k << " " << m;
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

TEST(ConcurrentEscape, APartThatWouldMeetAnotherAtOnceStartsWhenTheOtherHasPassedAndHoldsItsStartTillThen) {
  // Both through the door at (0, 0) at clock 3: robot 0 from the west, on to (0, 3); robot 1 from the
  // south, on to (3, 0).
  const EscapePart first{{0}, {{{-3, 0}}, {{0, 0}}, {{0, 3}}}};  // waypoints at clock 0, 3, 6
  const EscapePart second{{1}, {{{0, -3}}, {{0, 0}}, {{3, 0}}}};
  EXPECT_FALSE(keep_apart({first, second}, kRadii, kTau, 1e-6));
  const std::optional<EscapePart> placed = start_apart({first}, second, kRadii, kTau, 1e-6);
  ASSERT_TRUE(placed.has_value());
  // Not at once; from clock 3, when robot 0 is in the door, robot 1 comes up 3 m behind it.
  EXPECT_EQ(placed->start, 3.0);
  EXPECT_TRUE(keep_apart({first, *placed}, kRadii, kTau, 1e-6));
  const EscapePart joint = join({first, *placed});  // clock 0, 3, 6, 9
  ASSERT_EQ(joint.path.size(), 4U);
  EXPECT_EQ(joint.path[0][1], Vec2(0, -3));  // holding its start till clock 3
  EXPECT_EQ(joint.path[1][1], Vec2(0, -3));
  EXPECT_EQ(joint.path[1][0], Vec2(0, 0));
  EXPECT_EQ(joint.path[2][1], Vec2(0, 0));
  EXPECT_EQ(joint.path[3][0], Vec2(0, 3));  // robot 0 holding its end while robot 1 goes on
  EXPECT_EQ(joint.path[3][1], Vec2(3, 0));
  EXPECT_NEAR(duration(joint.path), 3.0 + duration(second.path), 1e-12);
  // A part apart from the first starts at once; one that ends where the first ends meets it however late
  // it starts.
  const EscapePart far{{1}, {{{9, 0}}, {{9, 3}}}};
  EXPECT_EQ(start_apart({first}, far, kRadii, kTau, 1e-6)->start, 0.0);
  const EscapePart to_its_end{{1}, {{{5, 3}}, {{0.3, 3}}}};
  EXPECT_FALSE(start_apart({first}, to_its_end, kRadii, kTau, 1e-6).has_value());
}

TEST(ConcurrentEscape, AJointEndTheFieldCannotTakeOverIsRefusedThoughEachPartAloneWouldDo) {
  // Two robots from far apart to goals 0.45 m apart (sensing reach √(0.4² + σ + s̲) = 0.47 m): each part's end, the
  // other robot still at its start, is clear of every barrier; together, their ends are inside each other's sensing
  // range.
  const ObstacleGeometry open({}, {}, std::nullopt);
  static const std::vector<Disc> kNoDiscs;
  EscapeProblem p;
  p.geometry = &open;
  p.field_discs = &kNoDiscs;
  p.positions = {{1, 1}, {1, 9}};
  p.goals = {{10, 5}, {10, 5.45}};
  p.radii = {0.2, 0.2};
  p.tau_m = kTau;
  p.workspace = {{0, 0}, {20, 10}};
  const EscapePart a{{0}, {{{1, 1}}, {{10, 5}}}}, b{{1}, {{{1, 9}}, {{10, 5.45}}}};
  for (const EscapePart* part : {&a, &b}) {
    EscapeProblem alone = p;
    alone.moving = part->moving;
    EXPECT_TRUE(joint_end_accepted(alone, *part));
  }
  const EscapePart joint = join({a, b});
  p.moving = joint.moving;
  EXPECT_FALSE(joint_end_accepted(p, joint));
  // With the second goal 5 m off, the joint end is accepted.
  p.goals[1] = {10, 0.5};
  const EscapePart far = join({a, {{1}, {{{1, 9}}, {{10, 0.5}}}}});
  EXPECT_TRUE(joint_end_accepted(p, far));
}

}  // namespace
}  // namespace certnav
