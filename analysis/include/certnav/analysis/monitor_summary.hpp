#pragma once
// What the runtime monitors found over a run: the summary's monitor fields (DESIGN §4, §5), written by
// the run and recomputed by `certnav check`'s replay. A vocabulary type of its own so that the run
// record (run_summary.hpp) holds it without the monitors themselves.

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
  /// \brief Every monitor's violations together (what bench tables and report banners count).
  [[nodiscard]] long violations() const {
    return lyapunov_violations + safety_violations + disturbance_violations + funnel_violations;
  }
  /// \brief No monitor found a violation.
  [[nodiscard]] bool clean() const { return violations() == 0; }
};

}  // namespace certnav
