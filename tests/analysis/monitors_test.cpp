// Each monitor alone, fed by hand: it must flag what breaks its claim and stay quiet otherwise; then all
// of them through the one feed the run and the replay share (make_run_monitors, RunMonitors::observe).
#include "certnav/analysis/monitors.hpp"
#include "certnav/lib/field_policy.hpp"
#include "certnav/lib/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace certnav {
namespace {

ObstacleGeometry unit_square() {
  Polygon square{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {}};
  return ObstacleGeometry({square}, {}, std::nullopt);
}

// A straight motion x(t) = a + (t − t_a)/(t_b − t_a)·(b − a) per robot, as a degree-1 "integrator polynomial".
class LinearMotion final : public StepPolynomial {
 public:
  LinearMotion(double ta, double tb, std::vector<Vec2> a, std::vector<Vec2> b)
      : ta_(ta), tb_(tb), a_(std::move(a)), b_(std::move(b)) {}
  [[nodiscard]] int order() const override { return 1; }
  void position_derivative(double t, int k, std::vector<Vec2>& out) const override {
    out.resize(a_.size());
    for (std::size_t i = 0; i < a_.size(); ++i) {
      const Vec2 velocity = (b_[i] - a_[i]) / (tb_ - ta_);
      out[i] = k == 0 ? Vec2(a_[i] + (t - ta_) * velocity) : (k == 1 ? velocity : Vec2::Zero());
    }
  }

 private:
  double ta_, tb_;
  std::vector<Vec2> a_, b_;
};

TEST(SafetyMonitor, FlagsARobotInsideTheObstacleAndOverlappingRobots) {
  const ObstacleGeometry g = unit_square();
  SafetyMonitor safety(g, {0.2, 0.2});
  std::vector<MonitorEvent> events;
  safety.start({{3.0, 0.5}, {5.0, 0.5}}, events);
  EXPECT_EQ(safety.violations(), 0);
  EXPECT_NEAR(safety.min_obstacle_m(), 1.8, 1e-12);
  safety.at_step(0.0, 1.0, {{1.1, 0.5}, {1.3, 0.5}}, 1.0, events);  // into the square's edge; discs overlap
  EXPECT_EQ(safety.violations(), 2);
  ASSERT_EQ(events.size(), 2U);
  EXPECT_EQ(events[0].type, EventType::kUnsafe);
  EXPECT_EQ(events[0].robots, std::vector<int>{0});
  EXPECT_LT(events[0].size, 0.0);
  EXPECT_EQ(events[1].robots, (std::vector<int>{0, 1}));
  EXPECT_NEAR(safety.min_robot_m(), -0.2, 1e-12);
}

TEST(SafetyMonitor, ProvesTheInteriorOfAStepOrFlagsAPassThroughTheWall) {
  const ObstacleGeometry g = unit_square();
  // Clear at both ends and in between: no violation, and a positive proven bound.
  {
    SafetyMonitor safety(g, {0.1});
    std::vector<MonitorEvent> events;
    safety.start({{2.0, 0.5}}, events);
    safety.at_step(0.0, 1.0, {{2.0, 2.0}}, 1.0, events);
    safety.between_steps(0.0, 1.0, LinearMotion(0.0, 1.0, {{2.0, 0.5}}, {{2.0, 2.0}}), events);
    EXPECT_EQ(safety.violations(), 0);
    EXPECT_GT(safety.min_obstacle_between_m(), 0.0);
    EXPECT_LE(safety.min_obstacle_between_m(), 0.9 + 1e-12);  // the true minimum is 1 − 0.1
  }
  // Both ends clear, the straight way between them crosses the square: it must not be proven.
  {
    SafetyMonitor safety(g, {0.1});
    std::vector<MonitorEvent> events;
    safety.start({{-1.0, 0.5}}, events);
    safety.at_step(0.0, 1.0, {{2.0, 0.5}}, 1.0, events);
    EXPECT_EQ(safety.violations(), 0);  // the steps alone look safe
    safety.between_steps(0.0, 1.0, LinearMotion(0.0, 1.0, {{-1.0, 0.5}}, {{2.0, 0.5}}), events);
    EXPECT_EQ(safety.violations(), 1);
    EXPECT_EQ(events.back().type, EventType::kUnsafeBetweenSteps);
  }
}

TEST(SafetyMonitor, AnIntervalLongerThanTheIntegratorStepIsNotProven) {
  const ObstacleGeometry g = unit_square();
  SafetyMonitor safety(g, {0.1});
  std::vector<MonitorEvent> events;
  safety.start({{3.0, 0.5}}, events);
  safety.at_step(0.0, 1.0, {{3.0, 0.6}}, 0.5, events);  // [0, 1] but the last internal step was 0.5 s
  EXPECT_EQ(safety.violations(), 1);
  EXPECT_EQ(events.back().type, EventType::kUnsafeBetweenSteps);
  safety.margin_reached_zero(1.0, 0, events);
  EXPECT_EQ(safety.violations(), 2);
  EXPECT_EQ(events.back().type, EventType::kMarginZero);
}

// One robot, no obstacles: V = (k/2)‖γ‖² + ½‖e_v‖².
TEST(LyapunovMonitor, FlagsAnIncreaseBeyondTheBoundAndAcceptsADecrease) {
  FieldParameters p;
  const FieldPolicy policy(p, {0.3}, {{0.0, 0.0}}, {});
  IntegratorParameters integrator;
  LyapunovMonitor lyapunov(policy, integrator);
  std::vector<MonitorEvent> events;
  const std::vector<Vec2> x{{1.0, 0.0}}, v{{0.0, 0.0}};
  std::vector<Vec2> vr, vr_dot;
  policy.reference_velocity(x, v, vr, vr_dot);
  lyapunov.restart(1.0);
  lyapunov.observe(0.1, 0.9, -0.05, x, v, vr, events);  // ΔV = −0.1 ≤ ΔQ = −0.05
  EXPECT_EQ(lyapunov.violations(), 0);
  lyapunov.observe(0.2, 1.0, -0.1, x, v, vr, events);  // ΔV = +0.1 > ΔQ = −0.05
  EXPECT_EQ(lyapunov.violations(), 1);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].type, EventType::kLyapunovViolation);
  EXPECT_NEAR(events[0].size, 0.15, 1e-4);
  EXPECT_NEAR(lyapunov.max_excess(), 0.15, 1e-4);
}

TEST(FunnelMonitor, FlagsAnErrorAtTheBoundaryOrABoundaryRoot) {
  FunnelMonitor funnel(0.1);
  std::vector<MonitorEvent> events;
  EXPECT_FALSE(funnel.observe(0.0, {{1.0, 1.0}}, {{1.05, 0.95}}, false, events));
  EXPECT_NEAR(funnel.min_margin_m(), 0.05, 1e-12);
  EXPECT_TRUE(funnel.observe(0.1, {{1.0, 1.0}}, {{1.0, 1.0}}, true, events));   // a root fired inside the step
  EXPECT_TRUE(funnel.observe(0.2, {{1.0, 1.0}}, {{1.0, 1.1}}, false, events));  // |e_y| = ρ: on the boundary
  EXPECT_EQ(funnel.violations(), 2);
  EXPECT_EQ(events.back().type, EventType::kFunnelViolation);
}

TEST(DisturbanceMonitor, FlagsAForceAboveLambdaTimesTheSpeed) {
  DisturbanceMonitor disturbance(0.5);
  std::vector<MonitorEvent> events;
  disturbance.observe(0.0, {{0.3, 0.4}, {0.0, 0.0}}, {1.0, 0.0}, events);  // 0.5 ≤ 0.5 · 1; 0 ≤ 0
  EXPECT_EQ(disturbance.violations(), 0);
  disturbance.observe(1.0, {{0.3, 0.4}, {0.0, 1e-6}}, {0.9, 0.0}, events);  // 0.5 > 0.45; f ≠ 0 at rest
  EXPECT_EQ(disturbance.violations(), 2);
  EXPECT_EQ(events[0].robots, std::vector<int>{0});
  EXPECT_EQ(events[1].robots, std::vector<int>{1});
}

// The unit square as the obstacle, inside a workspace box `box`.
World square_world(const Box& box) { return World{box, unit_square(), std::nullopt, {}}; }

std::vector<EventType> types_of(const std::vector<MonitorEvent>& events) {
  std::vector<EventType> types;
  for (const MonitorEvent& e : events) types.push_back(e.type);
  return types;
}

TEST(RunMonitors, SummaryGathersEveryMonitor) {
  const World world = square_world({{-5.0, -5.0}, {5.0, 5.0}});
  FieldParameters p;
  const FieldPolicy policy(p, {0.3}, {{0.0, 0.0}}, {});
  RunMonitors monitors = make_run_monitors(world, {0.3}, policy, Parameters{}, 0.1);
  std::vector<MonitorEvent> events;
  monitors.start(0.0, {{0.5, 0.5}}, 1.0, events);  // inside the square
  monitors.disturbance.observe(0.0, {{1.0, 0.0}}, {0.0}, events);
  const MonitorSummary s = monitors.summary();
  EXPECT_EQ(s.safety_violations, 1);
  EXPECT_EQ(s.disturbance_violations, 1);
  EXPECT_FALSE(s.clean());
  EXPECT_TRUE(monitors.unsafe());
  EXPECT_EQ(s.min_funnel_margin_m, 1e300);
}

// One robot far from the square, at rest, no disturbance: a field step whose V rises by 0.1 while its
// bound's integral falls by 0.05 is a Lyapunov violation found through the feed, and nothing else is.
TEST(RunMonitors, TheFeedFlagsALyapunovIncrease) {
  const World world = square_world({{-5.0, -5.0}, {5.0, 5.0}});
  FieldParameters p;
  const FieldPolicy policy(p, {0.3}, {{0.0, 0.0}}, {});
  RunMonitors monitors = make_run_monitors(world, {0.3}, policy, Parameters{}, 0.1);
  std::vector<MonitorEvent> events;
  const std::vector<Vec2> x{{3.0, 0.5}}, v{{0.0, 0.0}}, f{{0.0, 0.0}};
  const std::vector<double> speed{0.0};
  std::vector<Vec2> vr, vr_dot;
  policy.reference_velocity(x, v, vr, vr_dot);
  monitors.start(0.0, x, 1.0, events);
  monitors.observe({.t_before = 0.0,
                    .t = 0.1,
                    .phase = StepPhase::kField,
                    .x = x,
                    .velocity = v,
                    .polynomial = LinearMotion(0.0, 0.1, x, x),
                    .step_cap_s = 0.1,
                    .lyapunov = {1.1, -0.05, &vr},
                    .force = f,
                    .speed = speed,
                    .events = events});
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].type, EventType::kLyapunovViolation);
  EXPECT_NEAR(events[0].size, 0.15, 1e-4);
  const MonitorSummary s = monitors.summary();
  EXPECT_EQ(s.lyapunov_violations, 1);
  EXPECT_EQ(s.safety_violations + s.disturbance_violations + s.funnel_violations, 0);
  EXPECT_EQ(monitors.workspace.violations(), 0);
  EXPECT_FALSE(monitors.unsafe());  // (a Lyapunov finding does not end a run)
}

// A field step that breaks every claim at once reaches every monitor, and their findings come in the
// order events.jsonl has them within a step: Lyapunov, safety at the step, workspace, disturbance,
// safety between the steps. The box's edge x = 0.5 runs through the square: the robot ends inside both.
TEST(RunMonitors, OneStepReachesEveryMonitorInTheOrderOfTheEvents) {
  const World world = square_world({{0.5, -5.0}, {5.0, 5.0}});
  FieldParameters p;
  const FieldPolicy policy(p, {0.3}, {{4.0, 4.0}}, {});
  RunMonitors monitors = make_run_monitors(world, {0.3}, policy, Parameters{}, 0.1);
  std::vector<MonitorEvent> events;
  const std::vector<Vec2> start{{3.0, 0.5}}, x{{0.6, 0.5}}, v{{0.0, 0.0}}, f{{1.0, 0.0}};
  const std::vector<double> speed{0.0};
  std::vector<Vec2> vr, vr_dot;
  policy.reference_velocity(x, v, vr, vr_dot);
  monitors.start(0.0, start, 1.0, events);
  ASSERT_TRUE(events.empty());
  monitors.observe({.t_before = 0.0,
                    .t = 1.0,
                    .phase = StepPhase::kField,
                    .x = x,
                    .velocity = v,
                    .polynomial = LinearMotion(0.0, 1.0, start, x),
                    .step_cap_s = 1.0,
                    .lyapunov = {2.0, 0.0, &vr},
                    .force = f,
                    .speed = speed,
                    .events = events});
  EXPECT_EQ(types_of(events),
            (std::vector<EventType>{EventType::kLyapunovViolation, EventType::kUnsafe, EventType::kLeftWorkspace,
                                    EventType::kDisturbanceBound, EventType::kUnsafeBetweenSteps}));
  EXPECT_EQ(monitors.workspace.robots_left(), 1);
  EXPECT_TRUE(monitors.unsafe());
}

// An escape step goes to the funnel (here |e_x| = 0.15 > ρ = 0.1) and not to the Lyapunov monitor,
// which has no inputs in an escape; a funnel exit ends a run.
TEST(RunMonitors, AnEscapeStepReachesTheFunnelAndNotTheLyapunovMonitor) {
  const World world = square_world({{-5.0, -5.0}, {5.0, 5.0}});
  FieldParameters p;
  const FieldPolicy policy(p, {0.3}, {{0.0, 0.0}}, {});
  RunMonitors monitors = make_run_monitors(world, {0.3}, policy, Parameters{}, 0.1);
  std::vector<MonitorEvent> events;
  const std::vector<Vec2> x{{3.0, 0.5}}, x_d{{3.15, 0.5}}, v{{0.0, 0.0}}, f{{0.0, 0.0}};
  const std::vector<double> speed{0.0};
  monitors.start(0.0, x, 1.0, events);
  monitors.observe({.t_before = 0.0,
                    .t = 0.05,
                    .phase = StepPhase::kEscape,
                    .x = x,
                    .velocity = v,
                    .polynomial = LinearMotion(0.0, 0.05, x, x),
                    .step_cap_s = 0.05,
                    .force = f,
                    .speed = speed,
                    .funnel = {&x_d, false},
                    .events = events});
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].type, EventType::kFunnelViolation);
  EXPECT_NEAR(events[0].size, -0.05, 1e-12);
  EXPECT_EQ(monitors.summary().lyapunov_violations, 0);
  EXPECT_NEAR(monitors.summary().min_funnel_margin_m, -0.05, 1e-12);
  EXPECT_TRUE(monitors.unsafe());
}

}  // namespace
}  // namespace certnav
