#pragma once
// The run directory of DESIGN §5, as one schema that the writer (sim/run_outputs) and every reader
// (`certnav check`, `report`, `bench`) share, so they cannot drift: file names, the run status and
// method, the event types of events.jsonl, the trace's columns and phases, the summary's field names.

#include "certnav/lib/deadlock_detector.hpp"
#include "certnav/lib/field_policy.hpp"
#include "certnav/lib/name_table.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/types.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace certnav {

/// \brief How a run ended (summary.json "status").
enum class RunStatus { kSuccess, kDeadlock, kTimeout, kUnsafe, kIntegratorFailure };
std::string_view to_string(RunStatus status);
std::optional<RunStatus> run_status_from_string(std::string_view text);

/// \brief What ran (summary.json "method"): the field policy alone, the paper's hybrid method, or
/// the centralized baseline.
enum class Method { kField, kHybrid, kCentralized };
std::span<const Named<Method>> method_names();
std::string_view to_string(Method method);
std::optional<Method> method_from_string(std::string_view text);

/// \brief The planner of a planning run (`--planner`, the manifest's invocation, summary.json "planner"): the
/// hybrid's escape portfolio (its default), the paper's EST (Alg. 2; the centralized baseline's default), or
/// RRT-Connect (Alg. 2's subsets, or the tuned centralized baseline).
enum class PlannerChoice { kPortfolio, kEst, kRrtConnect };
std::span<const Named<PlannerChoice>> planner_choice_names();
std::string_view to_string(PlannerChoice planner);
std::optional<PlannerChoice> planner_choice_from_string(std::string_view text);
/// \brief The planner a method runs when none is named: the portfolio for the hybrid, EST for the centralized
/// baseline, none for the field.
std::optional<PlannerChoice> default_planner(Method method);
/// \brief The deadlock rules a run of `method` with `planner` applies (DESIGN §2 step 1): the hybrid's
/// portfolio predicts rule (b) as well; every other run keeps the paper's two rules. The executive takes
/// them from here and `certnav check` from the summary's method and planner, so both apply the same.
DeadlockRules deadlock_rules_of(Method method, std::optional<PlannerChoice> planner);

/// \brief The "type" of an events.jsonl line.
enum class EventType {
  kArrival,             ///< a robot came within the goal tolerance
  kDeadlock,            ///< Alg. 1 line 3
  kUnsafe,              ///< a robot disc meets the exact obstacles or another robot at a step
  kUnsafeBetweenSteps,  ///< clearance not proven between two steps
  kMarginZero,          ///< a barrier margin d_ij or d_ik reached zero (root function)
  kLyapunovViolation,
  kDisturbanceBound,  ///< ‖f_i‖ > λ‖v_i‖
  kFunnelViolation,
  kEscapeCertified,
  kEscapeRejected,
  kEscapeEnd,
  kPlanningBudget,  ///< the run's planning budget is spent
  kEscapeCap,       ///< the run's executive.max_escapes escapes are spent
  kIntegratorFailure,
  kLeftWorkspace,  ///< a robot disc is first found outside the workspace box at a step (the run goes on)
};
std::string_view to_string(EventType type);
std::optional<EventType> event_type_from_string(std::string_view text);
/// \brief The events that summary.json's safety_violations counts.
bool is_safety_event(EventType type);

/// \brief A monitor or executive finding, one line of events.jsonl.
struct MonitorEvent {
  double t = 0.0;
  EventType type = EventType::kArrival;
  std::vector<int> robots;  ///< robots involved (empty when global)
  double size = 0.0;        ///< how much (excess of V, negative clearance, ...)
  std::string detail;
};
nlohmann::json event_to_json(const MonitorEvent& event);
/// \brief Whether `events` holds one of `type` at exactly time t.
bool has_event(const std::vector<MonitorEvent>& events, EventType type, double t);
/// \brief Every line of an events.jsonl; InputError naming FILE and the line for a malformed one.
std::vector<MonitorEvent> read_events(const std::filesystem::path& file);

/// \brief The files of a run directory.
namespace run_files {
inline constexpr const char* kManifest = "manifest.json";
inline constexpr const char* kSummary = "summary.json";
inline constexpr const char* kTrace = "trace.csv.gz";    ///< the default: gzip of the CSV
inline constexpr const char* kPlainTrace = "trace.csv";  ///< simulate --plain-trace
inline constexpr const char* kEvents = "events.jsonl";
inline constexpr const char* kResolvedScene = "scene.resolved.json";
/// \brief "certificates/escape-NNN.json", relative to the run directory.
std::string certificate(std::size_t index);
/// \brief The run's trace file: trace.csv.gz, else trace.csv when only that exists.
std::filesystem::path trace_in(const std::filesystem::path& dir);
/// \brief Whether `name` (relative to a run directory) is one of the files a run writes, or the temporary
/// a killed run leaves of one.
bool is_run_file(const std::string& name);
/// \brief Whether `name` is one of the files a finished run writes (no temporary): what a manifest may list.
bool is_output_name(const std::string& name);
/// \brief Whether `name` is a certificate's, "certificates/escape-NNN.json": what a summary may name.
bool is_certificate(const std::string& name);
}  // namespace run_files

/// \brief The scene of a run directory, read from its scene.resolved.json (the run's own copy of every
/// parameter it used; the map by absolute path). InputError for a missing or malformed file.
Scene load_resolved_scene(const std::filesystem::path& run_dir);

/// \brief The scene as scene.resolved.json holds it (without its "resolved" import figures): every
/// value explicit, the map by its absolute path, so that the scene a run names can be compared with it.
nlohmann::json resolved_scene_json(const Scene& scene, NeutralValues neutral = NeutralValues::kOmitted);

/// \brief manifest.json's invocation: with the scene file, enough to run it again.
struct Invocation {
  Method method = Method::kField;
  ControlLaw law = ControlLaw::kCorrected;
  /// The planner where the run named one that its method's record must say: the centralized baseline's, and
  /// the hybrid's when it is not the paper's EST (runs of the hybrid with EST wrote none before the hybrid had
  /// a choice, and none still reads as EST). Written "" when absent.
  std::optional<PlannerChoice> planner;
  std::uint64_t seed = 1;
  std::size_t robots = 0;  ///< the scene's first N robots (0: all)
  std::optional<double> timeout_s;
  std::optional<double> planning_budget_s;
  /// The edition of the parameters' defaults the scene was resolved with (lib/parameters.hpp); manifests
  /// without it were written before editions were recorded, and are edition 1.
  int parameter_defaults = kParameterDefaults;
  /// \brief The planner that ran: the recorded one, else EST for a planning method (see `planner`), none for
  /// the field.
  [[nodiscard]] std::optional<PlannerChoice> planner_that_ran() const;
};

/// \brief manifest.json: what a run was made of and what it wrote.
struct RunManifest {
  struct Input {
    std::string role;  ///< "scene", "map_yaml" or "map_image"
    std::string path;  ///< absolute
    std::string sha256;
  };
  std::string certnav_version;
  std::vector<Input> inputs;
  Invocation invocation;
  std::vector<std::pair<std::string, std::string>> outputs;  ///< file (relative to the run), SHA-256
};
nlohmann::json manifest_to_json(const RunManifest& manifest);

/// \throws InputError naming the file and the field.
RunManifest manifest_from_json(const nlohmann::json& document, const std::string& file);

/// \brief The trace: "t,phase,x0,y0,vx0,vy0,x1,..." and one row per accepted integrator step and per root
/// located within a step (docs/run-format.md).
namespace trace_columns {
inline constexpr const char* kField = "field";
inline constexpr const char* kEscape = "escape";
std::string header(std::size_t robots);
}  // namespace trace_columns

/// \brief summary.json's field names (DESIGN §5; more may be added, none renamed).
namespace summary_fields {
inline constexpr const char* kFormat = "format";
inline constexpr const char* kFormatVersion = "certnav-run/1";
inline constexpr const char* kScene = "scene";
inline constexpr const char* kStatus = "status";
inline constexpr const char* kMethod = "method";
inline constexpr const char* kPlanner = "planner";
inline constexpr const char* kSeed = "seed";
inline constexpr const char* kRobots = "robots";
inline constexpr const char* kSimTime = "sim_time_s";
inline constexpr const char* kMakespan = "makespan_s";
inline constexpr const char* kFlowtime = "flowtime_s";
inline constexpr const char* kWallTime = "wall_time_s";
inline constexpr const char* kIntegrationWallTime = "integration_wall_time_s";
inline constexpr const char* kRealTimeFactor = "real_time_factor";
inline constexpr const char* kPlanningTime = "planning_time_s";
inline constexpr const char* kEscapes = "escapes";
inline constexpr const char* kMinClearanceObstacle = "min_clearance_obstacle_m";
inline constexpr const char* kMinClearanceObstacleRobot = "min_clearance_obstacle_robot";
inline constexpr const char* kMinClearanceRobot = "min_clearance_robot_m";
inline constexpr const char* kMinClearanceRobotPair = "min_clearance_robot_pair";
inline constexpr const char* kMinClearanceObstacleBetween = "min_clearance_obstacle_between_steps_m";
inline constexpr const char* kMinClearanceRobotBetween = "min_clearance_robot_between_steps_m";
inline constexpr const char* kLyapunovViolations = "lyapunov_violations";
inline constexpr const char* kLyapunovMaxExcess = "lyapunov_max_excess";
inline constexpr const char* kSafetyViolations = "safety_violations";
inline constexpr const char* kDisturbanceViolations = "disturbance_violations";
inline constexpr const char* kFunnelViolations = "funnel_violations";
inline constexpr const char* kMinFunnelMargin = "min_funnel_margin";
inline constexpr const char* kCertificates = "certificates";
inline constexpr const char* kRho = "rho_m";
inline constexpr const char* kTau = "tau_m";
inline constexpr const char* kPlannerCalls = "planner_calls";
inline constexpr const char* kIntegrator = "integrator";
inline constexpr const char* kTrace = "trace";
inline constexpr const char* kDiscCover = "disc_cover";
inline constexpr const char* kVersions = "versions";
inline constexpr const char* kParameters = "parameters";
inline constexpr const char* kWarnings = "warnings";
}  // namespace summary_fields

}  // namespace certnav
