#pragma once
// One closed-loop run of a prepared scene (DESIGN §2): the field policy alone, the paper's hybrid
// method (Alg. 1–2: the field until a deadlock, then a certified escape for the smallest subset of
// robots that yields one, tracked with PPC inside funnels), or the centralized baseline (one certified
// plan for all robots from the start). SUNDIALS CVODES integrates ẍ_i = u_i + f_i with error control;
// the monitors of analysis/ run at every accepted step. This is the facade of sim/; its rooms
// (integrator, closed loop, deadlock rules, escape search, executive) live in sim/src.

#include "certnav/analysis/monitors.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/certificates/tube_certificate.hpp"
#include "certnav/lib/field_policy.hpp"
#include "certnav/lib/prepared_scene.hpp"
#include "certnav/planner/escape_planner.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace certnav {

struct TraceRow;

struct SimulationOptions {
  Method method = Method::kField;
  ControlLaw law = ControlLaw::kCorrected;
  std::uint64_t seed = 1;
  /// The centralized baseline's planner, and the planner of the hybrid's subsets (Alg. 2; EST is the paper's).
  PlannerAlgorithm planner = PlannerAlgorithm::kEst;
  /// The hybrid's portfolio (`--planner portfolio`): at each deadlock, RRT-Connect first on the clusters of
  /// robots in each other's way (planner/deadlock_cluster.hpp), then Alg. 2 with `planner`.
  bool clusters_first = false;
  /// The deadlock rules (lib/deadlock_detector.hpp): `deadlock_rules_of` the run's method and planner, so
  /// that `certnav check` replays the same ones from the summary (the portfolio: with the stall prediction).
  DeadlockRules deadlock_rules = DeadlockRules::kSpeedAndProgress;
  /// Progress lines for a person watching (deadlocks, escapes, every 100 s simulated); may be empty.
  std::function<void(const std::string&)> progress;
  /// Called with the trace so far every kRowsPerHandOver rows (its rows stay the run's; the callee copies
  /// what it needs, such as the trace file being written while the run goes); may be empty.
  std::function<void(const std::vector<TraceRow>&)> rows_recorded;
  static constexpr std::size_t kRowsPerHandOver = 4096;
};

/// \brief One accepted integrator step: time and the state [x0, y0, vx0, vy0, x1, ...].
struct TraceRow {
  double t = 0.0;
  std::vector<double> state;
  bool escape = false;  ///< phase: an escape (PPC) or the field
};

/// \brief The integrator's work over the run.
struct IntegratorStats {
  long steps = 0;
  long rhs_evaluations = 0;
  long rhs_calls = 0;       ///< every call of the right-hand side (with the linear solver's)
  double rhs_wall_s = 0.0;  ///< wall time spent in them (varies run to run)
  long root_evaluations = 0;
  double integration_wall_s = 0.0;  ///< wall time of the integration loop with its monitors (varies run to run)
  std::string failure;              ///< CVODE's message on integrator_failure
};

/// \brief One call of the escape planner (Alg. 2 line 8) and what became of its path. Every member has a
/// default, so a call is built by field name with what its maker knows (`PlannerCall{.t = t, .robots = s}`),
/// never by position.
struct PlannerCall {
  double t = 0.0;
  std::vector<int> robots = {};
  double time_limit_s = 0.0;
  double planning_time_s = 0.0;
  std::string status = {};
  int certificate = -1;  ///< index into ExecutiveRecord::certificates, when a path was certified or rejected
  bool executed = false;
  /// The call's planner, where a run mixes them (the portfolio); empty where the run's planner made every call.
  std::string planner = {};
};

/// \brief What the executive planned, certified and ran (empty for Method::kField).
struct ExecutiveRecord {
  Funnel funnel;
  long escapes = 0;
  double planning_time_s = 0.0;
  std::vector<PlannerCall> planner_calls;
  std::vector<TubeCertificate> certificates;  ///< every certification, in order
};

struct SimulationResult {
  RunStatus status = RunStatus::kTimeout;
  double sim_time_s = 0.0;
  std::vector<bool> arrived;
  IntegratorStats integrator;
  MonitorSummary monitors;
  ExecutiveRecord executive;
  std::vector<MonitorEvent> events;
  std::vector<TraceRow> trace;
};

/// \brief Runs the scene from its starts (at rest) until success, deadlock, timeout, an unsafe state
/// or an integrator failure. InputError for parameters the run cannot use (a funnel wider than
/// MinClearance, a route grid finer than memory allows).
SimulationResult simulate(const PreparedScene& prepared, const SimulationOptions& options);

}  // namespace certnav
