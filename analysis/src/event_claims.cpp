#include "event_claims.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <set>

namespace certnav {
namespace {

bool has_call_at(const RunSummary& summary, double t) {
  if (!summary.planner_calls) return false;
  return std::any_of(summary.planner_calls->begin(), summary.planner_calls->end(),
                     [&](const PlannerCallRecord& c) { return c.t == t; });
}

// Within the goal tolerance up to an arrival root's rounding (a root is located on the tolerance circle: a
// relative 1e-6).
bool within_goal_loosely(const Scene& scene, std::size_t i, const Vec2& x) {
  return (x - scene.robots[i].goal).norm() <= scene.parameters.executive.goal_tolerance_m * (1 + 1e-6) + 1e-9;
}

// Why `e` is out of place; empty when it is where its type belongs.
std::string misplaced(const MonitorEvent& e, const Scene& scene, const RunSummary& summary, const RunTrace& trace,
                      std::set<int>& arrived) {
  const std::size_t n = scene.robots.size();
  for (const int i : e.robots) {
    if (i < 0 || static_cast<std::size_t>(i) >= n) return fmt::format("names robot {}, not one of the run's {}", i, n);
  }
  const std::size_t last = trace.t.size() - 1;
  if (e.type == EventType::kIntegratorFailure)
    return e.t >= trace.t[last] ? "" : "an integrator failure before the last row";
  const auto row = row_at(trace, e.t);
  if (!row) return "at no row of the trace";
  switch (e.type) {
    case EventType::kArrival: {
      if (e.robots.size() != 1) return "an arrival of other than one robot";
      const auto i = static_cast<std::size_t>(e.robots[0]);
      if (!within_goal_loosely(scene, i, trace.x[*row][i])) {
        return fmt::format("robot {} is not within its goal tolerance there", i);
      }
      if (!arrived.insert(e.robots[0]).second) return fmt::format("robot {} arrives a second time", i);
      return "";
    }
    case EventType::kDeadlock:
      if (trace.phase[*row] != trace_columns::kField) return "a deadlock at an escape row";
      return *row == last || has_call_at(summary, e.t)
                 ? ""
                 : "a deadlock that neither ends the run nor is answered by a planner call";
    case EventType::kEscapeCertified:
    case EventType::kEscapeRejected:
      return has_call_at(summary, e.t) ? "" : "a certification at no planner call";
    case EventType::kEscapeEnd: {
      const bool escape_row = trace.phase[*row] == trace_columns::kEscape;
      const bool segment_end = *row == last || trace.phase[*row + 1] != trace_columns::kEscape;
      return escape_row && segment_end ? "" : "an escape's end at no escape's last row";
    }
    case EventType::kPlanningBudget:
    case EventType::kEscapeCap:
      return *row == last ? "" : "a spent budget or escape cap before the last row";
    default:  // (the violations and left_workspace: claimed none by summary.* and workspace)
      return "";
  }
}

// The executive's arrival rule (sim/src/hybrid_executive.cpp, field_step): at every row whose step was a field
// step (a field row after row 0), a robot not yet arrived arrives when its arrival root fired there (a row on
// the tolerance circle, up to the root's rounding) or when it is within its goal tolerance. Without the
// roots' flags the check brackets the row: not before the first field row within the loosened circle, not
// after the first within the tolerance itself, and at a field row.
std::string arrival_rule(const Scene& scene, const RunTrace& trace, const std::vector<MonitorEvent>& events) {
  const double tolerance = scene.parameters.executive.goal_tolerance_m;
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    std::optional<std::size_t> claimed;
    for (const MonitorEvent& e : events) {
      if (e.type == EventType::kArrival && e.robots.size() == 1 && e.robots[0] == static_cast<int>(i)) {
        claimed = row_at(trace, e.t);
        if (!claimed) return fmt::format("robot {}'s arrival is at no row", i);
        break;
      }
    }
    std::optional<std::size_t> within, loosely;
    for (std::size_t k = 1; k < trace.t.size() && !within; ++k) {
      if (trace.phase[k] != trace_columns::kField) continue;
      if (!loosely && within_goal_loosely(scene, i, trace.x[k][i])) loosely = k;
      if ((trace.x[k][i] - scene.robots[i].goal).norm() <= tolerance) within = k;
    }
    if (claimed && trace.phase[*claimed] != trace_columns::kField)
      return fmt::format("robot {} arrives at an escape row (t = {}): the executive notes arrivals in field steps", i,
                         trace.t[*claimed]);
    if (within && !claimed)
      return fmt::format("robot {} is within its goal at row {} (t = {}), and no arrival is declared", i, *within,
                         trace.t[*within]);
    if (claimed && within && *claimed > *within)
      return fmt::format("robot {}'s arrival at t = {} is late: it is within its goal from row {} (t = {})", i,
                         trace.t[*claimed], *within, trace.t[*within]);
    if (claimed && (!loosely || *claimed < *loosely))
      return fmt::format("robot {}'s arrival at t = {} precedes every field row at its goal", i, trace.t[*claimed]);
  }
  return "";
}

}  // namespace

ClaimVerdict check_arrivals(const Scene& scene, const RunTrace& trace, const std::vector<MonitorEvent>& events) {
  if (trace.t.empty()) return {"events.arrivals", false, "the trace has no row", false};
  const std::string why = arrival_rule(scene, trace, events);
  return {"events.arrivals", why.empty(),
          why.empty() ? "the arrival rule replayed on the field rows: each robot's arrival where the executive notes it"
                      : why};
}

namespace {
std::string seconds(const std::optional<double>& t) { return t ? fmt::format("{:.17g} s", *t) : "none"; }
}  // namespace

std::vector<ClaimVerdict> check_arrival_times(const RunSummary& summary, const RunTrace& trace,
                                              const std::vector<MonitorEvent>& events) {
  const std::size_t n = summary.robots.size();
  const std::vector<std::optional<double>> arrivals = arrival_times(events, n);
  std::string wrong;
  for (std::size_t i = 0; i < n; ++i) {
    if (summary.robots[i].arrival_t_s == arrivals[i]) continue;
    if (wrong.empty())
      wrong = fmt::format("robot {} claims {}, its arrival event {}", i, seconds(summary.robots[i].arrival_t_s),
                          seconds(arrivals[i]));
  }
  std::vector<ClaimVerdict> out;
  out.push_back(
      {"summary.arrival_t_s", wrong.empty(),
       wrong.empty() ? fmt::format("each of the {} robots' arrival time that of its arrival event", n) : wrong});
  if (trace.t.empty()) {
    out.push_back({"summary.makespan_s", false, "the trace has no row", false});
    out.push_back({"summary.flowtime_s", false, "the trace has no row", false});
    return out;
  }
  const MakespanFlowtime recomputed = makespan_and_flowtime(summary.status, trace.t.back(), arrivals);
  const bool success = summary.status == RunStatus::kSuccess;
  out.push_back(
      {"summary.makespan_s", summary.makespan_s == recomputed.makespan_s,
       fmt::format(
           "claimed {}, recomputed {} ({})", seconds(summary.makespan_s), seconds(recomputed.makespan_s),
           success ? "the last row's t, where every robot is within its tolerance" : "none: the run did not succeed")});
  out.push_back(
      {"summary.flowtime_s", summary.flowtime_s == recomputed.flowtime_s,
       fmt::format("claimed {}, recomputed {} ({})", seconds(summary.flowtime_s), seconds(recomputed.flowtime_s),
                   !success                ? "none: the run did not succeed"
                   : recomputed.flowtime_s ? "the sum of the arrival events' times"
                                           : "none: a robot has no arrival event")});
  return out;
}

ClaimVerdict check_events(const Scene& scene, const RunSummary& summary, const RunTrace& trace,
                          const std::vector<MonitorEvent>& events) {
  if (trace.t.empty()) return {"events.placed", false, "the trace has no row", false};
  std::set<int> arrived;
  std::size_t wrong = 0;
  std::string first;
  for (std::size_t k = 0; k < events.size(); ++k) {
    const std::string why = misplaced(events[k], scene, summary, trace, arrived);
    if (!why.empty() && wrong++ == 0) {
      first = fmt::format("line {} ({} at t = {}): {}", k + 1, to_string(events[k].type), events[k].t, why);
    }
  }
  return {"events.placed", wrong == 0,
          wrong == 0 ? fmt::format("each of the {} events at a row and where its type belongs", events.size())
                     : fmt::format("{} events out of place, the first {}", wrong, first)};
}

}  // namespace certnav
