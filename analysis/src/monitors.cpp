#include "certnav/analysis/monitors.hpp"

namespace certnav {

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
