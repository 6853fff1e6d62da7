// One contract, run against every planner certnav offers (EST — the escapes' and the centralized
// baseline's — and RRT-Connect, the second centralized baseline), on subsets and on all robots:
//  1. a returned path starts at the start, every motion passes the planner's own continuous rule, and
//     the exact certifier (separate code) accepts it;
//  2. it ends at the goals, or closer to them by the progress step (as the crow flies: these problems
//     give no route distance, see escape_planner_test.cpp for one that does), where the field can take
//     over (clear of every barrier, even when the goal is not);
//  3. robots outside the moving set are obstacles it respects;
//  4. an invalid start or an enclosed goal gives no path and says why — never an invalid one;
//  5. the iteration budget ends a hopeless search (deterministic, not a wall-clock race).
#include "certnav/certificates/tube_certificate.hpp"
#include "certnav/planner/escape_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace certnav {
namespace {

class PlannerContract : public ::testing::TestWithParam<PlannerAlgorithm> {
 protected:
  static void SetUpTestSuite() { seed_planner(1); }

  EscapePlan plan(const EscapeProblem& p, double time_limit_s = 2.0) const {
    return plan_escape(p, {GetParam(), time_limit_s, 2e4, 3.0});
  }

  // Contract items 1–2 for a found plan.
  static void expect_sound(const ObstacleGeometry& g, const EscapeProblem& p, const EscapePlan& plan) {
    ASSERT_TRUE(plan.found) << plan.status;
    ASSERT_GE(plan.path.size(), 2U);
    for (std::size_t m = 0; m < p.moving.size(); ++m) {
      EXPECT_EQ(plan.path.front()[m], p.positions[static_cast<std::size_t>(p.moving[m])]);
    }
    for (std::size_t k = 0; k + 1 < plan.path.size(); ++k) {
      EXPECT_TRUE(escape_motion_valid(p, plan.path[k], plan.path[k + 1])) << "segment " << k;
    }
    double before = 0.0, after = 0.0;
    for (std::size_t m = 0; m < p.moving.size(); ++m) {
      const Vec2 goal = p.goals[static_cast<std::size_t>(p.moving[m])];
      before += (plan.path.front()[m] - goal).norm();
      after += (plan.path.back()[m] - goal).norm();
    }
    EXPECT_LT(after, before - p.min_progress_m);
    EscapeRequest request;
    request.moving = p.moving;
    request.path = plan.path;
    for (std::size_t j = 0; j < p.positions.size(); ++j) {
      if (std::find(p.moving.begin(), p.moving.end(), static_cast<int>(j)) == p.moving.end()) {
        request.stationary.push_back(static_cast<int>(j));
        request.stationary_positions.push_back(p.positions[j]);
      }
    }
    request.radii = p.radii;
    request.tau_m = p.tau_m;
    request.rho_m = p.tau_m / std::sqrt(2.0);
    request.workspace = p.workspace;
    const TubeCertificate certificate = certify_tube(g, request);
    EXPECT_TRUE(certificate.certified) << certificate.worst.kind << " robot " << certificate.worst.robot;
  }
};

// A wall [4, 5] × [−3, 3] between start and goal.
ObstacleGeometry wall() {
  return ObstacleGeometry({Polygon{{{4, -3}, {5, -3}, {5, 3}, {4, 3}}, {}}}, {}, std::nullopt);
}

EscapeProblem base(const ObstacleGeometry& g) {
  EscapeProblem p;
  p.geometry = &g;
  p.tau_m = 0.05;
  p.workspace = {{0, -5}, {10, 5}};
  return p;
}

TEST_P(PlannerContract, GoesAroundAWallAndTheCertifierAgrees) {
  const ObstacleGeometry g = wall();
  EscapeProblem p = base(g);
  p.moving = {0};
  p.positions = {{1, 0}, {8, -4}};
  p.goals = {{8, 0}, {8, -4}};
  p.radii = {0.3, 0.3};
  const EscapePlan found = plan(p);
  expect_sound(g, p, found);
  EXPECT_TRUE(found.exact);
  EXPECT_GE(found.path.size(), 3U);  // it cannot go straight
  EXPECT_LT((found.path.back()[0] - p.goals[0]).norm(), 1e-9);
}

TEST_P(PlannerContract, AllRobotsTogetherSwapPlacesAcrossTheWall) {
  // The centralized baseline's problem: every robot moves, in R^{2N}.
  const ObstacleGeometry g = wall();
  EscapeProblem p = base(g);
  p.positions = {{1, -1}, {8, 1}, {1, 1}};
  p.goals = {{8, -1}, {1, 1}, {1, 3.5}};
  p.radii = {0.3, 0.3, 0.3};
  p.moving = {0, 1, 2};
  const EscapePlan found = plan(p, 4.0);
  expect_sound(g, p, found);
  for (std::size_t m = 0; m < 3; ++m) EXPECT_LT((found.path.back()[m] - p.goals[m]).norm(), 1e-9);
}

TEST_P(PlannerContract, StationaryRobotsAreRespected) {
  // A robot parked in the only gap (y ∈ [3, 5]) forces the mover to wait: no path gets through, and
  // with the gap free one does.
  const ObstacleGeometry g = wall();
  EscapeProblem p = base(g);
  p.moving = {0};
  p.positions = {{1, 0}, {4.5, 4.0}};
  p.goals = {{8, 0}, {4.5, 4.0}};
  p.radii = {0.3, 0.6};
  p.workspace = {{0, -3}, {10, 5}};  // the wall touches the bottom: the top gap is the only way
  const EscapePlan blocked = plan(p, 0.5);
  if (blocked.found) {
    // An approximate path is allowed — if it is sound and stays on the start side of the wall.
    expect_sound(g, p, blocked);
    EXPECT_LT(blocked.path.back()[0].x(), 4.0);
  }
  p.positions[1] = {8, -2};
  p.goals[1] = {8, -2};
  expect_sound(g, p, plan(p));
}

TEST_P(PlannerContract, AnInvalidStartGivesNoPathAndSaysWhy) {
  const ObstacleGeometry g = wall();
  EscapeProblem p = base(g);
  p.moving = {0};
  p.positions = {{3.7, 0}};  // 0.3 m from the wall: clearance 0 < τ
  p.goals = {{8, 0}};
  p.radii = {0.3};
  const EscapePlan refused = plan(p);
  EXPECT_FALSE(refused.found);
  EXPECT_TRUE(refused.path.empty());
  EXPECT_NE(refused.status.find("not a valid start"), std::string::npos) << refused.status;
}

TEST_P(PlannerContract, AnEnclosedGoalEndsWithinTheBudgetWithoutAnInvalidPath) {
  // The goal sits inside a closed ring of walls: unreachable. The search must end on its iteration
  // budget (0.2 s × 2e4 iterations) and return at most a sound approximate path that stays outside.
  const ObstacleGeometry g(
      {Polygon{{{6, -2}, {9, -2}, {9, 2}, {6, 2}}, {{{6.5, -1.5}, {6.5, 1.5}, {8.5, 1.5}, {8.5, -1.5}}}}}, {},
      std::nullopt);
  EscapeProblem p = base(g);
  p.moving = {0};
  p.positions = {{1, 0}};
  p.goals = {{7.5, 0}};
  p.radii = {0.3};
  const EscapePlan result = plan(p, 0.2);
  EXPECT_FALSE(result.exact);
  if (result.found) {
    expect_sound(g, p, result);
    const Vec2 end = result.path.back()[0];
    EXPECT_FALSE(end.x() > 6.5 && end.x() < 8.5 && end.y() > -1.5 && end.y() < 1.5) << "it got into the ring";
  } else {
    EXPECT_TRUE(result.path.empty());
    EXPECT_FALSE(result.status.empty());
  }
  EXPECT_LT(result.planning_time_s, 20 * 0.2);  // the wall-clock cap is never what stops it
}

TEST_P(PlannerContract, AnApproximatePlanStartsWhereTheRobotsStandWhicheverTreeCameClosest) {
  // Four robots cross a plus-shaped junction of 1 m corridors, with a budget far too small to connect
  // them (2e3 iterations): RRT-Connect's approximate solution can be its goal tree's path, which
  // starts at the goals. A returned plan must start at the start all the same (or there is none).
  const auto block = [](double x0, double y0, double x1, double y1) {
    return Polygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}};
  };
  const ObstacleGeometry g({block(-3.5, -3.5, -0.5, -0.5), block(0.5, -3.5, 3.5, -0.5), block(-3.5, 0.5, -0.5, 3.5),
                            block(0.5, 0.5, 3.5, 3.5)},
                           {}, std::nullopt);
  EscapeProblem p = base(g);
  p.tau_m = 0.005;
  p.workspace = {{-3.5, -3.5}, {3.5, 3.5}};
  p.moving = {0, 1, 2, 3};
  p.positions = {{2.8, 0}, {0, 2.8}, {-2.8, 0}, {0, -2.8}};
  p.goals = {{-2.8, 0}, {0, -2.8}, {2.8, 0}, {0, 2.8}};
  p.radii = {0.2, 0.2, 0.2, 0.2};
  const EscapePlan result = plan(p, 0.1);
  EXPECT_FALSE(result.exact);
  if (result.found) {
    expect_sound(g, p, result);
  } else {
    EXPECT_TRUE(result.path.empty()) << result.status;
  }
}

TEST_P(PlannerContract, APlanEndsClearOfEveryBarrierEvenWhenItsGoalIsInOne) {
  // Robot 0's goal is 0.62 m from the parked robot 1 (d = 0.62² − 0.6² − σ = 0.0144 m² < s̲ = 0.05 m²):
  // valid for the planner, but the field would start there with a steep barrier. The plan must be
  // cut back (or taken from the tree) to a point with d ≥ s̲ and the funnel's slack, still progressing.
  const ObstacleGeometry g({}, {}, std::nullopt);
  EscapeProblem p = base(g);
  p.tau_m = 0.005;
  p.moving = {0};
  p.positions = {{1, 0}, {9, 0}};
  p.goals = {{8.38, 0}, {9, 0}};
  p.radii = {0.3, 0.3};
  const EscapePlan found = plan(p);
  expect_sound(g, p, found);
  EXPECT_FALSE(found.exact) << "it ended at the goal, inside the barrier";
  const double s = p.radii[0] + p.radii[1];
  const double clear = std::sqrt(s * s + p.field.sigma_m2 + p.field.sensing_m2) + 2.0 * p.tau_m;
  EXPECT_GT((found.path.back()[0] - p.positions[1]).norm(), clear) << found.status;
  EXPECT_LT((found.path.back()[0] - p.goals[0]).norm(), 0.1) << "it gave up more than it had to";
}

INSTANTIATE_TEST_SUITE_P(EveryPlanner, PlannerContract,
                         ::testing::Values(PlannerAlgorithm::kEst, PlannerAlgorithm::kRrtConnect),
                         [](const ::testing::TestParamInfo<PlannerAlgorithm>& param_info) {
                           return param_info.param == PlannerAlgorithm::kEst ? std::string("EST")
                                                                             : std::string("RRTConnect");
                         });

}  // namespace
}  // namespace certnav
