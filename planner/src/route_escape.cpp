#include "certnav/planner/route_escape.hpp"

#include "escape_solution.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>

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

// `route` straightened for the single robot of `p` (p.moving = {i}): its first point, then from each point
// the farthest one reachable; none when a piece cannot be followed.
std::optional<std::vector<Vec2>> straighten(const EscapeProblem& p, const std::vector<Vec2>& route) {
  std::vector<Vec2> out{route.front()};
  for (std::size_t k = 0; k + 1 < route.size();) {
    const std::size_t next = farthest_reachable(p, route, k);
    if (next == k) return std::nullopt;
    out.push_back(route[next]);
    k = next;
  }
  return out;
}

// The problem of one robot of `p` alone, the others where `positions` has them, heading for `goal`.
EscapeProblem alone(const EscapeProblem& p, int robot, std::vector<Vec2> positions, const Vec2& goal) {
  EscapeProblem single = p;
  single.moving = {robot};
  single.positions = std::move(positions);
  single.goals[static_cast<std::size_t>(robot)] = goal;
  return single;
}

// The way back `way` (straightened, its last point where the robot stood) up to the point nearest that end
// where no barrier acts on the robot of `single` (a robot that stood against a wall, within the barrier's
// reach, where the field does not take over from a funnel); none when no such point is on it. Walks back
// from the end in steps of kShortOfStep_m.
constexpr double kShortOfStep_m = 0.02;
std::optional<std::vector<Vec2>> short_of_the_barriers(const EscapeProblem& single, const std::vector<Vec2>& way) {
  for (std::size_t k = way.size() - 1; k >= 1; --k) {
    const Vec2 from = way[k], to = way[k - 1];
    const int steps = std::max(1, static_cast<int>(std::ceil((to - from).norm() / kShortOfStep_m)));
    for (int s = 0; s < steps; ++s) {
      const Vec2 q = from + (static_cast<double>(s) / steps) * (to - from);
      if (!detail::clear_of_barriers(single, {q})) continue;
      std::vector<Vec2> part(way.begin(), way.begin() + static_cast<std::ptrdiff_t>(k));
      part.push_back(q);
      return part;
    }
  }
  return std::nullopt;
}

enum class Ending { kBack, kAside, kShortOfTheBarriers };

// The robots in the way of a make-way plan (p.moving[1], …) back from where they stepped to (`at`, `joint`:
// every robot's place and the moving robots' configuration after the passer's way), the last first, along
// the ways they went (`aways`, straightened) reversed: all the way, or (`short_of`) only as far as no
// barrier acts on each; appended to `path`. False when a way back cannot be followed.
bool bring_back(const EscapeProblem& p, const std::vector<std::vector<Vec2>>& aways, bool short_of,
                std::vector<Vec2> at, std::vector<Vec2> joint, detail::JointPath& path) {
  for (std::size_t j = p.moving.size() - 1; j >= 1; --j) {
    const auto ib = static_cast<std::size_t>(p.moving[j]);
    const std::vector<Vec2>& away = aways[j - 1];
    const EscapeProblem single = alone(p, p.moving[j], at, p.positions[ib]);
    auto way_back = straighten(single, std::vector<Vec2>(away.rbegin(), away.rend()));
    if (way_back && short_of) way_back = short_of_the_barriers(single, *way_back);
    if (!way_back) return false;
    for (std::size_t k = 1; k < way_back->size(); ++k) {
      joint[j] = (*way_back)[k];
      path.push_back(joint);
    }
    at[ib] = way_back->back();
  }
  return true;
}

EscapePlan finished(EscapePlan plan, const std::chrono::steady_clock::time_point& t0, std::string status) {
  plan.status = std::move(status);
  plan.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

}  // namespace

EscapePlan plan_route_escape(const EscapeProblem& p, const std::vector<Vec2>& route) {
  const auto t0 = std::chrono::steady_clock::now();
  EscapePlan plan;
  if (p.moving.size() != 1) return finished(plan, t0, "a route escape moves one robot");
  if (route.size() < 2) return finished(plan, t0, "no route to the goal that passes no other robot");
  std::vector<Vec2> way = route;
  way.back() = detail::reachable_goals(p).front();  // the goal, or the nearest valid point beside it
  if (!escape_state_valid(p, {way.front()}))
    return finished(plan, t0, "the deadlock configuration is not a valid start (clearance below tau)");
  const auto straight = straighten(p, way);
  if (!straight) return finished(plan, t0, "a piece of the route no straight motion follows");
  for (const Vec2& q : *straight) plan.path.push_back({q});
  if (!detail::exact_end_accepted(p, plan.path.back(), plan.path.front())) {
    plan.path.clear();
    return finished(plan, t0, "the route's end is not one the field can take over from");
  }
  plan.found = plan.exact = true;
  return finished(plan, t0, "route");
}

EscapePlan plan_make_way(const EscapeProblem& p, const MakeWayRoutes& routes) {
  const auto t0 = std::chrono::steady_clock::now();
  EscapePlan plan;
  if (p.moving.size() < 2 || routes.asides.size() != p.moving.size() - 1) {
    return finished(plan, t0, "a make-way plan moves a robot and the robots in its way, each with its way aside");
  }
  const bool routed =
      routes.passer.size() >= 2 &&
      std::all_of(routes.asides.begin(), routes.asides.end(), [](const std::vector<Vec2>& a) { return a.size() >= 2; });
  if (!routed) return finished(plan, t0, "no route aside, or none past");
  const int u = p.moving[0];
  const auto iu = static_cast<std::size_t>(u);
  std::vector<Vec2> at = p.positions;  // where every robot stands as the legs go
  std::vector<Vec2> joint;             // the moving robots' configuration, in p.moving's order
  for (int r : p.moving) joint.push_back(p.positions[static_cast<std::size_t>(r)]);
  // 1. each robot in the way to its place, in turn, the others where they stand
  std::vector<std::vector<Vec2>> aways;
  for (std::size_t j = 1; j < p.moving.size(); ++j) {
    const int b = p.moving[j];
    const auto ib = static_cast<std::size_t>(b);
    const Vec2 spot = routes.asides[j - 1].back();
    auto away = straighten(alone(p, b, at, spot), routes.asides[j - 1]);
    if (!away) return finished(plan, t0, "the way aside no straight motion follows");
    for (std::size_t k = j == 1 ? 0 : 1; k < away->size(); ++k) {
      joint[j] = (*away)[k];
      plan.path.push_back(joint);
    }
    at[ib] = spot;
    aways.push_back(std::move(*away));
  }
  // 2. u along its route to its (reachable) goal, the others at their places
  const EscapeProblem passing = alone(p, u, at, p.goals[iu]);
  std::vector<Vec2> way = routes.passer;
  way.back() = detail::reachable_goals(passing).front();
  const auto past = straighten(passing, way);
  if (!past) return finished(plan, t0, "a piece of the route past no straight motion follows");
  for (std::size_t k = 1; k < past->size(); ++k) {
    joint[0] = (*past)[k];
    plan.path.push_back(joint);
  }
  at[iu] = past->back();
  // 3. the robots in the way back, the last first (u at the end of its way) — unless the robots back where
  //    they stood are not an end the field can take over from (a knot of robots inside each other's
  //    barriers): then they stay where they stepped to; or else (they stood against a wall and stepped to
  //    the other, in a lane with no place aside) each comes back only as far as no barrier acts on it.
  const auto accepted = [&](const detail::JointPath& path) {
    return detail::exact_end_accepted(p, path.back(), path.front());
  };
  const detail::JointPath aside = plan.path;
  Ending ending = Ending::kBack;
  if (!(bring_back(p, aways, false, at, joint, plan.path) && accepted(plan.path))) {
    ending = Ending::kAside;
    plan.path = aside;
    if (!accepted(plan.path)) {
      ending = Ending::kShortOfTheBarriers;
      if (!(bring_back(p, aways, true, at, joint, plan.path) && accepted(plan.path))) {
        plan.path.clear();
        return finished(plan, t0,
                        "the make-way plan's end is not one the field can take over from, with the robots in the way "
                        "back or aside");
      }
    }
  }
  plan.found = plan.exact = true;
  return finished(plan, t0,
                  ending == Ending::kBack    ? "make-way"
                  : ending == Ending::kAside ? "make-way (the robots in the way stay aside)"
                                             : "make-way (the robots in the way come back short of the barriers)");
}

}  // namespace certnav
