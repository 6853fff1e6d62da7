// The attempts that call a sampling planner (escape_attempts.hpp): the portfolio's EST glance and
// RRT-Connect on the deadlock's clusters, and the paper's Alg. 2 (EscapeSchedule's subsets).
#include "escape_attempts.hpp"

#include "certnav/lib/timed_path.hpp"
#include "certnav/planner/deadlock_cluster.hpp"
#include "certnav/planner/subset_order.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

namespace certnav {
namespace {

// The portfolio's clusters: at most this many robots (RRT-Connect solved 6-robot door swaps in
// milliseconds and 8 robots of Scene 1 in about a second from the starts; 12 not in 60 s), at most this
// many clusters per deadlock, and this many MPTimeouts of iterations each.
constexpr std::size_t kClusterMaxRobots = 6;
constexpr std::size_t kClustersPerDeadlock = 3;
constexpr double kClusterTimeoutFactor = 8.0;
// A cluster's plan may take this many times as long as its robots going one after another straight to
// their goals, plus this slack. The wandering plans on Willow Garage took 4.7–6.4 times and none fitted
// in the simulated time left (checked as well); a factor of 3 refused plans that would have ended a
// 15-robot run in time (seed 17: 120 s of path with 250 s left), where the straight line is much
// shorter than the corridors' way.
constexpr double kClusterDetourFactor = 6.0;
constexpr double kClusterDetourSlack_s = 10.0;
// A glance at each robot alone before anything else: 1/64 of MPTimeout (3e3 iterations; the singles
// that succeeded in a field of posts needed a few hundred).
constexpr double kSingleGlanceFraction = 1.0 / 64.0;

// A cluster's RRT-Connect plan moves every robot of the cluster at once, at random, all the way to the
// goals: through a door or a junction a few metres, fine, but on a floor plan's long way round it wanders
// (Willow Garage, 15 robots: a robot 35 m from its goal got a 630–860 s escape, and four runs of twenty
// ran out of simulated time that the paper's subsets had finished in). The reference is the robots
// going one after another, each straight to its goal at the escapes' peak speed (robots through a door
// take turns; the route distance would be tighter, but it carries tolls for the stationary robots): a
// timed path more than kClusterDetourFactor times as long is refused, and so is one that cannot end
// within the run's simulated time (executive.timeout_s); Alg. 2's subsets then make the progress in
// shorter steps. The reason, or nothing when the plan is acceptable.
EscapeContext::Refusal wandering(const DeadlockView& deadlock, const EscapeContext& context,
                                 const std::vector<int>& subset) {
  return [&deadlock, &context, &subset](const EscapePlan& plan) -> std::optional<std::string> {
    double one_after_another = 0.0;
    for (int r : subset) {
      const auto i = static_cast<std::size_t>(r);
      one_after_another += (deadlock.x[i] - context.goals()[i]).norm();
    }
    const double v = context.params().ppc.path_speed_m_s;
    const double reference_s =
        15.0 / 8.0 * one_after_another / v;  // the quintic's time over those ways (timed_path.hpp)
    const double duration_s = TimedPath(plan.path, v).duration_s();
    if (auto late = context.out_of_time(deadlock.t, duration_s)) return late;
    if (duration_s <= kClusterDetourFactor * reference_s + kClusterDetourSlack_s) return std::nullopt;
    return fmt::format(
        "the path takes {:.0f} s; its robots one after another, straight to their goals, {:.0f} s (more than {:g} "
        "times)",
        duration_s, reference_s, kClusterDetourFactor);
  };
}

// One of the portfolio's quick calls: only a plan that reaches the goals (exact_only), within the budget
// left; the subset and its budget remembered for Alg. 2. False when the budget is spent.
bool quick_call(DeadlockView& deadlock, EscapeContext& context, SamplingCall call, AttemptResult& result,
                const EscapeContext::Refusal& also = {}) {
  const double remaining = context.budget().remaining_s();
  if (remaining <= 0.0) return false;
  deadlock.tried.insert({call.subset, call.time_limit_s});
  call.time_limit_s = std::min(call.time_limit_s, remaining);
  call.exact_only = true;
  if (const auto certified = context.sample(deadlock, call, result, also)) {
    result.status = AttemptStatus::kEscape;
    result.escape = certified;
  }
  return true;
}

// RRT-Connect on every cluster not yet tried with `limit`, taking only plans that do not wander.
AttemptResult clusters_with(DeadlockView& deadlock, EscapeContext& context, double limit) {
  AttemptResult result;
  for (const std::vector<int>& cluster : deadlock.clusters.value_or(std::vector<std::vector<int>>{})) {
    if (deadlock.tried.contains({cluster, limit})) continue;
    const SamplingCall call{.subset = cluster,
                            .time_limit_s = limit,
                            .algorithm = PlannerAlgorithm::kRrtConnect,
                            .range_m = context.params().executive.centralized_range_m,
                            .min_step_fraction = 1.0};
    quick_call(deadlock, context, call, result, wandering(deadlock, context, cluster));
    if (result.status == AttemptStatus::kEscape) return result;
  }
  return result;
}

// The clusters of robots in each other's way (deadlock_cluster.hpp), their search charged in one piece
// (it asks for routes, which charge themselves).
void find_clusters(DeadlockView& deadlock, EscapeContext& context) {
  PlanningBudget::Stopwatch search = context.budget().start();
  deadlock.clusters =
      deadlock_clusters({.positions = deadlock.x,
                         .goals = context.goals(),
                         .radii = context.radii(),
                         .arrived = deadlock.arrived,
                         .route_passes = [&](std::size_t i) { return context.route_passes(deadlock, i); }},
                        kClusterMaxRobots, kClustersPerDeadlock);
  const double elapsed = search.stop();
  context.say(fmt::format(
      "  every robot's route passes another; clusters in each other's way: {} ({:.2f} s)",
      deadlock.clusters->empty() ? std::string("none") : fmt::format("{}", fmt::join(*deadlock.clusters, " ")),
      elapsed));
}

}  // namespace

// The clusters are found first, before the glance's calls: their search is charged to the budget before
// any call is given what is left.
AttemptResult glance(DeadlockView& deadlock, EscapeContext& context) {
  find_clusters(deadlock, context);
  AttemptResult result;
  const double limit = kSingleGlanceFraction * context.params().executive.planner_initial_timeout_s;
  for (int i : deadlock.unarrived) {
    const SamplingCall call{.subset = {i},
                            .time_limit_s = limit,
                            .algorithm = PlannerAlgorithm::kEst,
                            .range_m = context.params().executive.est_range_m,
                            .min_step_fraction = context.params().executive.est_min_step_fraction};
    quick_call(deadlock, context, call, result);
    if (result.status == AttemptStatus::kEscape) return result;
  }
  return result;
}

AttemptResult clusters(DeadlockView& deadlock, EscapeContext& context) {
  return clusters_with(deadlock, context, context.params().executive.planner_initial_timeout_s);
}

AttemptResult clusters_longer(DeadlockView& deadlock, EscapeContext& context) {
  return clusters_with(deadlock, context, kClusterTimeoutFactor * context.params().executive.planner_initial_timeout_s);
}

// Alg. 2 (DESIGN §2 step 2): the schedule's subsets (NRobMP and MPTimeout growing), one call each within
// the budget left, the first certified plan the escape.
AttemptResult paper_subsets(DeadlockView& deadlock, EscapeContext& context) {
  const Parameters& params = context.params();
  const std::size_t n = deadlock.x.size();
  AttemptResult result;
  EscapeSchedule schedule(deadlock.x, context.goals(), deadlock.arrived,
                          static_cast<std::size_t>(params.executive.planner_initial_robots),
                          params.executive.planner_initial_timeout_s, std::max<std::size_t>(8, 2 * n),
                          [&] { return context.route_blockers(deadlock); });
  while (const auto next = schedule.next()) {
    const double remaining = context.budget().remaining_s();
    if (remaining <= 0.0) {
      result.status = AttemptStatus::kBudgetSpent;
      return result;
    }
    if (deadlock.tried.contains({next->robots, next->time_limit_s})) continue;  // the portfolio's, already refused
    const SamplingCall call{.subset = next->robots,
                            .time_limit_s = std::min(next->time_limit_s, remaining),
                            .algorithm = context.strategy().subsets,
                            .range_m = params.executive.est_range_m,
                            .min_step_fraction = params.executive.est_min_step_fraction};
    if (const auto certified = context.sample(deadlock, call, result)) {
      result.status = AttemptStatus::kEscape;
      result.escape = certified;
      return result;
    }
  }
  return result;
}

}  // namespace certnav
