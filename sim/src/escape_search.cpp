#include "escape_search.hpp"

#include "escape_attempts.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace certnav {

EscapeSearch::EscapeSearch(const PreparedScene& prepared, Funnel funnel, bool routes, std::uint64_t seed,
                           std::vector<MonitorEvent>& events, Progress say, EscapeStrategy strategy)
    : context_(prepared, funnel, routes, events, std::move(say), strategy), seed_(seed), events_(events) {
  record_.funnel = funnel;
}

std::optional<EscapeMotion> EscapeSearch::take(AttemptResult result, const std::vector<Vec2>& x) {
  const std::size_t calls_before = record_.planner_calls.size();
  const int certificates_before = static_cast<int>(record_.certificates.size());
  for (PlannerCall& call : result.calls) {
    if (call.certificate >= 0) call.certificate += certificates_before;
    record_.planner_calls.push_back(std::move(call));
  }
  for (TubeCertificate& certificate : result.certificates) record_.certificates.push_back(std::move(certificate));
  record_.planning_time_s = context_.budget().spent_s();
  if (result.status != AttemptStatus::kEscape) return std::nullopt;
  return execute(calls_before + *result.escape, x);
}

EscapeMotion EscapeSearch::execute(std::size_t index, const std::vector<Vec2>& x) {
  PlannerCall& call = record_.planner_calls[index];
  call.executed = true;
  const EscapeRequest& certified = record_.certificates[static_cast<std::size_t>(call.certificate)].request;
  const double path_speed_m_s = context_.params().ppc.path_speed_m_s;
  EscapeMotion motion = escape_motion(certified.path, certified.moving, x, call.t, path_speed_m_s);
  ++record_.escapes;
  context_.say(fmt::format(
      "t = {:.1f} s: escape {} certified for robots {} ({} waypoints, {:.1f} s of path, planning {:.2f} s so far)",
      call.t, record_.escapes, fmt::join(certified.moving, ","), certified.path.size(), motion.path.duration_s(),
      record_.planning_time_s));
  return motion;
}

void EscapeSearch::seed_planner_once() {
  if (planner_seeded_) return;
  seed_planner(seed_);
  planner_seeded_ = true;
}

// The attempts in order, one loop: the first escape runs; an attempt that finds the rest of the portfolio
// not for this deadlock hands over to Alg. 2's subsets; a spent budget ends the search.
std::optional<EscapeMotion> EscapeSearch::after_deadlock(double t, const std::vector<Vec2>& x) {
  if (static_cast<double>(record_.escapes) >= context_.params().executive.max_escapes) {
    escapes_exhausted_ = true;
    return std::nullopt;
  }
  seed_planner_once();
  DeadlockView deadlock = context_.deadlock_at(t, x);
  bool to_subsets = false;
  for (const EscapeAttempt& attempt : escape_attempts(context_.strategy())) {
    if (to_subsets && attempt.run != &paper_subsets) continue;
    AttemptResult result = attempt.run(deadlock, context_);
    const AttemptStatus status = result.status;
    if (auto motion = take(std::move(result), x)) return motion;
    if (status == AttemptStatus::kBudgetSpent) {
      planning_exhausted_ = true;
      return std::nullopt;
    }
    to_subsets = to_subsets || status == AttemptStatus::kToSubsets;
  }
  return std::nullopt;
}

std::optional<EscapeMotion> EscapeSearch::for_all_robots(double t, const std::vector<Vec2>& x,
                                                         PlannerAlgorithm algorithm) {
  seed_planner_once();
  const Parameters& params = context_.params();
  std::vector<int> everyone(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) everyone[i] = static_cast<int>(i);
  context_.say(fmt::format("planning one {} path for all {} robots ({:g} s budget)", planner_name(algorithm), x.size(),
                           params.executive.planning_budget_s));
  // The baseline keeps OMPL's own sampler, tuned as DESIGN §2 measured (range only).
  DeadlockView start = context_.deadlock_at(t, x);
  AttemptResult result;
  if (const auto certified = context_.sample(start,
                                             {.subset = everyone,
                                              .time_limit_s = params.executive.planning_budget_s,
                                              .algorithm = algorithm,
                                              .range_m = params.executive.centralized_range_m,
                                              .min_step_fraction = 1.0},
                                             result)) {
    result.status = AttemptStatus::kEscape;
    result.escape = certified;
  }
  auto motion = take(std::move(result), x);
  if (!motion) {
    // No certified path within the cap: the baseline failed (the field alone is another method).
    // (size: the budget, not the wall time spent: events.jsonl holds no wall clock, so a re-run gives its bytes)
    events_.push_back({t, EventType::kPlanningBudget, everyone, params.executive.planning_budget_s,
                       fmt::format("no certified {} path for all robots within {} s", planner_name(algorithm),
                                   params.executive.planning_budget_s)});
    planning_exhausted_ = true;
  }
  return motion;
}

}  // namespace certnav
