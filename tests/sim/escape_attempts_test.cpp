// The escape seam's pieces on their own: the portfolio's order, the planning budget's accounting, the
// planner registry and the closed loop's root layout.
#include "escape_attempts.hpp"
#include "planning_budget.hpp"

#include "certnav/lib/closed_loop.hpp"
#include "certnav/planner/escape_planner.hpp"

#include <gtest/gtest.h>

#include <string_view>
#include <vector>

namespace certnav {
namespace {

std::vector<std::string_view> names_of(std::span<const EscapeAttempt> attempts) {
  std::vector<std::string_view> names;
  for (const EscapeAttempt& attempt : attempts) names.push_back(attempt.name);
  return names;
}

TEST(EscapeAttempts, ThePortfolioTriesItsStepsCheapestFirstAndEndsWithThePapersSubsets) {
  const auto portfolio = escape_attempts({.subsets = PlannerAlgorithm::kEst, .clusters_first = true});
  EXPECT_EQ(names_of(portfolio), (std::vector<std::string_view>{
                                     "route escape", "tight route", "make-way for one", "make-way for two or three",
                                     "side-steps", "glance", "clusters", "clusters, longer", "the paper's subsets"}));
  EXPECT_EQ(portfolio.back().run, &paper_subsets);
}

TEST(EscapeAttempts, ThePapersHybridMakesAlg2sSubsetsAlone) {
  const auto paper = escape_attempts({.subsets = PlannerAlgorithm::kEst, .clusters_first = false});
  ASSERT_EQ(paper.size(), 1U);
  EXPECT_EQ(paper.front().run, &paper_subsets);
}

TEST(PlanningBudget, ChargesAddUpAndTheBudgetIsSpentWhenTheyReachIt) {
  PlanningBudget budget(1.0);
  EXPECT_FALSE(budget.spent());
  budget.charge(0.25);
  budget.charge(0.5);
  EXPECT_DOUBLE_EQ(budget.spent_s(), 0.75);
  EXPECT_DOUBLE_EQ(budget.remaining_s(), 0.25);
  budget.charge(0.25);
  EXPECT_TRUE(budget.spent());
  EXPECT_LE(budget.remaining_s(), 0.0);
}

TEST(PlanningBudget, AStopwatchChargesItsWorkOnceWhateverTheWorkChargedMeanwhile) {
  PlanningBudget budget(10.0);
  budget.charge(1.0);
  PlanningBudget::Stopwatch outer = budget.start();
  budget.charge(5.0);  // (work inside, such as a route search that charges itself, counted in the outer time)
  const double elapsed_s = outer.stop();
  EXPECT_GE(elapsed_s, 0.0);
  EXPECT_DOUBLE_EQ(budget.spent_s(), 1.0 + elapsed_s);
}

TEST(PlannerRegistry, EveryPlannerHasOneNameThatNamesItBack) {
  for (const PlannerAlgorithm algorithm : {PlannerAlgorithm::kEst, PlannerAlgorithm::kRrtConnect}) {
    const std::string_view name = planner_name(algorithm);
    EXPECT_NE(name, "?");
    EXPECT_EQ(planner_from_name(name), algorithm);
  }
  EXPECT_FALSE(planner_from_name("glance").has_value());
}

TEST(RootLayout, TheArrivalsComeFirstThenTheLowSpeedRootThenTheBarrierMargins) {
  const FieldRootLayout field{3};
  EXPECT_EQ(field.arrival(0), 0U);
  EXPECT_EQ(field.arrival(2), 2U);
  EXPECT_EQ(field.low_speed(), 3U);
  EXPECT_EQ(field.barrier(0), 4U);
  EXPECT_EQ(field.barrier(2), 6U);
  EXPECT_EQ(field.count(), 7U);
  const EscapeRootLayout escape{3};
  EXPECT_EQ(escape.funnel_x(1), 2U);
  EXPECT_EQ(escape.funnel_y(1), 3U);
  EXPECT_EQ(escape.count(), 6U);
}

}  // namespace
}  // namespace certnav
