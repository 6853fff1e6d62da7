// Closed-loop runs with known answers, and monitors that must fail when they should.
#include "certnav/sim/simulation.hpp"
#include "certnav/lib/field_policy.hpp"
#include "certnav/lib/prepared_scene.hpp"
#include "certnav/lib/scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

namespace certnav {
namespace {

Scene open_scene(std::vector<RobotSpec> robots) {
  Scene s;
  s.file = "(test)";
  s.name = "open";
  s.workspace = Box{{-50, -50}, {50, 50}};
  s.robots = std::move(robots);
  s.parameters = default_parameters(2);  // (the paper's gains, k_goal = 0.01, which these tests are about)
  s.parameters.disturbance.model = "none";
  return s;
}

SimulationResult run(Scene scene, ControlLaw law = ControlLaw::kCorrected, std::uint64_t seed = 1) {
  scene.parameters.approx.max_disc_depth_m = 2.0;
  const PreparedScene prepared = prepare_scene(std::move(scene));
  SimulationOptions options;
  options.law = law;
  options.seed = seed;
  return simulate(prepared, options);
}

// One robot, no obstacles, no disturbance: with v_r = −kγ the closed loop is linear,
// γ̈ + (k + k_v)γ̇ + k(1 + k_v)γ = 0, γ(0) = γ₀, γ̇(0) = 0.
TEST(FieldSimulation, SingleRobotMatchesTheLinearClosedLoopAndVNeverIncreases) {
  Scene scene = open_scene({{0.3, {10.0, -4.0}, {0.0, 0.0}, ""}});
  scene.parameters.executive.timeout_s = 30.0;
  const SimulationResult r = run(scene);
  ASSERT_EQ(r.status, RunStatus::kTimeout);  // k = 0.01: it takes ~600 s to arrive
  const double k = scene.parameters.field.k_goal, kv = scene.parameters.field.k_velocity;
  const double b = k + kv, c = k * (1.0 + kv);
  const double disc = std::sqrt(b * b - 4.0 * c);
  const double l1 = 0.5 * (-b + disc), l2 = 0.5 * (-b - disc);
  const FieldPolicy policy(scene.parameters.field, {0.3}, {{0.0, 0.0}}, {});
  double v_prev = 1e300;
  ASSERT_GT(r.trace.size(), 10U);
  for (const TraceRow& row : r.trace) {
    const double shape = (l2 * std::exp(l1 * row.t) - l1 * std::exp(l2 * row.t)) / (l2 - l1);
    EXPECT_NEAR(row.state[0], 10.0 * shape, 1e-4) << "t = " << row.t;
    EXPECT_NEAR(row.state[1], -4.0 * shape, 1e-4) << "t = " << row.t;
    std::vector<Vec2> vr, vr_dot;
    policy.reference_velocity({{row.state[0], row.state[1]}}, {{row.state[2], row.state[3]}}, vr, vr_dot);
    const double v = policy.potential({{row.state[0], row.state[1]}}) +
                     0.5 * (Vec2(row.state[2], row.state[3]) - vr[0]).squaredNorm();
    EXPECT_LE(v, v_prev + 1e-9) << "V increased at t = " << row.t;
    v_prev = v;
  }
  EXPECT_EQ(r.monitors.lyapunov_violations, 0);
}

TEST(FieldSimulation, TwoRobotsHeadOnStopInADetectedSymmetricDeadlock) {
  Scene scene = open_scene({{0.3, {-3.0, 0.0}, {3.0, 0.0}, ""}, {0.3, {3.0, 0.0}, {-3.0, 0.0}, ""}});
  scene.parameters.field.k_goal = 0.2;
  scene.parameters.executive.timeout_s = 300.0;
  const SimulationResult r = run(scene);
  EXPECT_EQ(r.status, RunStatus::kDeadlock);
  EXPECT_EQ(r.monitors.safety_violations, 0);
  EXPECT_EQ(r.monitors.lyapunov_violations, 0);
  const auto& last = r.trace.back().state;
  EXPECT_NEAR(last[0], -last[4], 1e-6);  // symmetric about the origin
  EXPECT_NEAR(last[1], 0.0, 1e-9);
  EXPECT_GT(last[4] - last[0], 0.6);  // apart, each short of its goal
  const auto deadlock = std::find_if(r.events.begin(), r.events.end(),
                                     [](const MonitorEvent& e) { return e.type == EventType::kDeadlock; });
  ASSERT_NE(deadlock, r.events.end());
  EXPECT_EQ(deadlock->robots.size(), 2U);
}

TEST(FieldSimulation, ArrivesWhenNothingIsInTheWay) {
  Scene scene = open_scene({{0.3, {2.0, 1.0}, {0.0, 0.0}, ""}});
  scene.parameters.field.k_goal = 0.5;
  scene.parameters.executive.timeout_s = 100.0;
  const SimulationResult r = run(scene);
  EXPECT_EQ(r.status, RunStatus::kSuccess);
  EXPECT_TRUE(r.arrived[0]);
}

// The printed law u = v̇_r − v_r − k_v e_v: from rest, e_v = −v_r and V̇ = (1 − k_v)‖v_r‖² > 0 for
// k_v < 1 while its bound is negative. The monitor must flag it — and must not flag the corrected law.
TEST(LyapunovMonitor, FlagsThePrintedLawAndAcceptsTheCorrectedOne) {
  Scene scene = open_scene({{0.3, {4.0, 0.0}, {0.0, 0.0}, ""}, {0.3, {0.0, 4.0}, {4.0, 4.0}, ""}});
  scene.parameters.field.k_goal = 1.0;
  scene.parameters.field.k_velocity = 0.5;
  scene.parameters.executive.timeout_s = 5.0;
  const SimulationResult printed = run(scene, ControlLaw::kPrinted);
  EXPECT_GT(printed.monitors.lyapunov_violations, 0);
  EXPECT_TRUE(std::any_of(printed.events.begin(), printed.events.end(), [](const MonitorEvent& e) {
    return e.type == EventType::kLyapunovViolation && e.size > 0.0;
  }));
  const SimulationResult corrected = run(scene, ControlLaw::kCorrected);
  EXPECT_EQ(corrected.monitors.lyapunov_violations, 0);
}

TEST(DisturbanceMonitor, FlagsADisturbanceLargerThanTheAssumedBound) {
  Scene scene = open_scene({{0.3, {4.0, 0.0}, {0.0, 0.0}, ""}});
  scene.parameters.field.k_goal = 0.5;
  scene.parameters.disturbance.model = "sinusoidal";
  scene.parameters.disturbance.amplitude_max = 5.0;  // A_i up to 5 ...
  scene.parameters.disturbance.lambda = 0.5;         // ... while the monitors assume ‖f‖ ≤ 0.5‖v‖
  scene.parameters.executive.timeout_s = 10.0;
  const SimulationResult flagged = run(scene, ControlLaw::kCorrected, 3);
  EXPECT_GT(flagged.monitors.disturbance_violations, 0);
  scene.parameters.disturbance.amplitude_max = 0.5;
  const SimulationResult within = run(scene, ControlLaw::kCorrected, 3);
  EXPECT_EQ(within.monitors.disturbance_violations, 0);
}

TEST(FieldSimulation, AnIntegratorFailureEndsTheRunWithItsStatusTimeAndState) {
  Scene scene = open_scene({{0.3, {4.0, 0.0}, {0.0, 0.0}, ""}});
  scene.parameters.integrator.max_step_s = 1e-6;  // a million steps a second ...
  scene.parameters.integrator.max_steps = 1000;   // ... against a budget of a thousand
  const SimulationResult r = run(scene);
  EXPECT_EQ(r.status, RunStatus::kIntegratorFailure);
  EXPECT_FALSE(r.integrator.failure.empty());
  ASSERT_FALSE(r.trace.empty());
  EXPECT_TRUE(std::any_of(r.events.begin(), r.events.end(),
                          [](const MonitorEvent& e) { return e.type == EventType::kIntegratorFailure; }));
}

TEST(FieldSimulation, SameSeedSameTrajectory) {
  Scene scene = open_scene({{0.3, {4.0, 0.0}, {-4.0, 0.5}, ""}, {0.3, {-4.0, 0.0}, {4.0, -0.5}, ""}});
  scene.parameters.disturbance.model = "sinusoidal";
  scene.parameters.field.k_goal = 0.2;
  scene.parameters.executive.timeout_s = 20.0;
  const SimulationResult a = run(scene, ControlLaw::kCorrected, 7);
  const SimulationResult b = run(scene, ControlLaw::kCorrected, 7);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t k = 0; k < a.trace.size(); ++k) {
    ASSERT_EQ(a.trace[k].t, b.trace[k].t);
    ASSERT_EQ(a.trace[k].state, b.trace[k].state);
  }
  const SimulationResult c = run(scene, ControlLaw::kCorrected, 8);
  EXPECT_NE(a.trace.back().state, c.trace.back().state);  // the seed matters
}

// The first deadlock event at or after t (none: nullptr).
const MonitorEvent* deadlock_after(const SimulationResult& r, double t) {
  for (const MonitorEvent& e : r.events) {
    if (e.type == EventType::kDeadlock && e.t >= t) return &e;
  }
  return nullptr;
}

// The goals' own pull with the run's disturbance, k_goal = 0.01: one robot 3 m from its goal for 100 s,
// every accepted step under the portfolio's rules. No rule may interrupt it: it still gets 0.2 m closer
// every 20 s, and the stall prediction sees as much.
TEST(DeadlockRules, TheStallPredictionLeavesAFreeApproachUnderTheRealLawAndDisturbanceAlone) {
  Scene scene = open_scene({{0.3, {3.0, 0.0}, {0.0, 0.0}, ""}});
  scene.parameters.disturbance.model = "sinusoidal";
  scene.parameters.executive.timeout_s = 100.0;
  const PreparedScene prepared = prepare_scene(std::move(scene));
  SimulationOptions options;
  options.deadlock_rules = DeadlockRules::kWithStallPrediction;
  const SimulationResult r = simulate(prepared, options);
  EXPECT_EQ(r.status, RunStatus::kTimeout);
  EXPECT_EQ(deadlock_after(r, 0.0), nullptr);
  EXPECT_LT(r.trace.back().state[0], 1.2);  // (it did move: 3 e^{−1.1} ≈ 1.0 m)
}

// The hybrid's portfolio on door-swap-3: after an escape, the robots left in the field's local minimum are
// at rest, so no fall below δ starts rule (a)'s spell and rule (b) waits its 20 s; the stall prediction
// declares the deadlock W = 4 s (and a row) after the escape's end. Both runs succeed, the predicting one
// sooner. One escape at a time (executive.concurrent_escapes = 1): else the three go through the door in
// one joint escape, the second after the first, and no deadlock is left after it.
TEST(DeadlockRules, ThePortfolioDeclaresTheDeadlockLeftAfterAnEscapeAWindowLater) {
  Scene scene = load_scene(std::string(CERTNAV_SCENES_DIR) + "/tight/door-swap-3.json");
  scene.parameters.executive.concurrent_escapes = 1.0;
  const PreparedScene prepared = prepare_scene(scene);
  SimulationOptions options;
  options.method = Method::kHybrid;
  options.clusters_first = true;
  // The first escape's end, and the time from it to the next deadlock.
  const auto after_first_escape = [&](DeadlockRules rules) {
    options.deadlock_rules = rules;
    SimulationResult r = simulate(prepared, options);
    const auto end = std::find_if(r.events.begin(), r.events.end(),
                                  [](const MonitorEvent& e) { return e.type == EventType::kEscapeEnd; });
    EXPECT_NE(end, r.events.end());
    const MonitorEvent* next = end == r.events.end() ? nullptr : deadlock_after(r, end->t);
    EXPECT_NE(next, nullptr);
    const double gap = next ? next->t - end->t : std::nan("");
    return std::make_tuple(r.status, r.sim_time_s, gap, next ? next->detail : std::string());
  };
  const auto [predicting, predicting_s, predicting_gap, predicting_reason] =
      after_first_escape(DeadlockRules::kWithStallPrediction);
  const auto [paper, paper_s, paper_gap, paper_reason] = after_first_escape(DeadlockRules::kSpeedAndProgress);
  EXPECT_EQ(predicting, RunStatus::kSuccess);
  EXPECT_EQ(paper, RunStatus::kSuccess);
  EXPECT_GE(predicting_gap, 4.0);
  EXPECT_LE(predicting_gap, 5.0);
  EXPECT_NE(predicting_reason.find("continued geometrically"), std::string::npos) << predicting_reason;
  EXPECT_GE(paper_gap, 20.0);
  EXPECT_NE(paper_reason.find("closer to its goal in 20 s"), std::string::npos) << paper_reason;
  EXPECT_LT(predicting_s, paper_s);
}

}  // namespace
}  // namespace certnav
