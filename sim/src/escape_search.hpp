#pragma once
// The paper's Alg. 2 (DESIGN §2 steps 2–3): on a deadlock, robot subsets in the schedule's order
// (EscapeSchedule: NRobMP and MPTimeout growing), one EST call each, every path certified against the
// MinClearance tube with exact arithmetic before it may run; the first certified path is executed.
// Also the centralized baseline (one call for all robots from the starts). Owns the run's planning
// budget, its escape cap, the floor plan's route grids (route_blockers.hpp) and the record of every
// planner call and certificate.

#include "certnav/analysis/run_record.hpp"
#include "certnav/lib/prepared_scene.hpp"
#include "certnav/planner/escape_planner.hpp"
#include "certnav/planner/route_blockers.hpp"
#include "certnav/planner/route_escape.hpp"
#include "certnav/sim/simulation.hpp"
#include "certnav/lib/closed_loop.hpp"

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace certnav {

/// \brief How the hybrid plans at a deadlock: Alg. 2's subsets with `subsets` (EST: the paper's), after
/// the portfolio's attempts when `clusters_first` (EscapeSearch::portfolio).
struct EscapeStrategy {
  PlannerAlgorithm subsets = PlannerAlgorithm::kEst;
  bool clusters_first = false;
};

class EscapeSearch {
 public:
  using Progress = std::function<void(const std::string&)>;
  /// \param routes judge approximate escapes by route distance and move blockers first (the hybrid
  /// method; the centralized baseline keeps the Euclidean judgement).
  /// \throws InputError when executive.route_cell_m would need an unreasonably large grid.
  /// \param strategy the planner of Alg. 2's subsets, and whether the deadlock's clusters are tried first.
  EscapeSearch(const PreparedScene& prepared, Funnel funnel, bool routes, std::uint64_t seed, std::vector<MonitorEvent>& events,
               Progress say, EscapeStrategy strategy = {});

  /// \brief Alg. 2 at a deadlock at time t with the robots at x: the escape to run, or none.
  std::optional<EscapeMotion> after_deadlock(double t, const std::vector<Vec2>& x);
  /// \brief The centralized baseline: one planner call for every robot, the planning budget its cap.
  std::optional<EscapeMotion> for_all_robots(double t, const std::vector<Vec2>& x, PlannerAlgorithm algorithm);

  [[nodiscard]] bool planning_exhausted() const { return planning_exhausted_; }
  [[nodiscard]] bool escapes_exhausted() const { return escapes_exhausted_; }
  [[nodiscard]] const ExecutiveRecord& record() const { return record_; }
  ExecutiveRecord take_record() { return std::move(record_); }

 private:
  struct Call {
    std::vector<int> subset;
    double time_limit_s;
    PlannerAlgorithm algorithm;
    double range_m;
    double min_step_fraction;
    bool exact_only = false;
  };
  /// One planner call (Alg. 2 line 8) and its certificate; the escape when it is certified.
  std::optional<EscapeMotion> attempt(double t, const std::vector<Vec2>& x, const Call& call);
  /// Robot `robot` alone along its route (route_escape.hpp), certified like every plan; `tight`: a route
  /// passing the other robots with no more room than the planner's clearance (RouteObstacles::spare_m = 0).
  std::optional<EscapeMotion> route_attempt(double t, const std::vector<Vec2>& x, int robot, bool tight = false);
  /// The plan of route_attempt, its planning time the route's search included.
  EscapePlan route_plan(const std::vector<Vec2>& x, int robot, bool tight);
  /// `in_the_way`, the robots on `passer`'s route, step aside in turn; `passer` follows its route; they
  /// come back, the last first (plan_make_way), certified like every plan. `side_step`: they squeeze off the
  /// route by less than the clearance and the passer is routed round them (a lane with no place aside).
  std::optional<EscapeMotion> make_way_attempt(double t, const std::vector<Vec2>& x, int passer, std::vector<int> in_the_way,
                                               bool side_step = false);
  /// The routes of one make-way order: the passer's (round the robots in the way for a side-step) and each
  /// robot's way aside, `side_fraction` of the pair clearance off the passer's route (0: all of it).
  MakeWayRoutes make_way_routes(const std::vector<Vec2>& x, int passer, const std::vector<Vec2>& passer_route,
                                const std::vector<int>& order, double side_fraction);
  /// What a plan must pass besides its certificate: nothing more (the paper's calls), the simulated time
  /// the run has left (route plans), or that and the detour rule (the clusters' RRT-Connect plans).
  enum class PlanChecks { kNone, kTimeLeft, kDetours };
  /// Why a plan may not run, besides `PlanChecks`; nothing when it may.
  using Refusal = std::function<std::optional<std::string>(const EscapePlan&)>;
  /// A plan's record (`call`: when, who, the budget and the planner's recorded name; `shown` in the
  /// progress lines), its checks (and `also`), its certificate; the index of its call in the record when
  /// it is certified (not yet executed).
  std::optional<std::size_t> certify(const std::vector<Vec2>& x, PlannerCall call, const std::string& shown, const EscapePlan& plan,
                                     PlanChecks checks, const Refusal& also = {});
  /// The escape of the certified call `call`: marked executed, counted, timed from where the robots stand.
  EscapeMotion execute(std::size_t call, const std::vector<Vec2>& x);
  /// certify, then execute when certified.
  std::optional<EscapeMotion> adopt(const std::vector<Vec2>& x, PlannerCall call, const std::string& shown, const EscapePlan& plan,
                                    PlanChecks checks);
  /// Concurrent escapes (concurrent_escape.hpp): the route plans of the robots of `candidates`, in order,
  /// that keep apart from the certified escape `first` and from each other on their joint timing, and whose
  /// joint end the field can take over from, joined with it into one joint path and certified as a whole; the call to execute (the joint one, or `first` when none joins or
  /// the joint path is not certified).
  std::size_t join_concurrent(double t, const std::vector<Vec2>& x, std::size_t first, const std::vector<int>& candidates);
  [[nodiscard]] EscapeProblem problem_for(const std::vector<Vec2>& x, const std::vector<int>& subset) const;
  [[nodiscard]] EscapeRequest certification_request(const std::vector<Vec2>& x, const std::vector<int>& subset,
                                                    const EscapePlan& plan) const;
  const RouteGrid& route_grid(std::size_t robot);
  [[nodiscard]] RouteObstacles route_obstacles(const std::vector<Vec2>& x, std::size_t robot, const std::vector<int>& moving,
                                               std::vector<int>* robot_of = nullptr) const;
  std::vector<int> route_blockers(const std::vector<Vec2>& x, const std::vector<bool>& arrived);
  [[nodiscard]] std::vector<int> unarrived_nearest_first(const std::vector<Vec2>& x, const std::vector<bool>& arrived) const;
  std::vector<int> robots_on_route(const std::vector<Vec2>& x, std::size_t robot);
  /// A subset and the budget it was given at this deadlock.
  using Tried = std::pair<std::vector<int>, double>;
  /// The portfolio's attempts before Alg. 2: a robot whose route passes no other robot along its route;
  /// when every stuck robot's route passes another, each robot alone at a glance (EST), then the clusters
  /// of robots in each other's way (RRT-Connect); each subset tried is added to `tried`.
  std::optional<EscapeMotion> portfolio(double t, const std::vector<Vec2>& x, const std::vector<bool>& arrived, std::set<Tried>& tried);
  /// Why a plan of `duration_s` (its timed path) started at t cannot end within the simulated time the run
  /// has left; nothing when it can.
  [[nodiscard]] std::optional<std::string> out_of_time(double t, double duration_s) const;
  /// Why a cluster's plan wanders too far, or takes longer than the run has left, to be worth running;
  /// nothing when it is acceptable.
  [[nodiscard]] std::optional<std::string> wandering(double t, const std::vector<Vec2>& x, const std::vector<int>& subset,
                                                     const EscapePlan& plan) const;
  void say(const std::string& line) const {
    if (say_) say_(line);
  }
  // OMPL's seed sequence starts from the run's seed before the run's first planner (seed_planner).
  void seed_planner_once();

  const PreparedScene& prepared_;
  const Parameters& params_;
  Funnel funnel_;
  bool routes_;
  std::uint64_t seed_;
  std::vector<double> radii_;
  std::vector<Vec2> goals_;
  std::vector<MonitorEvent>& events_;
  Progress say_;
  EscapeStrategy strategy_;
  ExecutiveRecord record_;
  bool planning_exhausted_ = false;  // the run's planning budget (executive.planning_budget_s) is spent
  bool escapes_exhausted_ = false;   // the run executed executive.max_escapes escapes
  bool planner_seeded_ = false;
  std::map<double, RouteGrid> route_grids_;  // by the robots' reach r + τ
  // The route distances of the current deadlock, by subset (one per moving robot, built when the
  // planner first asks): the schedule offers a subset again with a doubled time, around the same
  // stationary robots.
  std::map<std::vector<int>, std::vector<std::optional<RouteDistance>>> route_fields_;
};

}  // namespace certnav
