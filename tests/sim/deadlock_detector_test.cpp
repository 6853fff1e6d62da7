// DESIGN §2's two deadlock rules, each alone.
#include "deadlock_detector.hpp"

#include <gtest/gtest.h>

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

TEST(DeadlockDetector, LowSpeedForTheDwellTimeIsADeadlock) {
  DeadlockDetector d(rules(), {{10.0, 0.0}, {0.0, 0.0}});
  const std::vector<Vec2> x{{0.0, 0.0}, {0.0, 0.0}};  // robot 1 has arrived
  d.restart(0.0, x);
  d.speeds_fell_below_threshold(1.0);
  EXPECT_FALSE(d.observe(2.5, x, 0.001));  // slow for 1.5 s < 2 s
  const auto deadlock = d.observe(3.0, x, 0.001);
  ASSERT_TRUE(deadlock);
  EXPECT_EQ(deadlock->stuck, std::vector<int>{0});
  EXPECT_NE(deadlock->reason.find("every speed below"), std::string::npos);
}

TEST(DeadlockDetector, SpeedingUpEndsTheLowSpeedSpell) {
  DeadlockDetector d(rules(), {{10.0, 0.0}});
  std::vector<Vec2> x{{0.0, 0.0}};
  d.restart(0.0, x);
  d.speeds_fell_below_threshold(1.0);
  x[0].x() = 0.5;
  EXPECT_FALSE(d.observe(1.5, x, 0.02));  // faster than δ again
  x[0].x() = 1.0;
  EXPECT_FALSE(d.observe(3.5, x, 0.001));  // the spell restarts only with the next root
}

TEST(DeadlockDetector, NoProgressWithinTheWindowIsADeadlockEvenWhenMoving) {
  DeadlockDetector d(rules(), {{10.0, 0.0}});
  d.restart(0.0, {{0.0, 0.0}});
  // Robot 0 circles at speed 1 m/s around the same spot, never closer than 0.05 m to its goal's distance.
  std::optional<Deadlock> deadlock;
  double t = 0.0;
  for (; t <= 12.0 && !deadlock; t += 0.25) deadlock = d.observe(t, {{0.01 * std::sin(t), 0.5 * std::cos(t)}}, 1.0);
  ASSERT_TRUE(deadlock);
  EXPECT_GE(t, 10.0);
  EXPECT_NE(deadlock->reason.find("closer to its goal"), std::string::npos);
}

TEST(DeadlockDetector, SteadyProgressIsNoDeadlockAndARestartClearsTheWindow) {
  DeadlockDetector d(rules(), {{100.0, 0.0}});
  d.restart(0.0, {{0.0, 0.0}});
  for (double t = 0.0; t <= 30.0; t += 0.25) EXPECT_FALSE(d.observe(t, {{0.1 * t, 0.0}}, 0.1)) << t;
  d.restart(30.0, {{3.0, 0.0}});
  EXPECT_FALSE(d.observe(39.0, {{3.0, 0.0}}, 0.1));  // 9 s of no progress: inside the window
  EXPECT_TRUE(d.observe(41.0, {{3.0, 0.0}}, 0.1));
}

}  // namespace
}  // namespace certnav
