#include "certnav/analysis/safety_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace certnav {

SafetyMonitor::SafetyMonitor(const ObstacleGeometry& geometry, std::vector<double> radii, double between_share)
    : geometry_(geometry),
      radii_(std::move(radii)),
      between_share_(between_share),
      cache_(geometry, radii_.size()),
      reach_(radii_.size()),
      derivatives_(radii_.size()) {}

void SafetyMonitor::record(const ClearanceSnapshot& c, double t, std::vector<MonitorEvent>& events) {
  const double obstacle = c.min_obstacle();
  if (obstacle < min_obstacle_m_) {
    min_obstacle_m_ = obstacle;
    min_obstacle_robot_ = c.min_obstacle_robot();
  }
  if (c.robot_m < min_robot_m_) {
    min_robot_m_ = c.robot_m;
    min_robot_pair_ = {c.robot_a, c.robot_b};
  }
  if (!(obstacle > 0.0)) {
    ++violations_;
    events.push_back(
        {t, EventType::kUnsafe, {c.min_obstacle_robot()}, obstacle, "robot disc meets the exact obstacles"});
  }
  if (radii_.size() > 1 && !(c.robot_m > 0.0)) {
    ++violations_;
    events.push_back({t, EventType::kUnsafe, {c.robot_a, c.robot_b}, c.robot_m, "robot discs overlap"});
  }
}

void SafetyMonitor::start(const std::vector<Vec2>& x, std::vector<MonitorEvent>& events) {
  x_now_ = x;
  clear_now_ = cache_.measure(x, radii_);
  record(clear_now_, 0.0, events);
}

void SafetyMonitor::at_step(double t_before, double t, const std::vector<Vec2>& x, double last_step,
                            std::vector<MonitorEvent>& events) {
  x_prev_ = std::move(x_now_);
  clear_prev_ = std::move(clear_now_);
  x_now_ = x;
  clear_now_ = cache_.measure(x, radii_);
  record(clear_now_, t, events);
  const double h = t - t_before;
  if (h > last_step * (1.0 + 1e-9) + 1e-12 * (1.0 + std::fabs(t))) {
    ++violations_;
    events.push_back(
        {t, EventType::kUnsafeBetweenSteps, {}, h - last_step, "interval spans more than one integrator step"});
  }
}

void SafetyMonitor::between_steps(double t_before, double t, const StepPolynomial& polynomial,
                                  std::vector<MonitorEvent>& events) {
  const BetweenSteps between = prove_between(t_before, t, clear_prev_, clear_now_, x_prev_, x_now_, polynomial, 10);
  min_obstacle_between_m_ = std::min(min_obstacle_between_m_, between.obstacle_m);
  min_robot_between_m_ = std::min(min_robot_between_m_, between.robot_m);
  if (!(between.obstacle_m > 0.0)) {
    ++violations_;
    events.push_back({t,
                      EventType::kUnsafeBetweenSteps,
                      {between.obstacle_robot},
                      between.obstacle_m,
                      "obstacle clearance not proven between steps"});
  }
  if (radii_.size() > 1 && !(between.robot_m > 0.0)) {
    ++violations_;
    events.push_back({t,
                      EventType::kUnsafeBetweenSteps,
                      {between.robot_a, between.robot_b},
                      between.robot_m,
                      "robot clearance not proven between steps"});
  }
}

void SafetyMonitor::margin_reached_zero(double t, int robot, std::vector<MonitorEvent>& events) {
  ++violations_;
  events.push_back({t, EventType::kMarginZero, {robot}, 0.0, "a barrier margin d_ij or d_ik reached zero"});
}

// Lower bounds over [ta, tb] from the ends and the polynomial's reach (its derivatives at tb); where
// that is inconclusive (not above between_share_ of the ends' clearance), bisect on the same polynomial (exact
// clearances at the midpoint) up to `depth` times.
BetweenSteps SafetyMonitor::prove_between(double ta, double tb, const ClearanceSnapshot& ca,
                                          const ClearanceSnapshot& cb, const std::vector<Vec2>& xa,
                                          const std::vector<Vec2>& xb, const StepPolynomial& polynomial, int depth) {
  const std::size_t n = radii_.size();
  const int order = polynomial.order();
  for (auto& d : derivatives_) d.assign(static_cast<std::size_t>(order), Vec2::Zero());
  for (int k = 1; k <= order; ++k) {
    polynomial.position_derivative(tb, k, derivative_k_);
    for (std::size_t i = 0; i < n; ++i) derivatives_[i][static_cast<std::size_t>(k - 1)] = derivative_k_[i];
  }
  for (std::size_t i = 0; i < n; ++i) reach_[i] = polynomial_reach(derivatives_[i], tb - ta);
  const BetweenSteps whole = clearance_between(ca, cb, reach_, xa, xb, radii_, pair_sweep_);
  const auto target = [&](double a, double b) { return between_share_ > 0.0 ? between_share_ * std::min(a, b) : 0.0; };
  const bool obstacles = whole.obstacle_m > target(ca.min_obstacle(), cb.min_obstacle());
  if ((obstacles && (n < 2 || whole.robot_m > target(ca.robot_m, cb.robot_m))) || depth == 0) return whole;
  const double tm = 0.5 * (ta + tb);
  std::vector<Vec2> xm;
  polynomial.position_derivative(tm, 0, xm);
  const ClearanceSnapshot cm = measure_clearances(geometry_, xm, radii_);
  const BetweenSteps left = prove_between(ta, tm, ca, cm, xa, xm, polynomial, depth - 1);
  const BetweenSteps right = prove_between(tm, tb, cm, cb, xm, xb, polynomial, depth - 1);
  BetweenSteps out = left.obstacle_m < right.obstacle_m ? left : right;
  const BetweenSteps& pairs = left.robot_m < right.robot_m ? left : right;
  out.robot_m = pairs.robot_m;
  out.robot_a = pairs.robot_a;
  out.robot_b = pairs.robot_b;
  return out;
}

}  // namespace certnav
