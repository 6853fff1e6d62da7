#pragma once
// Safety (DESIGN §4): at every accepted step, each robot disc's exact clearance to the exact obstacles
// and to every other robot; between steps, a rigorous lower bound along the integrator's interpolating
// polynomial (clearance.hpp), bisected on the same polynomial where the bound is inconclusive; and the
// barrier margins d_ij, d_ik reaching zero (the integrator's root functions). What it proves is the
// clearance of the computed (interpolated) trajectory.

#include "certnav/analysis/clearance.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/lib/obstacle_geometry.hpp"

#include <array>
#include <vector>

namespace certnav {

/// \brief The integrator's polynomial over its last accepted step (dense output), robot positions only.
class StepPolynomial {
 public:
  virtual ~StepPolynomial() = default;
  /// \brief Its degree q.
  [[nodiscard]] virtual int order() const = 0;
  /// \brief d^k/dt^k of every robot's position at t (k = 0: the positions).
  virtual void position_derivative(double t, int k, std::vector<Vec2>& out) const = 0;
};

class SafetyMonitor {
 public:
  /// \param between_share between steps, bisect until the bound exceeds this share of the lesser clearance at
  /// the step's ends (0: until it is positive). The check asks for more than the run (half): its bound on the
  /// cubic through the rows must leave room for the distance of the proven solution X from that cubic.
  SafetyMonitor(const ObstacleGeometry& geometry, std::vector<double> radii, double between_share = 0.0);

  /// \brief The first state (t = 0).
  void start(const std::vector<Vec2>& x, std::vector<MonitorEvent>& events);
  /// \brief The accepted step [t_before, t] ending at positions x; `last_step` is the integrator's
  /// last internal step (the interval must lie within one polynomial, else nothing is proven).
  void at_step(double t_before, double t, const std::vector<Vec2>& x, double last_step,
               std::vector<MonitorEvent>& events);
  /// \brief The same step's interior, proven on the polynomial (after at_step).
  void between_steps(double t_before, double t, const StepPolynomial& polynomial, std::vector<MonitorEvent>& events);
  /// \brief The root function of robot i's barrier margins (min d_ij, d_ik) reached zero.
  void margin_reached_zero(double t, int robot, std::vector<MonitorEvent>& events);

  [[nodiscard]] long violations() const { return violations_; }
  [[nodiscard]] double min_obstacle_m() const { return min_obstacle_m_; }
  [[nodiscard]] int min_obstacle_robot() const { return min_obstacle_robot_; }
  [[nodiscard]] double min_robot_m() const { return min_robot_m_; }
  [[nodiscard]] std::array<int, 2> min_robot_pair() const { return min_robot_pair_; }
  [[nodiscard]] double min_obstacle_between_m() const { return min_obstacle_between_m_; }
  [[nodiscard]] double min_robot_between_m() const { return min_robot_between_m_; }

 private:
  void record(const ClearanceSnapshot& c, double t, std::vector<MonitorEvent>& events);
  BetweenSteps prove_between(double ta, double tb, const ClearanceSnapshot& ca, const ClearanceSnapshot& cb,
                             const std::vector<Vec2>& xa, const std::vector<Vec2>& xb, const StepPolynomial& polynomial,
                             int depth);

  const ObstacleGeometry& geometry_;
  std::vector<double> radii_;
  double between_share_;
  ClearanceCache cache_;
  // the last two steps
  std::vector<Vec2> x_prev_, x_now_;
  ClearanceSnapshot clear_prev_, clear_now_;
  // scratch of the polynomial's reach
  std::vector<double> reach_;
  std::vector<std::vector<Vec2>> derivatives_;
  std::vector<Vec2> derivative_k_;
  SweepOrder pair_sweep_;  // the robots by x at the start of the step being proven
  long violations_ = 0;
  double min_obstacle_m_ = 1e300;
  int min_obstacle_robot_ = -1;
  double min_robot_m_ = 1e300;
  std::array<int, 2> min_robot_pair_{-1, -1};
  double min_obstacle_between_m_ = 1e300;
  double min_robot_between_m_ = 1e300;
};

}  // namespace certnav
