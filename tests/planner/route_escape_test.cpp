// A single robot's escape along its route (planner/route_escape.hpp): the grid's staircase straightened
// into a few valid straight motions to the goal, and no plan where the route passes a robot, no route
// exists, or a piece of it cannot be followed.
#include "certnav/planner/route_escape.hpp"
#include "certnav/planner/route_blockers.hpp"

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

// A 1 m corridor (y ∈ [4.5, 5.5]) from x = 4 to x = 16 between two walls, with a 1 m bay below it at
// x ∈ [12, 13] (y down to 3.5): robot 1 parked mid-corridor at (10, 5), robot 0 has to pass from the west.
ObstacleGeometry corridor_with_bay() {
  return ObstacleGeometry(
      {Polygon{{{4, 0}, {12, 0}, {12, 4.5}, {4, 4.5}}, {}}, Polygon{{{13, 0}, {16, 0}, {16, 4.5}, {13, 4.5}}, {}},
       Polygon{{{12, 0}, {13, 0}, {13, 3.5}, {12, 3.5}}, {}}, Polygon{{{4, 5.5}, {16, 5.5}, {16, 10}, {4, 10}}, {}}},
      {}, std::nullopt);
}

TEST(MakeWay, TheRobotInTheCorridorStepsIntoTheBayLetsThePasserByAndComesBack) {
  const ObstacleGeometry g = corridor_with_bay();
  EscapeProblem p = problem_with(g, {{2, 5}, {10, 5}}, {{18, 5}, {10, 5}});
  p.moving = {0, 1};
  const RouteGrid grid(g, kWorkspace, kRadius + kTau, 0.1);
  RouteObstacles none;
  // robot 0's route passes robot 1 alone; its way with robot 1 left out runs along the corridor
  RouteObstacles robot1 = others_of(p);
  EXPECT_EQ(grid.blockers(p.positions[0], p.goals[0], robot1), std::vector<int>{0});
  MakeWayRoutes routes;
  routes.passer = grid.route(p.positions[0], p.goals[0], none);
  ASSERT_FALSE(routes.passer.empty());
  RouteObstacles robot0;
  robot0.centres = {p.positions[0]};
  robot0.reach_m = {2.0 * kRadius + 2.0 * kTau};
  const auto spot = grid.aside(p.positions[1], routes.passer, 2.0 * kRadius + 2.0 * kTau + 0.1, robot0, 10.0);
  ASSERT_TRUE(spot.has_value());
  EXPECT_LT(spot->y(), 4.5);  // in the bay
  routes.asides = {grid.route(p.positions[1], *spot, robot0)};
  const EscapePlan plan = plan_make_way(p, routes);
  ASSERT_TRUE(plan.found) << plan.status;
  EXPECT_EQ(plan.path.front(), (std::vector<Vec2>{p.positions[0], p.positions[1]}));
  EXPECT_EQ(plan.path.back(), (std::vector<Vec2>{p.goals[0], p.positions[1]}));  // passed, and robot 1 back
  for (std::size_t k = 0; k + 1 < plan.path.size(); ++k) {
    EXPECT_TRUE(escape_motion_valid(p, plan.path[k], plan.path[k + 1])) << "motion " << k;
    // one robot at a time
    EXPECT_TRUE(plan.path[k][0] == plan.path[k + 1][0] || plan.path[k][1] == plan.path[k + 1][1]) << "motion " << k;
  }
  // no bay: nowhere to step aside within reach of the route
  const ObstacleGeometry closed(
      {Polygon{{{4, 0}, {16, 0}, {16, 4.5}, {4, 4.5}}, {}}, Polygon{{{4, 5.5}, {16, 5.5}, {16, 10}, {4, 10}}, {}}}, {},
      std::nullopt);
  const RouteGrid closed_grid(closed, kWorkspace, kRadius + kTau, 0.1);
  const auto passer = closed_grid.route(p.positions[0], p.goals[0], none);
  EXPECT_FALSE(closed_grid.aside(p.positions[1], passer, 2.0 * kRadius + 2.0 * kTau + 0.1, robot0, 4.0).has_value());
  EXPECT_FALSE(plan_make_way(p, {passer, {{}}}).found);
}

TEST(MakeWay, TwoRobotsInTheCorridorStepIntoTheBayInTurnTheFarOneFirstAndDeeper) {
  const ObstacleGeometry g = corridor_with_bay();
  EscapeProblem p = problem_with(g, {{2, 5}, {8, 5}, {10, 5}}, {{18, 5}, {8, 5}, {10, 5}});
  p.moving = {0, 2, 1};  // robot 2, nearer the bay, steps aside first, then robot 1
  const RouteGrid grid(g, kWorkspace, kRadius + kTau, 0.1);
  const auto reach_of = [](const std::vector<Vec2>& centres) {
    RouteObstacles o;
    o.centres = centres;
    o.reach_m.assign(centres.size(), 2.0 * kRadius + 2.0 * kTau);
    return o;
  };
  MakeWayRoutes routes;
  routes.passer = grid.route(p.positions[0], p.goals[0], RouteObstacles{});
  ASSERT_FALSE(routes.passer.empty());
  const double clearance = 2.0 * kRadius + 2.0 * kTau + 0.1;
  const double room = 2.0 * kRadius + 2.0 * kTau + 0.1;  // for robot 1, which steps aside after it
  // robot 2 with robots 0 and 1 where they stand: deep in the bay, leaving room for robot 1
  const RouteObstacles around2 = reach_of({p.positions[0], p.positions[1]});
  const auto deep = grid.aside(p.positions[2], routes.passer, clearance + room, around2, 10.0);
  ASSERT_TRUE(deep.has_value());
  EXPECT_LT(deep->y(), 4.0);
  routes.asides.push_back(grid.route(p.positions[2], *deep, around2));
  // robot 1 with robot 2 in the bay: the bay's mouth
  const RouteObstacles around1 = reach_of({p.positions[0], *deep});
  const auto mouth = grid.aside(p.positions[1], routes.passer, clearance, around1, 10.0);
  ASSERT_TRUE(mouth.has_value());
  EXPECT_LT(mouth->y(), 4.5);
  routes.asides.push_back(grid.route(p.positions[1], *mouth, around1));
  const EscapePlan plan = plan_make_way(p, routes);
  ASSERT_TRUE(plan.found) << plan.status;
  EXPECT_EQ(plan.status, "make-way");
  EXPECT_EQ(plan.path.front(), (std::vector<Vec2>{p.positions[0], p.positions[2], p.positions[1]}));
  EXPECT_EQ(plan.path.back(), (std::vector<Vec2>{p.goals[0], p.positions[2], p.positions[1]}));  // passed, both back
  std::size_t moved_last = 3;  // which robot the previous motion moved: robot 2's legs first, then 1, 0, 1, 2
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k + 1 < plan.path.size(); ++k) {
    EXPECT_TRUE(escape_motion_valid(p, plan.path[k], plan.path[k + 1])) << "motion " << k;
    std::size_t moving = 0, which = 3;
    for (std::size_t m = 0; m < 3; ++m) {
      if (plan.path[k][m] != plan.path[k + 1][m]) {
        ++moving;
        which = m;
      }
    }
    EXPECT_EQ(moving, 1U) << "motion " << k;  // one robot at a time
    if (which != moved_last) order.push_back(which);
    moved_last = which;
  }
  EXPECT_EQ(order, (std::vector<std::size_t>{1, 2, 0, 2, 1}));  // (indices into p.moving)
  // without the way aside of the second robot, no plan
  routes.asides.pop_back();
  EXPECT_FALSE(plan_make_way(p, routes).found);
}

// A closed 1 m corridor (y ∈ [4.5, 5.5], x ∈ [4, 16]), its walls also as the field's discs (radius 5 cm
// along both faces), so that a robot standing against a wall is within the barriers' reach.
std::vector<Disc> corridor_wall_discs() {
  std::vector<Disc> discs;
  for (double x = 4.0; x <= 16.0 + 1e-9; x += 0.05) {
    discs.push_back({{x, 4.45}, 0.05});
    discs.push_back({{x, 5.55}, 0.05});
  }
  return discs;
}

TEST(MakeWay, ARobotAgainstOneWallOfALaneCrossesToTheOtherAndComesBackOnlyAsFarAsTheBarriersAllow) {
  const ObstacleGeometry g(
      {Polygon{{{4, 0}, {16, 0}, {16, 4.5}, {4, 4.5}}, {}}, Polygon{{{4, 5.5}, {16, 5.5}, {16, 10}, {4, 10}}, {}}}, {},
      std::nullopt);
  const std::vector<Disc> discs = corridor_wall_discs();
  // robot 1 stands against the lower wall (its edge 3 cm from it), in the way of robot 0's route below
  EscapeProblem p = problem_with(g, {{2, 5}, {10, 4.73}}, {{18, 5}, {10, 4.73}});
  p.field_discs = &discs;
  p.moving = {0, 1};
  const RouteGrid grid(g, kWorkspace, kRadius + kTau, 0.1);
  // it steps to the upper wall; robot 0 passes below it (no room kept beyond the clearance)
  const Vec2 spot{10, 5.27};
  RouteObstacles parked;
  parked.centres = {spot};
  parked.reach_m = {2.0 * kRadius + 2.0 * kTau};
  parked.spare_m = 0.0;
  MakeWayRoutes routes;
  routes.passer = grid.route(p.positions[0], p.goals[0], parked);
  ASSERT_FALSE(routes.passer.empty());
  routes.asides = {{p.positions[1], spot}};
  const EscapePlan plan = plan_make_way(p, routes);
  // back against the lower wall, or left at the upper one, robot 1 is within a barrier's reach: the plan
  // brings it back only to the first point of its way where no barrier acts on it
  ASSERT_TRUE(plan.found) << plan.status;
  EXPECT_EQ(plan.status, "make-way (the robots in the way come back short of the barriers)");
  const Vec2 end = plan.path.back()[1];
  EXPECT_EQ(plan.path.back()[0], p.goals[0]);
  EXPECT_DOUBLE_EQ(end.x(), 10.0);
  EXPECT_GT(end.y(), 4.73);
  EXPECT_LT(end.y(), 4.73 + 0.1);  // (the first clear point on the way back from below: 4.77)
  for (std::size_t k = 0; k + 1 < plan.path.size(); ++k) {
    EXPECT_TRUE(escape_motion_valid(p, plan.path[k], plan.path[k + 1])) << "motion " << k;
  }
  // with no barriers at the walls, it comes back all the way
  p.field_discs = problem_with(g, {}, {}).field_discs;
  const EscapePlan back = plan_make_way(p, routes);
  ASSERT_TRUE(back.found) << back.status;
  EXPECT_EQ(back.status, "make-way");
  EXPECT_EQ(back.path.back()[1], p.positions[1]);
}

}  // namespace
}  // namespace certnav
