// The portfolio's route attempts (escape_attempts.hpp): a robot alone along its grid route straightened
// (route_escape.hpp), no sampling, with the concurrent escapes beside it (escape_concurrent.cpp).
#include "escape_attempts.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>

namespace certnav {

// A robot whose cheapest route passes no other robot is stuck on the obstacles alone (the floor plans'
// deadlocks, nearly all of them): it follows its route, straightened (route_escape.hpp), nearest goal
// first, each route searched only when the nearer ones gave no plan; when no route plan is certified,
// Alg. 2 as the paper has it, whose single-robot EST is at its best there.
AttemptResult route_escape(DeadlockView& deadlock, EscapeContext& context) {
  AttemptResult result;
  bool free_route = false;
  for (int i : deadlock.unarrived) {
    if (!context.routes() || context.budget().spent()) break;  // (Alg. 2 then ends the run)
    if (!context.route_passes(deadlock, static_cast<std::size_t>(i)).empty()) continue;
    free_route = true;
    if (context.budget().spent()) break;
    context.say(fmt::format("  robot {}'s route passes no other robot", i));
    if (auto first =
            context.certify(deadlock.x, route_call(deadlock.t, {i}, RoutePlanner::kRoute), shown(RoutePlanner::kRoute),
                            context.route_plan(deadlock.x, i, false), EscapeContext::PlanChecks::kTimeLeft, result)) {
      result.escape = run_beside(deadlock, context, *first, result);
      result.status = AttemptStatus::kEscape;
      return result;
    }
  }
  if (free_route) {
    context.say("  no route plan certified: the paper's subsets");
    result.status = AttemptStatus::kToSubsets;
  }
  return result;
}

// A route that passes other robots only within the grid cell of room kept for a sampler to thread past
// them may still be a way for a plan that is checked exactly (Willow Garage, 15 robots: EST found such a
// way in 0.03 s after RRT-Connect on the cluster had spent 5–12 s).
AttemptResult tight_route(DeadlockView& deadlock, EscapeContext& context) {
  AttemptResult result;
  for (int i : deadlock.unarrived) {
    if (!context.routes() || context.budget().spent()) break;
    context.adopt(deadlock.x, route_call(deadlock.t, {i}, RoutePlanner::kRoute), shown(RoutePlanner::kRoute),
                  context.route_plan(deadlock.x, i, true), EscapeContext::PlanChecks::kTimeLeft, result);
    if (result.status == AttemptStatus::kEscape) {
      result.escape = run_beside(deadlock, context, *result.escape, result);
      return result;
    }
  }
  return result;
}

}  // namespace certnav
