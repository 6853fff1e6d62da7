// Escape planning: the subset order of Alg. 2 and EST paths that the exact certifier accepts.
#include "certnav/certificates/tube_certificate.hpp"
#include "certnav/planner/escape_planner.hpp"
#include "certnav/planner/subset_order.hpp"

#include <gtest/gtest.h>

#include <set>

namespace certnav {
namespace {

TEST(SubsetOrder, UnarrivedNearestToGoalFirstThenArrivedNearestToThem) {
  // Robot 2 is unarrived and nearest its goal, then robot 0; robots 1 and 3 have arrived, 3 is nearer.
  const std::vector<Vec2> x{{0, 0}, {10, 0}, {5, 5}, {1, 1}};
  const std::vector<Vec2> g{{4, 0}, {10, 0}, {5, 6}, {1, 1}};
  SubsetOrder singles(x, g, {false, true, false, true}, 1);
  std::vector<int> order;
  while (auto s = singles.next()) order.push_back(s->front());
  EXPECT_EQ(order, (std::vector<int>{2, 0, 3, 1}));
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

TEST(EscapePlanner, FindsAPathAroundAWallThatTheCertifierAccepts) {
  // A wall [4, 5] x [-3, 3] between the robot and its goal; a second robot holds station.
  const ObstacleGeometry g({Polygon{{{4, -3}, {5, -3}, {5, 3}, {4, 3}}, {}}}, {}, std::nullopt);
  EscapeProblem p;
  p.geometry = &g;
  p.moving = {0};
  p.positions = {{1, 0}, {8, -4}};
  p.goals = {{8, 0}, {8, -4}};
  p.radii = {0.3, 0.3};
  p.tau_m = 0.05;
  p.workspace = {{0, -5}, {10, 5}};
  seed_planner(1);
  const EscapePlan plan = plan_escape(p, {2.0, 2e4, 3.0});
  ASSERT_TRUE(plan.found) << plan.status;
  EXPECT_TRUE(plan.exact);
  EXPECT_GE(plan.path.size(), 3U);  // it cannot go straight
  for (std::size_t k = 0; k + 1 < plan.path.size(); ++k) EXPECT_TRUE(escape_motion_valid(p, plan.path[k], plan.path[k + 1]));
  EscapeRequest request;
  request.moving = p.moving;
  request.path = plan.path;
  request.stationary = {1};
  request.stationary_positions = {p.positions[1]};
  request.radii = p.radii;
  request.tau_m = p.tau_m;
  request.rho_m = p.tau_m / std::sqrt(2.0);
  request.workspace = p.workspace;
  EXPECT_TRUE(certify_tube(g, request).certified);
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

}  // namespace
}  // namespace certnav
