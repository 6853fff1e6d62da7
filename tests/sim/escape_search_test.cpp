// Alg. 2 on its own: a head-on pair in open space gets a certified escape; the planning budget and the
// escape cap end the search when they are spent.
#include "escape_search.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace certnav {
namespace {

PreparedScene head_on(double planning_budget_s = 120.0, double max_escapes = 50.0) {
  Scene s;
  s.file = "(test)";
  s.name = "open";
  s.workspace = Box{{-10, -10}, {10, 10}};
  s.robots = {{0.3, {-3.0, 0.0}, {3.0, 0.0}, ""}, {0.3, {3.0, 0.0}, {-3.0, 0.0}, ""}};
  s.parameters.disturbance.model = "none";
  s.parameters.executive.planning_budget_s = planning_budget_s;
  s.parameters.executive.max_escapes = max_escapes;
  return prepare_scene(std::move(s));
}

const std::vector<Vec2> kStuck{{-0.45, 0.0}, {0.45, 0.0}};  // face to face, each short of its goal

TEST(EscapeSearch, AHeadOnPairGetsACertifiedEscapeThatStartsWhereTheyStand) {
  const PreparedScene prepared = head_on();
  std::vector<MonitorEvent> events;
  EscapeSearch search(prepared, choose_funnel(prepared.scene, prepared.cover), true, 1, events, {});
  const auto motion = search.after_deadlock(10.0, kStuck);
  ASSERT_TRUE(motion);
  EXPECT_FALSE(motion->moving.empty());
  EXPECT_EQ(motion->start_s, 10.0);
  EXPECT_GT(motion->end_s, motion->start_s + motion->path.duration_s());
  EXPECT_EQ(motion->hold, kStuck);
  const ExecutiveRecord& record = search.record();
  EXPECT_EQ(record.escapes, 1);
  ASSERT_FALSE(record.planner_calls.empty());
  const PlannerCall& executed = record.planner_calls.back();
  EXPECT_TRUE(executed.executed);
  ASSERT_GE(executed.certificate, 0);
  EXPECT_TRUE(record.certificates[static_cast<std::size_t>(executed.certificate)].certified);
  EXPECT_TRUE(std::any_of(events.begin(), events.end(),
                          [](const MonitorEvent& e) { return e.type == EventType::kEscapeCertified; }));
  // The executed path starts at the robots' positions.
  for (std::size_t m = 0; m < motion->moving.size(); ++m) {
    EXPECT_EQ(motion->path.at(m, 0.0).position, kStuck[static_cast<std::size_t>(motion->moving[m])]);
  }
}

TEST(EscapeSearch, ASpentPlanningBudgetEndsTheSearch) {
  const PreparedScene prepared = head_on(1e-9);
  std::vector<MonitorEvent> events;
  EscapeSearch search(prepared, choose_funnel(prepared.scene, prepared.cover), true, 1, events, {});
  EXPECT_FALSE(search.after_deadlock(10.0, kStuck));
  EXPECT_TRUE(search.planning_exhausted());
  EXPECT_EQ(search.record().escapes, 0);
}

TEST(EscapeSearch, TheEscapeCapEndsTheSearchBeforeAnyPlannerCall) {
  const PreparedScene prepared = head_on(120.0, 0.0);
  std::vector<MonitorEvent> events;
  EscapeSearch search(prepared, choose_funnel(prepared.scene, prepared.cover), true, 1, events, {});
  EXPECT_FALSE(search.after_deadlock(10.0, kStuck));
  EXPECT_TRUE(search.escapes_exhausted());
  EXPECT_TRUE(search.record().planner_calls.empty());
}

TEST(EscapeSearch, TheCentralizedBaselinePlansForEveryRobotOnce) {
  const PreparedScene prepared = head_on(5.0);
  std::vector<MonitorEvent> events;
  EscapeSearch search(prepared, choose_funnel(prepared.scene, prepared.cover), false, 1, events, {});
  const auto motion = search.for_all_robots(0.0, {{-3.0, 0.0}, {3.0, 0.0}}, PlannerAlgorithm::kRrtConnect);
  ASSERT_TRUE(motion);
  EXPECT_EQ(motion->moving, (std::vector<int>{0, 1}));
  EXPECT_EQ(search.record().planner_calls.size(), 1U);
}

}  // namespace
}  // namespace certnav
