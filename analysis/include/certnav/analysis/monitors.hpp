#pragma once
// The runtime monitors of DESIGN §4, bundled as a run feeds them: safety (every step and between
// steps), Lyapunov (field phases), funnel (escape phases), the disturbance assumption, the workspace.
// Each is a function of states and outputs; none calls the integrator (dense output reaches the safety
// monitor through the StepPolynomial interface).
//
// One feed for both of their callers: the run (sim's hybrid executive, on the integrator's steps) and
// `certnav check`'s replay (on the trace's rows and their Hermite interpolant) each build the monitors
// with make_run_monitors, start them at row 0 and describe every accepted step as a StepSample for
// RunMonitors::observe, which hands each monitor the parts it reads. So the run and its check cannot
// drift apart in what they monitor or how.

#include "certnav/analysis/disturbance_monitor.hpp"
#include "certnav/analysis/funnel_monitor.hpp"
#include "certnav/analysis/lyapunov_monitor.hpp"
#include "certnav/analysis/monitor_summary.hpp"
#include "certnav/analysis/safety_monitor.hpp"
#include "certnav/analysis/workspace_monitor.hpp"

#include <vector>

namespace certnav {

struct World;

/// \brief The phase a step belongs to: the field law, or PPC tracking of a certified escape.
enum class StepPhase { kField, kEscape };

/// \brief The Lyapunov monitor's inputs at a field step's end.
struct LyapunovInputs {
  double v = 0.0;  ///< V(t)
  double q = 0.0;  ///< Q(t) = ∫ B dt since the field phase began (the integrator's quadrature, or Simpson's rule)
  const std::vector<Vec2>* reference_velocity = nullptr;  ///< v_r(x(t)), the field's reference velocities
};

/// \brief The funnel monitor's inputs at an escape step's end.
struct FunnelInputs {
  const std::vector<Vec2>* reference_position = nullptr;  ///< x_d(t) of every robot (the held ones: their station)
  bool boundary_root = false;  ///< a funnel boundary root function ρ − |e_ℓ| fired inside the step
};

/// \brief What one accepted step [t_before, t] gives the monitors. Each reads the parts it needs: the
/// phase's part (`lyapunov` in field phases, `funnel` in escapes) is read in that phase only.
struct StepSample {
  double t_before = 0.0;
  double t = 0.0;
  StepPhase phase = StepPhase::kField;
  const std::vector<Vec2>& x;         ///< positions at t
  const std::vector<Vec2>& velocity;  ///< velocities at t
  const StepPolynomial& polynomial;   ///< positions over [t_before, t], for the between-step bounds
  /// \brief The longest [t_before, t] may be while one polynomial spans it: the integrator's last
  /// internal step in a run, the phase's step cap in the replay (safety flags a longer interval).
  double step_cap_s = 0.0;
  LyapunovInputs lyapunov{};
  const std::vector<Vec2>& force;    ///< the disturbance f_i(t) of every robot
  const std::vector<double>& speed;  ///< ‖v_i(t)‖ of every robot
  FunnelInputs funnel{};
  std::vector<MonitorEvent>& events;  ///< where every finding goes, in the order it is found
};

struct RunMonitors {
  SafetyMonitor safety;
  LyapunovMonitor lyapunov;
  FunnelMonitor funnel;
  DisturbanceMonitor disturbance;
  WorkspaceMonitor workspace;

  /// \brief Row 0 at time t: the robots at x, a field phase beginning with V = lyapunov_v.
  void start(double t, const std::vector<Vec2>& x, double lyapunov_v, std::vector<MonitorEvent>& events);
  /// \brief A field phase resumes with V = lyapunov_v (an escape ended): Q restarts from 0.
  void begin_field_phase(double lyapunov_v);
  /// \brief One accepted step, to every monitor in the order its findings take in events.jsonl:
  /// Lyapunov (field phases), safety at t, workspace, disturbance, safety between the steps, funnel
  /// (escape phases).
  void observe(const StepSample& step);
  /// \brief A safety finding or a funnel exit: what ends a run as unsafe. (The Lyapunov, disturbance and
  /// workspace findings do not end it; the first funnel exit does, so a funnel violation is this step's.)
  [[nodiscard]] bool unsafe() const { return safety.violations() > 0 || funnel.violations() > 0; }
  [[nodiscard]] MonitorSummary summary() const;
};

/// \brief The monitors of a run in `world` (its exact obstacles and workspace box) with robots of
/// `radii` under the field `policy` (V, v_r) and `params` (the integrator's tolerances, the assumed
/// disturbance bound λ), escapes tracked within the funnel ρ = `funnel_rho_m`. The one place they are
/// built: the run and the replay both call it. `world` and `policy` must outlive the monitors.
/// `between_share`: SafetyMonitor's (the check's replay asks for more than the run).
RunMonitors make_run_monitors(const World& world, const std::vector<double>& radii, const FieldPolicy& policy,
                              const Parameters& params, double funnel_rho_m, double between_share = 0.0);

}  // namespace certnav
