// The integrator room against closed forms: a linear system against its matrix exponential, the
// quadrature of a known integrand, a root at a known time, dense output, and a restart.
#include "cvode_stepper.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>

namespace certnav {
namespace {

// ẏ = A y with A a damped rotation; q̇ = y₀; one root g = y₀ − ½ (downward: y₀ starts at 1).
class Linear final : public OdeSystem {
 public:
  Eigen::Matrix2d a{{-0.3, 2.0}, {-2.0, -0.3}};
  bool fail_after = false;
  bool derivative(double, const double* y, double* ydot) override {
    const Eigen::Vector2d d = a * Eigen::Vector2d(y[0], y[1]);
    ydot[0] = d[0];
    ydot[1] = d[1];
    return true;
  }
  double quadrature(double, const double* y) override { return y[0]; }
  [[nodiscard]] int root_count() const override { return 1; }
  void roots(double, const double* y, double* g) override { g[0] = y[0] - 0.5; }
};

IntegratorParameters tight(const std::string& solver) {
  IntegratorParameters p;
  p.solver = solver;
  p.rtol = 1e-10;
  p.atol = 1e-12;
  p.max_step_s = 0.1;
  return p;
}

class CvodeStepperSolvers : public ::testing::TestWithParam<std::string> {};

TEST_P(CvodeStepperSolvers, MatchesTheMatrixExponentialAndItsIntegral) {
  Linear system;
  const Eigen::Vector2d y0(1.0, 0.0);
  CvodeStepper stepper(system, {y0[0], y0[1]}, tight(GetParam()), {false, 0.1, 5.0});
  double t = 0.0;
  int steps = 0, root_returns = 0;
  bool root_seen = false;
  double root_t = 0.0;
  while (t < 5.0) {
    const StepOutcome s = stepper.step(5.0, t);
    ASSERT_TRUE(s.ok) << s.failure;
    ASSERT_GT(s.t, t);
    t = s.t;
    ++steps;
    const Eigen::Vector2d exact = (system.a * t).exp() * y0;
    EXPECT_NEAR(stepper.state()[0], exact[0], 1e-7) << "t = " << t;
    EXPECT_NEAR(stepper.state()[1], exact[1], 1e-7) << "t = " << t;
    root_returns += s.root ? 1 : 0;
    if (s.root && !root_seen) {
      root_seen = true;
      root_t = t;
      EXPECT_EQ(stepper.roots_found()[0], -1);  // a downward crossing
    }
  }
  EXPECT_GT(steps, 10);
  // ∫₀ᵗ e^{Aτ} dτ y₀ = A⁻¹ (e^{At} − I) y₀, its first component.
  const Eigen::Vector2d integral = system.a.inverse() * (((system.a * t).exp() - Eigen::Matrix2d::Identity()) * y0);
  EXPECT_NEAR(stepper.quadrature(), integral[0], 1e-7);
  // The first time y₀ = ½ (e^{−0.3t} cos 2t = ½), found by bisection on the closed form.
  ASSERT_TRUE(root_seen);
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (lo + hi);
    (std::exp(-0.3 * mid) * std::cos(2.0 * mid) > 0.5 ? lo : hi) = mid;
  }
  EXPECT_NEAR(root_t, lo, 1e-7);
  const StepperCounters c = stepper.counters();
  EXPECT_EQ(c.steps, steps - root_returns);  // a return at a root is inside a step, not a new one
  EXPECT_GE(c.rhs_calls, c.rhs_evaluations);
}
INSTANTIATE_TEST_SUITE_P(Solvers, CvodeStepperSolvers, ::testing::Values("bdf-dense", "bdf-spgmr", "adams"));

TEST(CvodeStepper, DenseOutputInterpolatesTheLastStepAndItsDerivative) {
  Linear system;
  const Eigen::Vector2d y0(1.0, 0.0);
  CvodeStepper stepper(system, {1.0, 0.0}, tight("bdf-dense"), {false, 0.1, 5.0});
  double t = 0.0;
  for (int k = 0; k < 30; ++k) t = stepper.step(5.0, t).t;
  const double mid = t - 0.5 * stepper.last_step();
  std::vector<double> y, dy;
  stepper.dense_output(mid, 0, y);
  stepper.dense_output(mid, 1, dy);
  const Eigen::Vector2d exact = (system.a * mid).exp() * y0;
  const Eigen::Vector2d slope = system.a * exact;
  EXPECT_NEAR(y[0], exact[0], 1e-6);
  EXPECT_NEAR(dy[1], slope[1], 1e-5);
  EXPECT_GE(stepper.last_order(), 1);
}

TEST(CvodeStepper, ARestartKeepsTheStateAndResetsTheQuadrature) {
  Linear system;
  CvodeStepper stepper(system, {1.0, 0.0}, tight("bdf-spgmr"), {false, 0.1, 5.0});
  double t = 0.0;
  while (t < 1.0) t = stepper.step(5.0, t).t;
  const double y_before = stepper.state()[0];
  stepper.restart(t, {true, 0.01, 2.0});
  EXPECT_EQ(stepper.state()[0], y_before);
  const StepOutcome s = stepper.step(5.0, t);
  ASSERT_TRUE(s.ok);
  EXPECT_LE(s.t - t, 0.01 + 1e-15);  // the new step cap
  EXPECT_NEAR(stepper.quadrature(), y_before * (s.t - t), 1e-4);
  while (t < 2.0) t = stepper.step(5.0, t).t;
  EXPECT_DOUBLE_EQ(t, 2.0);  // the stop time
}

// A right-hand side that is not finite ends the run with CVODE's message, never silently.
class Exploding final : public OdeSystem {
 public:
  bool derivative(double t, const double*, double* ydot) override {
    ydot[0] = t > 0.5 ? std::nan("") : 1.0;
    return true;
  }
  double quadrature(double, const double*) override { return 0.0; }
  [[nodiscard]] int root_count() const override { return 0; }
  void roots(double, const double*, double*) override {}
};

TEST(CvodeStepper, ANonFiniteRightHandSideIsAFailureWithItsMessage) {
  Exploding system;
  CvodeStepper stepper(system, {0.0}, tight("bdf-dense"), {false, 0.1, 5.0});
  double t = 0.0;
  StepOutcome s;
  for (int k = 0; k < 1000 && (s = stepper.step(5.0, t)).ok; ++k) t = s.t;
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.failure.find("right-hand side"), std::string::npos) << s.failure;  // CVODE's message, with the time
  EXPECT_LT(t, 0.5 + 1e-9);
}

}  // namespace
}  // namespace certnav
