#include "hybrid_executive.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace certnav {
namespace {

std::vector<double> start_at_rest(const Scene& scene) {
  std::vector<double> y;
  for (const RobotSpec& r : scene.robots) y.insert(y.end(), {r.start.x(), r.start.y(), 0.0, 0.0});
  return y;
}

PhaseSettings field_phase(const Parameters& p) { return {false, p.integrator.max_step_s, p.executive.timeout_s}; }

// The integrator's polynomial over its last step, as the safety monitor reads it: robot positions only.
// (`buffer` outlives the step: the run's, so that reading the polynomial allocates nothing.)
class StepperPolynomial final : public StepPolynomial {
 public:
  StepperPolynomial(const CvodeStepper& stepper, std::vector<double>& buffer) : stepper_(stepper), buffer_(buffer) {}
  [[nodiscard]] int order() const override { return stepper_.last_order(); }
  void position_derivative(double t, int k, std::vector<Vec2>& out) const override {
    stepper_.dense_output(t, k, buffer_);
    out.resize(buffer_.size() / 4);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = {buffer_[4 * i], buffer_[4 * i + 1]};
  }

 private:
  const CvodeStepper& stepper_;
  std::vector<double>& buffer_;
};

}  // namespace

HybridExecutive::HybridExecutive(const PreparedScene& prepared, const SimulationOptions& options)
    : params_(prepared.scene.parameters),
      options_(options),
      n_(prepared.scene.robots.size()),
      radii_(prepared.radii()),
      goals_(prepared.goals()),
      funnel_(options.method == Method::kField ? Funnel{} : choose_funnel(prepared.scene, prepared.cover)),
      policy_(params_.field, radii_, goals_, prepared.cover.discs),
      disturbance_(params_.disturbance, n_, options.seed),
      search_(prepared, funnel_, options.method == Method::kHybrid, options.seed, result_.events, options.progress,
              {options.planner, options.clusters_first}),
      loop_(policy_, disturbance_, options.law, params_, goals_, funnel_.rho_m),
      stepper_(loop_, start_at_rest(prepared.scene), params_.integrator, field_phase(params_)),
      monitors_(make_run_monitors(prepared.world, radii_, policy_, params_, funnel_.rho_m)),
      deadlock_(params_.executive, goals_, options.deadlock_rules),
      ydot_(4 * n_) {}

std::vector<Vec2> HybridExecutive::positions() const {
  const double* y = stepper_.state();
  std::vector<Vec2> x(n_);
  for (std::size_t i = 0; i < n_; ++i) x[i] = {y[4 * i], y[4 * i + 1]};
  return x;
}

std::vector<Vec2> HybridExecutive::velocities() const {
  const double* y = stepper_.state();
  std::vector<Vec2> v(n_);
  for (std::size_t i = 0; i < n_; ++i) v[i] = {y[4 * i + 2], y[4 * i + 3]};
  return v;
}

bool HybridExecutive::within_goal(std::size_t i, const Vec2& x) const {
  return (x - goals_[i]).norm() <= params_.executive.goal_tolerance_m;
}

// Paper Alg. 1, one accepted integrator step per pass.
SimulationResult HybridExecutive::run() {
  const auto wall_start = std::chrono::steady_clock::now();
  start();
  const double timeout = params_.executive.timeout_s;
  result_.status = RunStatus::kTimeout;
  while (!(options_.method == Method::kCentralized && search_.planning_exhausted()) && t_ < timeout) {
    const double t_before = t_;
    const StepOutcome step = stepper_.step(timeout, t_);  // integrate the closed loop (Alg. 1 line 2)
    t_ = step.t;
    if (const auto failure = integrator_failure(step, t_before)) {
      result_.status = RunStatus::kIntegratorFailure;
      result_.integrator.failure = *failure;
      note({t_, EventType::kIntegratorFailure, {}, 0.0, *failure});
      break;
    }
    record_row();
    monitor_step(t_before, step);  // every monitor: Lyapunov, safety, workspace, disturbance, funnel
    if (loop_.escape()) {
      if (!escape_step()) break;  // a funnel exit ends the run; the escape's end resumes the field
      continue;
    }
    if (!field_step(step)) break;  // arrivals, margins, deadlock (Alg. 1 line 3) and its escape
  }
  return finish(std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
}

// t = 0: the first row, the monitors' first state, the funnel; the centralized baseline plans here.
void HybridExecutive::start() {
  result_.arrived.assign(n_, false);
  loop_.evaluate(0.0, stepper_.state(), ydot_);
  const std::vector<Vec2> x = positions();
  const std::size_t first_event = result_.events.size();
  monitors_.start(0.0, x, loop_.lyapunov(), result_.events);
  announce_workspace_exits(first_event);
  record_row();
  deadlock_.restart(0.0, x, velocities());
  if (options_.method == Method::kField) return;
  say(fmt::format(
      "funnel: MinClearance tau = {:.6g} m, rho = tau/sqrt(2) = {:.6g} m (DESIGN 1.4: tau < sigma~_o, 2 tau < sigma~)",
      funnel_.tau_m, funnel_.rho_m));
  if (const double factor = params_.ppc.stress_funnel_factor; factor != 1.0) {
    say(fmt::format(
        "STRESS: the law tracks in a funnel {} x wider (rho = {:.6g} m) than the certified one; the monitor keeps "
        "rho = {:.6g} m",
        factor, factor * funnel_.rho_m, funnel_.rho_m));
  }
  if (options_.method != Method::kCentralized) return;
  if (auto motion = search_.for_all_robots(t_, x, options_.planner)) {
    loop_.begin_escape(std::move(*motion));
    begin_phase();
  }
}

// Switches the integrator to the current phase at time t: state and time continue; the quadrature
// (field phases only), the root functions, the step cap and the stop time restart.
void HybridExecutive::begin_phase() {
  const auto& escape = loop_.escape();
  const PhaseSettings phase = escape
                                  ? PhaseSettings{true, std::min(params_.ppc.max_step_s, params_.integrator.max_step_s),
                                                  std::min(escape->end_s, params_.executive.timeout_s)}
                                  : field_phase(params_);
  stepper_.restart(t_, phase);
  loop_.evaluate(t_, stepper_.state(), ydot_);
  if (!escape) monitors_.begin_field_phase(loop_.lyapunov());
  deadlock_.restart(t_, positions(), velocities());
}

std::optional<std::string> HybridExecutive::integrator_failure(const StepOutcome& step, double t_before) const {
  const bool stalled_time = step.ok && !(step.t > t_before);
  if (stalled_time) return fmt::format("time does not advance past t = {} (step size underflow)", step.t);
  if (static_cast<double>(result_.trace.size()) > params_.integrator.max_steps) {
    return fmt::format("more than {} steps (CV_TOO_MUCH_WORK) at t = {}", params_.integrator.max_steps, step.t);
  }
  if (!step.ok) return step.failure;
  return std::nullopt;
}

void HybridExecutive::record_row() {
  const double* y = stepper_.state();
  result_.trace.push_back({t_, std::vector<double>(y, y + 4 * n_), loop_.escape().has_value()});
  if (options_.rows_recorded && result_.trace.size() % SimulationOptions::kRowsPerHandOver == 0)
    options_.rows_recorded(result_.trace);
  if (t_ < next_report_s_) return;
  std::size_t within = 0;
  for (std::size_t i = 0; i < n_; ++i) within += within_goal(i, {y[4 * i], y[4 * i + 1]}) ? 1U : 0U;
  say(fmt::format("t = {:.0f} s simulated, {} steps, {}/{} arrived, {} escapes", t_, result_.trace.size(), within, n_,
                  search_.record().escapes));
  while (next_report_s_ <= t_) next_report_s_ += 100.0;
}

// The step as the monitors read it (RunMonitors::observe): the state at its end, the integrator's
// polynomial over it, V and Q with the law's v_r in field phases, the references x_d and whether a
// funnel root fired in escapes, the disturbance the plant felt.
void HybridExecutive::monitor_step(double t_before, const StepOutcome& step) {
  const bool escape = loop_.escape().has_value();
  LyapunovInputs lyapunov;
  FunnelInputs funnel;
  if (escape) {
    x_d_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) x_d_[i] = loop_.reference(i, t_).position;
    bool boundary_root = false;
    if (step.root) {  // (in escapes every root function is a funnel boundary)
      const std::vector<int>& found = stepper_.roots_found();
      boundary_root = std::any_of(found.begin(), found.end(), [](int f) { return f != 0; });
    }
    funnel = {&x_d_, boundary_root};
  } else {  // (the law at the step's end: V and v_r, field phases only)
    const double q = stepper_.quadrature();
    loop_.evaluate(t_, stepper_.state(), ydot_);
    lyapunov = {loop_.lyapunov(), q, &loop_.reference_velocities()};
  }
  const double* y = stepper_.state();
  x_now_.resize(n_);
  v_now_.resize(n_);
  speed_.resize(n_);
  force_.resize(n_);
  max_speed_ = 0.0;
  for (std::size_t i = 0; i < n_; ++i) {
    x_now_[i] = {y[4 * i], y[4 * i + 1]};
    v_now_[i] = {y[4 * i + 2], y[4 * i + 3]};
    speed_[i] = std::hypot(y[4 * i + 2], y[4 * i + 3]);
    max_speed_ = std::max(max_speed_, speed_[i]);
    force_[i] = disturbance_.force(i, t_, v_now_[i]);
  }
  const std::size_t first_event = result_.events.size();
  monitors_.observe({.t_before = t_before,
                     .t = t_,
                     .phase = escape ? StepPhase::kEscape : StepPhase::kField,
                     .x = x_now_,
                     .velocity = v_now_,
                     .polynomial = StepperPolynomial(stepper_, dense_buffer_),
                     .step_cap_s = stepper_.last_step(),
                     .lyapunov = lyapunov,
                     .force = force_,
                     .speed = speed_,
                     .funnel = funnel,
                     .events = result_.events});
  announce_workspace_exits(first_event);
}

// A robot pushed out of the workspace box (the workspace monitor's left_workspace events from
// `first_event` on) is also a progress line: where the free space reaches the box's edge the field's
// barriers do not hold the robots in, and the run goes on.
void HybridExecutive::announce_workspace_exits(std::size_t first_event) {
  for (std::size_t k = first_event; k < result_.events.size(); ++k) {
    const MonitorEvent& e = result_.events[k];
    if (e.type == EventType::kLeftWorkspace) say(fmt::format("t = {:.1f} s: {}", e.t, e.detail));
  }
}

// An escape step, after the monitors (the funnel among them: its margin at the step, its boundary as
// root functions): a funnel exit or a safety finding ends the run, else the escape's end resumes the
// field. Returns false when the run ends.
bool HybridExecutive::escape_step() {
  if (monitors_.unsafe()) {
    result_.status = RunStatus::kUnsafe;
    return false;
  }
  if (t_ >= loop_.escape()->end_s - 1e-12) {
    note({t_, EventType::kEscapeEnd, {}, monitors_.funnel.last_margin_m(), ""});
    loop_.end_escape();
    begin_phase();
  }
  return true;
}

// A field step: the events the root functions located, arrivals, then deadlock detection and, on a
// deadlock, the escape (Alg. 1 lines 3–8). Returns false when the run ends.
bool HybridExecutive::field_step(const StepOutcome& step) {
  if (step.root) {
    const std::vector<int>& found = stepper_.roots_found();
    const FieldRootLayout root{n_};
    for (std::size_t i = 0; i < n_; ++i) {
      if (found[root.arrival(i)] != 0 && !result_.arrived[i]) {
        result_.arrived[i] = true;
        note({t_, EventType::kArrival, {static_cast<int>(i)}, 0.0, ""});
      }
      // (here, not in the step's sample: each robot's margin event follows its arrival, as events.jsonl has them)
      if (found[root.barrier(i)] != 0) monitors_.safety.margin_reached_zero(t_, static_cast<int>(i), result_.events);
    }
  }
  if (monitors_.unsafe()) {
    result_.status = RunStatus::kUnsafe;
    return false;
  }
  bool all_arrived = true;
  for (std::size_t i = 0; i < n_; ++i) {
    const bool within = within_goal(i, x_now_[i]);
    if (within && !result_.arrived[i]) {
      result_.arrived[i] = true;
      note({t_, EventType::kArrival, {static_cast<int>(i)}, 0.0, ""});
    }
    all_arrived = all_arrived && within;
  }
  if (all_arrived) {
    result_.status = RunStatus::kSuccess;
    return false;
  }
  const auto deadlock = deadlock_.observe(t_, x_now_, v_now_);  // Alg. 1 line 3
  return !deadlock || escape_from(*deadlock);
}

// Alg. 1 line 8: escape through the planner (hybrid), else the run ends here.
bool HybridExecutive::escape_from(const Deadlock& deadlock) {
  note({t_, EventType::kDeadlock, deadlock.stuck, max_speed_, deadlock.reason});
  const bool hybrid = options_.method == Method::kHybrid;
  say(fmt::format("t = {:.1f} s: deadlock, {}/{} arrived{}", t_, n_ - deadlock.stuck.size(), n_,
                  hybrid ? "; planning an escape" : ""));
  if (hybrid) {
    if (auto motion = search_.after_deadlock(t_, x_now_)) {
      loop_.begin_escape(std::move(*motion));
      begin_phase();
      return true;
    }
  }
  result_.status =
      search_.planning_exhausted() || search_.escapes_exhausted() ? RunStatus::kTimeout : RunStatus::kDeadlock;
  if (search_.escapes_exhausted()) {
    note({t_, EventType::kEscapeCap, deadlock.stuck, static_cast<double>(search_.record().escapes),
          fmt::format("the run's {} escapes (executive.max_escapes) are spent", params_.executive.max_escapes)});
  }
  if (search_.planning_exhausted()) {
    // (size: the budget, not the wall time spent, so that events.jsonl holds no wall clock)
    note({t_, EventType::kPlanningBudget, deadlock.stuck, params_.executive.planning_budget_s,
          fmt::format("the run's planning budget of {} s is spent", params_.executive.planning_budget_s)});
  }
  return false;
}

SimulationResult HybridExecutive::finish(double wall_s) {
  result_.sim_time_s = t_;
  result_.integrator.integration_wall_s = wall_s;
  const std::vector<Vec2> x = positions();
  for (std::size_t i = 0; i < n_; ++i) result_.arrived[i] = within_goal(i, x[i]);
  const StepperCounters c = stepper_.counters();
  result_.integrator.steps = c.steps;
  result_.integrator.rhs_evaluations = c.rhs_evaluations;
  result_.integrator.rhs_calls = c.rhs_calls;
  result_.integrator.rhs_wall_s = c.rhs_wall_s;
  result_.integrator.root_evaluations = c.root_evaluations;
  result_.monitors = monitors_.summary();
  result_.executive = search_.take_record();
  return std::move(result_);
}

SimulationResult simulate(const PreparedScene& prepared, const SimulationOptions& options) {
  return HybridExecutive(prepared, options).run();
}

}  // namespace certnav
