#pragma once
// The runtime monitors of DESIGN §4, bundled as a run feeds them: safety (every step and between
// steps), Lyapunov (field phases), funnel (escape phases), the disturbance assumption. Each is a
// function of states and outputs; none calls the integrator (dense output reaches the safety monitor
// through the StepPolynomial interface).

#include "certnav/analysis/disturbance_monitor.hpp"
#include "certnav/analysis/funnel_monitor.hpp"
#include "certnav/analysis/lyapunov_monitor.hpp"
#include "certnav/analysis/monitor_summary.hpp"
#include "certnav/analysis/safety_monitor.hpp"

namespace certnav {

struct RunMonitors {
  SafetyMonitor safety;
  LyapunovMonitor lyapunov;
  FunnelMonitor funnel;
  DisturbanceMonitor disturbance;
  [[nodiscard]] MonitorSummary summary() const;
};

}  // namespace certnav
