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
// passes one other robot alone gets the same with that robot stepping aside first (plan_make_way).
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
  std::vector<Vec2> passer;  ///< the stuck robot's route to its goal, the robot in its way left out
  std::vector<Vec2> aside;   ///< the robot in the way, from where it stands to a place off that route
};

/// \brief A stuck robot u whose route passes one robot b alone (parked in a corridor or a doorway), with
/// problem.moving = {u, b}: b steps aside along its route, u follows its route (b where it stepped to),
/// b comes back the way it went (u at its goal), each leg straightened as in plan_route_escape, one joint
/// plan of one robot moving at a time. Where the two robots took turns in a joint sampling-based search
/// (RRT-Connect on the pair: Willow Garage, 2–5 s of planning for 185–470 s of wandering path), this is
/// milliseconds and a path no longer than the routes. found = false, with the reason, when a leg cannot be
/// followed or the end is not one the field can take over from.
EscapePlan plan_make_way(const EscapeProblem& problem, const MakeWayRoutes& routes);

}  // namespace certnav
