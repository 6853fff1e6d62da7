// Escape planning: the subset order of Alg. 2 and the planner's continuous motion rule (the planners'
// contract is in planner_contract_test.cpp).
#include "certnav/planner/escape_planner.hpp"
#include "certnav/planner/subset_order.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <set>

namespace certnav {
namespace {

TEST(SubsetOrder, UnarrivedNearestToGoalFirstThenArrivedNearestToThem) {
  // Robot 2 is unarrived and nearest its goal, then robot 0; robots 1 and 3 have arrived, 3 is nearer
  // to an unarrived robot (scores 1, 4, then 5 + √2 for robot 3 and 5 + √50 for robot 1).
  const std::vector<Vec2> x{{0, 0}, {10, 0}, {5, 5}, {1, 1}};
  const std::vector<Vec2> g{{4, 0}, {10, 0}, {5, 6}, {1, 1}};
  const std::vector<bool> arrived{false, true, false, true};
  SubsetOrder singles(x, g, arrived, 1);
  std::vector<int> order;
  while (auto s = singles.next()) order.push_back(s->front());
  EXPECT_EQ(order, (std::vector<int>{2, 0}));  // an arrived robot alone cannot make progress
  SubsetOrder pairs(x, g, arrived, 2);
  std::vector<std::vector<int>> pair_order;
  while (auto s = pairs.next()) pair_order.push_back(*s);
  // Summed scores 5, 6.4, 10.4, 13.1, 16.1; {1, 3} (both arrived) is never produced.
  EXPECT_EQ(pair_order, (std::vector<std::vector<int>>{{0, 2}, {2, 3}, {0, 3}, {1, 2}, {0, 1}}));
}

TEST(SubsetOrder, EverySubsetWithAnUnarrivedRobotExactlyOnce) {
  std::vector<Vec2> x, g;
  for (int i = 0; i < 6; ++i) {
    x.emplace_back(i, 0);
    g.emplace_back(i, i < 2 ? 3.0 : 0.0);
  }
  const std::vector<bool> arrived{false, false, true, true, true, true};
  for (std::size_t k = 1; k <= 3; ++k) {
    SubsetOrder order(x, g, arrived, k);
    std::set<std::vector<int>> seen;
    while (auto s = order.next()) {
      EXPECT_TRUE(seen.insert(*s).second);
      EXPECT_TRUE(s->front() < 2) << "a subset of arrived robots only";
    }
    // C(6, k) − C(4, k): 2, 9, 16.
    const std::size_t expected[] = {0, 2, 9, 16};
    EXPECT_EQ(seen.size(), expected[k]) << "k = " << k;
  }
  SubsetOrder none(x, g, std::vector<bool>(6, true), 1);
  EXPECT_FALSE(none.next().has_value());
}

TEST(SubsetOrder, EnumeratesEveryCombinationOnceLazilyAndInNonDecreasingScore) {
  std::vector<Vec2> x, g;
  for (int i = 0; i < 9; ++i) {
    x.emplace_back(i, 0);
    g.emplace_back(i, 1.0 + i);
  }
  SubsetOrder triples(x, g, std::vector<bool>(9, false), 3);
  std::set<std::vector<int>> seen;
  double last = 0.0;
  while (auto s = triples.next()) {
    EXPECT_TRUE(seen.insert(*s).second);
    double score = 0.0;
    for (int i : *s) score += 1.0 + i;
    EXPECT_GE(score, last);
    last = score;
  }
  EXPECT_EQ(seen.size(), 84U);  // C(9, 3)
}

TEST(EscapeSchedule, EachLevelRetriesTheSingleRobotsThenOffersLargerSubsetsWithDoublingTime) {
  // Robots 0 and 1 unarrived (0 nearer its goal), 2 and 3 arrived (2 nearer robot 0).
  const std::vector<Vec2> x{{0, 0}, {5, 0}, {1, 0}, {9, 0}};
  const std::vector<Vec2> g{{1, 1}, {5, 3}, {1, 0}, {9, 0}};
  EscapeSchedule schedule(x, g, {false, false, true, true}, 1, 2.0, 3);
  std::vector<std::pair<std::vector<int>, double>> got;
  while (auto a = schedule.next()) got.emplace_back(a->robots, a->time_limit_s);
  using V = std::vector<int>;
  const std::vector<std::pair<V, double>> expected{
      {V{0}, 2.0},  {V{1}, 2.0},  // level 1: the unarrived robots alone
      {V{0}, 4.0},  {V{1}, 4.0},  {V{0, 1}, 4.0},       {V{0, 2}, 4.0},    {V{1, 2}, 4.0},  // level 2: singles, 3 pairs
      {V{0}, 8.0},  {V{1}, 8.0},  {V{0, 1, 2}, 8.0},    {V{0, 1, 3}, 8.0}, {V{0, 2, 3}, 8.0},
      {V{0}, 16.0}, {V{1}, 16.0}, {V{0, 1, 2, 3}, 16.0}};  // level 4: every robot, reached
  EXPECT_EQ(got, expected);
}

TEST(EscapePlanner, TheMotionValidatorIsContinuousNotSampled) {
  // A 1 cm thin wall between two valid states: any sampling coarser than 1 cm would miss it.
  const ObstacleGeometry g({Polygon{{{4.995, -3}, {5.005, -3}, {5.005, 3}, {4.995, 3}}, {}}}, {}, std::nullopt);
  EscapeProblem p;
  p.geometry = &g;
  p.moving = {0};
  p.positions = {{1, 0}};
  p.goals = {{9, 0}};
  p.radii = {0.3};
  p.tau_m = 0.05;
  p.workspace = {{0, -5}, {10, 5}};
  EXPECT_TRUE(escape_state_valid(p, {{1, 0}}));
  EXPECT_TRUE(escape_state_valid(p, {{9, 0}}));
  EXPECT_FALSE(escape_motion_valid(p, {{1, 0}}, {{9, 0}}));
  EXPECT_TRUE(escape_motion_valid(p, {{1, 4}}, {{9, 4}}));
}

TEST(EscapePlanner, ApproximatePlansAreJudgedByTheRouteDistanceWhenOneIsGiven) {
  // A wall across the whole workspace: no exact plan. As the crow flies, progress is towards the wall
  // (x grows); a route distance that grows with x (say the way round went west) makes progress west.
  seed_planner(1);
  const ObstacleGeometry g({Polygon{{{4.5, -5}, {5.5, -5}, {5.5, 5}, {4.5, 5}}, {}}}, {}, std::nullopt);
  EscapeProblem p;
  p.geometry = &g;
  p.moving = {0};
  p.positions = {{2, 0}};
  p.goals = {{9, 0}};
  p.radii = {0.3};
  p.tau_m = 0.05;
  p.workspace = {{0, -5}, {10, 5}};
  const EscapePlannerOptions options{PlannerAlgorithm::kEst, 0.2, 2e4, 3.0};
  const EscapePlan euclidean = plan_escape(p, options);
  ASSERT_TRUE(euclidean.found) << euclidean.status;
  EXPECT_FALSE(euclidean.exact);
  EXPECT_GT(euclidean.path.back()[0].x(), 2.05);
  p.route_distance = [](std::size_t, const Vec2& q) { return 100.0 + q.x(); };
  const EscapePlan by_route = plan_escape(p, options);
  ASSERT_TRUE(by_route.found) << by_route.status;
  EXPECT_LT(by_route.path.back()[0].x(), 1.95);
  // A route distance unknown (infinite) at the start leaves the Euclidean judgement.
  p.route_distance = [](std::size_t, const Vec2&) { return std::numeric_limits<double>::infinity(); };
  const EscapePlan unknown = plan_escape(p, options);
  ASSERT_TRUE(unknown.found) << unknown.status;
  EXPECT_GT(unknown.path.back()[0].x(), 2.05);
}

}  // namespace
}  // namespace certnav
