#include "certnav/planner/route_escape.hpp"

#include "escape_solution.hpp"

#include <chrono>

namespace certnav {
namespace {

// The route from `from` on, straightened: the farthest later point reachable from `from` by one valid
// straight motion, walking along the route until the first point that is not (the next corner). Returns
// `from` itself when even the next point is not reachable.
std::size_t farthest_reachable(const EscapeProblem& p, const std::vector<Vec2>& route, std::size_t from) {
  std::size_t best = from;
  for (std::size_t j = from + 1; j < route.size(); ++j) {
    if (!escape_motion_valid(p, {route[from]}, {route[j]})) break;
    best = j;
  }
  return best;
}

}  // namespace

EscapePlan plan_route_escape(const EscapeProblem& p, const std::vector<Vec2>& route) {
  EscapePlan plan;
  const auto t0 = std::chrono::steady_clock::now();
  const auto finish = [&](std::string status) {
    plan.status = std::move(status);
    plan.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return plan;
  };
  if (p.moving.size() != 1) return finish("a route escape moves one robot");
  if (route.size() < 2) return finish("no route to the goal that passes no other robot");
  std::vector<Vec2> way = route;
  way.back() = detail::reachable_goals(p).front();  // the goal, or the nearest valid point beside it
  if (!escape_state_valid(p, {way.front()})) return finish("the deadlock configuration is not a valid start (clearance below tau)");
  plan.path.push_back({way.front()});
  for (std::size_t k = 0; k + 1 < way.size();) {
    const std::size_t next = farthest_reachable(p, way, k);
    if (next == k) return finish("a piece of the route no straight motion follows");
    plan.path.push_back({way[next]});
    k = next;
  }
  if (!detail::exact_end_accepted(p, plan.path.back(), plan.path.front())) {
    plan.path.clear();
    return finish("the route's end is not one the field can take over from");
  }
  plan.found = true;
  plan.exact = true;
  return finish("route");
}

}  // namespace certnav
