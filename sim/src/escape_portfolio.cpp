// EscapeSearch's portfolio (escape_search.hpp): the attempts the hybrid's default planner makes at a
// deadlock before the paper's Alg. 2 — route escapes (several at once when they keep apart), tight-route
// and make-way plans, then the glance and the clusters — and the rules that refuse their plans. The
// calls themselves, their certificates and Alg. 2 are in escape_search.cpp.
#include "escape_search.hpp"

#include "certnav/lib/timed_path.hpp"
#include "certnav/planner/concurrent_escape.hpp"
#include "certnav/planner/deadlock_cluster.hpp"
#include "certnav/planner/route_escape.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <set>

namespace certnav {
namespace {

// The portfolio's clusters: at most this many robots (RRT-Connect solved 6-robot door swaps in
// milliseconds and 8 robots of Scene 1 in about a second from the starts; 12 not in 60 s), at most this
// many clusters per deadlock, and this many MPTimeouts of iterations each.
constexpr std::size_t kClusterMaxRobots = 6;
constexpr std::size_t kClustersPerDeadlock = 3;
constexpr double kClusterTimeoutFactor = 8.0;
// A cluster's plan may take this many times as long as its robots going one after another straight to
// their goals, plus this slack. The wandering plans on Willow Garage took 4.7–6.4 times and none fitted
// in the simulated time left (checked as well); a factor of 3 refused plans that would have ended a
// 15-robot run in time (seed 17: 120 s of path with 250 s left), where the straight line is much
// shorter than the corridors' way.
constexpr double kClusterDetourFactor = 6.0;
constexpr double kClusterDetourSlack_s = 10.0;
// A glance at each robot alone before anything else: 1/64 of MPTimeout (3e3 iterations; the singles
// that succeeded in a field of posts needed a few hundred).
constexpr double kSingleGlanceFraction = 1.0 / 64.0;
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
// Escapes run beside each other only with this much more than the pair clearance between them (floating
// point picks them; the joint certificate decides exactly), and a joint path not certified loses a part
// and is tried again at most this many times in all.
constexpr double kApartSlack_m = 1e-6;
constexpr int kJointAttempts = 3;

}  // namespace

// The portfolio's attempts before Alg. 2 (DESIGN §2), cheapest first:
// 1. a robot whose cheapest route passes no other robot (stuck on the walls alone, nearly every deadlock
//    of the floor plans) along its route straightened (route_escape.hpp), nearest goal first, and beside it
//    every other stuck robot's route escape that keeps apart from it (join_concurrent); when such robots
//    exist but none gets a certified plan, Alg. 2, whose single-robot EST is at its best there;
// 2. each robot's route passing the others with only the planner's clearance (RouteObstacles::spare_m);
// 3. a robot whose route passes one robot alone: a make-way plan; then one whose route passes two or
//    three (a knot at a junction), those stepping aside in turn;
// When every route passes other robots (a door, a junction, a corridor, a knot of robots), Alg. 2 would
// pay a whole MPTimeout for each subset that cannot move (four robots crossing a junction: eight
// single-robot calls, 29 s, before the pair that went); instead, cheap calls first, each kind where it is
// strong:
// 4. every unarrived robot alone, at a glance (1/64 MPTimeout), with EST (in a field of posts a knot's
//    robots got theirs in a few hundred iterations, where RRT-Connect on the cluster of six timed out);
// 5. the clusters of robots in each other's way (deadlock_cluster.hpp, closed under "on my route"),
//    RRT-Connect to their goals within MPTimeout: a door swap or a corridor crossing is a narrow joint
//    space where RRT-Connect's iterations are cheap (six robots through a door: 1.2e4 of them);
// 6. the clusters again with several MPTimeouts (a 4-robot junction from its start: 1.4e6 iterations).
// Without route grids (route_cell_m = 0) only 4–6 run. Calls 4–6 take only a plan that reaches the
// goals (exact_only): a short search's approximate plan makes little progress and the next deadlock
// follows it at once (a GDC run with 15 robots spent its 3000 s on 40 such escapes); approximate escapes
// are left to Alg. 2's full budgets. Every subset tried is remembered in `tried` with its budget, so
// Alg. 2 does not repeat it.
std::optional<EscapeMotion> EscapeSearch::portfolio(double t, const std::vector<Vec2>& x, const std::vector<bool>& arrived,
                                                    std::set<Tried>& tried) {
  const auto since = [](std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const auto budget_spent = [&] { return record_.planning_time_s >= params_.executive.planning_budget_s; };
  std::map<std::size_t, std::vector<int>> passes;  // robot → the robots on its cheapest route, once asked
  const auto route_passes = [&](std::size_t i) -> const std::vector<int>& {
    auto it = passes.find(i);
    if (it == passes.end()) {
      const auto t0 = std::chrono::steady_clock::now();
      it = passes.emplace(i, routes_ ? robots_on_route(x, i) : std::vector<int>{}).first;
      record_.planning_time_s += since(t0);  // (a route search on a floor plan: tens of milliseconds)
    }
    return it->second;
  };
  const std::vector<int> unarrived = unarrived_nearest_first(x, arrived);
  // A robot whose cheapest route passes no other robot is stuck on the obstacles alone (the floor plans'
  // deadlocks, nearly all of them): it follows its route, straightened (route_escape.hpp), nearest goal
  // first, each route searched only when the nearer ones gave no plan; when no route plan is certified,
  // Alg. 2 as the paper has it, whose single-robot EST is at its best there.
  bool free_route = false;
  for (int i : unarrived) {
    if (!routes_ || budget_spent()) break;  // (Alg. 2 then ends the run)
    if (!route_passes(static_cast<std::size_t>(i)).empty()) continue;
    free_route = true;
    if (budget_spent()) break;
    say(fmt::format("  robot {}'s route passes no other robot", i));
    if (auto first = certify(x, {t, {i}, 0.0, 0.0, "", -1, false, "route"}, "route", route_plan(x, i, false), PlanChecks::kTimeLeft)) {
      std::vector<int> others(std::find(unarrived.begin(), unarrived.end(), i) + 1, unarrived.end());
      return execute(join_concurrent(t, x, *first, others), x);
    }
  }
  if (free_route) {
    say("  no route plan certified: the paper's subsets");
    return std::nullopt;
  }
  // A route that passes other robots only within the grid cell of room kept for a sampler to thread
  // past them may still be a way for a plan that is checked exactly (Willow Garage, 15 robots: EST found
  // such a way in 0.03 s after RRT-Connect on the cluster had spent 5–12 s).
  for (int i : unarrived) {
    if (!routes_ || budget_spent()) break;
    if (auto motion = route_attempt(t, x, i, true)) return motion;
  }
  // A robot whose route passes one robot alone: that one steps aside, it passes, that one comes back;
  // then robots whose routes pass a few (a knot at a junction): those step aside in turn.
  // Last, where none of those robots found a place off the route: side-steps (they squeeze against a
  // wall and the passer is routed round them).
  enum class Pass { kOne, kFew, kSideStep };
  for (const Pass pass : {Pass::kOne, Pass::kFew, Pass::kSideStep}) {
    for (int u : unarrived) {
      if (budget_spent()) break;
      const std::vector<int>& passed = route_passes(static_cast<std::size_t>(u));
      const bool fits = pass == Pass::kOne   ? passed.size() == 1
                        : pass == Pass::kFew ? passed.size() > 1 && passed.size() <= kMakeWayMaxInTheWay
                                             : !passed.empty() && passed.size() <= kSideStepMaxInTheWay;
      if (fits && !budget_spent()) {  // (the route search just made may have spent the budget)
        if (auto motion = make_way_attempt(t, x, u, passed, pass == Pass::kSideStep)) return motion;
      }
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const double counted = record_.planning_time_s;  // (the routes searched for the clusters are in since(t0))
  const std::vector<std::vector<int>> clusters = deadlock_clusters(
      {x, goals_, radii_, arrived, [&](std::size_t i) { return route_passes(i); }}, kClusterMaxRobots, kClustersPerDeadlock);
  record_.planning_time_s = counted + since(t0);
  say(fmt::format("  every robot's route passes another; clusters in each other's way: {} ({:.2f} s)",
                  clusters.empty() ? std::string("none") : fmt::format("{}", fmt::join(clusters, " ")), since(t0)));

  const double timeout = params_.executive.planner_initial_timeout_s;
  const auto run = [&](const std::vector<int>& subset, double limit, PlannerAlgorithm algorithm, double range,
                       double min_step) -> std::optional<EscapeMotion> {
    const double remaining = params_.executive.planning_budget_s - record_.planning_time_s;
    if (remaining <= 0.0) return std::nullopt;
    tried.insert({subset, limit});
    return attempt(t, x, {subset, std::min(limit, remaining), algorithm, range, min_step, true});
  };
  const auto clusters_with = [&](double limit) -> std::optional<EscapeMotion> {
    for (const std::vector<int>& cluster : clusters) {
      if (tried.contains({cluster, limit})) continue;
      if (auto motion = run(cluster, limit, PlannerAlgorithm::kRrtConnect, params_.executive.centralized_range_m, 1.0)) return motion;
    }
    return std::nullopt;
  };
  const auto singles_with = [&](double limit) -> std::optional<EscapeMotion> {
    for (int i : unarrived) {
      if (auto motion = run({i}, limit, PlannerAlgorithm::kEst, params_.executive.est_range_m, params_.executive.est_min_step_fraction)) {
        return motion;
      }
    }
    return std::nullopt;
  };
  if (auto motion = singles_with(kSingleGlanceFraction * timeout)) return motion;
  if (auto motion = clusters_with(timeout)) return motion;
  if (auto motion = clusters_with(kClusterTimeoutFactor * timeout)) return motion;
  return std::nullopt;
}

// Plans that cannot end within the run's simulated time (executive.timeout_s) are not worth running.
std::optional<std::string> EscapeSearch::out_of_time(double t, double duration_s) const {
  const double left_s = params_.executive.timeout_s - t;
  if (duration_s <= left_s) return std::nullopt;
  return fmt::format("the path takes {:.0f} s, more than the {:.0f} s of simulated time the run has left", duration_s, left_s);
}

// A cluster's RRT-Connect plan moves every robot of the cluster at once, at random, all the way to the
// goals: through a door or a junction a few metres, fine, but on a floor plan's long way round it wanders
// (Willow Garage, 15 robots: a robot 35 m from its goal got a 630–860 s escape, and four runs of twenty
// ran out of simulated time that the paper's subsets had finished in). The reference is the robots
// going one after another, each straight to its goal at the escapes' peak speed (robots through a door
// take turns; the route distance would be tighter, but it carries tolls for the stationary robots): a
// timed path more than kClusterDetourFactor times as long is refused, and so is one that cannot end
// within the run's simulated time (executive.timeout_s); Alg. 2's subsets then make the progress in
// shorter steps. The reason, or nothing when the plan is acceptable.
std::optional<std::string> EscapeSearch::wandering(double t, const std::vector<Vec2>& x, const std::vector<int>& subset,
                                                   const EscapePlan& plan) const {
  double one_after_another = 0.0;
  for (int r : subset) {
    const auto i = static_cast<std::size_t>(r);
    one_after_another += (x[i] - goals_[i]).norm();
  }
  const double v = params_.ppc.path_speed_m_s;
  const double reference_s = 15.0 / 8.0 * one_after_another / v;  // the quintic's time over those ways (timed_path.hpp)
  const double duration_s = TimedPath(plan.path, v).duration_s();
  if (auto late = out_of_time(t, duration_s)) return late;
  if (duration_s <= kClusterDetourFactor * reference_s + kClusterDetourSlack_s) return std::nullopt;
  return fmt::format("the path takes {:.0f} s; its robots one after another, straight to their goals, {:.0f} s (more than {:g} times)",
                     duration_s, reference_s, kClusterDetourFactor);
}

EscapePlan EscapeSearch::route_plan(const std::vector<Vec2>& x, int robot, bool tight) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto i = static_cast<std::size_t>(robot);
  RouteObstacles others = route_obstacles(x, i, {robot});
  if (tight) others.spare_m = 0.0;
  const std::vector<Vec2> route = route_grid(i).route(x[i], goals_[i], others);
  EscapePlan plan = plan_route_escape(problem_for(x, {robot}), route);
  plan.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();  // the route's search too
  return plan;
}

std::optional<EscapeMotion> EscapeSearch::route_attempt(double t, const std::vector<Vec2>& x, int robot, bool tight) {
  return adopt(x, {t, {robot}, 0.0, 0.0, "", -1, false, "route"}, "route", route_plan(x, robot, tight), PlanChecks::kTimeLeft);
}

// Concurrent escapes (concurrent_escape.hpp): while everyone else holds station, every other stuck robot
// whose certified route plan keeps apart from the escapes joined so far, on their joint timing, goes at the
// same time. The joint path is certified as a whole — each part against the walls and the robots holding
// station, every pair across the parts with the shared timing — like any plan; when it is not (the
// floating-point choice was within rounding), the part of the certificate's witness is left out and the
// rest certified again, at most kJointAttempts times, and then the first escape runs alone.
std::size_t EscapeSearch::join_concurrent(double t, const std::vector<Vec2>& x, std::size_t first, const std::vector<int>& candidates) {
  const auto part_of = [&](std::size_t call) {
    const EscapeRequest& r = record_.certificates[static_cast<std::size_t>(record_.planner_calls[call].certificate)].request;
    return EscapePart{r.moving, r.path};
  };
  std::vector<EscapePart> parts{part_of(first)};
  std::vector<std::size_t> joined{first};
  for (int j : candidates) {
    if (static_cast<double>(joined.size()) >= params_.executive.concurrent_escapes) break;
    if (record_.planning_time_s >= params_.executive.planning_budget_s) break;
    const Refusal meets_a_joined_escape = [&](const EscapePlan& plan) -> std::optional<std::string> {
      std::vector<EscapePart> with = parts;
      with.push_back({{j}, plan.path});
      const EscapePart joint = join(with);
      if (!parts_keep_apart(with, joint, radii_, funnel_.tau_m, kApartSlack_m)) return std::string("its path meets an escape it would run beside");
      if (!joint_end_accepted(problem_for(x, joint.moving), joint)) {
        return std::string("beside the escapes it would join, its end is not one the field can take over from");
      }
      return std::nullopt;
    };
    if (auto call = certify(x, {t, {j}, 0.0, 0.0, "", -1, false, "route"}, "route", route_plan(x, j, false), PlanChecks::kTimeLeft,
                            meets_a_joined_escape)) {
      parts.push_back(part_of(*call));
      joined.push_back(*call);
    }
  }
  for (int attempt = 0; attempt < kJointAttempts && joined.size() > 1; ++attempt) {
    const auto t0 = std::chrono::steady_clock::now();
    EscapePart joint = join(parts);
    EscapePlan plan;
    plan.found = true;
    plan.status = "concurrent";
    plan.path = std::move(joint.path);
    plan.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::size_t certified_before = record_.certificates.size();
    if (const auto call = certify(x, {t, joint.moving, 0.0, 0.0, "", -1, false, "concurrent"}, "concurrent", plan, PlanChecks::kTimeLeft)) {
      for (std::size_t k : joined) record_.planner_calls[k].status = "certified; runs in the concurrent escape";
      say(fmt::format("  {} escapes run at once, keeping apart: robots {}", joined.size(), fmt::join(joint.moving, ",")));
      return *call;
    }
    if (record_.certificates.size() == certified_before) break;  // refused before its certificate (out of time): so would the rest be
    // Leave out the part of the witness (never the first), or else the last one joined.
    const MarginWitness& worst = record_.certificates.back().worst;
    const auto holds = [&](const EscapePart& p, int robot) { return std::find(p.moving.begin(), p.moving.end(), robot) != p.moving.end(); };
    std::size_t drop = parts.size() - 1;
    for (std::size_t q = 1; q < parts.size(); ++q) {
      if (holds(parts[q], worst.robot) || (worst.kind == "moving_robot" && holds(parts[q], worst.other))) drop = q;
    }
    record_.planner_calls[joined[drop]].status = "certified; left out of the concurrent escape (its joint path was not certified)";
    parts.erase(parts.begin() + static_cast<std::ptrdiff_t>(drop));
    joined.erase(joined.begin() + static_cast<std::ptrdiff_t>(drop));
  }
  for (std::size_t k = 1; k < joined.size(); ++k) {
    record_.planner_calls[joined[k]].status = "certified; left out of the concurrent escape (its joint path was not certified)";
  }
  return first;
}

// The robots in the way step aside in turn, each to the nearest place off the passer's route by the
// planner's pair clearance and a cell to spare, the ones before it at their places and everyone else
// where they stand. A robot that steps aside before others leaves room for them: its place is off the
// route by their diameters, 2τ and a cell each as well, or else (none such within reach) by the
// clearance alone. A side-step (side_fraction > 0): each goes to the nearest place that fraction of the
// clearance off the route, and the passer takes the cheapest route round them as they then stand, with
// no room kept beyond the clearance (its legs are straightened and checked exactly).
MakeWayRoutes EscapeSearch::make_way_routes(const std::vector<Vec2>& x, int passer, const std::vector<Vec2>& passer_route,
                                            const std::vector<int>& order, double side_fraction) {
  const auto u = static_cast<std::size_t>(passer);
  const auto room_for = [&](int b) { return 2.0 * radii_[static_cast<std::size_t>(b)] + 2.0 * funnel_.tau_m + params_.executive.route_cell_m; };
  MakeWayRoutes routes{passer_route, {}};
  std::vector<Vec2> at = x;
  for (std::size_t j = 0; j < order.size(); ++j) {
    const auto b = static_cast<std::size_t>(order[j]);
    const double clearance = radii_[u] + radii_[b] + 2.0 * funnel_.tau_m + params_.executive.route_cell_m;
    const RouteObstacles around = route_obstacles(at, b, {order[j]});
    std::optional<Vec2> spot;
    if (side_fraction > 0.0) {
      spot = route_grid(b).aside(at[b], passer_route, side_fraction * clearance, around, kMaxAsideRoute_m);
    } else {
      double room = 0.0;
      for (std::size_t l = j + 1; l < order.size(); ++l) room += room_for(order[l]);
      spot = route_grid(b).aside(at[b], passer_route, clearance + room, around, kMaxAsideRoute_m);
      if (!spot && room > 0.0) spot = route_grid(b).aside(at[b], passer_route, clearance, around, kMaxAsideRoute_m);
    }
    if (!spot) break;
    routes.asides.push_back(route_grid(b).route(at[b], *spot, around));
    at[b] = *spot;
  }
  if (side_fraction > 0.0 && routes.asides.size() == order.size()) {  // the passer round them where they stand
    RouteObstacles round = route_obstacles(at, u, {passer});
    round.spare_m = 0.0;
    routes.passer = route_grid(u).route(x[u], goals_[u], round);
  }
  routes.asides.resize(order.size());  // (a robot with no place: an empty way, which the plan refuses)
  return routes;
}

// The make-way plans of make_way_routes for the orders of the robots in the way — every order of up to
// kMakeWayMaxInTheWay (sorted, then std::next_permutation), else the route's and its reverse — rung by
// rung of the side-steps (`side_step`) or once with the whole clearance, until one is found; that plan
// alone is certified.
std::optional<EscapeMotion> EscapeSearch::make_way_attempt(double t, const std::vector<Vec2>& x, int passer, std::vector<int> in_the_way,
                                                           bool side_step) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto u = static_cast<std::size_t>(passer);
  std::vector<int> leave_out{passer};
  leave_out.insert(leave_out.end(), in_the_way.begin(), in_the_way.end());
  const std::vector<Vec2> passer_route = route_grid(u).route(x[u], goals_[u], route_obstacles(x, u, leave_out));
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
  std::vector<int> moving;
  EscapePlan plan;
  for (const double side_fraction : rungs) {
    in_the_way = along_the_route;
    if (every_order) std::sort(in_the_way.begin(), in_the_way.end());
    do {
      moving.assign({passer});
      moving.insert(moving.end(), in_the_way.begin(), in_the_way.end());
      const MakeWayRoutes routes = passer_route.empty() ? MakeWayRoutes{{}, std::vector<std::vector<Vec2>>(in_the_way.size())}
                                                        : make_way_routes(x, passer, passer_route, in_the_way, side_fraction);
      plan = plan_make_way(problem_for(x, moving), routes);
    } while (!plan.found && next_order());
    if (plan.found) break;
  }
  plan.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();  // the routes' searches too
  if (side_step) plan.status = "side-steps: " + plan.status;
  return adopt(x, {t, moving, 0.0, 0.0, "", -1, false, "make-way"}, "make-way", plan, PlanChecks::kTimeLeft);
}

}  // namespace certnav
