#pragma once
// summary.json as one typed record (DESIGN §5, docs/run-format.md): the run writes a RunSummary, and every
// reader — `certnav check`, `export`, `report`, `bench`, `falsify`, the Python module — reads one, through
// the single pair to_json / run_summary_from_json. Reading is strict: a missing field, a field of the
// wrong type or a field the record does not know is an InputError naming the file and the field, so a
// summary cannot carry a claim that nothing reads (and therefore nothing checks).
//
// Every key has a role (summary_keys()): a *claim* that `certnav check` recomputes (named by the verdict
// that does), a *measurement* that says what the run cost or which build ran it (tied to the run by the
// manifest's digest only), or a *cost*, a measurement that differs between two runs of one invocation
// (wall clocks; the right-hand-side call count, which the linear solvers' difference quotients change
// without changing a step). tests/analysis/run_summary_test.cpp fails when a key has no role.

#include "certnav/analysis/monitor_summary.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/lib/parameters.hpp"
#include "certnav/lib/types.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace certnav {

/// \brief One robot of the run: the scene's radius, start and goal, whether it ended within the goal
/// tolerance, and when it first came within it.
struct RobotOutcome {
  double radius_m = 0.0;
  Vec2 start = Vec2::Zero();
  Vec2 goal = Vec2::Zero();
  bool arrived = false;
  /// The simulated time of its `arrival` event (the first time within the tolerance); none when it never
  /// arrived. A robot may be pushed out again afterwards: `arrived` is about the last row only.
  std::optional<double> arrival_t_s;
};

/// \brief One call of the escape (or centralized) planner as summary.json's planner_calls[] records it.
struct PlannerCallRecord {
  double t = 0.0;                          ///< simulated time of the deadlock the call answered
  std::vector<int> robots;                 ///< the robots it planned for
  double time_limit_s = 0.0;               ///< the planner's time budget (MPTimeout)
  double planning_time_s = 0.0;            ///< wall time it took (a cost)
  std::string status;                      ///< the planner's words ("Exact solution", ...)
  std::optional<std::string> certificate;  ///< "certificates/escape-NNN.json" when a path was certified or rejected
  bool executed = false;
  std::string planner;  ///< the call's planner where a run mixes them (the portfolio); "" (not written) otherwise
};

/// \brief The integrator's work (summary.json's integrator): measurements, never claims.
struct IntegratorRecord {
  long steps = 0;
  long rhs_evaluations = 0;
  double rhs_per_step = 0.0;
  long root_evaluations = 0;
  long rhs_calls = 0;
  double rhs_wall_time_s = 0.0;
  double rhs_cost_us = 0.0;
  std::string failure;  ///< CVODE's message on integrator_failure
};

/// \brief summary.json's trace: the file, its row count (a claim) and how rows were sampled.
struct TraceRecord {
  std::string file;
  std::size_t rows = 0;
  std::string sampling;
};

/// \brief summary.json's disc_cover: the certified cover the run used.
struct DiscCoverRecord {
  std::size_t disc_count = 0;
  double epsilon_m = 0.0;
  std::optional<bool> coverage_certified;  ///< "certified" / "failed"; absent when no certificate was made
  std::optional<double> hausdorff_bound_m;
};

/// \brief The escape record of a planning run (hybrid, centralized); absent for the field alone.
struct FunnelRecord {
  double rho_m = 0.0;
  double tau_m = 0.0;
};

struct RunSummary {
  static constexpr const char* kFormat = "certnav-run/1";
  std::string scene;
  RunStatus status = RunStatus::kTimeout;
  Method method = Method::kField;
  std::optional<PlannerChoice> planner;  ///< null for the field
  std::uint64_t seed = 0;
  std::vector<RobotOutcome> robots;
  double sim_time_s = 0.0;
  /// The time the run succeeded (every robot within its tolerance at once: the success's sim_time_s); none
  /// unless the status is success. Not the last first arrival: a robot that arrived may be pushed out again.
  std::optional<double> makespan_s;
  /// The sum of the robots' arrival_t_s, in robot order; none unless the run succeeded (then every robot has one).
  std::optional<double> flowtime_s;
  double wall_time_s = 0.0;
  double integration_wall_time_s = 0.0;
  double real_time_factor = 0.0;
  double planning_time_s = 0.0;
  long escapes = 0;
  /// The monitors' findings. With one robot there is no pair: min_clearance_robot_m and its between-step
  /// bound are written null and read back as 1e300 ("none"); so is a run without escapes' funnel margin.
  MonitorSummary monitors;
  std::vector<std::string> certificates;
  std::optional<FunnelRecord> funnel;                           ///< rho_m, tau_m (planning methods)
  std::optional<std::vector<PlannerCallRecord>> planner_calls;  ///< planning methods
  IntegratorRecord integrator;
  TraceRecord trace;
  std::optional<DiscCoverRecord> disc_cover;
  nlohmann::json versions = nlohmann::json::object();  ///< library name → version (a measurement)
  Parameters parameters;
  std::vector<std::string> warnings;  ///< the world's; the key is written only when there are any

  /// \brief The executed planner calls, in order (none for the field).
  [[nodiscard]] std::vector<const PlannerCallRecord*> executed_calls() const;
};

nlohmann::json to_json(const RunSummary& summary);
/// \throws InputError naming `file` and the field for anything but a certnav-run/1 summary.
RunSummary run_summary_from_json(const nlohmann::json& document, const std::string& file);
/// \brief DIR/summary.json, parsed and read strictly.
RunSummary read_run_summary(const std::filesystem::path& run_dir);

/// \brief Each robot's arrival_t_s: the time of its first `arrival` event in `events`, none without one.
std::vector<std::optional<double>> arrival_times(const std::vector<MonitorEvent>& events, std::size_t robots);

/// \brief makespan_s and flowtime_s as summary.json defines them: with status success, the time of the
/// success (`end_t_s`, the last row's) and the sum of `arrivals` in robot order (none when one is missing);
/// none for any other status. The run's writer and `certnav check` both apply it.
struct MakespanFlowtime {
  std::optional<double> makespan_s;
  std::optional<double> flowtime_s;
};
MakespanFlowtime makespan_and_flowtime(RunStatus status, double end_t_s,
                                       const std::vector<std::optional<double>>& arrivals);

/// \brief What a summary key is to `certnav check` (see the header comment).
enum class SummaryKeyRole {
  kSchema,       ///< the reader refuses any other value (the format)
  kClaim,        ///< recomputed by `certnav check` (the verdict `checked_by`)
  kMeasurement,  ///< what the run cost or which build ran it: tied to the run by the manifest's digest only
  kCost,         ///< a measurement that differs between two runs of one invocation
};

struct SummaryKey {
  const char* path;  ///< "status", "integrator.rhs_calls", "planner_calls[].planning_time_s"
  SummaryKeyRole role;
  const char* checked_by;  ///< claims: the name of the check verdict that recomputes it ("" otherwise)
};

/// \brief Every key summary.json may hold, at every depth, with its role. The one list of costs and
/// measurements: summary_without_costs, `check --rerun`, the reference-run comparison and the Python tests
/// read it.
std::span<const SummaryKey> summary_keys();

/// \brief summary.json without its costs (summary_keys()' kCost paths): what two runs of one invocation,
/// on any machine and build of the same results, must agree on byte for byte (`check --rerun`).
nlohmann::json summary_without_costs(nlohmann::json summary);

}  // namespace certnav
