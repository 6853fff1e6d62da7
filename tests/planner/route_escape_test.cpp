// A single robot's escape along its route (planner/route_escape.hpp): the grid's staircase straightened
// into a few valid straight motions to the goal, and no plan where the route passes a robot, no route
// exists, or a piece of it cannot be followed.
#include "certnav/planner/route_blockers.hpp"
#include "certnav/planner/route_escape.hpp"

#include <gtest/gtest.h>

namespace certnav {
namespace {

constexpr double kRadius = 0.2, kTau = 0.005;
const Box kWorkspace{{0, 0}, {20, 10}};

// A wall x ∈ [9.5, 10.5] from the floor to y = top: start and goal on either side, the way round its end.
ObstacleGeometry wall(double top = 8.0) {
  return ObstacleGeometry({Polygon{{{9.5, 0}, {10.5, 0}, {10.5, top}, {9.5, top}}, {}}}, {}, std::nullopt);
}

EscapeProblem problem_with(const ObstacleGeometry& g, std::vector<Vec2> positions, std::vector<Vec2> goals) {
  EscapeProblem p;
  p.geometry = &g;
  static const std::vector<Disc> kNoDiscs;
  p.field_discs = &kNoDiscs;
  p.positions = std::move(positions);
  p.goals = std::move(goals);
  p.radii.assign(p.positions.size(), kRadius);
  p.tau_m = kTau;
  p.workspace = kWorkspace;
  p.moving = {0};
  return p;
}

RouteObstacles others_of(const EscapeProblem& p) {
  RouteObstacles o;
  for (std::size_t j = 1; j < p.positions.size(); ++j) {
    o.centres.push_back(p.positions[j]);
    o.reach_m.push_back(2.0 * kRadius + 2.0 * kTau);
  }
  return o;
}

TEST(RouteEscape, StraightensTheRouteRoundTheWallIntoAFewValidMotionsToTheGoal) {
  const ObstacleGeometry g = wall();
  const EscapeProblem p = problem_with(g, {{8, 2}, {2, 8}}, {{12, 2}, {2, 8}});
  const RouteGrid grid(g, kWorkspace, kRadius + kTau, 0.1);
  const std::vector<Vec2> route = grid.route(p.positions[0], p.goals[0], others_of(p));
  ASSERT_GT(route.size(), 50U);  // a staircase of cells, round the wall's end at y = 8
  EXPECT_EQ(route.front(), p.positions[0]);
  EXPECT_EQ(route.back(), p.goals[0]);
  const EscapePlan plan = plan_route_escape(p, route);
  ASSERT_TRUE(plan.found) << plan.status;
  EXPECT_TRUE(plan.exact);
  EXPECT_LE(plan.path.size(), 8U);  // a few corners, not the cells
  EXPECT_EQ(plan.path.front().front(), p.positions[0]);
  EXPECT_EQ(plan.path.back().front(), p.goals[0]);
  double top = 0.0;
  for (std::size_t k = 0; k + 1 < plan.path.size(); ++k) {
    EXPECT_TRUE(escape_motion_valid(p, plan.path[k], plan.path[k + 1])) << "motion " << k;
    top = std::max(top, plan.path[k].front().y());
  }
  EXPECT_GT(top, 8.0);  // it went round the wall's end
}

TEST(RouteEscape, NoRouteWhereItWouldPassARobotAndNoPlanWithoutARoute) {
  const ObstacleGeometry g = wall(9.0);
  // robot 1 parked in the 1 m gap above the wall's end: every way passes it
  const EscapeProblem p = problem_with(g, {{8, 2}, {10, 9.5}}, {{12, 2}, {10, 9.5}});
  const RouteGrid grid(g, kWorkspace, kRadius + kTau, 0.1);
  EXPECT_TRUE(grid.route(p.positions[0], p.goals[0], others_of(p)).empty());
  const EscapePlan plan = plan_route_escape(p, {});
  EXPECT_FALSE(plan.found);
  EXPECT_NE(plan.status.find("no route"), std::string::npos);
}

TEST(RouteEscape, RefusesARouteItCannotFollowAndMoreThanOneRobot) {
  const ObstacleGeometry g = wall();
  EscapeProblem p = problem_with(g, {{8, 2}, {2, 8}}, {{12, 2}, {2, 8}});
  // straight through the wall: not a route the grid would give, and no straight motion follows it
  const EscapePlan through = plan_route_escape(p, {{8, 2}, {10, 2}, {12, 2}});
  EXPECT_FALSE(through.found);
  EXPECT_NE(through.status.find("no straight motion"), std::string::npos) << through.status;
  p.moving = {0, 1};
  EXPECT_FALSE(plan_route_escape(p, {{8, 2}, {12, 2}}).found);
}

}  // namespace
}  // namespace certnav
