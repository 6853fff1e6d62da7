#pragma once
// The seam of the escape search (DESIGN §2 steps 2–3): at a deadlock, every escape attempt — each step of
// the portfolio, and the paper's Alg. 2 — has one signature (escape_attempts.hpp): it sees the DeadlockView
// (time, state, who is stuck, the routes) and the EscapeContext (the scene, the route grids, the planning
// budget left, the certifier), and returns an AttemptResult: a certified plan to execute or none, with
// every planner call it made. Like OMPL's solve(PlannerTerminationCondition) → PlannerStatus, the
// attempt reports how it ended (AttemptStatus) and the search's one loop decides what follows.

#include "certnav/analysis/run_record.hpp"
#include "certnav/lib/closed_loop.hpp"
#include "certnav/lib/name_table.hpp"
#include "certnav/lib/prepared_scene.hpp"
#include "certnav/planner/escape_planner.hpp"
#include "certnav/planner/route_blockers.hpp"
#include "certnav/sim/simulation.hpp"

#include "planning_budget.hpp"

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace certnav {

/// \brief How the hybrid plans at a deadlock: Alg. 2's subsets with `subsets` (EST: the paper's), after
/// the portfolio's attempts when `clusters_first` (escape_portfolio.cpp).
struct EscapeStrategy {
  PlannerAlgorithm subsets = PlannerAlgorithm::kEst;
  bool clusters_first = false;
};

/// \brief The portfolio's own planners, which straighten grid routes (route_escape.hpp) and join them
/// (concurrent_escape.hpp) where the sampling planners of planner_names() search: the names their calls
/// record (PlannerCall::planner).
enum class RoutePlanner { kRoute, kMakeWay, kConcurrent };
inline constexpr Named<RoutePlanner> kRoutePlannerNames[] = {
    {RoutePlanner::kRoute, "route"},
    {RoutePlanner::kMakeWay, "make-way"},
    {RoutePlanner::kConcurrent, "concurrent"},
};
[[nodiscard]] constexpr std::string_view route_planner_name(RoutePlanner planner) {
  return name_in<RoutePlanner>(kRoutePlannerNames, planner);
}

/// \brief A deadlock as every attempt sees it, with what the attempts learn about it on the way.
struct DeadlockView {
  /// A subset and the budget it was given at this deadlock.
  using Tried = std::pair<std::vector<int>, double>;
  double t = 0.0;
  const std::vector<Vec2>& x;
  std::vector<bool> arrived = {};
  std::vector<int> unarrived = {};  ///< nearest their goals first (the order in which the attempts go through them)
  std::map<std::size_t, std::vector<int>> passes = {};  ///< robot → the robots on its cheapest route, once asked
  std::optional<std::vector<std::vector<int>>> clusters = {};  ///< the robots in each other's way, once found
  std::set<Tried> tried = {};  ///< every subset a portfolio call planned for, with its budget: Alg. 2 skips them
  // The route distances by subset (one per moving robot, built when the planner first asks): the schedule
  // offers a subset again with a doubled time, around the same stationary robots.
  std::map<std::vector<int>, std::vector<std::optional<RouteDistance>>> route_fields = {};
};

/// \brief How an attempt ended.
enum class AttemptStatus {
  kEscape,       ///< AttemptResult::escape is a certified plan to execute
  kNone,         ///< no certified plan: the next attempt
  kToSubsets,    ///< no certified plan, and the rest of the portfolio is not for this deadlock: Alg. 2 next
  kBudgetSpent,  ///< the run's planning budget is spent: the search gives up (the run ends as a timeout)
};

/// \brief What one attempt did: every planner call it made, in order, each with its certificate when one
/// was issued; the call to execute when it found one.
struct AttemptResult {
  AttemptStatus status = AttemptStatus::kNone;
  std::vector<PlannerCall> calls;             ///< PlannerCall::certificate indexes `certificates`
  std::vector<TubeCertificate> certificates;  ///< every certification, in order
  std::optional<std::size_t> escape;          ///< index into `calls`: the certified plan to execute
};

/// \brief One call of a sampling planner (Alg. 2 line 8).
struct SamplingCall {
  std::vector<int> subset = {};
  double time_limit_s = 0.0;
  PlannerAlgorithm algorithm = PlannerAlgorithm::kEst;
  double range_m = 0.0;
  double min_step_fraction = 1.0;
  bool exact_only = false;
};

/// \brief What every attempt may use: the scene and its parameters, the route grids, the planning budget,
/// the sampling planners and the certifier; the progress lines.
class EscapeContext {
 public:
  using Progress = std::function<void(const std::string&)>;
  /// Why a plan may not run; nothing when it may.
  using Refusal = std::function<std::optional<std::string>(const EscapePlan&)>;
  /// What a plan must pass besides its certificate and `also`: nothing more (the sampling calls), or the
  /// simulated time the run has left (route plans).
  enum class PlanChecks { kNone, kTimeLeft };

  /// \param routes route grids (the hybrid method): approximate escapes judged by route distance, blockers
  /// moved first. \throws InputError when executive.route_cell_m would need an unreasonably large grid.
  EscapeContext(const PreparedScene& prepared, Funnel funnel, bool routes, std::vector<MonitorEvent>& events,
                Progress say, EscapeStrategy strategy);

  [[nodiscard]] const Parameters& params() const { return params_; }
  [[nodiscard]] const PreparedScene& prepared() const { return prepared_; }
  [[nodiscard]] const Funnel& funnel() const { return funnel_; }
  [[nodiscard]] bool routes() const { return routes_; }
  [[nodiscard]] const EscapeStrategy& strategy() const { return strategy_; }
  [[nodiscard]] const std::vector<double>& radii() const { return radii_; }
  [[nodiscard]] const std::vector<Vec2>& goals() const { return goals_; }
  PlanningBudget& budget() { return budget_; }
  [[nodiscard]] const PlanningBudget& budget() const { return budget_; }
  void say(const std::string& line) const {
    if (say_) say_(line);
  }

  /// \brief The deadlock at time t with the robots at x: who has arrived, the unarrived nearest first.
  [[nodiscard]] DeadlockView deadlock_at(double t, const std::vector<Vec2>& x) const;

  const RouteGrid& route_grid(std::size_t robot);
  /// \brief The robots a route of `robot` must not pass: every robot outside `moving` (which holds
  /// `robot`), with the clearance the planner requires; `robot_of` maps their indices back to robots.
  [[nodiscard]] RouteObstacles route_obstacles(const std::vector<Vec2>& x, std::size_t robot,
                                               const std::vector<int>& moving,
                                               std::vector<int>* robot_of = nullptr) const;
  /// \brief The robots on robot i's cheapest route, in order along it; asked once per deadlock, its time charged.
  const std::vector<int>& route_passes(DeadlockView& deadlock, std::size_t i);
  /// \brief The arrived robots in the way of the unarrived ones nearest their goals (the subset order's
  /// blockers, once single robots have failed); its time charged.
  std::vector<int> route_blockers(const DeadlockView& deadlock);
  /// \brief Robot `robot` alone along its route straightened (route_escape.hpp), its planning time the
  /// route's search included; `tight`: passing the other robots with no more room than the planner's
  /// clearance (RouteObstacles::spare_m = 0).
  EscapePlan route_plan(const std::vector<Vec2>& x, int robot, bool tight);
  [[nodiscard]] EscapeProblem problem_for(const std::vector<Vec2>& x, const std::vector<int>& subset) const;

  /// \brief One sampling planner call and its certificate, recorded in `result`; the index of the call
  /// there when it is certified. `also` refuses plans besides the certificate.
  std::optional<std::size_t> sample(DeadlockView& deadlock, const SamplingCall& call, AttemptResult& result,
                                    const Refusal& also = {});
  /// \brief A plan's record (`call`: when, who, the budget and the planner's recorded name; `shown` in the
  /// progress lines), its checks (and `also`), its certificate, recorded in `result`; its planning time
  /// charged; the index of its call there when it is certified (not yet executed).
  std::optional<std::size_t> certify(const std::vector<Vec2>& x, PlannerCall call, const std::string& shown,
                                     const EscapePlan& plan, PlanChecks checks, AttemptResult& result,
                                     const Refusal& also = {});
  /// \brief certify's record and checks without a certificate of its own: a part of a joint escape planned with
  /// the robots it joins where they end (x is still where everyone stands), which only the joint path's
  /// certificate can vouch for. The index of its call there when every check passes.
  std::optional<std::size_t> record_for_joint(const std::vector<Vec2>& x, PlannerCall call, const std::string& shown,
                                              const EscapePlan& plan, PlanChecks checks, AttemptResult& result,
                                              const Refusal& also = {});
  /// \brief certify, and on a certified plan `result` ends with it as the escape.
  AttemptResult& adopt(const std::vector<Vec2>& x, PlannerCall call, const std::string& shown, const EscapePlan& plan,
                       PlanChecks checks, AttemptResult& result);
  /// \brief Why a plan of `duration_s` (its timed path) started at t cannot end within the simulated time
  /// the run has left; nothing when it can.
  [[nodiscard]] std::optional<std::string> out_of_time(double t, double duration_s) const;

 private:
  bool passes_checks(const std::vector<Vec2>& x, PlannerCall& call, const std::string& shown, const EscapePlan& plan,
                     PlanChecks checks, AttemptResult& result, const Refusal& also);
  [[nodiscard]] EscapeRequest certification_request(const std::vector<Vec2>& x, const std::vector<int>& subset,
                                                    const EscapePlan& plan) const;
  [[nodiscard]] std::vector<int> unarrived_nearest_first(const std::vector<Vec2>& x,
                                                         const std::vector<bool>& arrived) const;
  std::vector<int> robots_on_route(const std::vector<Vec2>& x, std::size_t robot);

  const PreparedScene& prepared_;
  const Parameters& params_;
  Funnel funnel_;
  bool routes_;
  std::vector<double> radii_;
  std::vector<Vec2> goals_;
  std::vector<MonitorEvent>& events_;
  Progress say_;
  EscapeStrategy strategy_;
  PlanningBudget budget_;
  std::map<double, RouteGrid> route_grids_;  // by the robots' reach r + τ
};

}  // namespace certnav
