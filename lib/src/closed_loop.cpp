#include "certnav/lib/closed_loop.hpp"

#include "certnav/lib/deadlock_detector.hpp"

#include <algorithm>
#include <cmath>

namespace certnav {

ClosedLoop::ClosedLoop(const FieldPolicy& policy, const Disturbance& disturbance, ControlLaw law,
                       const Parameters& parameters, std::vector<Vec2> goals, double rho_m)
    : policy_(policy),
      disturbance_(disturbance),
      law_(law),
      goals_(std::move(goals)),
      goal_tolerance_m_(parameters.executive.goal_tolerance_m),
      deadlock_speed_m_s_(parameters.executive.deadlock_speed_m_s),
      lambda_(parameters.disturbance.lambda),
      rho_m_(rho_m),
      law_rho_m_(rho_m * parameters.ppc.stress_funnel_factor),
      input_gain_(parameters.plant.input_gain),
      ppc_k_(parameters.ppc.k),
      ppc_kv_(parameters.ppc.k_v) {}

EscapeMotion escape_motion(std::vector<std::vector<Vec2>> path, std::vector<int> moving, std::vector<Vec2> positions,
                           double t, double path_speed_m_s) {
  TimedPath timed(std::move(path), path_speed_m_s);
  const double end = t + timed.duration_s() + EscapeMotion::kSettle_s;
  return {std::move(timed), std::move(moving), std::move(positions), t, end};
}

void ClosedLoop::unpack(const double* y) {
  const std::size_t n = goals_.size();
  x_.resize(n);
  v_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    x_[i] = {y[4 * i], y[4 * i + 1]};
    v_[i] = {y[4 * i + 2], y[4 * i + 3]};
  }
}

void ClosedLoop::begin_escape(EscapeMotion motion) {
  slot_.assign(goals_.size(), -1);
  for (std::size_t m = 0; m < motion.moving.size(); ++m)
    slot_[static_cast<std::size_t>(motion.moving[m])] = static_cast<int>(m);
  escape_.emplace(std::move(motion));
}

PpcReference ClosedLoop::reference(std::size_t i, double t) const {
  if (slot_[i] < 0) return {escape_->hold[i], Vec2::Zero(), Vec2::Zero()};
  return escape_->path.at(static_cast<std::size_t>(slot_[i]), t - escape_->start_s);
}

// ẏ = [v, g u + f] (g = 1 unless the plant's input gain is given). Returns false where the law is undefined (a tracking
// error outside its funnel): CVODE then retries the step smaller (a recoverable failure), so the numerical solution
// never jumps across.
// ẋ_i = v_i, v̇_i = g_i u_i + f_i(t, v_i) into ydot.
void ClosedLoop::write_acceleration(std::size_t i, double t, const Vec2& u, double* ydot) const {
  const Vec2 a = (i < input_gain_.size() ? Vec2(input_gain_[i] * u) : u) + disturbance_.force(i, t, v_[i]);
  ydot[4 * i] = v_[i].x();
  ydot[4 * i + 1] = v_[i].y();
  ydot[4 * i + 2] = a.x();
  ydot[4 * i + 3] = a.y();
}

// Robot i tracking its escape's reference with PPC, into ydot; whether its error is inside the law's funnel.
bool ClosedLoop::track(std::size_t i, double t, double* ydot) const {
  const PpcOutput out = ppc_control(ppc_k_, ppc_kv_, law_rho_m_, x_[i], v_[i], reference(i, t));
  write_acceleration(i, t, out.u, ydot);
  return out.funnel_margin_m > 0.0;
}

bool ClosedLoop::derivative(double t, const double* y, double* ydot) {
  unpack(y);
  if (escape_) {
    bool inside = true;
    for (std::size_t i = 0; i < x_.size(); ++i) inside = track(i, t, ydot) && inside;
    return inside;
  }
  policy_.control(law_, x_, v_, control_);
  for (std::size_t i = 0; i < x_.size(); ++i) write_acceleration(i, t, control_.u[i], ydot);
  return true;
}

bool ClosedLoop::derivative_of(const std::vector<std::size_t>& robots, double t, const double* y, double* ydot) {
  unpack(y);
  if (escape_) {
    bool inside = true;
    for (std::size_t i : robots) inside = track(i, t, ydot) && inside;
    return inside;
  }
  policy_.control_of(law_, robots, x_, v_, control_);
  for (std::size_t i : robots) write_acceleration(i, t, control_.u[i], ydot);
  return true;
}

std::vector<Vec2> ClosedLoop::accelerations(double t, const std::vector<Vec2>& x, const std::vector<Vec2>& v) {
  std::vector<double> y, ydot(4 * x.size());
  y.reserve(4 * x.size());
  for (std::size_t i = 0; i < x.size(); ++i) y.insert(y.end(), {x[i].x(), x[i].y(), v[i].x(), v[i].y()});
  derivative(t, y.data(), ydot.data());
  std::vector<Vec2> a(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) a[i] = {ydot[4 * i + 2], ydot[4 * i + 3]};
  return a;
}

double ClosedLoop::quadrature(double /*t*/, const double* y) {
  if (escape_) return 0.0;  // the field's Lyapunov monitor covers field phases only
  unpack(y);
  policy_.reference_velocity(x_, v_, control_.v_ref, control_.v_ref_dot);
  return policy_.lyapunov_rate_bound(v_, control_.v_ref, lambda_);
}

int ClosedLoop::root_count() const {
  return static_cast<int>(escape_ ? EscapeRootLayout{goals_.size()}.count() : FieldRootLayout{goals_.size()}.count());
}

void ClosedLoop::roots(double t, const double* y, double* g) {
  unpack(y);
  const std::size_t n = x_.size();
  if (escape_) {
    const EscapeRootLayout root{n};
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 e = x_[i] - reference(i, t).position;
      g[root.funnel_x(i)] = rho_m_ - std::fabs(e.x());
      g[root.funnel_y(i)] = rho_m_ - std::fabs(e.y());
    }
    return;
  }
  const FieldRootLayout root{n};
  for (std::size_t i = 0; i < n; ++i) {
    g[root.arrival(i)] = (x_[i] - goals_[i]).squaredNorm() - goal_tolerance_m_ * goal_tolerance_m_;
  }
  // (the deadlock rules start their low-speed spell where this crosses zero: one function for both)
  g[root.low_speed()] = DeadlockDetector::low_speed_root(v_, deadlock_speed_m_s_);
  policy_.min_margins(x_, margins_);
  for (std::size_t i = 0; i < n; ++i) g[root.barrier(i)] = margins_[i];
}

}  // namespace certnav
