#include "trace_replay.hpp"

#include "certnav/lib/defect_enclosure.hpp"
#include "certnav/lib/disturbance.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

namespace certnav {
namespace {

std::vector<double> state_of(const RunTrace& trace, std::size_t k) {
  std::vector<double> y;
  y.reserve(4 * trace.x[k].size());
  for (std::size_t i = 0; i < trace.x[k].size(); ++i)
    y.insert(y.end(), {trace.x[k][i].x(), trace.x[k][i].y(), trace.v[k][i].x(), trace.v[k][i].y()});
  return y;
}

// The positions of the cubic Hermite interpolant of one step, as the safety monitor reads a step's
// polynomial: p(τ) = x_b + v_b τ + c₂τ² + c₃τ³ with τ = t − t_b, matching x and v at both rows.
class HermitePositions final : public StepPolynomial {
 public:
  explicit HermitePositions(StepCubic p) : p_(std::move(p)) {}
  [[nodiscard]] int order() const override { return 3; }
  void position_derivative(double t, int k, std::vector<Vec2>& out) const override {
    const double s = t - p_.tb;
    out.resize(p_.x.size());
    for (std::size_t i = 0; i < p_.x.size(); ++i) {
      switch (k) {
        case 0:
          out[i] = p_.x[i] + s * (p_.v[i] + s * (p_.c2[i] + s * p_.c3[i]));
          break;
        case 1:
          out[i] = p_.v[i] + s * (2.0 * p_.c2[i] + 3.0 * s * p_.c3[i]);
          break;
        case 2:
          out[i] = 2.0 * p_.c2[i] + 6.0 * s * p_.c3[i];
          break;
        case 3:
          out[i] = 6.0 * p_.c3[i];
          break;
        default:
          out[i] = Vec2::Zero();
      }
    }
  }

 private:
  StepCubic p_;  // (lib's defect_enclosure.hpp: the proof bounds X's distance from the same polynomial)
};

// The closed loop evaluated at one state: ẏ, and in field phases the Lyapunov bound with the actual
// disturbance and V.
struct Evaluation {
  bool defined = true;
  std::vector<double> ydot;
  double bound = 0.0;
  double v = 0.0;           ///< with_lyapunov only
  std::vector<Vec2> v_ref;  ///< with_lyapunov only
};

class Replay {
 public:
  Replay(const PreparedScene& prepared, const Funnel& funnel, ControlLaw law, std::uint64_t seed, const RunTrace& trace,
         const std::vector<ReplayEscape>& escapes)
      : p_(prepared.scene.parameters),
        trace_(trace),
        escapes_(escapes),
        n_(prepared.scene.robots.size()),
        policy_(p_.field, prepared.radii(), prepared.goals(), prepared.cover.discs),
        disturbance_(p_.disturbance, n_, seed),
        loop_(policy_, disturbance_, law, p_, prepared.goals(), funnel.rho_m),
        monitors_(make_run_monitors(prepared.world, prepared.radii(), policy_, p_, funnel.rho_m, kBetweenShare)),
        workspace_(prepared.world.workspace),
        radii_(prepared.radii()) {}

  ReplayFindings run();

 private:
  // Between rows, the clearance of the cubic is proven above half the lesser clearance at the step's ends
  // (bisected up to ten times): the proof's solution X lies within a few micrometres of the cubic, and its
  // clearance is the cubic's less that distance (run_check.cpp), which a bound merely positive would not cover.
  static constexpr double kBetweenShare = 0.5;

  std::optional<std::size_t> escape_of_step(std::size_t k) const;
  void enter_phase(std::optional<std::size_t> escape);
  Evaluation evaluate(double t, const std::vector<double>& y, bool with_lyapunov = false);
  /// A field phase begins at t with V = v: the replay's record of V and its bound (ReplayFindings::lyapunov)
  /// starts from v. (The Lyapunov monitor restarts through RunMonitors.)
  void restart_lyapunov_record(double t, double v) {
    q_ = 0.0;
    v_start_ = v;
    f_.lyapunov.push_back({t, v, v, true});
  }
  void step(std::size_t k);
  void check_barrier_margins(std::size_t k);
  std::vector<Vec2> forces(double t, const std::vector<Vec2>& v) const;

  const Parameters& p_;
  const RunTrace& trace_;
  const std::vector<ReplayEscape>& escapes_;
  std::size_t n_;
  FieldPolicy policy_;
  Disturbance disturbance_;
  ClosedLoop loop_;
  RunMonitors monitors_;
  ReplayFindings f_;
  std::optional<std::size_t> phase_;  // the escape being replayed, if any
  double q_ = 0.0;                    // ∫ bound over the current field phase
  double v_start_ = 0.0;              // V where the current field phase began
  std::vector<double> margins_;
  Box workspace_;
  std::vector<double> radii_;
};

std::optional<std::size_t> Replay::escape_of_step(std::size_t k) const {
  for (std::size_t e = 0; e < escapes_.size(); ++e) {
    if (escapes_[e].call_row < k && k <= escapes_[e].last_row) return e;
  }
  return std::nullopt;
}

void Replay::enter_phase(std::optional<std::size_t> escape) {
  phase_ = escape;
  if (escape) {
    loop_.begin_escape(escapes_[*escape].motion);
  } else {
    loop_.end_escape();
  }
}

std::vector<Vec2> Replay::forces(double t, const std::vector<Vec2>& v) const {
  std::vector<Vec2> f(n_);
  for (std::size_t i = 0; i < n_; ++i) f[i] = disturbance_.force(i, t, v[i]);
  return f;
}

Evaluation Replay::evaluate(double t, const std::vector<double>& y, bool with_lyapunov) {
  Evaluation e;
  e.ydot.resize(y.size());
  e.defined = loop_.derivative(t, y.data(), e.ydot.data());
  if (!phase_) {
    e.bound =
        policy_.lyapunov_rate_bound(loop_.velocities(), loop_.reference_velocities(), forces(t, loop_.velocities()));
    if (with_lyapunov) {
      e.v = loop_.lyapunov();
      e.v_ref = loop_.reference_velocities();
    }
  }
  return e;
}

// A row check of the replay's own (the run has root functions for it instead): the barrier margins
// d_ij, d_ik at a row where the field acts (a field row or a phase switch).
void Replay::check_barrier_margins(std::size_t k) {
  policy_.min_margins(trace_.x[k], margins_);
  for (double m : margins_) {
    if (m < f_.min_barrier_margin) {
      f_.min_barrier_margin = m;
      f_.min_barrier_row = k;
    }
  }
}

void Replay::step(std::size_t k) {
  const auto escape = escape_of_step(k);
  if (escape != phase_) enter_phase(escape);
  const double ta = trace_.t[k - 1], tb = trace_.t[k], h = tb - ta;
  const std::vector<double> ya = state_of(trace_, k - 1), yb = state_of(trace_, k);
  const Evaluation a = evaluate(ta, ya);
  const Evaluation b = evaluate(tb, yb, true);
  std::vector<double> ym(ya.size());
  std::vector<double> slope(ya.size());
  for (std::size_t c = 0; c < ya.size(); ++c) {
    ym[c] = 0.5 * (ya[c] + yb[c]) + h / 8.0 * (a.ydot[c] - b.ydot[c]);
    slope[c] = 1.5 * (yb[c] - ya[c]) / h - 0.25 * (a.ydot[c] + b.ydot[c]);
  }
  const Evaluation m = evaluate(0.5 * (ta + tb), ym);
  if (!a.defined || !b.defined || !m.defined) ++f_.undefined_steps;
  // The step's defect, per component in tolerances over the step: positions (ẋ = v, smooth in every
  // phase) and velocities (the law and the disturbance; stiff near a funnel's boundary) apart.
  StepDefect& velocity = phase_ ? f_.velocity_escape : f_.velocity_field;
  double step_position = 0.0, step_velocity = 0.0;
  for (std::size_t c = 0; c < ya.size(); ++c) {
    const double scale = p_.integrator.atol + p_.integrator.rtol * std::max(std::fabs(ya[c]), std::fabs(yb[c]));
    double defect = std::fabs(slope[c] - m.ydot[c]) * h / scale;
    if (std::isnan(defect)) defect = std::numeric_limits<double>::infinity();
    double& worst = c % 4 < 2 ? step_position : step_velocity;
    worst = std::max(worst, defect);
  }
  for (auto [kind, defect] :
       {std::pair<StepDefect*, double>{&f_.position, step_position}, {&velocity, step_velocity}}) {
    kind->steps.push_back(defect);
    if (!(defect <= kind->max)) {
      kind->max = defect;
      kind->row = k;
    }
  }
  // The monitors, fed as the run feeds them: the row's state, the interpolant between the rows, V and
  // its bound integrated by Simpson's rule (field), the certified path's references (escapes; the
  // trace has no root functions, the margin at the rows stands for them).
  const std::vector<Vec2>& xb = trace_.x[k];
  const std::vector<Vec2>& vb = trace_.v[k];
  LyapunovInputs lyapunov;
  FunnelInputs funnel;
  std::vector<Vec2> x_d;
  if (phase_) {
    x_d.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) x_d[i] = loop_.reference(i, tb).position;
    funnel = {&x_d, false};
  } else {
    q_ += h / 6.0 * (a.bound + 4.0 * m.bound + b.bound);
    lyapunov = {b.v, q_, &b.v_ref};
    f_.lyapunov.push_back({tb, b.v, v_start_ + q_, false});
  }
  std::vector<double> speed(n_);
  for (std::size_t i = 0; i < n_; ++i) speed[i] = std::hypot(vb[i].x(), vb[i].y());
  // The cubic between the rows, which the safety monitor proves clear of the obstacles and the workspace
  // margin is bounded on (run_check.cpp carries both to X).
  StepCubic cubic = step_cubic(ta, trace_.x[k - 1], trace_.v[k - 1], tb, xb, vb);
  const double inside = workspace_margin_on_cubic(cubic, ta, workspace_, radii_);
  if (inside < f_.min_workspace_margin_m) {
    f_.min_workspace_margin_m = inside;
    f_.min_workspace_row = k;
  }
  const double cap = phase_ ? std::min(p_.ppc.max_step_s, p_.integrator.max_step_s) : p_.integrator.max_step_s;
  monitors_.observe({.t_before = ta,
                     .t = tb,
                     .phase = phase_ ? StepPhase::kEscape : StepPhase::kField,
                     .x = xb,
                     .velocity = vb,
                     .polynomial = HermitePositions(std::move(cubic)),
                     .step_cap_s = cap,
                     .lyapunov = lyapunov,
                     .force = forces(tb, vb),
                     .speed = speed,
                     .funnel = funnel,
                     .events = f_.events});
  const bool switch_row = phase_ && k == escapes_[*phase_].last_row;
  if (!phase_ || switch_row) check_barrier_margins(k);
  if (switch_row) {  // the field resumes here: V and its integral start afresh
    enter_phase(std::nullopt);
    const double v = evaluate(tb, yb, true).v;
    monitors_.begin_field_phase(v);
    restart_lyapunov_record(tb, v);
  }
}

ReplayFindings Replay::run() {
  if (trace_.t.empty()) return f_;
  enter_phase(std::nullopt);
  const double v0 = evaluate(trace_.t[0], state_of(trace_, 0), true).v;
  monitors_.start(trace_.t[0], trace_.x[0], v0, f_.events);
  restart_lyapunov_record(trace_.t[0], v0);
  check_barrier_margins(0);
  for (std::size_t k = 1; k < trace_.t.size(); ++k) {
    if (!(trace_.t[k] > trace_.t[k - 1])) continue;  // (time must increase: a verdict of its own)
    step(k);
  }
  f_.monitors = monitors_.summary();
  f_.workspace_violations = monitors_.workspace.violations();
  if (const auto& first = monitors_.workspace.first_exit()) {
    f_.first_workspace_violation = fmt::format("robot {} at [{:.6g}, {:.6g}] (t = {}) leaves the workspace",
                                               first->robot, first->position.x(), first->position.y(), first->t);
  }
  return f_;
}

}  // namespace

double StepDefect::quantile(double q) const {
  if (steps.empty()) return 0.0;
  std::vector<double> sorted = steps;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1));
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k), sorted.end());
  return sorted[k];
}

ReplayFindings replay_trace(const PreparedScene& prepared, const Funnel& funnel, ControlLaw law, std::uint64_t seed,
                            const RunTrace& trace, const std::vector<ReplayEscape>& escapes) {
  return Replay(prepared, funnel, law, seed, trace, escapes).run();
}

}  // namespace certnav
