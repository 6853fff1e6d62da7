#pragma once
// The escape attempts (escape_context.hpp: one signature), each in its room:
// - escape_route_attempts.cpp: a robot alone along its route straightened; the tight routes;
// - escape_concurrent.cpp: the escapes that run beside the first found, at once or in turn;
// - escape_make_way_attempts.cpp: make-way plans for a robot held up by one, or two or three, robots, and
//   the side-steps;
// - escape_sampling_attempts.cpp: EST at a glance, RRT-Connect on the deadlock's clusters, and the
//   paper's Alg. 2 subsets;
// and their order, the portfolio, in escape_portfolio.cpp.

#include "escape_context.hpp"

#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace certnav {

/// \brief The record of a call at t of one of the portfolio's own planners for `robots`, and its name.
inline PlannerCall route_call(double t, std::vector<int> robots, RoutePlanner planner) {
  return {.t = t, .robots = std::move(robots), .planner = std::string(route_planner_name(planner))};
}
inline std::string shown(RoutePlanner planner) { return std::string(route_planner_name(planner)); }

/// \brief One step of the escape search at a deadlock: what it is called in the code and the docs, and
/// the attempt itself.
struct EscapeAttempt {
  using Run = AttemptResult (*)(DeadlockView& deadlock, EscapeContext& context);
  std::string_view name;
  Run run;
};

/// \brief The attempts at a deadlock, in the order the search makes them: the portfolio's then Alg. 2's
/// subsets (`strategy.clusters_first`), or Alg. 2 alone (the paper's hybrid).
std::span<const EscapeAttempt> escape_attempts(const EscapeStrategy& strategy);

/// \brief A robot whose cheapest route passes no other robot, nearest goal first, along its route
/// straightened, with the escapes beside it (run_beside).
/// kToSubsets when such robots exist but none gets a certified plan.
AttemptResult route_escape(DeadlockView& deadlock, EscapeContext& context);
/// \brief The escape to execute when `first`, a certified call of `result`, is: it with every other stuck
/// robot's route or make-way plan that keeps apart from it and the others joined (at once, or starting when
/// one of them reaches a waypoint), as one joint path certified as a whole; `first` alone when none joins
/// or the joint path is not certified.
std::size_t run_beside(DeadlockView& deadlock, EscapeContext& context, std::size_t first, AttemptResult& result);
/// \brief Each robot's route passing the others with only the planner's clearance, with the escapes beside
/// the first certified one (run_beside).
AttemptResult tight_route(DeadlockView& deadlock, EscapeContext& context);
/// \brief A robot whose route passes one robot alone: that one steps aside, the robot passes, it comes back.
AttemptResult make_way_for_one(DeadlockView& deadlock, EscapeContext& context);
/// \brief A make-way plan for `passer`, the robots `in_the_way` (on its route) stepping aside in turn (their
/// side-steps with `side_step`), every order of them tried until one is found; `moving` the passer, then
/// them. Not certified.
EscapePlan make_way_plan(const DeadlockView& deadlock, EscapeContext& context, int passer, std::vector<int> in_the_way,
                         bool side_step, std::vector<int>& moving);
/// \brief A robot whose route passes two or three: they step aside in turn.
AttemptResult make_way_for_a_few(DeadlockView& deadlock, EscapeContext& context);
/// \brief Up to five robots in a lane with no place aside squeeze towards a wall; the robot goes round them.
AttemptResult side_steps(DeadlockView& deadlock, EscapeContext& context);
/// \brief The deadlock's clusters found (their search charged before any call), then every unarrived
/// robot alone with EST at a glance.
AttemptResult glance(DeadlockView& deadlock, EscapeContext& context);
/// \brief RRT-Connect on each cluster of robots in each other's way, within MPTimeout.
AttemptResult clusters(DeadlockView& deadlock, EscapeContext& context);
/// \brief The clusters again with several MPTimeouts.
AttemptResult clusters_longer(DeadlockView& deadlock, EscapeContext& context);
/// \brief The paper's Alg. 2: the schedule's subsets, one planner call each, skipping those the portfolio
/// tried with the same budget. kBudgetSpent when the planning budget runs out.
AttemptResult paper_subsets(DeadlockView& deadlock, EscapeContext& context);

}  // namespace certnav
