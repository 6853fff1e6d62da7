// Closed-loop runs with known answers, and monitors that must fail when they should.
#include "certnav/sim/simulation.hpp"
#include "certnav/lib/field_policy.hpp"
#include "certnav/lib/prepared_scene.hpp"
#include "certnav/lib/scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace certnav {
namespace {

Scene open_scene(std::vector<RobotSpec> robots) {
  Scene s;
  s.file = "(test)";
  s.name = "open";
  s.workspace = Box{{-50, -50}, {50, 50}};
  s.robots = std::move(robots);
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

}  // namespace
}  // namespace certnav
