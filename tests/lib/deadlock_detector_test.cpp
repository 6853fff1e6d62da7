// DESIGN §2's two deadlock rules, each alone, on rows of positions and velocities as the executive feeds
// them and `certnav check` replays them.
#include "certnav/lib/deadlock_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace certnav
