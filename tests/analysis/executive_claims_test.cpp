// The executive's rules re-derived from the rows: a run that goes past its timeout, one that goes on past a
// field row where every robot is within its goal tolerance (where the run ends as a success), a planner
// call that answers no declared deadlock, and a deadlock declared where the rules do not fire (or not
// declared where they do, or the field going on past it) each fail; the run that keeps them passes. The
// rules are the run's: the portfolio's prediction (rule (c)) is replayed where its summary says so, and a
// run directory whose rule-(c) deadlock is moved later or removed fails.
#include "executive_claims.hpp"
#include "certnav/analysis/run_check.hpp"
#include "certnav/lib/deadlock_detector.hpp"
#include "test_utilities/genuine_runs.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>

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

TEST(ExecutiveClaims, TheRulesAreTheRunsMethodAndPlanners) {
  EXPECT_EQ(deadlock_rules_of(Method::kHybrid, PlannerChoice::kPortfolio), DeadlockRules::kWithStallPrediction);
  EXPECT_EQ(deadlock_rules_of(Method::kHybrid, PlannerChoice::kEst), DeadlockRules::kSpeedAndProgress);
  EXPECT_EQ(deadlock_rules_of(Method::kHybrid, PlannerChoice::kRrtConnect), DeadlockRules::kSpeedAndProgress);
  EXPECT_EQ(deadlock_rules_of(Method::kHybrid, std::nullopt), DeadlockRules::kSpeedAndProgress);  // (EST's records)
  EXPECT_EQ(deadlock_rules_of(Method::kField, std::nullopt), DeadlockRules::kSpeedAndProgress);
  EXPECT_EQ(deadlock_rules_of(Method::kCentralized, PlannerChoice::kRrtConnect), DeadlockRules::kSpeedAndProgress);
}

// A robot that stands still 1.5 m from its goal from t = 0 (rows every 0.5 s to t = 6): rule (c) fires at
// t = 4 (W after the start), (a) and (b) not before t = 20. Declared there, the portfolio's run passes and
// the same rows as a run with EST fail; declared nowhere, the other way round.
TEST(ExecutiveClaims, TheStallPredictionIsReplayedForThePortfolioAlone) {
  OneRobot run;
  run.scene.robots.front().goal = Vec2(1.5, 0);
  run.scene.parameters.executive = ExecutiveParameters{};
  run.trace = {};
  for (int k = 0; k <= 12; ++k) {
    run.trace.t.push_back(0.5 * k);
    run.trace.phase.emplace_back(k <= 8 ? trace_columns::kField : trace_columns::kEscape);
    run.trace.x.push_back({Vec2(0, 0)});
    run.trace.v.push_back({Vec2(0, 0)});
  }
  DeadlockDetector rules(run.scene.parameters.executive, {run.scene.robots[0].goal},
                         DeadlockRules::kWithStallPrediction);
  rules.restart(0.0, run.trace.x[0], run.trace.v[0]);
  std::optional<Deadlock> fired;
  for (std::size_t k = 1; k <= 8 && !fired; ++k) fired = rules.observe(run.trace.t[k], run.trace.x[k], run.trace.v[k]);
  ASSERT_TRUE(fired);
  RunSummary portfolio = run.summary;
  portfolio.planner = PlannerChoice::kPortfolio;
  RunSummary est = run.summary;
  est.planner = PlannerChoice::kEst;
  std::vector<MonitorEvent> declared{{4.0, EventType::kDeadlock, fired->stuck, 0.0, fired->reason}};
  portfolio.planner_calls->push_back(call_at(4.0));
  est.planner_calls->push_back(call_at(4.0));
  const auto verdicts = check_executive(run.scene, portfolio, run.trace, declared);
  for (const ClaimVerdict& v : verdicts) EXPECT_TRUE(v.holds) << v.claim << ": " << v.detail;
  EXPECT_TRUE(test::fails(check_executive(run.scene, est, run.trace, declared), "executive.deadlocks"));
  // No deadlock declared and the field going on to t = 6: the paper's rules hold, the portfolio's do not.
  for (std::size_t k = 9; k < run.trace.t.size(); ++k) run.trace.phase[k] = trace_columns::kField;
  est.planner_calls->clear();
  portfolio.planner_calls->clear();
  EXPECT_FALSE(test::fails(check_executive(run.scene, est, run.trace, {}), "executive.deadlocks"));
  EXPECT_TRUE(test::fails(check_executive(run.scene, portfolio, run.trace, {}), "executive.deadlocks"));
}

// A genuine run of the hybrid's default, the portfolio, on Scene 1's first four robots: some of its
// deadlocks are rule (c)'s, and `certnav check` replays them; the run directory with the first of them moved
// to a later row (the end of its escape) or removed, its manifest rehashed, fails executive.deadlocks.
class PredictedDeadlocks : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir();
    test::make_run(genuine(), Method::kHybrid);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::filesystem::path genuine() { return dir_->path() / "run"; }
  static bool predicted(const MonitorEvent& e) {
    return e.type == EventType::kDeadlock && e.detail.find("continued geometrically") != std::string::npos;
  }
  // A copy of the genuine run with its events edited, rehashed; its check's verdicts.
  static std::vector<ClaimVerdict> with_events(
      const std::function<void(std::vector<std::string>&, const std::vector<MonitorEvent>&)>& edit) {
    const std::filesystem::path dir = test::copy_run(genuine(), dir_->path() / "forged");
    std::vector<std::string> lines;
    {
      std::ifstream in(dir / run_files::kEvents);
      for (std::string line; std::getline(in, line);) lines.push_back(line);
    }
    edit(lines, read_events(dir / run_files::kEvents));
    {
      std::ofstream out(dir / run_files::kEvents, std::ios::trunc);
      for (const std::string& line : lines) out << line << "\n";
    }
    test::rehash_outputs(dir);
    std::vector<ClaimVerdict> verdicts = check_run(dir).verdicts;
    std::filesystem::remove_all(dir);
    return verdicts;
  }
  static std::size_t first_predicted(const std::vector<MonitorEvent>& events) {
    return static_cast<std::size_t>(std::find_if(events.begin(), events.end(), predicted) - events.begin());
  }
  static test::TempDir* dir_;
};
test::TempDir* PredictedDeadlocks::dir_ = nullptr;

TEST_F(PredictedDeadlocks, AGenuinePortfolioRunsPredictedDeadlocksReplay) {
  const test::RunFiles run = test::read_run_files(genuine());
  ASSERT_EQ(run.summary.planner, PlannerChoice::kPortfolio);
  ASSERT_LT(first_predicted(run.events), run.events.size()) << "no deadlock of rule (c) in the run";
  const RunCheckReport report = check_run(genuine());
  EXPECT_TRUE(report.passed()) << test::verdicts_text(report.verdicts);
  EXPECT_TRUE(test::verdict_of(report.verdicts, "executive.deadlocks").holds);
  // The same rows under the paper's rules alone are another run: its deadlocks are not where they fire.
  RunSummary as_est = run.summary;
  as_est.planner = PlannerChoice::kEst;
  EXPECT_TRUE(test::fails(check_executive(run.prepared.scene, as_est, run.trace, run.events), "executive.deadlocks"));
}

TEST_F(PredictedDeadlocks, APredictedDeadlockMovedLaterFails) {
  EXPECT_TRUE(test::fails(with_events([](std::vector<std::string>& lines, const std::vector<MonitorEvent>& events) {
                            const std::size_t k = first_predicted(events);
                            const auto end =
                                std::find_if(events.begin() + static_cast<std::ptrdiff_t>(k), events.end(),
                                             [](const MonitorEvent& e) { return e.type == EventType::kEscapeEnd; });
                            ASSERT_NE(end, events.end());
                            MonitorEvent later = events[k];
                            later.t = end->t;
                            lines[k] = event_to_json(later).dump();
                          }),
                          "executive.deadlocks"));
}

TEST_F(PredictedDeadlocks, APredictedDeadlockRemovedFails) {
  EXPECT_TRUE(test::fails(with_events([](std::vector<std::string>& lines, const std::vector<MonitorEvent>& events) {
                            lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(first_predicted(events)));
                          }),
                          "executive.deadlocks"));
}

}  // namespace
}  // namespace certnav
