// The workspace monitor alone, fed by hand: a disc that leaves the box must be flagged once, the first
// time, and a disc inside (touching the edge included) never.
#include "certnav/analysis/workspace_monitor.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace certnav {
namespace {

const Box kBox{{0.0, 0.0}, {10.0, 2.0}};

TEST(WorkspaceMonitor, FlagsTheFirstExitOfADiscThatLeavesTheBox) {
  WorkspaceMonitor workspace(kBox, {0.2, 0.2});
  std::vector<MonitorEvent> events;
  workspace.observe(0.0, {{1.0, 1.0}, {9.0, 1.0}}, events);
  EXPECT_TRUE(events.empty());
  workspace.observe(1.5, {{1.0, 1.9}, {9.0, 1.0}}, events);  // robot 0's disc reaches y = 2.1 > 2
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].type, EventType::kLeftWorkspace);
  EXPECT_EQ(events[0].t, 1.5);
  EXPECT_EQ(events[0].robots, std::vector<int>{0});
  EXPECT_EQ(events[0].size, 0.0);
  EXPECT_EQ(events[0].detail, "robot 0 at [1, 1.9] leaves the workspace [0, 10] x [0, 2] (radius 0.2 m)");
  ASSERT_TRUE(workspace.first_exit().has_value());
  EXPECT_EQ(workspace.first_exit()->robot, 0);
  EXPECT_EQ(workspace.first_exit()->t, 1.5);
  EXPECT_EQ(workspace.first_exit()->position, Vec2(1.0, 1.9));
  // Still outside, and now robot 1 too: one more event (robot 1's first exit), every step outside counted.
  workspace.observe(2.0, {{1.0, 2.5}, {10.1, 1.0}}, events);
  ASSERT_EQ(events.size(), 2U);
  EXPECT_EQ(events[1].robots, std::vector<int>{1});
  EXPECT_EQ(events[1].t, 2.0);
  EXPECT_EQ(workspace.violations(), 3);
  EXPECT_EQ(workspace.robots_left(), 2);
  EXPECT_EQ(workspace.first_exit()->robot, 0);  // the first exit stays the first
  // Back inside and out again: no second event for the same robot.
  workspace.observe(3.0, {{1.0, 1.0}, {9.0, 1.0}}, events);
  workspace.observe(4.0, {{-0.5, 1.0}, {9.0, 1.0}}, events);
  EXPECT_EQ(events.size(), 2U);
  EXPECT_EQ(workspace.violations(), 4);
}

TEST(WorkspaceMonitor, StaysQuietForDiscsInsideTheBox) {
  WorkspaceMonitor workspace(kBox, {0.5});
  std::vector<MonitorEvent> events;
  for (const Vec2& x : {Vec2(5.0, 1.0), Vec2(0.5, 0.5), Vec2(9.5, 1.5), Vec2(0.5, 1.5)}) {
    workspace.observe(x.x(), {x}, events);
  }
  EXPECT_TRUE(events.empty());  // (the last three touch the box's edges: touching counts as inside)
  EXPECT_EQ(workspace.violations(), 0);
  EXPECT_EQ(workspace.robots_left(), 0);
  EXPECT_FALSE(workspace.first_exit().has_value());
}

}  // namespace
}  // namespace certnav
