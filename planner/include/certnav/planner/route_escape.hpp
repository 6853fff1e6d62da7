#pragma once
// A single robot's escape along its route (route_blockers.hpp), for a robot stuck on the obstacles alone:
// its cheapest route to the goal passes no other robot, so the field is caught in a local minimum of the
// walls (a room whose door faces away from the goal, a corridor's dead end). The route's staircase of
// grid-cell centres is straightened greedily — from each waypoint, the farthest later point of the route
// reachable by one straight motion the planner's validator accepts (escape_motion_valid: exact swept
// clearance τ to the obstacles, 2τ plus radii to the stationary robots) — and must end at the robot's
// (reachable) goal where the field can take over (exact_end_accepted). No sampling: milliseconds where
// EST spends its whole budget failing to reach a goal tens of metres round the walls, and the same plan
// on every machine. Like every plan it is certified before it runs (certify_tube).
#include "certnav/planner/escape_planner.hpp"

#include <vector>

namespace certnav {

/// \brief The plan for problem.moving = {i} along `route` (RouteGrid::route: the robot's position first,
/// its goal last), or found = false with the reason in status: no route, a piece of it no straight motion
/// can follow (a cell centre the grid took for free that is not, a corner too tight), or an end the field
/// cannot take over from.
EscapePlan plan_route_escape(const EscapeProblem& problem, const std::vector<Vec2>& route);

}  // namespace certnav
