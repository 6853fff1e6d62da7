#pragma once
// The escape attempts (escape_context.hpp: one signature), each in its room:
// - escape_route_attempts.cpp: a robot alone along its route straightened, with the concurrent escapes
//   that keep apart from it; the tight routes;
// - escape_make_way_attempts.cpp: make-way plans for a robot held up by one, or two or three, robots, and
//   the side-steps;
// - escape_sampling_attempts.cpp: EST at a glance, RRT-Connect on the deadlock's clusters, and the
//   paper's Alg. 2 subsets;
// and their order, the portfolio, in escape_portfolio.cpp.

#include "escape_context.hpp"

#include <span>
#include <string_view>

namespace certnav {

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
/// straightened; beside the first certified one, every other stuck robot's that keeps apart from it.
/// kToSubsets when such robots exist but none gets a certified plan.
AttemptResult route_escape(DeadlockView& deadlock, EscapeContext& context);
/// \brief Each robot's route passing the others with only the planner's clearance.
AttemptResult tight_route(DeadlockView& deadlock, EscapeContext& context);
/// \brief A robot whose route passes one robot alone: that one steps aside, the robot passes, it comes back.
AttemptResult make_way_for_one(DeadlockView& deadlock, EscapeContext& context);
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
