// The makespan bound's route lengths (planner/route_bound.hpp): below every way a robot can take, close
// to the shortest one, and the bound itself.
#include "certnav/planner/route_bound.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace certnav {
namespace {

const Box kWorkspace{{0, 0}, {20, 10}};

std::vector<RobotSpec> robots(const std::vector<std::pair<Vec2, Vec2>>& ways, double radius_m = 0.2) {
  std::vector<RobotSpec> out;
  for (const auto& [start, goal] : ways)
    out.push_back({.radius_m = radius_m, .start = start, .goal = goal, .label = ""});
  return out;
}

TEST(RouteBound, TheRouteLengthIsBelowTheShortestWayAndCloseToIt) {
  const ObstacleGeometry open({}, {}, std::nullopt);
  // In the open: the straight line, of 12.37 m; the bound is below it, by at most the octile excess.
  const Vec2 s{2, 2}, g{14, 5};
  const double straight = (g - s).norm();
  const std::vector<double> open_bound = route_length_bounds(open, kWorkspace, robots({{s, g}}), 0.1);
  EXPECT_LE(open_bound[0], straight);
  EXPECT_GE(open_bound[0], straight * std::cos(std::numbers::pi / 8.0) - 0.2);
  // A wall x ∈ [9, 11] from y = 0 to y = 8 between them: the shortest way for a robot of 0.2 m goes over
  // its top corners (9, 8.2) and (11, 8.2), 20.7 m from (2, 2) to (18, 2); the bound is below it and far
  // above the straight 16 m.
  const ObstacleGeometry wall({Polygon{{{9, 0}, {11, 0}, {11, 8}, {9, 8}}, {}}}, {}, std::nullopt);
  const Vec2 a{2, 2}, b{18, 2}, c1{9, 8.2}, c2{11, 8.2};
  const double around = (c1 - a).norm() + (c2 - c1).norm() + (b - c2).norm();
  const std::vector<double> bound = route_length_bounds(wall, kWorkspace, robots({{a, b}, {a, {2, 4}}}), 0.1);
  EXPECT_LE(bound[0], around);
  EXPECT_GT(bound[0], 17.5);
  EXPECT_LE(bound[1], 2.0);  // (a second robot, its own way)
  // No way through: a wall across the whole height.
  const ObstacleGeometry closed({Polygon{{{9, 0}, {11, 0}, {11, 10}, {9, 10}}, {}}}, {}, std::nullopt);
  EXPECT_TRUE(std::isinf(route_length_bounds(closed, kWorkspace, robots({{a, b}}), 0.1)[0]));
}

TEST(RouteBound, TheMakespanBoundIsTheSlowestRobotsAndUnknownForOneThatNeverMoved) {
  EXPECT_DOUBLE_EQ(makespan_bound({10.0, 3.0}, {0.5, 0.1}, 0.0), 30.0);
  // Arriving is coming within the goal tolerance: 3 m less 0.05 m at 0.1 m/s.
  EXPECT_DOUBLE_EQ(makespan_bound({10.0, 3.0}, {0.5, 0.1}, 0.05), 29.5);
  EXPECT_TRUE(std::isnan(makespan_bound({10.0, 3.0}, {0.5, 0.0}, 0.05)));
  EXPECT_TRUE(std::isnan(makespan_bound({10.0, INFINITY}, {0.5, 0.5}, 0.05)));
  // A robot within the tolerance of its goal from the start need not move: it counts 0.
  EXPECT_DOUBLE_EQ(makespan_bound({10.0, 0.03}, {0.5, 0.0}, 0.05), 19.9);
}

}  // namespace
}  // namespace certnav
