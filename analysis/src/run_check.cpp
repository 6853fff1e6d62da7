#include "certnav/analysis/run_check.hpp"

#include "certnav/analysis/run_summary.hpp"
#include "certnav/analysis/run_trace.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"
#include "check_inputs.hpp"
#include "escape_claims.hpp"
#include "event_claims.hpp"
#include "executive_claims.hpp"
#include "replay_claims.hpp"
#include "trace_faithfulness.hpp"
#include "trace_replay.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <limits>
#include <optional>

namespace certnav {
namespace {

class Checker {
 public:
  Checker(std::filesystem::path dir, CheckOptions options) : dir_(std::move(dir)), options_(std::move(options)) {}
  RunCheckReport run();

 private:
  void add(std::string claim, bool holds, std::string detail, bool checked = true) {
    report_.verdicts.push_back({std::move(claim), holds, std::move(detail), checked});
  }
  void add_all(const std::vector<ClaimVerdict>& verdicts) {
    report_.verdicts.insert(report_.verdicts.end(), verdicts.begin(), verdicts.end());
  }
  void check_trace_shape(const PreparedScene& prepared);
  void add_all(ClaimsAndMeasurements claims) {
    add_all(claims.verdicts);
    report_.measurements.insert(report_.measurements.end(), claims.measurements.begin(), claims.measurements.end());
  }
  void check_status(const PreparedScene& prepared, const ReplayFindings& f);
  void check_summary_facts(const PreparedScene& prepared, const ReplayFindings& f);
  /// \brief Robot i within the goal tolerance at the last row: what "arrived" means to the status and the summary.
  [[nodiscard]] bool within_goal_at_end(const Scene& scene, std::size_t i) const {
    return (trace_.x.back()[i] - scene.robots[i].goal).norm() <= scene.parameters.executive.goal_tolerance_m;
  }

  std::filesystem::path dir_;
  CheckOptions options_;
  RunCheckReport report_;
  RunSummary summary_;
  RunTrace trace_;
  std::vector<MonitorEvent> events_;
};

// The trace as an object of its own: rows as claimed, time increasing, the scene's starts at rest, phases of the
// documented set.
void Checker::check_trace_shape(const PreparedScene& prepared) {
  const std::size_t rows = summary_.trace.rows;
  add("trace.rows", rows == trace_.t.size(), fmt::format("{} rows, {} claimed", trace_.t.size(), rows));
  bool increasing = !trace_.t.empty() && trace_.t[0] == 0.0;
  for (std::size_t k = 1; k < trace_.t.size() && increasing; ++k) increasing = trace_.t[k] > trace_.t[k - 1];
  add("trace.time", increasing, "starts at t = 0 and increases row by row");
  bool at_start = !trace_.t.empty();
  for (std::size_t i = 0; at_start && i < prepared.scene.robots.size(); ++i) {
    at_start = trace_.x[0][i] == prepared.scene.robots[i].start && trace_.v[0][i] == Vec2::Zero();
  }
  add("trace.start", at_start, "row 0 is every robot at its start in the scene, at rest");
  std::size_t bad = 0;
  for (const std::string& phase : trace_.phase)
    bad += phase == trace_columns::kField || phase == trace_columns::kEscape ? 0U : 1U;
  add("trace.phases", bad == 0 && (trace_.phase.empty() || trace_.phase[0] == trace_columns::kField),
      bad == 0 ? "every row is field or escape; row 0 is field"
               : fmt::format("{} rows with a phase that is neither field nor escape", bad));
}

// The status against the last row and the events that end a run.
void Checker::check_status(const PreparedScene& prepared, const ReplayFindings& f) {
  const std::string text(to_string(summary_.status));
  report_.status = summary_.status;
  if (trace_.t.empty()) {
    add("status", false, "the trace has no row");
    return;
  }
  const double t_last = trace_.t.back();
  std::size_t arrived = 0;
  for (std::size_t i = 0; i < prepared.scene.robots.size(); ++i) {
    arrived += within_goal_at_end(prepared.scene, i) ? 1U : 0U;
  }
  const auto ended_by = [&](EventType type) { return has_event(events_, type, t_last); };
  const std::size_t n = prepared.scene.robots.size();
  bool consistent = false;
  switch (*report_.status) {
    case RunStatus::kSuccess:
      consistent = arrived == n;
      break;
    case RunStatus::kDeadlock:
      consistent = arrived < n && ended_by(EventType::kDeadlock);
      break;
    case RunStatus::kTimeout:
      consistent = arrived < n && (t_last >= prepared.scene.parameters.executive.timeout_s * (1 - 1e-12) ||
                                   ended_by(EventType::kPlanningBudget) || ended_by(EventType::kEscapeCap));
      break;
    case RunStatus::kUnsafe:
      consistent = !f.monitors.clean() || f.workspace_violations > 0;
      break;
    case RunStatus::kIntegratorFailure:  // (the failed step is not a row: its event is at or after the last row)
      consistent = std::any_of(events_.begin(), events_.end(), [&](const MonitorEvent& e) {
        return e.type == EventType::kIntegratorFailure && e.t >= t_last;
      });
      break;
  }
  add("status", consistent,
      fmt::format("'{}' claimed; {} of {} robots within tolerance at the last row (t = {}); {}", text, arrived, n,
                  t_last, consistent ? "the trace and events bear it out" : "the trace and events do not bear it out"));
}

// The summary's remaining facts against the scene, the rebuilt cover and the trace. (Its wall clocks,
// integrator statistics and versions measure the run rather than claim anything of it; the manifest's
// digest is all that ties them to it.)
void Checker::check_summary_facts(const PreparedScene& prepared, const ReplayFindings& f) {
  const Scene& scene = prepared.scene;
  const double t_last = trace_.t.back();
  const double sim = summary_.sim_time_s;
  const bool failed = report_.status == RunStatus::kIntegratorFailure;
  add("summary.sim_time_s", failed ? sim >= t_last : sim == t_last,
      fmt::format("claimed {}, the last row at t = {}{}", sim, t_last, failed ? " (a failed step may end later)" : ""));
  // Every robot as the scene has it, and arrived exactly when its last row is within the goal tolerance.
  std::string robots_wrong;
  const std::vector<RobotOutcome>& robots = summary_.robots;
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotSpec& r = scene.robots[i];
    const bool same = i < robots.size() && robots[i].radius_m == r.radius_m && robots[i].start == r.start &&
                      robots[i].goal == r.goal && robots[i].arrived == within_goal_at_end(scene, i);
    if (!same) robots_wrong += (robots_wrong.empty() ? "" : ", ") + std::to_string(i);
  }
  if (robots.size() != scene.robots.size())
    robots_wrong += fmt::format(" ({} listed for {} robots)", robots.size(), scene.robots.size());
  add("summary.robots", robots_wrong.empty(),
      robots_wrong.empty() ? "every robot's radius, start and goal as the scene has them; arrived exactly where the "
                             "last row is within tolerance"
                           : "differs for robots " + robots_wrong);
  const bool certified = prepared.cover_certificate.coverage_certified;
  const std::optional<DiscCoverRecord>& cover = summary_.disc_cover;
  add("summary.disc_cover",
      cover && cover->coverage_certified == certified &&
          cover->hausdorff_bound_m == prepared.cover_certificate.hausdorff_bound_m &&
          cover->epsilon_m == prepared.cover.epsilon_m,
      fmt::format("claimed {}, recomputed coverage {}, bound {:.17g} m, epsilon {} m",
                  cover ? fmt::format("coverage {}, bound {:.17g} m, epsilon {} m",
                                      !cover->coverage_certified   ? "none"
                                      : *cover->coverage_certified ? "certified"
                                                                   : "failed",
                                      cover->hausdorff_bound_m.value_or(std::nan("")), cover->epsilon_m)
                        : std::string("no disc cover"),
                  certified ? "certified" : "failed", prepared.cover_certificate.hausdorff_bound_m,
                  prepared.cover.epsilon_m));
  add("summary.parameters", parameters_to_json(summary_.parameters) == parameters_to_json(scene.parameters),
      "every parameter as scene.resolved.json resolves it");
  add("summary.warnings", summary_.warnings == prepared.world.warnings,
      fmt::format("{} warnings claimed, {} when the world is built again", summary_.warnings.size(),
                  prepared.world.warnings.size()));
  add("summary.scene", summary_.scene == scene.name,
      fmt::format("claimed '{}', the resolved scene's name '{}'", summary_.scene, scene.name));
  // (The run integrates the bound over its dense output, the check over the rows: the two excesses
  // differ in their last digits, but they must agree on whether V ever exceeded its bound.)
  const double excess = summary_.monitors.lyapunov_max_excess;
  add("summary.lyapunov_max_excess", (excess > 0.0) == (f.monitors.lyapunov_max_excess > 0.0),
      fmt::format(
          "claimed {:.6g}, recomputed {:.6g}: {}", excess, f.monitors.lyapunov_max_excess,
          f.monitors.lyapunov_max_excess > 0.0 ? "V exceeds its bound somewhere" : "V never exceeds its bound"));
  // The run's own between-step bounds (from its dense output) are not the check's (a Hermite
  // interpolant of the rows, safety.* above): they must be positive and no larger than the row minima.
  // (A run that ended at its first row has no step: the run writes its "none yet" 1e300 there.)
  const bool no_step = trace_.t.size() == 1;
  const auto between = [&](double b, double at_rows) { return no_step ? b >= 1e299 : b > 0.0 && b <= at_rows; };
  const MonitorSummary& c = summary_.monitors;
  const bool pairs = scene.robots.size() > 1;
  add("summary.between_steps",
      between(c.min_clearance_obstacle_between_m, c.min_clearance_obstacle_m) &&
          (!pairs || between(c.min_clearance_robot_between_m, c.min_clearance_robot_m)),
      "the run's own between-step minima are positive and at most its row minima (the check proves its own, safety.*)");
}

RunCheckReport Checker::run() {
  InputClaims inputs = check_inputs(dir_, options_);
  add_all(inputs.verdicts);
  // Nothing else is read from a directory that holds what a run does not write (a link out of it, a FIFO).
  if (!inputs.directory_sound) return report_;
  summary_ = read_run_summary(dir_);
  Scene scene = load_resolved_scene(dir_);
  if (scene.map && inputs.moved.contains(scene.map->yaml_path))
    scene.map->yaml_path = inputs.moved.at(scene.map->yaml_path);
  report_.verdicts.push_back(check_resolved_scene(inputs, scene));
  report_.scene = describe_scene(inputs, scene, options_);
  // (the trace read beside the scene's preparation, its disc cover, when the proof has threads)
  const std::filesystem::path trace_file = run_files::trace_in(dir_);
  std::future<RunTrace> trace_read;
  if (options_.prove_closed_loop && options_.proof_threads > 1 && std::filesystem::exists(trace_file)) {
    trace_read = std::async(std::launch::async,
                            [&trace_file, robots = scene.robots.size()] { return read_trace(trace_file, robots); });
  }
  std::shared_ptr<const PreparedScene> prepared;
  try {
    prepared = std::make_shared<const PreparedScene>(prepare_scene(scene));
  } catch (const InputError& e) {
    add("scene", false, std::string("scene.resolved.json does not prepare: ") + e.what());
    return report_;
  }
  report_.prepared = prepared;
  add("scene.disc_cover", summary_.disc_cover && summary_.disc_cover->disc_count == prepared->cover.discs.size(),
      fmt::format("rebuilt and certified: {} discs, error bound {:.3g} m", prepared->cover.discs.size(),
                  prepared->cover_certificate.hausdorff_bound_m));
  const Method method = summary_.method;
  const ControlLaw law = inputs.manifest ? inputs.manifest->invocation.law : ControlLaw::kCorrected;
  const bool invocation = !inputs.manifest || (inputs.manifest->invocation.method == method &&
                                               inputs.manifest->invocation.seed == summary_.seed &&
                                               summary_.planner == inputs.manifest->invocation.planner_that_ran());
  add("invocation", invocation, "method, planner and seed as the manifest has them");
  if (!invocation) return report_;
  Funnel funnel;
  if (method != Method::kField) {
    funnel = choose_funnel(prepared->scene, prepared->cover);
    add("funnel.size",
        summary_.funnel && summary_.funnel->tau_m == funnel.tau_m && summary_.funnel->rho_m == funnel.rho_m,
        fmt::format("tau = {:.6g} m, rho = {:.6g} m recomputed from the scene (DESIGN 1.4)", funnel.tau_m,
                    funnel.rho_m));
  } else {
    add("funnel.size", !summary_.funnel && !summary_.planner_calls,
        "the field alone claims no funnel and no planner call");
  }
  if (!std::filesystem::exists(trace_file)) {
    add("trace", false,
        "no trace in the directory: the trace, the escapes, the replay and the status are not checked (check --rerun "
        "regenerates it)",
        false);
    return report_;
  }
  trace_ = trace_read.valid() ? trace_read.get() : read_trace(trace_file, scene.robots.size());
  events_ = read_events(dir_ / run_files::kEvents);
  check_trace_shape(*prepared);
  const EscapeClaims escapes = check_escapes(dir_, summary_, *prepared, funnel, trace_, events_);
  add_all(escapes.verdicts);
  // The replay and the proof, which only read the scene and the trace: side by side when the proof has threads.
  const auto replay = [&] { return replay_trace(*prepared, funnel, law, summary_.seed, trace_, escapes.escapes); };
  std::future<ReplayFindings> beside;
  if (options_.prove_closed_loop && options_.proof_threads > 1) beside = std::async(std::launch::async, replay);
  std::optional<FaithfulnessFindings> proof;
  const double from_s = options_.proof_from_s.value_or(0.0);
  if (options_.prove_closed_loop)
    proof = prove_faithful(*prepared, funnel, law, summary_.seed, trace_, escapes.escapes, from_s,
                           std::max(1U, options_.proof_threads));
  ReplayFindings findings = beside.valid() ? beside.get() : replay();
  const std::size_t robots = prepared->scene.robots.size();
  add_all(replay_claims(findings, robots, proof ? &*proof : nullptr, options_.proof_from_s.has_value(), events_));
  add_all(claimed_monitor_claims(summary_.monitors, findings, robots, events_));
  if (proof) {
    add_all(solution_claim(*proof, prepared->scene.parameters.disturbance.lambda));
    if (options_.proof_from_s) {  // (a diagnostic: what lies before is not proven)
      ClaimVerdict& v = report_.verdicts.back();
      v.detail = fmt::format("from t = {:g} s only (check --proof-from, a diagnostic): {}", from_s, v.detail);
      v.holds = false;
      v.checked = false;
    }
  } else {
    add("closed_loop.solution", false, "not proven (check --skip-proof): a pass needs the proof", false);
  }
  check_status(*prepared, findings);
  add_all(check_executive(prepared->scene, summary_, trace_, events_));
  report_.verdicts.push_back(check_events(prepared->scene, summary_, trace_, events_));
  report_.verdicts.push_back(check_arrivals(prepared->scene, trace_, events_));
  add_all(check_arrival_times(summary_, trace_, events_));
  check_summary_facts(*prepared, findings);
  report_.lyapunov = std::move(findings.lyapunov);
  report_.trace = std::make_shared<const RunTrace>(std::move(trace_));
  return report_;
}

}  // namespace

bool RunCheckReport::all_hold() const {
  return std::all_of(verdicts.begin(), verdicts.end(), [](const ClaimVerdict& v) { return v.holds && v.checked; });
}

bool RunCheckReport::all_hold_but(std::string_view claim) const {
  return std::all_of(verdicts.begin(), verdicts.end(),
                     [&](const ClaimVerdict& v) { return v.claim == claim || (v.holds && v.checked); });
}

const ClaimVerdict* RunCheckReport::verdict(std::string_view claim) const {
  const auto it =
      std::find_if(verdicts.begin(), verdicts.end(), [&](const ClaimVerdict& v) { return v.claim == claim; });
  return it == verdicts.end() ? nullptr : &*it;
}

RunCheckReport check_run(const std::filesystem::path& dir, const CheckOptions& options) {
  return Checker(dir, options).run();
}

}  // namespace certnav
