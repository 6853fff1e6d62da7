#include "certnav/analysis/run_check.hpp"

#include "certnav/analysis/run_summary.hpp"
#include "certnav/analysis/run_trace.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"
#include "check_inputs.hpp"
#include "escape_claims.hpp"
#include "event_claims.hpp"
#include "executive_claims.hpp"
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
  void check_replay(const ReplayFindings& f, std::size_t robots, const FaithfulnessFindings* proof);
  void check_solution(const FaithfulnessFindings& f, double lambda);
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

// The closed-loop proof of DESIGN §4: X is proven a solution of the recorded closed loop, with a disturbance
// within δ of the seed's at every instant of every phase, and every row within the checker's distance of X
// (claim closed_loop.solution); what it found, phase by phase, beside it as measurements.
void Checker::check_solution(const FaithfulnessFindings& f, double lambda) {
  using B = FaithfulnessBounds;
  const auto line = [&](const char* name, const PhaseProof& p, double delta) {
    if (p.intervals == 0) return;
    report_.measurements.push_back(fmt::format(
        "closed loop, {}: {:.3f}% of {:.6g} s proven within {:g} m/s^2 of the seed's disturbance at every instant "
        "({} of {} knot intervals, {} pieces); the {} others ({} with a switch of the law's branch) are windows of "
        "{:.3g} s in all, the largest defect in them proven between {:.3g} and {:.3g} m/s^2, and at most {:.3g} m/s of "
        "velocity carried by them in all; the disturbance that makes X exact is proven admissible, ||f*_i|| <= lambda "
        "||v_i||, on {:.3f}% of the robot-time; lambda* = {:.3g} where a robot moves (at least the deadlock speed), "
        "against lambda = {:g}",
        name, p.span_s > 0.0 ? 100.0 * p.proven_s / p.span_s : 100.0, p.span_s, delta, p.proven, p.intervals, p.pieces,
        p.intervals - p.proven, p.switching, p.span_s - p.proven_s, p.unproven_lower, p.window_bound, p.window_impulse,
        100.0 * p.admissible_share, p.lambda_star, lambda));
  };
  line("field phases", f.field, B::kDefectField_m_s2);
  line("escapes", f.escape, B::kDefectEscape_m_s2);
  const auto unproven = [](const PhaseProof& p) { return p.span_s - p.proven_s; };
  const bool whole = f.ran && f.field.proven == f.field.intervals && f.escape.proven == f.escape.intervals;
  const bool near = f.row_deviation_m <= B::kRowDeviation_m && f.row_deviation_m_s <= B::kRowDeviation_m_s;
  std::string detail;
  if (!f.ran) {
    detail = "nothing is proven of rows whose times do not increase";
  } else {
    detail = fmt::format(
        "X (piecewise quintic, C2 within each phase) {} a solution of the recorded closed loop with a disturbance "
        "within "
        "{:g} m/s^2 (field) and {:g} m/s^2 (escapes) of the seed's at every instant{}; every row within {:.3g} m and "
        "{:.3g} m/s of X (at most {:g} m and {:g} m/s)",
        whole && near ? "is proven" : "is not proven", B::kDefectField_m_s2, B::kDefectEscape_m_s2,
        whole ? fmt::format(" ({} pieces)", f.field.pieces + f.escape.pieces)
              : fmt::format(": {:.3g} s of the field and {:.3g} s of the escapes are not proven, the largest defect "
                            "there proven above {:.3g} m/s^2",
                            unproven(f.field), unproven(f.escape),
                            std::max(f.field.unproven_lower, f.escape.unproven_lower)),
        f.row_deviation_m, f.row_deviation_m_s, B::kRowDeviation_m, B::kRowDeviation_m_s);
  }
  if (std::isfinite(f.refuted_at_s))
    detail += fmt::format("; the proof stopped there, at t = {:.6g} s", f.refuted_at_s);
  add("closed_loop.solution", whole && near, detail);
}

void Checker::check_replay(const ReplayFindings& f, std::size_t robots, const FaithfulnessFindings* proof) {
  const MonitorSummary& m = f.monitors;
  // The cubic replay's defects per step, in tolerances: what the integrator left between two rows. A
  // measurement: closed_loop.solution proves the trajectory, whatever the rows' layout.
  const auto defect = [&](const char* what, const StepDefect& d) {
    report_.measurements.push_back(
        fmt::format("replay, {} defect per step in tolerances: median {:.3g}, 90% {:.3g}, largest {:.3g} at row {}",
                    what, d.quantile(0.5), d.quantile(0.9), d.max, d.row));
  };
  defect("position (x' = v)", f.position);
  defect("velocity, field steps,", f.velocity_field);
  defect("velocity, escape steps,", f.velocity_escape);
  add("replay.defined", f.undefined_steps == 0,
      fmt::format("{} steps where the law is undefined (outside a funnel)", f.undefined_steps));
  // On X, the trajectory closed_loop.solution is about: clearance is 1-Lipschitz in a robot's centre, so X's is
  // at least the cubic's less E = sup ‖X − H‖ (twice that for a pair), H's proven at and between the rows.
  const auto on_x = [&](double rows, double between, double share) {
    if (proof == nullptr) return std::pair{true, std::string("; on X not proven (check --skip-proof)")};
    const double lower = std::min(rows, between) - share * proof->cubic_distance_m;
    return std::pair{
        lower > 0.0,
        fmt::format("; {:.6g} m on X, the proven solution{} (the cubic within {:.3g} m of X)", lower,
                    std::isfinite(proof->refuted_at_s) ? ", as far as it is examined" : "", proof->cubic_distance_m)};
  };
  const auto obstacles_on_x = on_x(m.min_clearance_obstacle_m, m.min_clearance_obstacle_between_m, 1.0);
  add("safety.obstacles",
      m.min_clearance_obstacle_m > 0.0 && m.min_clearance_obstacle_between_m > 0.0 && obstacles_on_x.first,
      fmt::format("min exact clearance {:.6g} m at the rows, {:.6g} m proven between them on the cubic (robot {}){}",
                  m.min_clearance_obstacle_m, m.min_clearance_obstacle_between_m, m.min_clearance_obstacle_robot,
                  obstacles_on_x.second));
  if (robots > 1) {
    const auto robots_on_x = on_x(m.min_clearance_robot_m, m.min_clearance_robot_between_m, 2.0);
    add("safety.robots", m.min_clearance_robot_m > 0.0 && m.min_clearance_robot_between_m > 0.0 && robots_on_x.first,
        fmt::format("min clearance {:.6g} m at the rows, {:.6g} m proven between them on the cubic{}",
                    m.min_clearance_robot_m, m.min_clearance_robot_between_m, robots_on_x.second));
  }
  add("safety.steps", m.safety_violations == 0,
      fmt::format("{} safety findings (clearance, steps longer than the integrator's cap)", m.safety_violations));
  const bool left_claimed = std::any_of(events_.begin(), events_.end(),
                                        [](const MonitorEvent& e) { return e.type == EventType::kLeftWorkspace; });
  // Between the rows too: the margin is 1-Lipschitz in a robot's centre, so X's is at least the cubic's less E.
  const auto inside_on_x = on_x(f.min_workspace_margin_m, f.min_workspace_margin_m, 1.0);
  add("workspace", f.workspace_violations == 0 && !left_claimed && f.min_workspace_margin_m > 0.0 && inside_on_x.first,
      f.workspace_violations > 0 ? f.first_workspace_violation
      : left_claimed
          ? std::string("events.jsonl has a left_workspace event, but every disc is inside the workspace at every row")
          : fmt::format("every disc inside the workspace at every row; its margin proven at least {:.6g} m between "
                        "them on the cubic (the step ending at row {}){}",
                        f.min_workspace_margin_m, f.min_workspace_row, inside_on_x.second));
  // On X: the proof bounds a field piece only where every barrier margin in sensing range is proven at least
  // 1e-12 m² over it (lib's closed_loop_series forms a barrier's series nowhere else), so field phases proven
  // whole, from the first row to the last, keep every d_ij, d_ik of X positive at every instant.
  // (with --skip-proof or the diagnostic --proof-from the check cannot pass: the rows' margins alone decide)
  const bool diagnostic = proof == nullptr || options_.proof_from_s.has_value();
  const bool field_on_x =
      !diagnostic && proof->ran && !std::isfinite(proof->refuted_at_s) && proof->field.proven == proof->field.intervals;
  add("barrier_margins", f.min_barrier_margin > 0.0 && (diagnostic || field_on_x),
      fmt::format("min d_ij, d_ik {:.6g} over the field rows and phase switches (row {}){}", f.min_barrier_margin,
                  f.min_barrier_row,
                  proof == nullptr ? "; on X not proven (check --skip-proof)"
                  : diagnostic     ? "; on X not proven (check --proof-from, a diagnostic)"
                  : field_on_x     ? "; at least 1e-12 m^2 on X at every instant of the field phases (with "
                                     "closed_loop.solution)"
                               : "; on X not proven (closed_loop.solution does not hold over the whole field phases)"));
  add("lyapunov", m.lyapunov_violations == 0,
      fmt::format("{} steps where V(t_b) - V(t_a) exceeds the integral of its bound with the actual disturbance "
                  "(largest excess {:.3g})",
                  m.lyapunov_violations, m.lyapunov_max_excess));
  add("disturbance", m.disturbance_violations == 0,
      fmt::format("{} rows where ||f_i|| > lambda ||v_i||", m.disturbance_violations));
  add("funnel", m.funnel_violations == 0,
      m.min_funnel_margin_m < 1e299
          ? fmt::format("min margin rho - |e| {:.6g} m over the escape rows", m.min_funnel_margin_m)
          : "no escape rows");
  // The run's claims against what the replay found.
  const MonitorSummary& c = summary_.monitors;
  const auto same = [](double a, double b) { return a == b || std::fabs(a - b) <= 1e-12 * (1.0 + std::fabs(b)); };
  add("summary.min_clearance_obstacle_m",
      same(c.min_clearance_obstacle_m, m.min_clearance_obstacle_m) &&
          c.min_clearance_obstacle_robot == m.min_clearance_obstacle_robot,
      fmt::format("claimed {:.17g} (robot {}), recomputed {:.17g} (robot {})", c.min_clearance_obstacle_m,
                  c.min_clearance_obstacle_robot, m.min_clearance_obstacle_m, m.min_clearance_obstacle_robot));
  if (robots > 1) {
    add("summary.min_clearance_robot_m",
        same(c.min_clearance_robot_m, m.min_clearance_robot_m) &&
            c.min_clearance_robot_pair == m.min_clearance_robot_pair,
        fmt::format("claimed {:.17g} (robots {}, {}), recomputed {:.17g} (robots {}, {})", c.min_clearance_robot_m,
                    c.min_clearance_robot_pair[0], c.min_clearance_robot_pair[1], m.min_clearance_robot_m,
                    m.min_clearance_robot_pair[0], m.min_clearance_robot_pair[1]));
  }
  const bool escapes = m.min_funnel_margin_m < 1e299;
  const bool claimed_escapes = c.min_funnel_margin_m < 1e299;
  add("summary.min_funnel_margin",
      escapes == claimed_escapes && (!escapes || same(c.min_funnel_margin_m, m.min_funnel_margin_m)),
      fmt::format("claimed {}, recomputed {}", claimed_escapes ? fmt::format("{:.17g}", c.min_funnel_margin_m) : "none",
                  escapes ? fmt::format("{:.17g}", m.min_funnel_margin_m) : "none"));
  // Claimed violations: the summary's counts, the events, and the replay must all say zero.
  const auto count_events = [&](auto predicate) { return std::count_if(events_.begin(), events_.end(), predicate); };
  struct Count {
    const char* key;
    long claim;
    long found;
    long events;
  };
  const Count counts[] = {
      {summary_fields::kSafetyViolations, c.safety_violations, m.safety_violations,
       count_events([](const MonitorEvent& e) { return is_safety_event(e.type); })},
      {summary_fields::kLyapunovViolations, c.lyapunov_violations, m.lyapunov_violations,
       count_events([](const MonitorEvent& e) { return e.type == EventType::kLyapunovViolation; })},
      {summary_fields::kDisturbanceViolations, c.disturbance_violations, m.disturbance_violations,
       count_events([](const MonitorEvent& e) { return e.type == EventType::kDisturbanceBound; })},
      {summary_fields::kFunnelViolations, c.funnel_violations, m.funnel_violations,
       count_events([](const MonitorEvent& e) { return e.type == EventType::kFunnelViolation; })},
  };
  for (const Count& k : counts) {
    add(std::string("summary.") + k.key, k.claim == 0 && k.events == 0 && k.found == 0,
        fmt::format("claimed {}, {} in events.jsonl, {} recomputed", k.claim, k.events, k.found));
  }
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
  check_replay(findings, prepared->scene.robots.size(), proof ? &*proof : nullptr);
  if (proof) {
    check_solution(*proof, prepared->scene.parameters.disturbance.lambda);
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
