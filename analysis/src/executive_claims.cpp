#include "executive_claims.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace certnav {
namespace {

// Every robot within executive.goal_tolerance_m of its goal at row k: the executive's success (a field step).
bool all_within_goals(const Scene& scene, const RunTrace& trace, std::size_t k) {
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    if ((trace.x[k][i] - scene.robots[i].goal).norm() > scene.parameters.executive.goal_tolerance_m) return false;
  }
  return true;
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
