// The field policy: the C² switch, v_r = −∇Φ, and the forward-mode v̇_r against finite differences.
#include "certnav/lib/field_policy.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace certnav {
namespace {

TEST(SwitchBeta, IsTwiceContinuouslyDifferentiableAtTheSensingRadius) {
  const double y = 0.3, bar = 1.0, h = 1e-6;
  // The jumps across y of β, β', β'' vanish as h → 0 (like h³, h², h): no jump survives at y itself.
  for (const double step : {1e-4, 1e-5, 1e-6}) {
    const SwitchValue left = switch_beta(y - step, y, bar);
    const SwitchValue right = switch_beta(y + step, y, bar);
    EXPECT_LE(std::fabs(left.value - right.value), 2.0 / (y * y * y) * step * step * step + 1e-15);
    EXPECT_LE(std::fabs(left.first - right.first), 4.0 / (y * y * y) * step * step);
    EXPECT_LE(std::fabs(left.second - right.second), 8.0 / (y * y * y) * step);
  }
  const SwitchValue left = switch_beta(y - h, y, bar);
  const SwitchValue right = switch_beta(y + h, y, bar);
  // Finite differences across y agree with the analytic derivatives (both zero there).
  EXPECT_NEAR((right.value - left.value) / (2 * h), 0.0, 1e-9);
  EXPECT_NEAR((right.first - left.first) / (2 * h), switch_beta(y, y, bar).second, 1e-4);
  // And inside (0, y), the analytic derivatives match finite differences of ϑ.
  const double d = 0.1;
  const SwitchValue at = switch_beta(d, y, bar);
  EXPECT_NEAR((switch_beta(d + h, y, bar).value - switch_beta(d - h, y, bar).value) / (2 * h), at.first, 1e-6);
  EXPECT_NEAR((switch_beta(d + h, y, bar).first - switch_beta(d - h, y, bar).first) / (2 * h), at.second, 1e-5);
  EXPECT_EQ(switch_beta(0.0, y, bar).value, 0.0);
  EXPECT_EQ(switch_beta(y, y, bar).value, bar);
}

// Three robots close together next to two discs: every barrier is active.
struct Cluster {
  // Wide barriers (σ = σ_o = 0.05 m², s̲ = 0.5 m², s̲_o = 0.3 m²) so that every barrier below is active.
  FieldParameters p = [] {
    FieldParameters q;
    q.sigma_m2 = q.sigma_o_m2 = 0.05;
    q.sensing_m2 = 0.5;
    q.sensing_obstacle_m2 = 0.3;
    return q;
  }();
  FieldPolicy policy{p, {0.3, 0.3, 0.2}, {{5, 0}, {-5, 1}, {0, 6}}, {{{0.95, 0.0}, 0.5}, {{-0.5, 1.1}, 0.4}}};
  std::vector<Vec2> x{{0.0, 0.0}, {0.2, 0.75}, {-0.55, 0.1}};
  std::vector<Vec2> v{{0.3, -0.1}, {-0.2, 0.05}, {0.1, 0.4}};
};

TEST(FieldPolicy, ReferenceVelocityIsMinusTheGradientOfThePotential) {
  Cluster c;
  std::vector<Vec2> vr, vr_dot;
  c.policy.reference_velocity(c.x, c.v, vr, vr_dot);
  const double h = 1e-6;
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    for (int k = 0; k < 2; ++k) {
      std::vector<Vec2> plus = c.x, minus = c.x;
      plus[i][k] += h;
      minus[i][k] -= h;
      const double gradient = (c.policy.potential(plus) - c.policy.potential(minus)) / (2 * h);
      EXPECT_NEAR(vr[i][k], -gradient, 1e-5 * (1.0 + std::fabs(gradient))) << "robot " << i << " axis " << k;
    }
  }
  // The barriers are active, so this is not just the goal term.
  EXPECT_GT((vr[0] + c.p.k_goal * (c.x[0] - Vec2(5, 0))).norm(), 1e-3);
}

TEST(FieldPolicy, AutomaticDirectionalDerivativeMatchesFiniteDifferences) {
  Cluster c;
  std::vector<Vec2> vr, vr_dot, vr_plus, vr_minus, unused;
  c.policy.reference_velocity(c.x, c.v, vr, vr_dot);
  const double h = 1e-6;
  std::vector<Vec2> plus = c.x, minus = c.x;
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    plus[i] += h * c.v[i];
    minus[i] -= h * c.v[i];
  }
  c.policy.reference_velocity(plus, c.v, vr_plus, unused);
  c.policy.reference_velocity(minus, c.v, vr_minus, unused);
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    const Vec2 fd = (vr_plus[i] - vr_minus[i]) / (2 * h);
    EXPECT_NEAR((fd - vr_dot[i]).norm(), 0.0, 1e-5 * (1.0 + fd.norm())) << "robot " << i;
  }
  EXPECT_GT(vr_dot[0].norm(), 1e-3);
}

TEST(FieldPolicy, TheLawOfSomeRobotsIsTheirsInTheLawOfAll) {
  // control_of sums a robot's barrier terms in the order control does (its discs, then the others by index),
  // so the values agree to the bit; the entries of the robots left out are not touched.
  Cluster c;
  FieldPolicy::Control all, some;
  c.policy.control(ControlLaw::kCorrected, c.x, c.v, all);
  some.u.assign(3, Vec2(7.0, 7.0));
  c.policy.control_of(ControlLaw::kCorrected, {0, 2}, c.x, c.v, some);
  for (std::size_t i : {0U, 2U}) {
    EXPECT_EQ(some.u[i], all.u[i]) << "robot " << i;
    EXPECT_EQ(some.v_ref[i], all.v_ref[i]);
    EXPECT_EQ(some.v_ref_dot[i], all.v_ref_dot[i]);
  }
  EXPECT_EQ(some.u[1], Vec2(7.0, 7.0));
  // Robot 1's neighbours are both in range: its law alone is not its goal term, and moving robot 0 changes it.
  c.policy.control_of(ControlLaw::kPrinted, {1}, c.x, c.v, some);
  c.policy.control(ControlLaw::kPrinted, c.x, c.v, all);
  EXPECT_EQ(some.u[1], all.u[1]);
  std::vector<Vec2> moved = c.x;
  moved[0].x() += 0.05;
  FieldPolicy::Control other;
  c.policy.control_of(ControlLaw::kPrinted, {1}, moved, c.v, other);
  EXPECT_GT((other.u[1] - some.u[1]).norm(), 1e-6);
}

TEST(FieldPolicy, OneFreeRobotFollowsTheGoalTerm) {
  FieldParameters p;
  p.goal_speed_m_s = 0.0;  // (the paper's quadratic: the pull is −kγ everywhere)
  const FieldPolicy policy(p, {0.3}, {{1.0, 2.0}}, {});
  std::vector<Vec2> vr, vr_dot;
  policy.reference_velocity({{4.0, -2.0}}, {{0.5, 0.25}}, vr, vr_dot);
  EXPECT_DOUBLE_EQ(vr[0].x(), -p.k_goal * 3.0);
  EXPECT_DOUBLE_EQ(vr[0].y(), -p.k_goal * -4.0);
  EXPECT_DOUBLE_EQ(vr_dot[0].x(), -p.k_goal * 0.5);
}

// The goal pull bounded by c (FieldParameters::goal_speed_m_s): still −∇Φ with its exact directional
// derivative among active barriers, −kγ near the goal, and below c however far the goal is.
TEST(FieldPolicy, TheBoundedGoalPullIsMinusTheGradientAndStaysBelowItsBound) {
  Cluster c;
  c.p.k_goal = 0.3;
  c.p.goal_speed_m_s = 0.5;
  const FieldPolicy policy(c.p, {0.3, 0.3, 0.2}, {{5, 0}, {-5, 1}, {0, 6}}, {{{0.95, 0.0}, 0.5}, {{-0.5, 1.1}, 0.4}});
  std::vector<Vec2> vr, vr_dot, vr_plus, vr_minus, unused;
  policy.reference_velocity(c.x, c.v, vr, vr_dot);
  const double h = 1e-6;
  std::vector<Vec2> along_plus = c.x, along_minus = c.x;
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    for (int k = 0; k < 2; ++k) {
      std::vector<Vec2> plus = c.x, minus = c.x;
      plus[i][k] += h;
      minus[i][k] -= h;
      const double gradient = (policy.potential(plus) - policy.potential(minus)) / (2 * h);
      EXPECT_NEAR(vr[i][k], -gradient, 1e-5 * (1.0 + std::fabs(gradient))) << "robot " << i << " axis " << k;
    }
    along_plus[i] += h * c.v[i];
    along_minus[i] -= h * c.v[i];
  }
  policy.reference_velocity(along_plus, c.v, vr_plus, unused);
  policy.reference_velocity(along_minus, c.v, vr_minus, unused);
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    const Vec2 fd = (vr_plus[i] - vr_minus[i]) / (2 * h);
    EXPECT_NEAR((fd - vr_dot[i]).norm(), 0.0, 1e-5 * (1.0 + fd.norm())) << "robot " << i;
  }
  // One free robot: 1 mm from its goal the pull is kγ within 1e-6 of it; 100 m away it is just below c
  // (the unbounded pull would be 30 m/s).
  FieldParameters free = c.p;
  const FieldPolicy alone(free, {0.3}, {{0.0, 0.0}}, {});
  alone.reference_velocity({{1e-3, 0.0}}, {{0.0, 0.0}}, vr, vr_dot);
  EXPECT_NEAR(vr[0].x(), -0.3e-3, 1e-9);
  alone.reference_velocity({{100.0, 0.0}}, {{0.0, 0.0}}, vr, vr_dot);
  EXPECT_LT(vr[0].norm(), 0.5);
  EXPECT_GT(vr[0].norm(), 0.499);
}

TEST(FieldPolicy, MarginsAreTheSmallestActiveBarrierArgument) {
  Cluster c;
  std::vector<double> m;
  c.policy.min_margins(c.x, m);
  const double pair = (c.x[0] - c.x[2]).squaredNorm() - 0.25 - c.p.sigma_m2;
  EXPECT_LE(m[0], pair);
  EXPECT_GT(m[0], 0.0);
}

}  // namespace
}  // namespace certnav
