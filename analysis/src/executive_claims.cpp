#include "executive_claims.hpp"

#include "certnav/lib/deadlock_detector.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>

namespace certnav {
namespace {

// Every robot within executive.goal_tolerance_m of its goal at row k: the executive's success (a field step).
bool all_within_goals(const Scene& scene, const RunTrace& trace, std::size_t k) {
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    if ((trace.x[k][i] - scene.robots[i].goal).norm() > scene.parameters.executive.goal_tolerance_m) return false;
  }
  return true;
}

double max_speed(const RunTrace& trace, std::size_t k) { return DeadlockDetector::max_speed(trace.v[k]); }

const MonitorEvent* deadlock_event_at(const std::vector<MonitorEvent>& events, double t) {
  for (const MonitorEvent& e : events) {
    if (e.type == EventType::kDeadlock && e.t == t) return &e;
  }
  return nullptr;
}

// What one field row shows against the rules: nothing, or the first discrepancy, for a person.
std::optional<std::string> row_against_rules(const std::optional<Deadlock>& fired, const MonitorEvent* declared,
                                             const RunTrace& trace, std::size_t k) {
  const double t = trace.t[k];
  if (!fired && !declared) return std::nullopt;
  if (!fired) return fmt::format("a deadlock is declared at t = {} (row {}) where neither rule fires", t, k);
  if (!declared) {
    return fmt::format("a deadlock rule fires at t = {} (row {}: {}) and no deadlock is declared there", t, k,
                       fired->reason);
  }
  if (declared->robots != fired->stuck || declared->detail != fired->reason || declared->size != max_speed(trace, k)) {
    return fmt::format(
        "the deadlock at t = {} (row {}) is declared with robots, reason or speed other than the rules give ({}; "
        "{} robots not home; fastest {} m/s)",
        t, k, fired->reason, fired->stuck.size(), max_speed(trace, k));
  }
  if (k + 1 < trace.t.size() && trace.phase[k + 1] == trace_columns::kField) {
    return fmt::format("the field goes on past the deadlock declared at t = {} (row {}): no escape follows it", t, k);
  }
  return std::nullopt;
}

// DESIGN §2's deadlock rules (lib's DeadlockDetector, which reads rows only) replayed on the trace as the
// executive applies them — the rules of the summary's method and planner (`deadlock_rules_of`; the
// invocation claim ties both to the manifest): restarted at the first row and wherever an escape hands back to the
// field (its last row), fed every field row but one that ends the run as a success. The run must declare a deadlock at
// exactly the rows where a rule fires, with the robots, the reason and the speed the rule gives, and the
// field must not go on past one.
ClaimVerdict deadlock_verdict(const Scene& scene, const RunSummary& summary, const RunTrace& trace,
                              const std::vector<MonitorEvent>& events) {
  std::vector<Vec2> goals;
  for (const RobotSpec& robot : scene.robots) goals.push_back(robot.goal);
  DeadlockDetector rules(scene.parameters.executive, goals, deadlock_rules_of(summary.method, summary.planner));
  rules.restart(trace.t[0], trace.x[0], trace.v[0]);
  std::size_t declared = 0;
  for (std::size_t k = 1; k < trace.t.size(); ++k) {
    if (trace.phase[k] != trace_columns::kField) {
      const bool hands_back = k + 1 < trace.t.size() && trace.phase[k + 1] == trace_columns::kField;
      if (hands_back) rules.restart(trace.t[k], trace.x[k], trace.v[k]);
      continue;
    }
    if (all_within_goals(scene, trace, k)) continue;  // (the executive's success: executive.success holds it)
    const MonitorEvent* event = deadlock_event_at(events, trace.t[k]);
    if (event) ++declared;
    if (auto wrong = row_against_rules(rules.observe(trace.t[k], trace.x[k], trace.v[k]), event, trace, k)) {
      return {"executive.deadlocks", false, *wrong};
    }
  }
  const auto in_events = static_cast<std::size_t>(std::count_if(
      events.begin(), events.end(), [](const MonitorEvent& e) { return e.type == EventType::kDeadlock; }));
  if (in_events != declared) {
    return {
        "executive.deadlocks", false,
        fmt::format("{} deadlock events, {} of them at field rows where the rules were applied", in_events, declared)};
  }
  return {"executive.deadlocks", true,
          fmt::format("the deadlock rules replayed on every field row fire exactly at the {} declared deadlocks",
                      declared)};
}

}  // namespace

std::vector<ClaimVerdict> check_executive(const Scene& scene, const RunSummary& summary, const RunTrace& trace,
                                          const std::vector<MonitorEvent>& events) {
  std::vector<ClaimVerdict> out;
  if (trace.t.empty()) return out;
  const double timeout = scene.parameters.executive.timeout_s;
  const double t_last = trace.t.back();
  out.push_back(
      {"executive.timeout", t_last <= timeout * (1 + 1e-12),
       fmt::format("the last row at t = {} s, the simulated-time budget executive.timeout_s = {} s", t_last, timeout)});
  // The executive ends the run at the first field step that leaves every robot within tolerance.
  std::size_t first_success = trace.t.size();
  for (std::size_t k = 1; k + 1 < trace.t.size() && first_success == trace.t.size(); ++k) {
    if (trace.phase[k] == trace_columns::kField && all_within_goals(scene, trace, k)) first_success = k;
  }
  out.push_back(
      {"executive.success", first_success == trace.t.size(),
       first_success == trace.t.size()
           ? std::string("no field row before the last has every robot within its goal tolerance")
           : fmt::format("every robot is within its goal tolerance at field row {} (t = {}), where the run ends as a "
                         "success, yet it goes on to t = {}",
                         first_success, trace.t[first_success], t_last)});
  out.push_back(deadlock_verdict(scene, summary, trace, events));
  // Every planner call answers a deadlock declared at its time (the centralized plan: the start).
  if (summary.planner_calls) {
    std::size_t unanswered = 0;
    double first = 0.0;
    for (const PlannerCallRecord& call : *summary.planner_calls) {
      const bool declared =
          summary.method == Method::kCentralized ? call.t == 0.0 : has_event(events, EventType::kDeadlock, call.t);
      if (!declared && unanswered++ == 0) first = call.t;
    }
    out.push_back(
        {"executive.planner_calls", unanswered == 0,
         unanswered == 0
             ? fmt::format("each of the {} planner calls answers a deadlock declared at its time{}",
                           summary.planner_calls->size(), summary.method == Method::kCentralized ? " (the start)" : "")
             : fmt::format("{} planner calls answer no deadlock event at their time (the first at t = {})", unanswered,
                           first)});
  }
  return out;
}

}  // namespace certnav
