// DESIGN §2's deadlock rules, each alone, on rows of positions and velocities as the executive feeds
// them and `certnav check` replays them: (a) and (b), the paper's, and (c), the portfolio's prediction of
// (b) — where it must fire long before (a) and (b) would, and where it must not fire at all.
#include "certnav/lib/deadlock_detector.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <functional>
#include <string>
#include <utility>

namespace certnav {
namespace {

ExecutiveParameters rules() {
  ExecutiveParameters p;
  p.goal_tolerance_m = 0.05;
  p.deadlock_speed_m_s = 0.01;
  p.deadlock_dwell_s = 2.0;
  p.progress_window_s = 10.0;
  p.progress_min_m = 0.05;
  return p;
}

// Every robot of `n` moving at `speed` along x.
std::vector<Vec2> at_speed(double speed, std::size_t n = 1) { return std::vector<Vec2>(n, Vec2(speed, 0.0)); }

TEST(DeadlockDetector, LowSpeedForTheDwellTimeIsADeadlock) {
  DeadlockDetector d(rules(), {{10.0, 0.0}, {0.0, 0.0}});
  const std::vector<Vec2> x{{0.0, 0.0}, {0.0, 0.0}};  // robot 1 has arrived
  d.restart(0.0, x, at_speed(0.5, 2));
  EXPECT_FALSE(d.observe(0.5, x, at_speed(0.02, 2)));
  EXPECT_FALSE(d.observe(1.0, x, at_speed(0.001, 2)));  // the crossing of δ: the spell starts
  EXPECT_FALSE(d.observe(2.5, x, at_speed(0.001, 2)));  // slow for 1.5 s < 2 s
  const auto deadlock = d.observe(3.0, x, at_speed(0.001, 2));
  ASSERT_TRUE(deadlock);
  EXPECT_EQ(deadlock->stuck, std::vector<int>{0});
  EXPECT_NE(deadlock->reason.find("every speed below"), std::string::npos);
  EXPECT_NE(deadlock->reason.find("since t = 1"), std::string::npos) << deadlock->reason;
}

TEST(DeadlockDetector, SpeedingUpEndsTheLowSpeedSpellAndTheNextCrossingStartsOne) {
  DeadlockDetector d(rules(), {{10.0, 0.0}});
  std::vector<Vec2> x{{0.0, 0.0}};
  d.restart(0.0, x, at_speed(0.5));
  EXPECT_FALSE(d.observe(1.0, x, at_speed(0.001)));  // the spell starts
  x[0].x() = 0.5;
  EXPECT_FALSE(d.observe(1.5, x, at_speed(0.02)));  // faster than δ again: it ends
  x[0].x() = 1.0;
  EXPECT_FALSE(d.observe(2.0, x, at_speed(0.001)));  // a new crossing, a new spell ...
  EXPECT_FALSE(d.observe(3.5, x, at_speed(0.001)));  // ... 1.5 s long, not 2.5 s
  EXPECT_TRUE(d.observe(4.0, x, at_speed(0.001)));
}

TEST(DeadlockDetector, APhaseThatStartsSlowHasNoSpellUntilItWasFast) {
  // The start at rest is not a deadlock: rule (a) needs a fall below δ, not a start below it.
  DeadlockDetector d(rules(), {{10.0, 0.0}});
  const std::vector<Vec2> x{{0.0, 0.0}};
  d.restart(0.0, x, at_speed(0.0));
  for (double t = 0.25; t <= 5.0; t += 0.25) EXPECT_FALSE(d.observe(t, x, at_speed(0.001))) << t;
  // The same rows after a fast start: the spell runs from the first row and fires after the dwell.
  DeadlockDetector fast(rules(), {{10.0, 0.0}});
  fast.restart(0.0, x, at_speed(0.5));
  std::optional<Deadlock> deadlock;
  double t = 0.25;
  for (; t <= 5.0 && !deadlock; t += 0.25) deadlock = fast.observe(t, x, at_speed(0.001));
  ASSERT_TRUE(deadlock);
  EXPECT_DOUBLE_EQ(t - 0.25, 2.25);  // the spell from t = 0.25 s, the dwell 2 s
}

TEST(DeadlockDetector, ACrossingRowAtExactlyDeltaStartsNoSpell) {
  // The row the root function located may carry a speed of δ itself (its root is of ‖v‖² − δ², the speed
  // is √ of it): not below δ, so the spell the crossing started ends at once, and the slow rows after it
  // start none (there is no new crossing) — as the executive has always applied rule (a).
  DeadlockDetector d(rules(), {{10.0, 0.0}});
  const std::vector<Vec2> x{{0.0, 0.0}};
  d.restart(0.0, x, at_speed(0.5));
  const double delta = rules().deadlock_speed_m_s;
  std::vector<Vec2> at_delta = at_speed(delta);
  ASSERT_LE(DeadlockDetector::low_speed_root(at_delta, delta), 0.0);  // (a crossing row: g ≤ 0)
  ASSERT_GE(DeadlockDetector::max_speed(at_delta), delta);
  EXPECT_FALSE(d.observe(1.0, x, at_delta));
  for (double t = 1.25; t <= 5.0; t += 0.25) EXPECT_FALSE(d.observe(t, x, at_speed(0.001))) << t;
}

TEST(DeadlockDetector, NoProgressWithinTheWindowIsADeadlockEvenWhenMoving) {
  DeadlockDetector d(rules(), {{10.0, 0.0}});
  d.restart(0.0, {{0.0, 0.0}}, at_speed(0.0));
  // Robot 0 circles at speed 1 m/s around the same spot, never closer than 0.05 m to its goal's distance.
  std::optional<Deadlock> deadlock;
  double t = 0.0;
  for (; t <= 12.0 && !deadlock; t += 0.25)
    deadlock = d.observe(t, {{0.01 * std::sin(t), 0.5 * std::cos(t)}}, at_speed(1.0));
  ASSERT_TRUE(deadlock);
  EXPECT_GE(t, 10.0);
  EXPECT_NE(deadlock->reason.find("closer to its goal"), std::string::npos);
}

TEST(DeadlockDetector, SteadyProgressIsNoDeadlockAndARestartClearsTheWindow) {
  DeadlockDetector d(rules(), {{100.0, 0.0}});
  d.restart(0.0, {{0.0, 0.0}}, at_speed(0.0));
  for (double t = 0.0; t <= 30.0; t += 0.25) EXPECT_FALSE(d.observe(t, {{0.1 * t, 0.0}}, at_speed(0.1))) << t;
  d.restart(30.0, {{3.0, 0.0}}, at_speed(0.1));
  EXPECT_FALSE(d.observe(39.0, {{3.0, 0.0}}, at_speed(0.1)));  // 9 s of no progress: inside the window
  EXPECT_TRUE(d.observe(41.0, {{3.0, 0.0}}, at_speed(0.1)));
}

// Rule (c) with the executive's defaults: δ = 0.01 m/s for 1 s, 0.05 m in 20 s, W = 4 s.
ExecutiveParameters defaults() { return ExecutiveParameters{}; }

// The rows of one robot from t = 0 to t_end every 0.25 s (the executive's rows are at most 0.5 s apart), at
// goal distance d(t) from its goal (10, 0), and a velocity of its own; the first row at rest is the restart.
struct Rows {
  std::function<double(double)> distance;
  std::function<Vec2(double)> velocity;
  // At distance d(t) on the circle round the goal, at the angle θ(t) (0: on the x axis, left of the goal).
  std::function<double(double)> angle = [](double) { return 0.0; };
  [[nodiscard]] std::vector<Vec2> x(double t) const {
    const double d = distance(t), a = angle(t);
    return {Vec2(10.0 - d * std::cos(a), -d * std::sin(a))};
  }
  // The first time a detector with `rules` fires on the rows (NaN: none up to t_end), and its reason.
  [[nodiscard]] std::pair<double, std::string> first_deadlock(DeadlockRules rules, double t_end,
                                                              ExecutiveParameters p = defaults()) const {
    DeadlockDetector d(p, {Vec2(10.0, 0.0)}, rules);
    d.restart(0.0, x(0.0), {Vec2(0.0, 0.0)});
    for (int k = 1; 0.25 * k <= t_end; ++k) {
      const double t = 0.25 * k;
      if (const auto fired = d.observe(t, x(t), {velocity(t)})) return {t, fired->reason};
    }
    return {std::nan(""), ""};
  }
};

TEST(StallPrediction, TheApproachContinuedGeometricallyIsTheSumOfItsThirds) {
  // Both decays 0.5: 0.04 (0.5 + 0.25 + ... + 0.5^15) over m = 15 thirds.
  EXPECT_NEAR(DeadlockDetector::predicted_approach(0.16, 0.08, 0.04, 15.0), 0.04 * (1.0 - std::pow(0.5, 15)), 1e-15);
  // The slower of the two decays counts: a robot turned aside once (0.1, 0.1, 0.01) is continued linearly.
  EXPECT_DOUBLE_EQ(DeadlockDetector::predicted_approach(0.1, 0.1, 0.01, 15.0), 0.15);
  EXPECT_NEAR(DeadlockDetector::predicted_approach(0.1, 0.02, 0.01, 15.0), 0.01 * (1.0 - std::pow(0.5, 15)), 1e-15);
  EXPECT_DOUBLE_EQ(DeadlockDetector::predicted_approach(0.0, 0.0, 0.01, 15.0), 0.15);      // no decay known
  EXPECT_DOUBLE_EQ(DeadlockDetector::predicted_approach(0.002, 0.005, 0.01, 15.0), 0.15);  // speeding up: linear
  EXPECT_DOUBLE_EQ(DeadlockDetector::predicted_approach(0.08, 0.04, -0.01, 15.0), 0.0);    // receding: none
  EXPECT_DOUBLE_EQ(DeadlockDetector::predicted_approach(0.08, -0.04, 0.01, 15.0), 0.15);  // (−0.04 approached nothing)
  EXPECT_NEAR(DeadlockDetector::predicted_approach(1.0, 1.0, 1.0 - 1e-12, 15.0), 15.0, 1e-9);  // q → 1: m
  // A free approach d = d0 e^{−kt} (q = e^{−kW/3}) predicts d (1 − e^{−kT}): what rule (b) then measures.
  const double k = 0.011, h = 4.0 / 3.0, d0 = 0.3;
  const double d1 = d0 * std::exp(-k * h), d2 = d1 * std::exp(-k * h), d3 = d2 * std::exp(-k * h);
  EXPECT_NEAR(DeadlockDetector::predicted_approach(d0 - d1, d1 - d2, d2 - d3, 15.0), d3 * (1.0 - std::exp(-20.0 * k)),
              1e-12);
}

TEST(StallPrediction, ACreepIntoALocalMinimumAtSpeedsAboveDeltaIsDeclaredLongBeforeTheOldRules) {
  // The goal distance decays to 2 m (d = 2 + 0.3 e^{−t/2}) while the robot slides round the goal at
  // 0.2 rad/s, 0.4 m/s along a wall: every speed above δ, so rule (a) never fires and rule (b) waits its 20 s.
  Rows creep{[](double t) { return 2.0 + 0.3 * std::exp(-0.5 * t); },
             [](double t) { return Vec2(0.0, 0.2 * (2.0 + 0.3 * std::exp(-0.5 * t))); }};
  creep.angle = [](double t) { return 0.2 * t; };
  const auto [predicted, reason] = creep.first_deadlock(DeadlockRules::kWithStallPrediction, 60.0);
  const auto [old, old_reason] = creep.first_deadlock(DeadlockRules::kSpeedAndProgress, 60.0);
  // P < 0.05 m from about t = 3.6 s on; rule (c) needs a whole window W = 4 s since the phase began.
  EXPECT_GE(predicted, 4.0);
  EXPECT_LE(predicted, 5.0);
  EXPECT_NE(reason.find("continued geometrically"), std::string::npos) << reason;
  EXPECT_GE(old, 20.0);
  EXPECT_NE(old_reason.find("closer to its goal in 20 s"), std::string::npos) << old_reason;
  EXPECT_GE(old - predicted, 15.0);
}

TEST(StallPrediction, ARobotLeftAtRestInALocalMinimumIsDeclaredAWindowAfterThePhaseStarts) {
  // After an escape a robot holds still 1.5 m from its goal: no fall below δ starts rule (a)'s spell, rule
  // (b) needs its whole window; rule (c) needs W.
  const Rows still{[](double) { return 1.5; }, [](double) { return Vec2(0.0, 0.0); }};
  EXPECT_DOUBLE_EQ(still.first_deadlock(DeadlockRules::kWithStallPrediction, 60.0).first, 4.0);
  EXPECT_DOUBLE_EQ(still.first_deadlock(DeadlockRules::kSpeedAndProgress, 60.0).first, 20.0);
  ExecutiveParameters off = defaults();  // stall_window_s = 0: the portfolio's run keeps (a) and (b) alone
  off.stall_window_s = 0.0;
  EXPECT_DOUBLE_EQ(still.first_deadlock(DeadlockRules::kWithStallPrediction, 60.0, off).first, 20.0);
}

TEST(StallPrediction, SlowButSteadyProgressIsNotInterrupted) {
  // A constant 3 mm/s straight at the goal (0.06 m in 20 s, below δ all along): no rule, old or new, fires.
  const Rows constant{[](double t) { return 2.0 - 0.003 * t; }, [](double) { return Vec2(0.003, 0.0); }};
  EXPECT_TRUE(std::isnan(constant.first_deadlock(DeadlockRules::kWithStallPrediction, 300.0).first));
  EXPECT_TRUE(std::isnan(constant.first_deadlock(DeadlockRules::kSpeedAndProgress, 300.0).first));
  // The goals' own pull, d = 3 e^{−0.011 t} (k_goal with the law's 1 + 1/k_v), with the wobble the
  // disturbance leaves on it (0.1 % of d at 0.5 rad/s), from 3 m to 1.1 m in 90 s.
  const auto free = [](double t) { return 3.0 * std::exp(-0.011 * t) * (1.0 + 1e-3 * std::sin(0.5 * t)); };
  const Rows approach{free, [&](double t) { return Vec2(0.011 * free(t), 0.0); }};
  EXPECT_TRUE(std::isnan(approach.first_deadlock(DeadlockRules::kWithStallPrediction, 90.0).first));
  EXPECT_TRUE(std::isnan(approach.first_deadlock(DeadlockRules::kSpeedAndProgress, 90.0).first));
}

TEST(StallPrediction, AFreeApproachIsDeclaredWhereRuleBWouldBeAndNotFarther) {
  // The same approach from 0.6 m: rule (b) fires once 20 s bring less than 0.05 m (d ≲ 0.25 m, then 20 s
  // on), rule (c) as d comes to that, and never while d is above 0.3 m.
  const Rows approach{[](double t) { return 0.6 * std::exp(-0.011 * t); },
                      [](double t) { return Vec2(0.011 * 0.6 * std::exp(-0.011 * t), 0.0); }};
  const double predicted = approach.first_deadlock(DeadlockRules::kWithStallPrediction, 300.0).first;
  const double old = approach.first_deadlock(DeadlockRules::kSpeedAndProgress, 300.0).first;
  EXPECT_LT(0.6 * std::exp(-0.011 * predicted), 0.3);
  EXPECT_GT(0.6 * std::exp(-0.011 * predicted), 0.2);
  EXPECT_NEAR(old - predicted, 20.0, 1.0);
}

TEST(StallPrediction, OneRobotStillApproachingKeepsTheOthersFromBeingDeclared) {
  // Robot 0 at rest 1.5 m from its goal, robot 1 on its way (0.05 m/s): as rule (b), every unarrived robot
  // must be predicted stalled; robot 2 at its goal does not count.
  DeadlockDetector d(defaults(), {Vec2(10.0, 0.0), Vec2(0.0, 10.0), Vec2(5.0, 5.0)},
                     DeadlockRules::kWithStallPrediction);
  const auto x = [](double t) { return std::vector<Vec2>{Vec2(8.5, 0.0), Vec2(0.0, 0.05 * t), Vec2(5.0, 5.0)}; };
  const std::vector<Vec2> v{Vec2(0.0, 0.0), Vec2(0.0, 0.05), Vec2(0.0, 0.0)};
  d.restart(0.0, x(0.0), v);
  for (double t = 0.25; t <= 19.0; t += 0.25) EXPECT_FALSE(d.observe(t, x(t), v)) << t;
}

// executive.stall_window_s is written only away from its default, so that every record written before it
// (the paper's configuration's among them) keeps its bytes; it reads back, and a negative one is refused.
TEST(StallPrediction, TheWindowIsWrittenOnlyAwayFromItsDefaultAndReadBack) {
  Parameters p;
  EXPECT_FALSE(parameters_to_json(p).at("executive").contains("stall_window_s"));
  p.executive.stall_window_s = 3.0;
  const nlohmann::json written = parameters_to_json(p);
  EXPECT_EQ(written.at("executive").at("stall_window_s"), 3.0);
  JsonObjectReader reader(written, "(test)", "parameters");
  EXPECT_EQ(parameters_from_json(reader).executive.stall_window_s, 3.0);
  const nlohmann::json negative = nlohmann::json::parse(R"({"executive": {"stall_window_s": -1}})");
  JsonObjectReader bad(negative, "s.json", "parameters");
  try {
    (void)parameters_from_json(bad);
    FAIL() << "a negative window was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stall_window_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace certnav
