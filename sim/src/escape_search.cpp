#include "escape_search.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/timed_path.hpp"
#include "certnav/planner/subset_order.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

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

EscapeSearch::EscapeSearch(const PreparedScene& prepared, Funnel funnel, bool routes, std::uint64_t seed,
                           std::vector<MonitorEvent>& events, Progress say, EscapeStrategy strategy)
    : prepared_(prepared),
      params_(prepared.scene.parameters),
      funnel_(funnel),
      routes_(routes && prepared.scene.parameters.executive.route_cell_m > 0.0),
      seed_(seed),
      radii_(prepared.radii()),
      goals_(prepared.goals()),
      events_(events),
      say_(std::move(say)),
      strategy_(strategy) {
  record_.funnel = funnel;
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

const RouteGrid& EscapeSearch::route_grid(std::size_t robot) {
  const double reach = radii_[robot] + funnel_.tau_m;
  auto grid = route_grids_.find(reach);
  if (grid == route_grids_.end()) {
    // The portfolio's many route searches per deadlock are goal-directed; the paper-faithful hybrid keeps
    // Dijkstra, whose choice among equally cheap routes its committed records hold.
    const RouteSearch search = strategy_.clusters_first ? RouteSearch::kAStar : RouteSearch::kDijkstra;
    grid = route_grids_.try_emplace(reach, prepared_.world.geometry, prepared_.world.workspace, reach, params_.executive.route_cell_m, search)
               .first;
  }
  return grid->second;
}

// The robots that a route of `robot` must not pass: every robot outside `moving` (which holds `robot`),
// with the clearance the planner requires; `robot_of` maps their indices back to robots.
RouteObstacles EscapeSearch::route_obstacles(const std::vector<Vec2>& x, std::size_t robot, const std::vector<int>& moving,
                                             std::vector<int>* robot_of) const {
  RouteObstacles others;
  for (std::size_t j = 0; j < x.size(); ++j) {
    if (contains(moving, j)) continue;
    others.centres.push_back(x[j]);
    others.reach_m.push_back(radii_[robot] + radii_[j] + 2.0 * funnel_.tau_m);
    if (robot_of != nullptr) robot_of->push_back(static_cast<int>(j));
  }
  return others;
}

// The arrived robots in the unarrived robots' way, for the subset order once single robots have
// failed. Its time counts as planning time.
// The unarrived robots, nearest their goals first (the order in which the subsets and clusters seed).
std::vector<int> EscapeSearch::unarrived_nearest_first(const std::vector<Vec2>& x, const std::vector<bool>& arrived) const {
  std::vector<int> unarrived;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!arrived[i]) unarrived.push_back(static_cast<int>(i));
  }
  const auto goal_distance = [&](int i) { return (x[static_cast<std::size_t>(i)] - goals_[static_cast<std::size_t>(i)]).norm(); };
  std::stable_sort(unarrived.begin(), unarrived.end(), [&](int a, int b) { return goal_distance(a) < goal_distance(b); });
  return unarrived;
}

// The other robots that robot i's cheapest route passes through, in order along it (RouteGrid::blockers
// around every other robot).
std::vector<int> EscapeSearch::robots_on_route(const std::vector<Vec2>& x, std::size_t i) {
  std::vector<int> robot_of;
  const RouteObstacles others = route_obstacles(x, i, {static_cast<int>(i)}, &robot_of);
  std::vector<int> on_route;
  for (int k : route_grid(i).blockers(x[i], goals_[i], others)) on_route.push_back(robot_of[static_cast<std::size_t>(k)]);
  return on_route;
}

std::vector<int> EscapeSearch::route_blockers(const std::vector<Vec2>& x, const std::vector<bool>& arrived) {
  std::vector<int> blockers;
  if (!routes_) return blockers;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<int> unarrived = unarrived_nearest_first(x, arrived);
  if (unarrived.size() > kRouted) unarrived.resize(kRouted);
  for (int u : unarrived) {
    for (int j : robots_on_route(x, static_cast<std::size_t>(u))) {
      if (arrived[static_cast<std::size_t>(j)] && std::find(blockers.begin(), blockers.end(), j) == blockers.end()) blockers.push_back(j);
    }
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  record_.planning_time_s += elapsed;
  say(fmt::format("  arrived robots in the way of robots {}: {} ({:.2f} s)", fmt::join(unarrived, ","),
                  blockers.empty() ? std::string("none") : fmt::format("{}", fmt::join(blockers, ",")), elapsed));
  return blockers;
}

EscapeProblem EscapeSearch::problem_for(const std::vector<Vec2>& x, const std::vector<int>& subset) const {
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
EscapeRequest EscapeSearch::certification_request(const std::vector<Vec2>& x, const std::vector<int>& subset,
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

std::optional<EscapeMotion> EscapeSearch::attempt(double t, const std::vector<Vec2>& x, const Call& c) {
  EscapeProblem problem = problem_for(x, c.subset);
  if (routes_) {
    // "Closer to the goals" for approximate escapes: the route distance around the stationary robots,
    // one field per moving robot, built when the planner first asks (exact plans never do).
    auto& fields = route_fields_[c.subset];
    if (fields.empty()) fields.resize(c.subset.size());
    problem.route_distance = [this, &fields, &x, subset = c.subset](std::size_t m, const Vec2& p) {
      auto& field = fields[m];
      if (!field) {
        const auto i = static_cast<std::size_t>(subset[m]);
        field = route_grid(i).distance_field(goals_[i], route_obstacles(x, i, subset));
      }
      return field->at(p);
    };
  }
  const EscapePlan plan =
      plan_escape(problem, {c.algorithm, c.time_limit_s, params_.executive.est_iterations_per_s, c.range_m, c.min_step_fraction, c.exact_only});
  // (the planner is named in the record only by the portfolio: the paper's runs keep their bytes)
  PlannerCall call{t, c.subset, c.time_limit_s, 0.0, "", -1, false, strategy_.clusters_first ? planner_name(c.algorithm) : ""};
  return adopt(x, std::move(call), planner_name(c.algorithm), plan,
               c.exact_only && c.algorithm == PlannerAlgorithm::kRrtConnect ? PlanChecks::kDetours : PlanChecks::kNone);
}

std::optional<EscapeMotion> EscapeSearch::adopt(const std::vector<Vec2>& x, PlannerCall call, const std::string& shown,
                                                const EscapePlan& plan, PlanChecks checks) {
  if (auto certified = certify(x, std::move(call), shown, plan, checks)) return execute(*certified, x);
  return std::nullopt;
}

std::optional<std::size_t> EscapeSearch::certify(const std::vector<Vec2>& x, PlannerCall call, const std::string& shown,
                                                 const EscapePlan& plan, PlanChecks checks, const Refusal& also) {
  const double t = call.t;
  const std::vector<int>& subset = call.robots;
  record_.planning_time_s += plan.planning_time_s;
  call.planning_time_s = plan.planning_time_s;
  call.status = plan.status;
  if (!plan.found) {
    say(fmt::format("  {} on robots {} ({:g} s budget): {} after {:.2f} s", shown, fmt::join(subset, ","), call.time_limit_s, plan.status,
                    plan.planning_time_s));
    record_.planner_calls.push_back(call);
    return std::nullopt;
  }
  std::optional<std::string> refusal;
  if (checks == PlanChecks::kDetours) refusal = wandering(t, x, subset, plan);
  if (checks == PlanChecks::kTimeLeft) refusal = out_of_time(t, TimedPath(plan.path, params_.ppc.path_speed_m_s).duration_s());
  if (!refusal && also) refusal = also(plan);
  if (refusal) {
    call.status = *refusal;
    say(fmt::format("  {} on robots {}: {}", shown, fmt::join(subset, ","), *refusal));
    record_.planner_calls.push_back(call);
    return std::nullopt;
  }
  // A path runs from where its robots stand, or the funnel starts around the wrong point: refused
  // (the planner guarantees it; the certificate is of the path alone, so the executive makes sure).
  for (std::size_t m = 0; m < subset.size(); ++m) {
    if (plan.path.front()[m] != x[static_cast<std::size_t>(subset[m])]) {
      call.status = "the plan does not start where its robots stand";
      record_.planner_calls.push_back(call);
      return std::nullopt;
    }
  }
  // Certify before execution (DESIGN §2 step 3); an uncertified path is never run.
  TubeCertificate certificate = certify_tube(prepared_.world.geometry, certification_request(x, subset, plan));
  call.certificate = static_cast<int>(record_.certificates.size());
  events_.push_back({t, certificate.certified ? EventType::kEscapeCertified : EventType::kEscapeRejected, subset,
                     certificate.min_margin_m,
                     fmt::format("{} waypoints, witness {} robot {} other {}", plan.path.size(), certificate.worst.kind,
                                 certificate.worst.robot, certificate.worst.other)});
  const bool certified = certificate.certified;
  record_.certificates.push_back(std::move(certificate));
  record_.planner_calls.push_back(call);
  if (!certified) return std::nullopt;
  return record_.planner_calls.size() - 1;
}

EscapeMotion EscapeSearch::execute(std::size_t index, const std::vector<Vec2>& x) {
  PlannerCall& call = record_.planner_calls[index];
  call.executed = true;
  const EscapeRequest& certified = record_.certificates[static_cast<std::size_t>(call.certificate)].request;
  EscapeMotion motion = escape_motion(certified.path, certified.moving, x, call.t, params_.ppc.path_speed_m_s);
  ++record_.escapes;
  say(fmt::format("t = {:.1f} s: escape {} certified for robots {} ({} waypoints, {:.1f} s of path, planning {:.2f} s so far)", call.t,
                  record_.escapes, fmt::join(certified.moving, ","), certified.path.size(), motion.path.duration_s(),
                  record_.planning_time_s));
  return motion;
}

void EscapeSearch::seed_planner_once() {
  if (planner_seeded_) return;
  seed_planner(seed_);
  planner_seeded_ = true;
}

std::optional<EscapeMotion> EscapeSearch::after_deadlock(double t, const std::vector<Vec2>& x) {
  if (static_cast<double>(record_.escapes) >= params_.executive.max_escapes) {
    escapes_exhausted_ = true;
    return std::nullopt;
  }
  seed_planner_once();
  route_fields_.clear();  // the robots stand elsewhere now
  const std::size_t n = x.size();
  std::vector<bool> arrived(n);
  for (std::size_t i = 0; i < n; ++i) arrived[i] = (x[i] - goals_[i]).norm() <= params_.executive.goal_tolerance_m;
  std::set<Tried> tried;
  if (strategy_.clusters_first) {
    if (auto motion = portfolio(t, x, arrived, tried)) return motion;
  }
  EscapeSchedule schedule(x, goals_, arrived, static_cast<std::size_t>(params_.executive.planner_initial_robots),
                          params_.executive.planner_initial_timeout_s, std::max<std::size_t>(8, 2 * n),
                          [&] { return route_blockers(x, arrived); });
  while (const auto next = schedule.next()) {
    const double remaining = params_.executive.planning_budget_s - record_.planning_time_s;
    if (remaining <= 0.0) {
      planning_exhausted_ = true;
      return std::nullopt;
    }
    if (tried.contains({next->robots, next->time_limit_s})) continue;  // the portfolio's, already refused
    auto motion = attempt(t, x, {next->robots, std::min(next->time_limit_s, remaining), strategy_.subsets,
                                 params_.executive.est_range_m, params_.executive.est_min_step_fraction});
    if (motion) return motion;
  }
  return std::nullopt;
}

std::optional<EscapeMotion> EscapeSearch::for_all_robots(double t, const std::vector<Vec2>& x, PlannerAlgorithm algorithm) {
  seed_planner_once();
  std::vector<int> everyone(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) everyone[i] = static_cast<int>(i);
  say(fmt::format("planning one {} path for all {} robots ({:g} s budget)", planner_name(algorithm), x.size(),
                  params_.executive.planning_budget_s));
  // The baseline keeps OMPL's own sampler, tuned as DESIGN §2 measured (range only).
  auto motion = attempt(t, x, {everyone, params_.executive.planning_budget_s, algorithm, params_.executive.centralized_range_m, 1.0});
  if (!motion) {
    // No certified path within the cap: the baseline failed (the field alone is another method).
    // (size: the budget, not the wall time spent: events.jsonl holds no wall clock, so a re-run gives its bytes)
    events_.push_back({t, EventType::kPlanningBudget, everyone, params_.executive.planning_budget_s,
                       fmt::format("no certified {} path for all robots within {} s", planner_name(algorithm),
                                   params_.executive.planning_budget_s)});
    planning_exhausted_ = true;
  }
  return motion;
}

}  // namespace certnav
