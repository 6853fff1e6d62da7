#pragma once
// A single robot's escape along its route (route_blockers.hpp), for a robot stuck on the obstacles alone:
// its cheapest route to the goal passes no other robot, so the field is caught in a local minimum of the
// walls (a room whose door faces away from the goal, a corridor's dead end). The route's staircase of
// grid-cell centres is straightened greedily — from each waypoint, the farthest later point of the route
// reachable by one straight motion the planner's validator accepts (escape_motion_valid: exact swept
// clearance τ to the obstacles, 2τ plus radii to the stationary robots) — and must end at the robot's
// (reachable) goal where the field can take over (exact_end_accepted). No sampling: milliseconds where
// EST spends its whole budget failing to reach a goal tens of metres round the walls, and the same plan
// on every machine. Like every plan it is certified before it runs (certify_tube). A robot whose route
// passes a few other robots gets the same with those robots stepping aside first (plan_make_way).
#include "certnav/planner/escape_planner.hpp"

#include <vector>

namespace certnav {

/// \brief The plan for problem.moving = {i} along `route` (RouteGrid::route: the robot's position first,
/// its goal last), or found = false with the reason in status: no route, a piece of it no straight motion
/// can follow (a cell centre the grid took for free that is not, a corner too tight), or an end the field
/// cannot take over from.
EscapePlan plan_route_escape(const EscapeProblem& problem, const std::vector<Vec2>& route);

/// \brief The routes a make-way plan follows (RouteGrid::route, RouteGrid::aside).
struct MakeWayRoutes {
  std::vector<Vec2> passer;               ///< the stuck robot's route to its goal, the robots in its way left out
  std::vector<std::vector<Vec2>> asides;  ///< each robot in the way (problem.moving[1], [2], … in turn), from where it
                                          ///< stands to a place off that route, the ones before it at their places
};

/// \brief A stuck robot u whose route passes a few robots b₁ … b_k alone (parked in a corridor or a doorway,
/// a knot at a junction), with problem.moving = {u, b₁, …, b_k}: each b_j in turn steps aside along its route
/// (the ones before it where they stepped to), u follows its route, then each b_j comes back the way it went,
/// the last first (u at its goal); each leg straightened as in plan_route_escape, one joint plan of one robot
/// moving at a time. Where the robots took turns in a joint sampling-based search (RRT-Connect on the pair:
/// Willow Garage, 2–5 s of planning for 185–470 s of wandering path; on four robots knotted at a junction,
/// 0.1–1.5 s from one seed to the next), this is milliseconds, a path no longer than the routes and the
/// same plan on every machine. Where the robots back where they stood are not an end the field can take
/// over from, they stay aside; where that is none either, each comes back only as far as no barrier acts
/// on it (it stood against a wall). found = false, with the reason, when a leg cannot be followed or no
/// such end is one the field can take over from.
EscapePlan plan_make_way(const EscapeProblem& problem, const MakeWayRoutes& routes);

}  // namespace certnav
