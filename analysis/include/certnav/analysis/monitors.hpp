#pragma once
// The runtime monitors of DESIGN §4, bundled as a run feeds them: safety (every step and between
// steps), Lyapunov (field phases), funnel (escape phases), the disturbance assumption. Each is a
// function of states and outputs; none calls the integrator (dense output reaches the safety monitor
// through the StepPolynomial interface).

#include "certnav/analysis/disturbance_monitor.hpp"
#include "certnav/analysis/funnel_monitor.hpp"
#include "certnav/analysis/lyapunov_monitor.hpp"
#include "certnav/analysis/safety_monitor.hpp"

#include <array>

namespace certnav {

/// \brief What the monitors found over a run (the summary's monitor fields).
struct MonitorSummary {
  double min_clearance_obstacle_m = 1e300;
  int min_clearance_obstacle_robot = -1;
  double min_clearance_robot_m = 1e300;
  std::array<int, 2> min_clearance_robot_pair{-1, -1};
  double min_clearance_obstacle_between_m = 1e300;
  double min_clearance_robot_between_m = 1e300;
  long lyapunov_violations = 0;
  double lyapunov_max_excess = 0.0;
  long safety_violations = 0;
  long disturbance_violations = 0;
  long funnel_violations = 0;
  double min_funnel_margin_m = 1e300;  ///< 1e300 when no escape ran
  /// \brief No monitor found a violation.
  [[nodiscard]] bool clean() const {
    return lyapunov_violations == 0 && safety_violations == 0 && disturbance_violations == 0 && funnel_violations == 0;
  }
};

struct RunMonitors {
  SafetyMonitor safety;
  LyapunovMonitor lyapunov;
  FunnelMonitor funnel;
  DisturbanceMonitor disturbance;
  [[nodiscard]] MonitorSummary summary() const;
};

}  // namespace certnav
