// Routes on the grid (planner/route_blockers.hpp): which arrived robots block a stuck robot's way, the
// route distance that judges approximate escapes, and how the subset order uses the blockers.
#include "certnav/planner/route_blockers.hpp"
#include "certnav/planner/subset_order.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace certnav {
namespace {

constexpr double kRadius = 0.2, kTau = 0.005;

// Two halls, x < 5 and x > 15, joined by a corridor of `width` centred on y = 5.
ObstacleGeometry halls(double width) {
  const double lo = 5.0 - width / 2.0, hi = 5.0 + width / 2.0;
  return ObstacleGeometry(
      {Polygon{{{5, 0}, {15, 0}, {15, lo}, {5, lo}}, {}}, Polygon{{{5, hi}, {15, hi}, {15, 10}, {5, 10}}, {}}}, {},
      std::nullopt);
}

RouteObstacles robots_at(const std::vector<Vec2>& centres) {
  RouteObstacles o;
  for (const Vec2& c : centres) {
    o.centres.push_back(c);
    o.reach_m.push_back(2.0 * kRadius + 2.0 * kTau);
  }
  return o;
}

const Box kWorkspace{{0, 0}, {20, 10}};

TEST(RouteGrid, ARobotParkedInACorridorBlocksOnesInTheHallsDoNot) {
  const ObstacleGeometry g = halls(1.0);
  const RouteGrid grid(g, kWorkspace, kRadius + kTau, 0.1);
  // Robot 0 parks mid-corridor; robot 1 stands in the west hall off the way; robot 2 stands on the
  // straight line to the goal in the east hall, where the route can go around it.
  const auto others = robots_at({{10, 5}, {2, 8}, {17, 5}});
  EXPECT_EQ(grid.blockers({2, 5}, {18, 5}, others), std::vector<int>{0});
  // Moved into the west hall, robot 0 blocks no one.
  EXPECT_TRUE(grid.blockers({2, 5}, {18, 5}, robots_at({{2, 1}, {2, 8}, {17, 5}})).empty());
}

TEST(RouteGrid, BlockersComeInTheOrderTheRoutePassesThem) {
  const ObstacleGeometry g = halls(1.0);
  const RouteGrid grid(g, kWorkspace, kRadius + kTau, 0.1);
  EXPECT_EQ(grid.blockers({2, 5}, {18, 5}, robots_at({{12, 5}, {8, 5}})), (std::vector<int>{1, 0}));
  EXPECT_EQ(grid.blockers({18, 5}, {2, 5}, robots_at({{12, 5}, {8, 5}})), (std::vector<int>{0, 1}));
}

double length(const std::vector<Vec2>& way) {
  double l = 0.0;
  for (std::size_t k = 1; k < way.size(); ++k) l += (way[k] - way[k - 1]).norm();
  return l;
}

TEST(RouteGrid, AStarFindsAsCheapARouteAsDijkstraAndTestsFewerCells) {
  const ObstacleGeometry g = halls(1.0);
  const RouteGrid dijkstra(g, kWorkspace, kRadius + kTau, 0.1, RouteSearch::kDijkstra);
  const RouteGrid guided(g, kWorkspace, kRadius + kTau, 0.1, RouteSearch::kAStar);
  // Through the corridor, round a robot standing in the east hall.
  const auto others = robots_at({{17, 5}});
  const std::vector<Vec2> a = dijkstra.route({2, 5}, {18, 5}, others), b = guided.route({2, 5}, {18, 5}, others);
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  // Equally cheap staircases of cell centres; only the pieces from the start and to the goal, off the
  // centres, may differ (by less than a cell's diagonal each).
  EXPECT_NEAR(length(a), length(b), 2.0 * std::sqrt(2.0) * 0.1);
  // Dijkstra settles every cell nearer than the goal (most of both halls); A* about the corridor's band.
  EXPECT_LT(guided.cells_tested(), dijkstra.cells_tested() / 2);
  // The same robot in the corridor's way for both.
  EXPECT_EQ(guided.blockers({2, 5}, {18, 5}, robots_at({{10, 5}, {2, 8}})), std::vector<int>{0});
  EXPECT_TRUE(guided.blockers({2, 5}, {18, 5}, robots_at({{2, 1}, {2, 8}})).empty());
}

TEST(RouteGrid, AGapNarrowerThanACellBesideARobotCountsAsBlocked) {
  // A 1.3 m corridor, the robot parked 0.1 m off its centre line: robot centres fit below it in a band
  // 3.5 cm wide (y ∈ [4.555, 4.59]) once one cell of room is asked for.
  const ObstacleGeometry g = halls(1.3);
  const RouteGrid grid(g, kWorkspace, kRadius + kTau, 0.1);
  EXPECT_EQ(grid.blockers({2, 5}, {18, 5}, robots_at({{10, 5.1}})), std::vector<int>{0});
  // Parked 0.2 m further off the centre (0.15 m from the wall), the band below is 0.235 m wide: passable.
  EXPECT_TRUE(grid.blockers({2, 5}, {18, 5}, robots_at({{10, 5.3}})).empty());
}

TEST(RouteGrid, NoRouteMeansNoBlockers) {
  // The corridor is narrower than a robot: nobody blocks a way that does not exist.
  const ObstacleGeometry g = halls(0.3);
  const RouteGrid grid(g, kWorkspace, kRadius + kTau, 0.1);
  EXPECT_TRUE(grid.blockers({2, 5}, {18, 5}, robots_at({{10, 5}})).empty());
}

TEST(RouteDistance, GoesAroundTheWallAndIsInfiniteWhereNoRouteExists) {
  // A wall x ∈ [4.5, 5.5] from the floor to y = 8 between start (2, 2) and goal (8, 2): as the crow
  // flies 6 m, around the wall's end about 2·√(3² + 6.5²) ≈ 14.3 m (the grid's 8 directions add a little).
  const ObstacleGeometry g({Polygon{{{4.5, 0}, {5.5, 0}, {5.5, 8}, {4.5, 8}}, {}}}, {}, std::nullopt);
  const RouteGrid grid(g, {{0, 0}, {10, 10}}, kRadius + kTau, 0.1);
  const RouteDistance d = grid.distance_field({8, 2}, {});
  EXPECT_LT(d.at({8, 2}), 0.1);
  EXPECT_GT(d.at({2, 2}), 14.0);
  EXPECT_LT(d.at({2, 2}), 16.5);
  // Sealed off (the wall up to the ceiling): no route, infinite.
  const ObstacleGeometry sealed({Polygon{{{4.5, 0}, {5.5, 0}, {5.5, 10}, {4.5, 10}}, {}}}, {}, std::nullopt);
  const RouteGrid closed(sealed, {{0, 0}, {10, 10}}, kRadius + kTau, 0.1);
  EXPECT_TRUE(std::isinf(closed.distance_field({8, 2}, {}).at({2, 2})));
}

TEST(RouteDistance, PassingARobotCostsMoreThanAnyWayAround) {
  const ObstacleGeometry g = halls(1.0);
  const RouteGrid grid(g, kWorkspace, kRadius + kTau, 0.1);
  const RouteDistance free_way = grid.distance_field({18, 5}, {});
  const RouteDistance blocked = grid.distance_field({18, 5}, robots_at({{10, 5}}));
  EXPECT_NEAR(free_way.at({2, 5}), 16.0, 0.5);
  EXPECT_GT(blocked.at({2, 5}), 4.0 * (20 + 10));  // the toll
  // Past the robot the toll is behind: a robot that got there is nearer by the whole toll.
  EXPECT_LT(blocked.at({12, 5}), 7.0);
}

TEST(SubsetOrder, BlockersRankBeforeNearerArrivedRobots) {
  // Robot 0 unarrived; arrived robot 1 is nearest to it, arrived robot 2 is its blocker.
  const std::vector<Vec2> x{{0, 0}, {1, 0}, {8, 0}, {20, 0}};
  const std::vector<Vec2> g{{10, 0}, {1, 0}, {8, 0}, {20, 0}};
  const std::vector<bool> arrived{false, true, true, true};
  SubsetOrder plain(x, g, arrived, 2);
  EXPECT_EQ(*plain.next(), (std::vector<int>{0, 1}));
  SubsetOrder with_blockers(x, g, arrived, 2, {2});
  EXPECT_EQ(*with_blockers.next(), (std::vector<int>{0, 2}));
  EXPECT_EQ(*with_blockers.next(), (std::vector<int>{0, 1}));
  EXPECT_EQ(*with_blockers.next(), (std::vector<int>{0, 3}));
  EXPECT_FALSE(with_blockers.next());
}

TEST(EscapeSchedule, AsksForTheBlockersOnceWhenSubsetsOfTwoBegin) {
  const std::vector<Vec2> x{{0, 0}, {1, 0}, {8, 0}};
  const std::vector<Vec2> g{{10, 0}, {1, 0}, {8, 0}};
  int asked = 0;
  EscapeSchedule schedule(x, g, {false, true, true}, 1, 2.0, 8, [&] {
    ++asked;
    return std::vector<int>{2};
  });
  const auto first = schedule.next();  // robot 0 alone at 2 s: no blockers needed yet
  ASSERT_TRUE(first);
  EXPECT_EQ(first->robots, std::vector<int>{0});
  EXPECT_EQ(asked, 0);
  EXPECT_EQ(schedule.next()->robots, std::vector<int>{0});  // alone again at 4 s
  EXPECT_EQ(asked, 0);
  EXPECT_EQ(schedule.next()->robots, (std::vector<int>{0, 2}));  // the blocker first
  EXPECT_EQ(schedule.next()->robots, (std::vector<int>{0, 1}));
  while (schedule.next()) {
  }
  EXPECT_EQ(asked, 1);
}

}  // namespace
}  // namespace certnav
