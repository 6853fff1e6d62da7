#pragma once
// `certnav check`'s replay of a trace: every step between two rows is taken as the cubic Hermite
// interpolant of its end states, with the end derivatives recomputed from the closed loop of the scene
// (paper eq. (1): the field law or the PPC escape of the certified path, and the disturbance drawn from
// the seed). The replay
//  - measures how far the rows are from a solution of *this* closed loop: the defect of the interpolant
//    at the step's midpoint, H'(t_m) − F(t_m, H(t_m)), per component in units of the integrator's
//    tolerance over the step (|·|·h / (atol + rtol·|y|)). A genuine step's defect comes from the
//    integrator's local error (≈ its tolerance) and from the interpolant's own error (O(h⁵ y⁽⁵⁾) against
//    the integrator's order up to 5, larger at the kinks of the acceleration); a teleport, a dropped
//    row, a forged velocity, another law or another seed's disturbance moves it by orders of magnitude;
//  - feeds the monitors of analysis/ through the run's own feed (RunMonitors::observe, one StepSample per
//    step): safety at every row and between rows (proven for the interpolant), the step cap, V and its
//    bound with the actual disturbance (Simpson on the interpolant), the funnel of the certified path,
//    the disturbance assumption, every disc inside the workspace at every row;
//  - checks what the run watches with root functions instead: every barrier margin d_ij, d_ik positive
//    at every field row and phase switch.

#include "certnav/analysis/check_verdict.hpp"
#include "certnav/analysis/monitors.hpp"
#include "certnav/analysis/run_trace.hpp"
#include "certnav/lib/closed_loop.hpp"
#include "certnav/lib/prepared_scene.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace certnav {

/// \brief An executed escape as the check reconstructs it: the rows it spans and its motion.
struct ReplayEscape {
  std::size_t call_row = 0;  ///< the last field row (its time is the planner call's)
  std::size_t last_row = 0;  ///< the last escape row
  EscapeMotion motion;
};

/// \brief The normalized defects of one kind of component: the largest with the row ending its step,
/// and every step's (for quantiles).
struct StepDefect {
  double max = 0.0;
  std::size_t row = 0;
  std::vector<double> steps;
  /// \brief The q-quantile of the steps' defects (0 when there are none).
  [[nodiscard]] double quantile(double q) const;
};

struct ReplayFindings {
  MonitorSummary monitors;
  std::vector<MonitorEvent> events;   ///< what the replayed monitors found
  StepDefect position;                ///< position components, every phase
  StepDefect velocity_field;          ///< velocity components, field steps
  StepDefect velocity_escape;         ///< velocity components, escape steps
  std::size_t undefined_steps = 0;    ///< steps whose midpoint leaves the funnel (the law is undefined there)
  double min_barrier_margin = 1e300;  ///< min over field rows and phase switches of min d_ij, d_ik
  std::size_t min_barrier_row = 0;
  long workspace_violations = 0;          ///< (row, robot) with the disc outside the workspace box
  std::string first_workspace_violation;  ///< the first of them, for a person
  /// A proven lower bound of every disc's margin to the workspace box's sides along the cubic between the
  /// rows (lib's workspace_margin_on_cubic), the least over the steps, and the row ending that step.
  double min_workspace_margin_m = 1e300;
  std::size_t min_workspace_row = 0;
  std::vector<LyapunovPoint> lyapunov;  ///< V and V(t_a) + ∫ bound at every field row
};

ReplayFindings replay_trace(const PreparedScene& prepared, const Funnel& funnel, ControlLaw law, std::uint64_t seed,
                            const RunTrace& trace, const std::vector<ReplayEscape>& escapes);

}  // namespace certnav
