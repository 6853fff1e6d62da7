#include "certnav/analysis/monitors.hpp"

#include "certnav/lib/world.hpp"

namespace certnav {

RunMonitors make_run_monitors(const World& world, const std::vector<double>& radii, const FieldPolicy& policy,
                              const Parameters& params, double funnel_rho_m, double between_share) {
  return RunMonitors{SafetyMonitor(world.geometry, radii, between_share), LyapunovMonitor(policy, params.integrator),
                     FunnelMonitor(funnel_rho_m), DisturbanceMonitor(params.disturbance.lambda),
                     WorkspaceMonitor(world.workspace, radii)};
}

void RunMonitors::start(double t, const std::vector<Vec2>& x, double lyapunov_v, std::vector<MonitorEvent>& events) {
  lyapunov.restart(lyapunov_v);
  safety.start(x, events);
  // (A run's starts are inside the box, build_world refuses others; a replayed row 0 need not be.)
  workspace.observe(t, x, events);
}

void RunMonitors::begin_field_phase(double lyapunov_v) { lyapunov.restart(lyapunov_v); }

void RunMonitors::observe(const StepSample& step) {
  if (step.phase == StepPhase::kField) {
    lyapunov.observe(step.t, step.lyapunov.v, step.lyapunov.q, step.x, step.velocity, *step.lyapunov.reference_velocity,
                     step.events);
  }
  safety.at_step(step.t_before, step.t, step.x, step.step_cap_s, step.events);
  workspace.observe(step.t, step.x, step.events);
  disturbance.observe(step.t, step.force, step.speed, step.events);
  safety.between_steps(step.t_before, step.t, step.polynomial, step.events);
  if (step.phase == StepPhase::kEscape) {
    funnel.observe(step.t, step.x, *step.funnel.reference_position, step.funnel.boundary_root, step.events);
  }
}

MonitorSummary RunMonitors::summary() const {
  MonitorSummary s;
  s.min_clearance_obstacle_m = safety.min_obstacle_m();
  s.min_clearance_obstacle_robot = safety.min_obstacle_robot();
  s.min_clearance_robot_m = safety.min_robot_m();
  s.min_clearance_robot_pair = safety.min_robot_pair();
  s.min_clearance_obstacle_between_m = safety.min_obstacle_between_m();
  s.min_clearance_robot_between_m = safety.min_robot_between_m();
  s.lyapunov_violations = lyapunov.violations();
  s.lyapunov_max_excess = lyapunov.max_excess();
  s.safety_violations = safety.violations();
  s.disturbance_violations = disturbance.violations();
  s.funnel_violations = funnel.violations();
  s.min_funnel_margin_m = funnel.min_margin_m();
  return s;
}

}  // namespace certnav
