// The executive's rules re-derived from the rows: a run that goes past its timeout, one that goes on past a
// field row where every robot is within its goal tolerance (where the run ends as a success), a planner
// call that answers no declared deadlock, and a deadlock declared where the rules do not fire (or not
// declared where they do, or the field going on past it) each fail; the run that keeps them passes.
#include "executive_claims.hpp"
#include "certnav/lib/deadlock_detector.hpp"
#include "test_utilities/genuine_runs.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

namespace certnav {
namespace {

PlannerCallRecord call_at(double t) {
  PlannerCallRecord call;
  call.t = t;
  call.robots = {0};
  return call;
}

// One robot from (0, 0) to (1, 0): rows at t = 0, 1, 2 and 3, at the goal at the last.
struct OneRobot {
  Scene scene;
  RunTrace trace;
  RunSummary summary;
  std::vector<MonitorEvent> events;
  OneRobot() {
    scene.robots.push_back({0.3, Vec2(0, 0), Vec2(1, 0), ""});
    scene.parameters.executive.timeout_s = 10.0;
    for (double t : {0.0, 1.0, 2.0, 3.0}) {
      trace.t.push_back(t);
      trace.phase.emplace_back(trace_columns::kField);
      trace.x.push_back({Vec2(t / 3.0, 0)});
      trace.v.push_back({Vec2(1.0 / 3.0, 0)});
    }
    summary.method = Method::kHybrid;
    summary.planner_calls.emplace();
  }
  [[nodiscard]] std::vector<ClaimVerdict> verdicts() const { return check_executive(scene, summary, trace, events); }
};

// One robot that slows below δ at t = 1 and stays slow: rule (a) fires at t = 2 (the dwell is 1 s), where
// the run declares the deadlock and an escape (its row at t = 3) follows.
struct Stalls : OneRobot {
  Stalls() {
    trace.v = {{Vec2(0.5, 0)}, {Vec2(0.001, 0)}, {Vec2(0.001, 0)}, {Vec2(0.2, 0)}};
    trace.x[2] = trace.x[1];
    trace.phase[3] = trace_columns::kEscape;
    // The event as the rules give it (their reason text is theirs, not this test's).
    DeadlockDetector rules(scene.parameters.executive, {scene.robots[0].goal});
    rules.restart(0.0, trace.x[0], trace.v[0]);
    (void)rules.observe(1.0, trace.x[1], trace.v[1]);
    const auto fired = rules.observe(2.0, trace.x[2], trace.v[2]);
    events.push_back({2.0, EventType::kDeadlock, fired->stuck, 0.001, fired->reason});
    summary.planner_calls->push_back(call_at(2.0));
  }
};

TEST(ExecutiveClaims, ARunThatKeepsTheRulesPasses) {
  Stalls run;
  for (const ClaimVerdict& v : run.verdicts()) EXPECT_TRUE(v.holds) << v.claim << ": " << v.detail;
  EXPECT_EQ(run.verdicts().size(), 4U);
}

TEST(ExecutiveClaims, ADeadlockTheRulesDoNotGiveFails) {
  OneRobot moving;  // always at 1/3 m/s and making progress: no rule fires
  moving.events.push_back({1.0, EventType::kDeadlock, {0}, 1.0 / 3.0, "every speed below 0.01 m/s since t = 0"});
  EXPECT_TRUE(test::fails(moving.verdicts(), "executive.deadlocks"));
  Stalls early;  // declared at the spell's start, before the dwell is over
  early.events.front().t = 1.0;
  EXPECT_TRUE(test::fails(early.verdicts(), "executive.deadlocks"));
  Stalls other_robots;
  other_robots.events.front().robots = {};
  EXPECT_TRUE(test::fails(other_robots.verdicts(), "executive.deadlocks"));
  Stalls other_speed;
  other_speed.events.front().size = 0.0;
  EXPECT_TRUE(test::fails(other_speed.verdicts(), "executive.deadlocks"));
}

TEST(ExecutiveClaims, ADeadlockNotDeclaredOrGoneOnPastFails) {
  Stalls undeclared;
  undeclared.events.clear();
  EXPECT_TRUE(test::fails(undeclared.verdicts(), "executive.deadlocks"));
  Stalls continued;  // the field goes on past the deadlock instead of an escape
  continued.trace.phase[3] = trace_columns::kField;
  EXPECT_TRUE(test::fails(continued.verdicts(), "executive.deadlocks"));
}

TEST(ExecutiveClaims, ARunPastItsTimeoutFails) {
  OneRobot run;
  run.scene.parameters.executive.timeout_s = 2.5;
  EXPECT_TRUE(test::fails(run.verdicts(), "executive.timeout"));
}

TEST(ExecutiveClaims, ARunThatGoesOnPastItsSuccessFails) {
  OneRobot run;
  run.trace.x[2][0] = Vec2(1.0, 0.01);  // within 0.05 m of the goal at a field row before the last
  EXPECT_TRUE(test::fails(run.verdicts(), "executive.success"));
  run.trace.phase[2] = trace_columns::kEscape;  // (an escape row is not where the executive looks)
  EXPECT_FALSE(test::fails(run.verdicts(), "executive.success"));
}

TEST(ExecutiveClaims, APlannerCallThatAnswersNoDeadlockFails) {
  OneRobot run;
  run.summary.planner_calls->push_back(call_at(2.0));
  run.events.push_back({1.0, EventType::kDeadlock, {0}, 0.0, ""});  // declared at another time
  EXPECT_TRUE(test::fails(run.verdicts(), "executive.planner_calls"));
  run.summary.method = Method::kCentralized;  // the centralized plan answers the start
  run.summary.planner_calls->front().t = 0.0;
  EXPECT_FALSE(test::fails(run.verdicts(), "executive.planner_calls"));
}

// Genuine runs of Scene 1: the hybrid's deadlocks (each answered by an escape) and the field's (which ends
// the run) are where the replayed rules fire; the field run continued past its deadlock — its rows after it
// the same again, later — fails.
TEST(ExecutiveClaims, GenuineDeadlocksReplayAndAFieldRunContinuedPastItsDeadlockFails) {
  test::TempDir scratch;
  for (Method method : {Method::kHybrid, Method::kField}) {
    const test::RunFiles run = test::read_run_files(test::make_run(scratch / std::string(to_string(method)), method));
    const auto verdicts = check_executive(run.prepared.scene, run.summary, run.trace, run.events);
    EXPECT_FALSE(test::fails(verdicts, "executive.deadlocks")) << test::verdicts_text(verdicts);
    EXPECT_TRUE(has_event(run.events, EventType::kDeadlock, run.trace.t.back()) || method == Method::kHybrid);
    if (method != Method::kField) continue;
    ASSERT_EQ(run.summary.status, RunStatus::kDeadlock);
    RunTrace continued = run.trace;  // the last row again, 0.1 s later: the field goes on past the deadlock
    continued.t.push_back(run.trace.t.back() + 0.1);
    continued.phase.push_back(run.trace.phase.back());
    continued.x.push_back(run.trace.x.back());
    continued.v.push_back(run.trace.v.back());
    EXPECT_TRUE(
        test::fails(check_executive(run.prepared.scene, run.summary, continued, run.events), "executive.deadlocks"));
  }
}

}  // namespace
}  // namespace certnav
