#include "certnav/analysis/lyapunov_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace certnav {

LyapunovMonitor::LyapunovMonitor(const FieldPolicy& policy, const IntegratorParameters& integrator)
    : policy_(policy), rtol_(integrator.rtol), atol_(integrator.atol) {}

void LyapunovMonitor::restart(double v) {
  v_prev_ = v;
  q_prev_ = 0.0;
}

double LyapunovMonitor::excess(double v_a, double q_a, double v_b, double q_b, double extra) const {
  const double dq = q_b - q_a;
  const double tol = 100.0 * rtol_ * (std::fabs(v_a) + std::fabs(v_b) + std::fabs(dq)) + 100.0 * atol_ + extra;
  return (v_b - v_a) - dq - tol;
}

double LyapunovMonitor::integration_tolerance(const std::vector<Vec2>& x, const std::vector<Vec2>& velocity,
                                              const std::vector<Vec2>& v_ref, bool full) const {
  const std::size_t n = x.size();
  double propagated = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    propagated += (v_ref[i].norm() + (velocity[i] - v_ref[i]).norm()) * (atol_ + rtol_ * x[i].norm());
  if (!full) return 100.0 * propagated;
  std::vector<Vec2> ev(n), unused, hessian_ev;
  for (std::size_t i = 0; i < n; ++i) ev[i] = velocity[i] - v_ref[i];
  policy_.reference_velocity(x, ev, unused, hessian_ev);
  double with_hessian = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    with_hessian += std::sqrt(2.0) * ((v_ref[i] + hessian_ev[i]).norm() * (atol_ + rtol_ * x[i].norm()) +
                                      ev[i].norm() * (atol_ + rtol_ * velocity[i].norm()));
  }
  return 100.0 * std::max(propagated, with_hessian);
}

void LyapunovMonitor::observe(double t, double v, double q, const std::vector<Vec2>& x,
                              const std::vector<Vec2>& velocity, const std::vector<Vec2>& v_ref,
                              std::vector<MonitorEvent>& events) {
  double extra = integration_tolerance(x, velocity, v_ref, false);
  if (excess(v_prev_, q_prev_, v, q, extra) > 0.0) extra = integration_tolerance(x, velocity, v_ref, true);
  const double e = excess(v_prev_, q_prev_, v, q, extra);
  max_excess_ = std::max(max_excess_, e);
  if (e > 0.0) {
    ++violations_;
    events.push_back({t, EventType::kLyapunovViolation, {}, e, "V(t_b) - V(t_a) exceeds the integral of its bound"});
  }
  v_prev_ = v;
  q_prev_ = q;
}

}  // namespace certnav
