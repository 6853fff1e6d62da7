// The portfolio's route attempts (escape_attempts.hpp): a robot alone along its grid route straightened
// (route_escape.hpp), no sampling, and the concurrent escapes that run beside the first of them
// (concurrent_escape.hpp).
#include "escape_attempts.hpp"

#include "certnav/planner/concurrent_escape.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>

namespace certnav {
namespace {

// Escapes run beside each other only with this much more than the pair clearance between them (floating
// point picks them; the joint certificate decides exactly), and a joint path not certified loses a part
// and is tried again at most this many times in all.
constexpr double kApartSlack_m = 1e-6;
constexpr int kJointAttempts = 3;

PlannerCall route_call(double t, std::vector<int> robots, RoutePlanner planner) {
  return {.t = t, .robots = std::move(robots), .planner = std::string(route_planner_name(planner))};
}
std::string shown(RoutePlanner planner) { return std::string(route_planner_name(planner)); }

// The path of the certified call `call` of `result` as one part of a joint escape.
EscapePart part_of(const AttemptResult& result, std::size_t call) {
  const EscapeRequest& r = result.certificates[static_cast<std::size_t>(result.calls[call].certificate)].request;
  return EscapePart{r.moving, r.path};
}

// Why robot j's route plan may not join the escapes `parts` at once; nothing when it may.
EscapeContext::Refusal meets_a_joined_escape(const DeadlockView& deadlock, EscapeContext& context,
                                             const std::vector<EscapePart>& parts, int j) {
  return [&deadlock, &context, &parts, j](const EscapePlan& plan) -> std::optional<std::string> {
    std::vector<EscapePart> with = parts;
    with.push_back({{j}, plan.path});
    const EscapePart joint = join(with);
    if (!parts_keep_apart(with, joint, context.radii(), context.funnel().tau_m, kApartSlack_m)) {
      return std::string("its path meets an escape it would run beside");
    }
    if (!joint_end_accepted(context.problem_for(deadlock.x, joint.moving), joint)) {
      return std::string("beside the escapes it would join, its end is not one the field can take over from");
    }
    return std::nullopt;
  };
}

// The joint path of `parts` (the calls `joined` of `result`) certified as a whole; when it is not, the
// part of the certificate's witness is left out (never the first; else the last one joined) and the rest
// tried again. The joint call when certified.
std::optional<std::size_t> certify_joint(const DeadlockView& deadlock, EscapeContext& context,
                                         std::vector<EscapePart>& parts, std::vector<std::size_t>& joined,
                                         AttemptResult& result) {
  const char* const left_out = "certified; left out of the concurrent escape (its joint path was not certified)";
  for (int attempt = 0; attempt < kJointAttempts && joined.size() > 1; ++attempt) {
    const auto t0 = std::chrono::steady_clock::now();
    EscapePart joint = join(parts);
    EscapePlan plan;
    plan.found = true;
    plan.status = shown(RoutePlanner::kConcurrent);
    plan.path = std::move(joint.path);
    plan.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::size_t certified_before = result.certificates.size();
    if (const auto call =
            context.certify(deadlock.x, route_call(deadlock.t, joint.moving, RoutePlanner::kConcurrent),
                            shown(RoutePlanner::kConcurrent), plan, EscapeContext::PlanChecks::kTimeLeft, result)) {
      for (std::size_t k : joined) result.calls[k].status = "certified; runs in the concurrent escape";
      context.say(fmt::format("  {} escapes run at once, keeping apart: robots {}", joined.size(),
                              fmt::join(joint.moving, ",")));
      return call;
    }
    if (result.certificates.size() == certified_before)
      break;  // refused before its certificate (out of time): so would the rest be
    const MarginWitness& worst = result.certificates.back().worst;
    const auto holds = [&](const EscapePart& p, int robot) {
      return std::find(p.moving.begin(), p.moving.end(), robot) != p.moving.end();
    };
    std::size_t drop = parts.size() - 1;
    for (std::size_t q = 1; q < parts.size(); ++q) {
      if (holds(parts[q], worst.robot) || (worst.kind == "moving_robot" && holds(parts[q], worst.other))) drop = q;
    }
    result.calls[joined[drop]].status = left_out;
    parts.erase(parts.begin() + static_cast<std::ptrdiff_t>(drop));
    joined.erase(joined.begin() + static_cast<std::ptrdiff_t>(drop));
  }
  for (std::size_t k = 1; k < joined.size(); ++k) result.calls[joined[k]].status = left_out;
  return std::nullopt;
}

// Concurrent escapes (concurrent_escape.hpp): while everyone else holds station, every other stuck robot
// of `candidates` whose certified route plan keeps apart from the escapes joined so far, on their joint
// timing, and whose joint end the field can take over from, goes at the same time. The joint path is
// certified as a whole — each part against the walls and the robots holding station, every pair across
// the parts with the shared timing — like any plan (certify_joint); the call to execute: the joint one,
// or `first` when none joins or the joint path is not certified.
std::size_t join_concurrent(const DeadlockView& deadlock, EscapeContext& context, std::size_t first,
                            const std::vector<int>& candidates, AttemptResult& result) {
  std::vector<EscapePart> parts{part_of(result, first)};
  std::vector<std::size_t> joined{first};
  for (int j : candidates) {
    if (static_cast<double>(joined.size()) >= context.params().executive.concurrent_escapes) break;
    if (context.budget().spent()) break;
    if (auto call =
            context.certify(deadlock.x, route_call(deadlock.t, {j}, RoutePlanner::kRoute), shown(RoutePlanner::kRoute),
                            context.route_plan(deadlock.x, j, false), EscapeContext::PlanChecks::kTimeLeft, result,
                            meets_a_joined_escape(deadlock, context, parts, j))) {
      parts.push_back(part_of(result, *call));
      joined.push_back(*call);
    }
  }
  return certify_joint(deadlock, context, parts, joined, result).value_or(first);
}

}  // namespace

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
      const std::vector<int> others(std::find(deadlock.unarrived.begin(), deadlock.unarrived.end(), i) + 1,
                                    deadlock.unarrived.end());
      result.escape = join_concurrent(deadlock, context, *first, others, result);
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
    if (result.status == AttemptStatus::kEscape) return result;
  }
  return result;
}

}  // namespace certnav
