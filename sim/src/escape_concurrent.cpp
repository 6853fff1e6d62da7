// Concurrent escapes (concurrent_escape.hpp, escape_attempts.hpp's run_beside): while everyone else holds
// station, the other stuck robots whose own route or make-way plans keep apart from the escape found first
// go with it, at once or starting when one of the joined robots reaches a waypoint (through the door
// first, then the next). The joint path is certified as a whole, like every plan.
#include "escape_attempts.hpp"

#include "certnav/planner/concurrent_escape.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <string>

namespace certnav {
namespace {

// Escapes run beside each other only with this much more than the pair clearance between them (floating
// point picks them; the joint certificate decides exactly), and a joint path not certified loses a part
// and is tried again at most this many times in all.
constexpr double kApartSlack_m = 1e-6;
constexpr int kJointAttempts = 3;
// A make-way plan joins only for a robot whose route passes at most this many others (as make_way_for_a_few).
constexpr std::size_t kBesideMaxInTheWay = 3;
// Why a plan that meets the joined escapes at every start is refused.
constexpr const char* kMeetsTheJoined = "its path meets an escape it would run beside, however late it starts";

// The path of the certified call `call` of `result` as one part of a joint escape, starting at `start`.
EscapePart part_of(const AttemptResult& result, std::size_t call, double start) {
  const EscapeRequest& r = result.certificates[static_cast<std::size_t>(result.calls[call].certificate)].request;
  return EscapePart{r.moving, r.path, start};
}

bool holds(const EscapePart& part, int robot) {
  return std::find(part.moving.begin(), part.moving.end(), robot) != part.moving.end();
}

// The robots' positions x with those of `parts` where their paths end.
std::vector<Vec2> where_they_end(const std::vector<Vec2>& x, const std::vector<EscapePart>& parts) {
  std::vector<Vec2> out = x;
  for (const EscapePart& part : parts) {
    for (std::size_t m = 0; m < part.moving.size(); ++m)
      out[static_cast<std::size_t>(part.moving[m])] = part.path.back()[m];
  }
  return out;
}

bool is_taken(const std::vector<int>& taken, int robot) {
  return std::find(taken.begin(), taken.end(), robot) != taken.end();
}

// Whether a make-way plan for the robots `passed` on a stuck robot's route (at `deadlock`) may join: one to
// kBesideMaxInTheWay of them, all arrived and none `taken` (in a part joined or waiting), and budget left.
bool make_way_may_join(const DeadlockView& deadlock, EscapeContext& context, const std::vector<int>& passed,
                       const std::vector<int>& taken) {
  return !passed.empty() && passed.size() <= kBesideMaxInTheWay &&
         std::none_of(passed.begin(), passed.end(),
                      [&](int b) { return !deadlock.arrived[static_cast<std::size_t>(b)] || is_taken(taken, b); }) &&
         !context.budget().spent();
}

// A joined or waiting call's status: `what` after "certified; " where the call has a certificate of its own,
// else after "planned; " (a plan with the joined robots where they end).
std::string status_of(const AttemptResult& result, std::size_t call, const std::string& what) {
  return (result.calls[call].certificate >= 0 ? "certified; " : "planned; ") + what;
}

// Whether the joint path of `parts` ends where the field can take over (joint_end_accepted).
bool ends_where_the_field_takes_over(const DeadlockView& deadlock, EscapeContext& context,
                                     const std::vector<EscapePart>& parts) {
  const EscapePart joint = join(parts);
  return joint_end_accepted(context.problem_for(deadlock.x, joint.moving), joint);
}

// Why the plan of `moving` may not join the escapes `parts`; nothing when it may, and then `start` is the
// earliest start at which it keeps apart from them (start_apart).
EscapeContext::Refusal meets_the_joined(const DeadlockView& deadlock, EscapeContext& context,
                                        const std::vector<EscapePart>& parts, std::vector<int> moving, double& start) {
  return [&deadlock, &context, &parts, moving = std::move(moving),
          &start](const EscapePlan& plan) -> std::optional<std::string> {
    const std::optional<EscapePart> placed =
        start_apart(parts, {moving, plan.path}, context.radii(), context.funnel().tau_m, kApartSlack_m);
    if (!placed) return std::string(kMeetsTheJoined);
    std::vector<EscapePart> with = parts;
    with.push_back(*placed);
    if (!ends_where_the_field_takes_over(deadlock, context, with)) {
      return std::string("beside the escapes it would join, its end is not one the field can take over from");
    }
    start = placed->start;
    return std::nullopt;
  };
}

// The joint path of `parts` (the calls `joined` of `result`) certified as a whole; when it is not, the
// part of the certificate's witness is left out (never the first; else the last one joined), with every
// part that starts later, and the rest tried again if its end is one the field can take over from. The
// joint call when certified.
std::optional<std::size_t> certify_joint(const DeadlockView& deadlock, EscapeContext& context,
                                         std::vector<EscapePart>& parts, std::vector<std::size_t>& joined,
                                         AttemptResult& result) {
  const std::string left_out = "left out of the concurrent escape (its joint path was not certified)";
  const auto leave_out = [&](std::size_t q) {
    result.calls[joined[q]].status = status_of(result, joined[q], left_out);
    parts.erase(parts.begin() + static_cast<std::ptrdiff_t>(q));
    joined.erase(joined.begin() + static_cast<std::ptrdiff_t>(q));
  };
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
      for (std::size_t k : joined) result.calls[k].status = status_of(result, k, "runs in the concurrent escape");
      const auto later = std::count_if(parts.begin(), parts.end(), [](const EscapePart& p) { return p.start > 0.0; });
      context.say(fmt::format("  {} escapes run together, keeping apart{}: robots {}", joined.size(),
                              later > 0 ? fmt::format(" ({} of them starting later)", later) : std::string(),
                              fmt::join(joint.moving, ",")));
      return call;
    }
    if (result.certificates.size() == certified_before)
      break;  // refused before its certificate (out of time): so would the rest be
    const MarginWitness& worst = result.certificates.back().worst;
    std::size_t drop = parts.size() - 1;
    for (std::size_t q = 1; q < parts.size(); ++q) {
      if (holds(parts[q], worst.robot) || (worst.kind == "moving_robot" && holds(parts[q], worst.other))) drop = q;
    }
    leave_out(drop);
    // The later starts were placed beside the part left out, and so was the joint end: without it they
    // may lengthen the escape for robots outside it, so they go too, and the end is judged again.
    for (std::size_t q = parts.size(); q-- > 1;) {
      if (parts[q].start > 0.0) leave_out(q);
    }
    if (!ends_where_the_field_takes_over(deadlock, context, parts)) break;
  }
  for (std::size_t k = 1; k < joined.size(); ++k)
    result.calls[joined[k]].status = status_of(result, joined[k], left_out);
  return std::nullopt;
}

// A plan to run beside the escapes joined: its call, its part and its start on the joint clock.
struct Beside {
  std::size_t call;
  EscapePart part;
  double start;
};

// Robot j's own escape beside `parts`, certified (each plan alone against the walls and the robots holding
// station; the joint certificate decides the rest): its route plan, else its tight route plan (passing the
// others with only the planner's clearance), else, when its route passes a few
// robots that have arrived and none of which is `taken` (in a part joined or waiting), their make-way plan (they step
// aside and come back to their goals; an unarrived robot in the way would come back to where it was stuck, where the
// field, once the escape has gone, might have carried it on).
std::optional<Beside> beside(DeadlockView& deadlock, EscapeContext& context, const std::vector<EscapePart>& parts,
                             const std::vector<int>& taken, int j, AttemptResult& result) {
  double start = 0.0;
  const auto certified = [&](std::size_t call) { return Beside{call, part_of(result, call, 0.0), start}; };
  for (const bool tight : {false, true}) {
    const EscapePlan plan = context.route_plan(deadlock.x, j, tight);
    if (tight && !plan.found) break;  // (the tight route's failure is the other's, said once)
    if (auto call = context.certify(deadlock.x, route_call(deadlock.t, {j}, RoutePlanner::kRoute),
                                    shown(RoutePlanner::kRoute), plan, EscapeContext::PlanChecks::kTimeLeft, result,
                                    meets_the_joined(deadlock, context, parts, {j}, start))) {
      return certified(*call);
    }
    if (plan.found || context.budget().spent()) break;  // (refused or not certified: so would the tight one be)
  }
  if (!context.routes() || context.budget().spent()) return std::nullopt;
  const std::vector<int>& passed = context.route_passes(deadlock, static_cast<std::size_t>(j));
  if (make_way_may_join(deadlock, context, passed, taken)) {
    std::vector<int> moving;
    const EscapePlan plan = make_way_plan(deadlock, context, j, passed, false, moving);
    if (auto call = context.certify(deadlock.x, route_call(deadlock.t, moving, RoutePlanner::kMakeWay),
                                    shown(RoutePlanner::kMakeWay), plan, EscapeContext::PlanChecks::kTimeLeft, result,
                                    meets_the_joined(deadlock, context, parts, moving, start))) {
      return certified(*call);
    }
  }
  return std::nullopt;
}

// Robot j's route with the robots of `parts` and `waiting` where they end, starting once those of `parts` are out
// of its way; else, where that route passes a few arrived robots in no part (not `taken`), their make-way plan with
// the robots of `parts` where they end (t-junction-6: the robot in the way of one stuck robot is itself in the
// first escape's make-way plan, and then another stands in it). Such a plan passes where the joined robots stood,
// so no certificate of its own can vouch for it: it is recorded without one and certified only in the joint path
// (pillar-10: robots whose ways pass where the first escape's robots stand).
std::optional<Beside> after_them(DeadlockView& deadlock, EscapeContext& context, const std::vector<EscapePart>& parts,
                                 const std::vector<Beside>& waiting, const std::vector<int>& taken, int j,
                                 AttemptResult& result) {
  double start = 0.0;
  // (planned with the waiting parts where they end too, but placed beside the parts that go at once alone: a
  // waiting part has no start yet, place_later gives each one in turn)
  std::vector<EscapePart> all = parts;
  for (const Beside& w : waiting) all.push_back(w.part);
  const std::vector<Vec2> ends = where_they_end(deadlock.x, all);
  const auto recorded = [&](const EscapePlan& plan, std::vector<int> moving,
                            RoutePlanner planner) -> std::optional<Beside> {
    if (auto call = context.record_for_joint(deadlock.x, route_call(deadlock.t, moving, planner), shown(planner), plan,
                                             EscapeContext::PlanChecks::kTimeLeft, result,
                                             meets_the_joined(deadlock, context, parts, moving, start))) {
      return Beside{*call, EscapePart{std::move(moving), plan.path, 0.0}, start};
    }
    return std::nullopt;
  };
  if (auto route = recorded(context.route_plan(ends, j, false), {j}, RoutePlanner::kRoute)) return route;
  if (!context.routes() || context.budget().spent()) return std::nullopt;
  DeadlockView at_ends = context.deadlock_at(deadlock.t, ends);
  const std::vector<int>& passed = context.route_passes(at_ends, static_cast<std::size_t>(j));
  if (!make_way_may_join(at_ends, context, passed, taken)) return std::nullopt;
  std::vector<int> moving;
  const EscapePlan plan = make_way_plan(at_ends, context, j, passed, false, moving);
  return recorded(plan, moving, RoutePlanner::kMakeWay);
}

// The calls `waiting` (each keeping apart from `parts` only starting later) placed in turn beside `parts`
// (start_apart), their calls appended to `joined`: all of them, or with `within` only those that end within
// the joint path of `parts` as it was. Each left out gets its reason as its status.
void place_later(const DeadlockView& deadlock, EscapeContext& context, const std::vector<Beside>& waiting, bool within,
                 std::vector<EscapePart>& parts, std::vector<std::size_t>& joined, AttemptResult& result) {
  const double end = clock_end(parts);
  for (const Beside& w : waiting) {
    const std::size_t call = w.call;
    std::string why = "left out of the concurrent escape (it meets the others however late it starts)";
    if (auto placed = start_apart(parts, w.part, context.radii(), context.funnel().tau_m, kApartSlack_m)) {
      std::vector<EscapePart> with = parts;
      with.push_back(*placed);
      if (within && clock_end({*placed}) > end * (1.0 + 1e-12)) {
        why = "left out of the concurrent escape (starting later, it would hold up the robots outside it)";
      } else if (!ends_where_the_field_takes_over(deadlock, context, with)) {
        why =
            "left out of the concurrent escape (beside the others, its end is not one the field can take "
            "over from)";
      } else {
        parts = std::move(with);
        joined.push_back(call);
        continue;
      }
    }
    result.calls[call].status = status_of(result, call, why);
  }
}

}  // namespace

// The escapes that keep apart at once join as they come; those that must start later wait for the rest,
// then are placed beside them in turn (taken as they came, they would hold a place and a time that parts
// going at once then could not have: pillar-6, 55 s → 75 s). A later start that lengthens the joint path
// holds up every robot outside it, which the field might have carried on once a shorter escape had gone
// (posts-8, seed 11: 54 s → 70 s), so the later ones may lengthen it only when every robot still to
// arrive is in it; else only those that end within it join.
std::size_t run_beside(DeadlockView& deadlock, EscapeContext& context, std::size_t first, AttemptResult& result) {
  std::vector<EscapePart> parts{part_of(result, first, 0.0)};
  std::vector<std::size_t> joined{first};
  std::vector<Beside> waiting;                    // plans that keep apart only starting later
  std::vector<int> taken = parts.front().moving;  // every robot of a part joined or waiting: in one part only
  // (no more parts: executive.concurrent_escapes of them, or the budget spent)
  const auto full = [&] {
    return static_cast<double>(joined.size() + waiting.size()) >= context.params().executive.concurrent_escapes ||
           context.budget().spent();
  };
  for (int j : deadlock.unarrived) {
    if (full()) break;
    if (is_taken(taken, j)) continue;
    if (auto b = beside(deadlock, context, parts, taken, j, result)) {
      taken.insert(taken.end(), b->part.moving.begin(), b->part.moving.end());
      if (b->start > 0.0) {
        waiting.push_back(std::move(*b));
      } else {
        joined.push_back(b->call);
        parts.push_back(std::move(b->part));
      }
    }
  }
  // Then the robots left that the joined ones are in the way of (a plan of theirs met them at every start, or
  // their route passes one), each with every robot joined or waiting where it ends. (Trying every robot left
  // costs a route search each: Willow Garage with 10 robots, 0.22 s → 0.35 s of planning, for nothing.)
  const auto held_up_by_the_joined = [&](int j) {
    const auto passes = deadlock.passes.find(static_cast<std::size_t>(j));
    return std::any_of(result.calls.begin(), result.calls.end(),
                       [&](const PlannerCall& call) {
                         return call.status == kMeetsTheJoined &&
                                std::find(call.robots.begin(), call.robots.end(), j) != call.robots.end();
                       }) ||
           (passes != deadlock.passes.end() &&
            std::any_of(passes->second.begin(), passes->second.end(), [&](int b) { return is_taken(taken, b); }));
  };
  for (int j : deadlock.unarrived) {
    if (full()) break;
    if (is_taken(taken, j) || !held_up_by_the_joined(j)) continue;
    if (auto b = after_them(deadlock, context, parts, waiting, taken, j, result)) {
      taken.insert(taken.end(), b->part.moving.begin(), b->part.moving.end());
      waiting.push_back(std::move(*b));
    }
  }
  std::vector<EscapePart> all = parts;
  std::vector<std::size_t> all_joined = joined;
  place_later(deadlock, context, waiting, false, all, all_joined, result);
  // (and every robot of it ends at its goal: a robot in the way that stays aside would need an escape of its own
  // after the joint path, which the later parts then only lengthen: door-swap-6, seed 1, 60 s → 74 s)
  const std::vector<Vec2> ends = where_they_end(deadlock.x, all);
  const double tolerance = context.params().executive.goal_tolerance_m;
  const bool everyone =
      std::all_of(deadlock.unarrived.begin(), deadlock.unarrived.end(),
                  [&](int j) {
                    return std::any_of(all.begin(), all.end(), [j](const EscapePart& p) { return holds(p, j); });
                  }) &&
      std::all_of(all.begin(), all.end(), [&](const EscapePart& p) {
        return std::all_of(p.moving.begin(), p.moving.end(), [&](int j) {
          const auto i = static_cast<std::size_t>(j);
          return (ends[i] - context.goals()[i]).norm() <= tolerance;
        });
      });
  if (everyone) {
    parts = std::move(all);
    joined = std::move(all_joined);
  } else {
    place_later(deadlock, context, waiting, true, parts, joined, result);
  }
  return certify_joint(deadlock, context, parts, joined, result).value_or(first);
}

}  // namespace certnav
