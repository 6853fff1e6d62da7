#include "escape_context.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/timed_path.hpp"
#include "certnav/planner/route_escape.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace certnav {
namespace {

// Blockers are looked for on the routes of the kRouted unarrived robots nearest their goals (the ones
// the order's first subsets hold), blockers of the nearest first.
constexpr std::size_t kRouted = 3;
// The route grid holds a cell per route_cell_m² of the workspace, and each route search a cost and a
// parent per cell: a cell size that would need more memory than a workstation has is bad input.
constexpr double kMaxRouteCells = 2e7;
bool contains(const std::vector<int>& robots, std::size_t robot) {
  return std::find(robots.begin(), robots.end(), static_cast<int>(robot)) != robots.end();
}

}  // namespace

EscapeContext::EscapeContext(const PreparedScene& prepared, Funnel funnel, bool routes,
                             std::vector<MonitorEvent>& events, Progress say, EscapeStrategy strategy)
    : prepared_(prepared),
      params_(prepared.scene.parameters),
      funnel_(funnel),
      routes_(routes && prepared.scene.parameters.executive.route_cell_m > 0.0),
      radii_(prepared.radii()),
      goals_(prepared.goals()),
      events_(events),
      say_(std::move(say)),
      strategy_(strategy),
      budget_(prepared.scene.parameters.executive.planning_budget_s) {
  if (!routes_) return;
  const Box& workspace = prepared.world.workspace;
  const Vec2 size = workspace.size();
  const double c = params_.executive.route_cell_m;
  if (RouteGrid::cell_count(workspace, c) > kMaxRouteCells) {
    throw InputError(prepared.scene.file, "parameters.executive.route_cell_m",
                     fmt::format("0 (no routes) or a cell of at least {:.3g} m for this {:.4g} m x {:.4g} m workspace "
                                 "(at most {:g} grid cells)",
                                 std::sqrt(size.x() * size.y() / kMaxRouteCells), size.x(), size.y(), kMaxRouteCells),
                     fmt::format("{} m", c));
  }
}

DeadlockView EscapeContext::deadlock_at(double t, const std::vector<Vec2>& x) const {
  DeadlockView deadlock{.t = t, .x = x};
  deadlock.arrived.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    deadlock.arrived[i] = (x[i] - goals_[i]).norm() <= params_.executive.goal_tolerance_m;
  deadlock.unarrived = unarrived_nearest_first(x, deadlock.arrived);
  return deadlock;
}

const RouteGrid& EscapeContext::route_grid(std::size_t robot) {
  const double reach = radii_[robot] + funnel_.tau_m;
  auto grid = route_grids_.find(reach);
  if (grid == route_grids_.end()) {
    // The portfolio's many route searches per deadlock are goal-directed; the paper-faithful hybrid keeps
    // Dijkstra, whose choice among equally cheap routes its committed records hold.
    const RouteSearch search = strategy_.clusters_first ? RouteSearch::kAStar : RouteSearch::kDijkstra;
    grid = route_grids_
               .try_emplace(reach, prepared_.world.geometry, prepared_.world.workspace, reach,
                            params_.executive.route_cell_m, search)
               .first;
  }
  return grid->second;
}

RouteObstacles EscapeContext::route_obstacles(const std::vector<Vec2>& x, std::size_t robot,
                                              const std::vector<int>& moving, std::vector<int>* robot_of) const {
  RouteObstacles others;
  for (std::size_t j = 0; j < x.size(); ++j) {
    if (contains(moving, j)) continue;
    others.centres.push_back(x[j]);
    others.reach_m.push_back(radii_[robot] + radii_[j] + 2.0 * funnel_.tau_m);
    if (robot_of != nullptr) robot_of->push_back(static_cast<int>(j));
  }
  return others;
}

// The unarrived robots, nearest their goals first (the order in which the subsets and clusters seed).
std::vector<int> EscapeContext::unarrived_nearest_first(const std::vector<Vec2>& x,
                                                        const std::vector<bool>& arrived) const {
  std::vector<int> unarrived;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!arrived[i]) unarrived.push_back(static_cast<int>(i));
  }
  const auto goal_distance = [&](int i) {
    return (x[static_cast<std::size_t>(i)] - goals_[static_cast<std::size_t>(i)]).norm();
  };
  std::stable_sort(unarrived.begin(), unarrived.end(),
                   [&](int a, int b) { return goal_distance(a) < goal_distance(b); });
  return unarrived;
}

// The other robots that robot i's cheapest route passes through, in order along it (RouteGrid::blockers
// around every other robot).
std::vector<int> EscapeContext::robots_on_route(const std::vector<Vec2>& x, std::size_t i) {
  std::vector<int> robot_of;
  const RouteObstacles others = route_obstacles(x, i, {static_cast<int>(i)}, &robot_of);
  std::vector<int> on_route;
  for (int k : route_grid(i).blockers(x[i], goals_[i], others))
    on_route.push_back(robot_of[static_cast<std::size_t>(k)]);
  return on_route;
}

const std::vector<int>& EscapeContext::route_passes(DeadlockView& deadlock, std::size_t i) {
  auto it = deadlock.passes.find(i);
  if (it == deadlock.passes.end()) {
    PlanningBudget::Stopwatch search = budget_.start();  // (a route search on a floor plan: tens of milliseconds)
    it = deadlock.passes.emplace(i, routes_ ? robots_on_route(deadlock.x, i) : std::vector<int>{}).first;
    search.stop();
  }
  return it->second;
}

std::vector<int> EscapeContext::route_blockers(const DeadlockView& deadlock) {
  std::vector<int> blockers;
  if (!routes_) return blockers;
  PlanningBudget::Stopwatch search = budget_.start();
  std::vector<int> unarrived = deadlock.unarrived;
  if (unarrived.size() > kRouted) unarrived.resize(kRouted);
  for (int u : unarrived) {
    for (int j : robots_on_route(deadlock.x, static_cast<std::size_t>(u))) {
      if (deadlock.arrived[static_cast<std::size_t>(j)] &&
          std::find(blockers.begin(), blockers.end(), j) == blockers.end()) {
        blockers.push_back(j);
      }
    }
  }
  const double elapsed = search.stop();
  say(fmt::format("  arrived robots in the way of robots {}: {} ({:.2f} s)", fmt::join(unarrived, ","),
                  blockers.empty() ? std::string("none") : fmt::format("{}", fmt::join(blockers, ",")), elapsed));
  return blockers;
}

EscapePlan EscapeContext::route_plan(const std::vector<Vec2>& x, int robot, bool tight) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto i = static_cast<std::size_t>(robot);
  RouteObstacles others = route_obstacles(x, i, {robot});
  if (tight) others.spare_m = 0.0;
  const std::vector<Vec2> route = route_grid(i).route(x[i], goals_[i], others);
  EscapePlan plan = plan_route_escape(problem_for(x, {robot}), route);
  plan.planning_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();  // the route's search too
  return plan;
}

EscapeProblem EscapeContext::problem_for(const std::vector<Vec2>& x, const std::vector<int>& subset) const {
  EscapeProblem problem;
  problem.geometry = &prepared_.world.geometry;
  problem.field_discs = &prepared_.cover.discs;
  problem.field = params_.field;
  problem.positions = x;
  problem.goals = goals_;
  problem.radii = radii_;
  problem.tau_m = funnel_.tau_m;
  problem.workspace = prepared_.world.workspace;
  problem.min_progress_m = params_.executive.progress_min_m;
  problem.moving = subset;
  return problem;
}

// The certifier's view of a plan: the moving robots' path, everyone else holding station where they stand.
EscapeRequest EscapeContext::certification_request(const std::vector<Vec2>& x, const std::vector<int>& subset,
                                                   const EscapePlan& plan) const {
  EscapeRequest request;
  request.moving = subset;
  request.path = plan.path;
  for (std::size_t j = 0; j < x.size(); ++j) {
    if (!contains(subset, j)) {
      request.stationary.push_back(static_cast<int>(j));
      request.stationary_positions.push_back(x[j]);
    }
  }
  request.radii = radii_;
  request.rho_m = funnel_.rho_m;
  request.tau_m = funnel_.tau_m;
  request.workspace = prepared_.world.workspace;
  return request;
}

std::optional<std::size_t> EscapeContext::sample(DeadlockView& deadlock, const SamplingCall& c, AttemptResult& result,
                                                 const Refusal& also) {
  EscapeProblem problem = problem_for(deadlock.x, c.subset);
  if (routes_) {
    // "Closer to the goals" for approximate escapes: the route distance around the stationary robots,
    // one field per moving robot, built when the planner first asks (exact plans never do).
    auto& fields = deadlock.route_fields[c.subset];
    if (fields.empty()) fields.resize(c.subset.size());
    problem.route_distance = [this, &fields, &x = deadlock.x, subset = c.subset](std::size_t m, const Vec2& p) {
      auto& field = fields[m];
      if (!field) {
        const auto i = static_cast<std::size_t>(subset[m]);
        field = route_grid(i).distance_field(goals_[i], route_obstacles(x, i, subset));
      }
      return field->at(p);
    };
  }
  const EscapePlan plan = plan_escape(problem, {.algorithm = c.algorithm,
                                                .time_limit_s = c.time_limit_s,
                                                .iterations_per_second = params_.executive.est_iterations_per_s,
                                                .range_m = c.range_m,
                                                .min_step_fraction = c.min_step_fraction,
                                                .exact_only = c.exact_only});
  // (the planner is named in the record only by the portfolio: the paper's runs keep their bytes)
  PlannerCall call{.t = deadlock.t,
                   .robots = c.subset,
                   .time_limit_s = c.time_limit_s,
                   .planner = strategy_.clusters_first ? planner_name(c.algorithm) : ""};
  return certify(deadlock.x, std::move(call), planner_name(c.algorithm), plan, PlanChecks::kNone, result, also);
}

AttemptResult& EscapeContext::adopt(const std::vector<Vec2>& x, PlannerCall call, const std::string& shown,
                                    const EscapePlan& plan, PlanChecks checks, AttemptResult& result) {
  if (const auto certified = certify(x, std::move(call), shown, plan, checks, result)) {
    result.status = AttemptStatus::kEscape;
    result.escape = certified;
  }
  return result;
}

// The checks a plan passes before any certificate: found, the simulated time left (kTimeLeft), `also`, and a path
// from where its robots stand. A refused plan's call is recorded in `result` (false).
bool EscapeContext::passes_checks(const std::vector<Vec2>& x, PlannerCall& call, const std::string& shown,
                                  const EscapePlan& plan, PlanChecks checks, AttemptResult& result,
                                  const Refusal& also) {
  const double t = call.t;
  const std::vector<int>& subset = call.robots;
  budget_.charge(plan.planning_time_s);
  call.planning_time_s = plan.planning_time_s;
  call.status = plan.status;
  if (!plan.found) {
    say(fmt::format("  {} on robots {} ({:g} s budget): {} after {:.2f} s", shown, fmt::join(subset, ","),
                    call.time_limit_s, plan.status, plan.planning_time_s));
    result.calls.push_back(call);
    return false;
  }
  std::optional<std::string> refusal;
  if (checks == PlanChecks::kTimeLeft)
    refusal = out_of_time(t, TimedPath(plan.path, params_.ppc.path_speed_m_s).duration_s());
  if (!refusal && also) refusal = also(plan);
  if (refusal) {
    call.status = *refusal;
    say(fmt::format("  {} on robots {}: {}", shown, fmt::join(subset, ","), *refusal));
    result.calls.push_back(call);
    return false;
  }
  // A path runs from where its robots stand, or the funnel starts around the wrong point: refused
  // (the planner guarantees it; the certificate is of the path alone, so the executive makes sure).
  for (std::size_t m = 0; m < subset.size(); ++m) {
    if (plan.path.front()[m] != x[static_cast<std::size_t>(subset[m])]) {
      call.status = "the plan does not start where its robots stand";
      result.calls.push_back(call);
      return false;
    }
  }
  return true;
}

std::optional<std::size_t> EscapeContext::certify(const std::vector<Vec2>& x, PlannerCall call,
                                                  const std::string& shown, const EscapePlan& plan, PlanChecks checks,
                                                  AttemptResult& result, const Refusal& also) {
  if (!passes_checks(x, call, shown, plan, checks, result, also)) return std::nullopt;
  // Certify before execution (DESIGN §2 step 3); an uncertified path is never run.
  TubeCertificate certificate = certify_tube(prepared_.world.geometry, certification_request(x, call.robots, plan));
  call.certificate = static_cast<int>(result.certificates.size());
  events_.push_back({call.t, certificate.certified ? EventType::kEscapeCertified : EventType::kEscapeRejected,
                     call.robots, certificate.min_margin_m,
                     fmt::format("{} waypoints, witness {} robot {} other {}", plan.path.size(), certificate.worst.kind,
                                 certificate.worst.robot, certificate.worst.other)});
  const bool certified = certificate.certified;
  result.certificates.push_back(std::move(certificate));
  result.calls.push_back(call);
  if (!certified) return std::nullopt;
  return result.calls.size() - 1;
}

std::optional<std::size_t> EscapeContext::record_for_joint(const std::vector<Vec2>& x, PlannerCall call,
                                                           const std::string& shown, const EscapePlan& plan,
                                                           PlanChecks checks, AttemptResult& result,
                                                           const Refusal& also) {
  if (!passes_checks(x, call, shown, plan, checks, result, also)) return std::nullopt;
  call.status = "planned with the robots it would join where they end; only the joint path is certified";
  result.calls.push_back(call);
  return result.calls.size() - 1;
}

// Plans that cannot end within the run's simulated time (executive.timeout_s) are not worth running.
std::optional<std::string> EscapeContext::out_of_time(double t, double duration_s) const {
  const double left_s = params_.executive.timeout_s - t;
  if (duration_s <= left_s) return std::nullopt;
  return fmt::format("the path takes {:.0f} s, more than the {:.0f} s of simulated time the run has left", duration_s,
                     left_s);
}

}  // namespace certnav
