// The portfolio's make-way attempts (escape_attempts.hpp): the robots on a robot's route step aside in
// turn, it follows its route, they come back the last first (route_escape.hpp's plan_make_way), one joint
// plan certified like every plan; the side-steps where none of them finds a place off the route.
#include "escape_attempts.hpp"

#include "certnav/planner/route_escape.hpp"

#include <algorithm>
#include <chrono>
#include <iterator>

namespace certnav {
namespace {

// How far along its route a robot in the way may step aside (and as far back): a corridor's side room or
// its end a few metres on, not the far side of the floor.
constexpr double kMaxAsideRoute_m = 10.0;
// At most this many robots step aside for one (three: a knot of four at a junction); their k! orders
// are tried in turn, each a few route searches.
constexpr std::size_t kMakeWayMaxInTheWay = 3;
// A side-step, where no robot in the way finds a place off the passer's route (a lane with no bay, the
// parked robots on its centre line): how far off the route each squeezes, as fractions of the pair
// clearance, tried in turn (in a 1 m lane the centres have ±0.29 m: the half rung gets 0.26 m off the
// centre line and the passer by 0.41 m on the other side).
constexpr double kSideStepFractions[] = {0.75, 0.5, 0.25};
// Side-steps take up to this many robots in the way (a lane of parked robots); beyond kMakeWayMaxInTheWay
// only in two orders, along the passer's route and against it.
constexpr std::size_t kSideStepMaxInTheWay = 5;

// The robots in the way step aside in turn, each to the nearest place off the passer's route by the
// planner's pair clearance and a cell to spare, the ones before it at their places and everyone else
// where they stand. A robot that steps aside before others leaves room for them: its place is off the
// route by their diameters, 2τ and a cell each as well, or else (none such within reach) by the
// clearance alone. A side-step (side_fraction > 0): each goes to the nearest place that fraction of the
// clearance off the route, and the passer takes the cheapest route round them as they then stand, with
// no room kept beyond the clearance (its legs are straightened and checked exactly).
MakeWayRoutes make_way_routes(EscapeContext& context, const std::vector<Vec2>& x, int passer,
                              const std::vector<Vec2>& passer_route, const std::vector<int>& order,
                              double side_fraction) {
  const auto u = static_cast<std::size_t>(passer);
  const std::vector<double>& radii = context.radii();
  const double tau_m = context.funnel().tau_m;
  const double cell_m = context.params().executive.route_cell_m;
  const auto room_for = [&](int b) { return 2.0 * radii[static_cast<std::size_t>(b)] + 2.0 * tau_m + cell_m; };
  MakeWayRoutes routes{passer_route, {}};
  std::vector<Vec2> at = x;
  for (std::size_t j = 0; j < order.size(); ++j) {
    const auto b = static_cast<std::size_t>(order[j]);
    const double clearance = radii[u] + radii[b] + 2.0 * tau_m + cell_m;
    const RouteObstacles around = context.route_obstacles(at, b, {order[j]});
    const RouteGrid& grid = context.route_grid(b);
    std::optional<Vec2> spot;
    if (side_fraction > 0.0) {
      spot = grid.aside(at[b], passer_route, side_fraction * clearance, around, kMaxAsideRoute_m);
    } else {
      double room = 0.0;
      for (std::size_t l = j + 1; l < order.size(); ++l) room += room_for(order[l]);
      spot = grid.aside(at[b], passer_route, clearance + room, around, kMaxAsideRoute_m);
      if (!spot && room > 0.0) spot = grid.aside(at[b], passer_route, clearance, around, kMaxAsideRoute_m);
    }
    if (!spot) break;
    routes.asides.push_back(grid.route(at[b], *spot, around));
    at[b] = *spot;
  }
  if (side_fraction > 0.0 && routes.asides.size() == order.size()) {  // the passer round them where they stand
    RouteObstacles round = context.route_obstacles(at, u, {passer});
    round.spare_m = 0.0;
    routes.passer = context.route_grid(u).route(x[u], context.goals()[u], round);
  }
  routes.asides.resize(order.size());  // (a robot with no place: an empty way, which the plan refuses)
  return routes;
}

}  // namespace

// The make-way plans of make_way_routes for the orders of the robots in the way — every order of up to
// kMakeWayMaxInTheWay (sorted, then std::next_permutation), else the route's and its reverse — rung by
// rung of the side-steps (`side_step`) or once with the whole clearance, until one is found.
EscapePlan make_way_plan(const DeadlockView& deadlock, EscapeContext& context, int passer, std::vector<int> in_the_way,
                         bool side_step, std::vector<int>& moving) {
  const std::vector<Vec2>& x = deadlock.x;
  const auto t0 = std::chrono::steady_clock::now();
  const auto u = static_cast<std::size_t>(passer);
  std::vector<int> leave_out{passer};
  leave_out.insert(leave_out.end(), in_the_way.begin(), in_the_way.end());
  const std::vector<Vec2> passer_route =
      context.route_grid(u).route(x[u], context.goals()[u], context.route_obstacles(x, u, leave_out));
  const bool every_order = in_the_way.size() <= kMakeWayMaxInTheWay;
  const std::vector<int> along_the_route = in_the_way;
  const auto next_order = [&] {
    if (every_order) return std::next_permutation(in_the_way.begin(), in_the_way.end());
    if (in_the_way != along_the_route) return false;
    std::reverse(in_the_way.begin(), in_the_way.end());
    return true;
  };
  std::vector<double> rungs{0.0};  // (0: the places off the route by the whole clearance)
  if (side_step) rungs.assign(std::begin(kSideStepFractions), std::end(kSideStepFractions));
  EscapePlan plan;
  for (const double side_fraction : rungs) {
    in_the_way = along_the_route;
    if (every_order) std::sort(in_the_way.begin(), in_the_way.end());
    do {
      moving.assign({passer});
      moving.insert(moving.end(), in_the_way.begin(), in_the_way.end());
      const MakeWayRoutes routes = passer_route.empty()
                                       ? MakeWayRoutes{{}, std::vector<std::vector<Vec2>>(in_the_way.size())}
                                       : make_way_routes(context, x, passer, passer_route, in_the_way, side_fraction);
      plan = plan_make_way(context.problem_for(x, moving), routes);
    } while (!plan.found && next_order());
    if (plan.found) break;
  }
  plan.planning_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();  // the routes' searches too
  if (side_step) plan.status = "side-steps: " + plan.status;
  return plan;
}

namespace {

// A make-way plan (make_way_plan) certified; the escape, with those that run beside it, when it is.
void make_way(DeadlockView& deadlock, EscapeContext& context, int passer, const std::vector<int>& in_the_way,
              bool side_step, AttemptResult& result) {
  std::vector<int> moving;
  const EscapePlan plan = make_way_plan(deadlock, context, passer, in_the_way, side_step, moving);
  context.adopt(deadlock.x, route_call(deadlock.t, moving, RoutePlanner::kMakeWay), shown(RoutePlanner::kMakeWay), plan,
                EscapeContext::PlanChecks::kTimeLeft, result);
  if (result.escape) result.escape = run_beside(deadlock, context, *result.escape, result);
}

// Every unarrived robot, nearest goal first, whose route passes robots `fits` takes: a make-way plan
// (their side-steps with `side_step`), the first certified one the escape.
template <typename Fits>
AttemptResult make_way_where(DeadlockView& deadlock, EscapeContext& context, Fits fits, bool side_step) {
  AttemptResult result;
  for (int u : deadlock.unarrived) {
    if (context.budget().spent()) break;
    const std::vector<int>& passed = context.route_passes(deadlock, static_cast<std::size_t>(u));
    if (fits(passed.size()) && !context.budget().spent()) {  // (the route search just made may have spent the budget)
      make_way(deadlock, context, u, passed, side_step, result);
      if (result.status == AttemptStatus::kEscape) return result;
    }
  }
  return result;
}

}  // namespace

AttemptResult make_way_for_one(DeadlockView& deadlock, EscapeContext& context) {
  return make_way_where(
      deadlock, context, [](std::size_t passed) { return passed == 1; }, false);
}

AttemptResult make_way_for_a_few(DeadlockView& deadlock, EscapeContext& context) {
  return make_way_where(
      deadlock, context, [](std::size_t passed) { return passed > 1 && passed <= kMakeWayMaxInTheWay; }, false);
}

AttemptResult side_steps(DeadlockView& deadlock, EscapeContext& context) {
  return make_way_where(
      deadlock, context, [](std::size_t passed) { return passed > 0 && passed <= kSideStepMaxInTheWay; }, true);
}

}  // namespace certnav
