#pragma once
// Escape planning for a robot subset S (paper §II-B, Alg. 2 line 8; DESIGN §1.4, §2): OMPL's EST in
// R^{2|S|}; the robots outside S hold station. A state is valid when every robot of S has exact
// clearance ≥ τ to the obstacles, ≥ 2τ (plus radii) to every stationary robot and to each other, and
// its disc grown by τ lies in the workspace. The motion validator checks each straight motion
// continuously (swept discs against the exact obstacles; closed-form pair distances over the shared
// parameter), not by sampling at a resolution. Goals too close to obstacles or robots are moved to the
// nearest valid point (the field finishes the way, as in the paper); approximate solutions are accepted
// when they end closer to the goals. The end of every plan must also be a valid start for the field:
// every margin d_ij, d_ik positive with the funnel's slack τ. OMPL stays inside planner/src.
//
// Determinism: EST stops at the first solution or after an iteration budget derived from the time
// limit (`iterations_per_second`), so the same seed gives the same plan on any machine; the wall
// clock is only a safety cap, far above the budget.

#include "certnav/lib/name_table.hpp"
#include "certnav/lib/obstacle_geometry.hpp"
#include "certnav/lib/parameters.hpp"
#include "certnav/lib/types.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace certnav {

struct EscapeProblem {
  const ObstacleGeometry* geometry = nullptr;
  const std::vector<Disc>* field_discs = nullptr;  ///< the cover the field policy uses (for the end state)
  FieldParameters field;
  std::vector<int> moving;      ///< S
  std::vector<Vec2> positions;  ///< every robot now (those outside S hold station here)
  std::vector<Vec2> goals;      ///< every robot's goal
  std::vector<double> radii;
  double tau_m = 0.0;
  Box workspace;
  double min_progress_m = 0.05;  ///< a plan must cut the summed goal distance of S by this much
  /// Optional: robot moving[m]'s distance to its goal along the way it has to go (route_blockers.hpp),
  /// infinite where unknown. When set, approximate plans are judged by it ("closer to the goals" along
  /// the route, not as the crow flies); exact plans end at the goals either way.
  std::function<double(std::size_t m, const Vec2& p)> route_distance;
};

/// \brief The sampling-based planner: EST (the paper's) or RRT-Connect (a second centralized baseline).
enum class PlannerAlgorithm { kEst, kRrtConnect };

/// \brief The planner registry by name, like OMPL's: every PlannerAlgorithm with the name the command line
/// and summary.json give it ("est", "rrt-connect"), in one table. (Which OMPL planner each constructs is
/// make_planner's switch in src/escape_planner.cpp, which the compiler keeps complete.)
std::span<const Named<PlannerAlgorithm>> planner_names();

/// \brief The planner's name in planner_names().
const char* planner_name(PlannerAlgorithm algorithm);

/// \brief The planner named `name` in planner_names(), if any.
std::optional<PlannerAlgorithm> planner_from_name(std::string_view name);

struct EscapePlannerOptions {
  PlannerAlgorithm algorithm = PlannerAlgorithm::kEst;
  double time_limit_s = 2.0;  ///< MPTimeout
  double iterations_per_second =
      1e5;               ///< the deterministic budget: time_limit_s × this (executive.est_iterations_per_s)
  double range_m = 0.0;  ///< the planner's range; 0 = OMPL's default (0.2 × the space's extent)
  /// EST's near samples fall within a radius drawn log-uniformly in [this × range, range] (1 = OMPL's
  /// uniform sampler within the range; RRT-Connect does not sample near states).
  double min_step_fraction = 1.0;
  /// Only a solution that reaches the goals counts (the escape portfolio's quick calls: a short search's
  /// approximate plan makes little progress, and a deadlock follows it at once).
  bool exact_only = false;
};

struct EscapePlan {
  bool found = false;
  bool exact = false;
  std::vector<std::vector<Vec2>> path;  ///< path[k][m]: robot moving[m] at waypoint k
  double planning_time_s = 0.0;         ///< wall time of the planner call
  std::string status;                   ///< OMPL's status, or why the plan was refused
};

/// \brief OMPL's version, "MAJOR.MINOR.PATCH" (for the run's list of library versions).
std::string ompl_version();

/// \brief Starts OMPL's process-wide seed sequence from `seed`: every OMPL RNG created afterwards (by
/// the planners and samplers) gets the seed it gets in a fresh process seeded so. A run calls it once,
/// before its first planner, so it plans the same whether it is the process's first run or follows
/// others (the Python module, a search over runs). Runs in parallel threads of one process would share
/// the sequence: run them in processes (as `certnav bench` does).
void seed_planner(std::uint64_t seed);

EscapePlan plan_escape(const EscapeProblem& problem, const EscapePlannerOptions& options);

/// \brief The validity rule of the planner for one joint state (exposed for tests).
bool escape_state_valid(const EscapeProblem& problem, const std::vector<Vec2>& q);

/// \brief The motion rule of the planner for one straight joint motion (exposed for tests).
bool escape_motion_valid(const EscapeProblem& problem, const std::vector<Vec2>& a, const std::vector<Vec2>& b);

}  // namespace certnav
