#pragma once
// The post-processing of plan_escape's solutions (escape_planner.cpp), without OMPL: how the end of a
// plan is judged, and the prefixes that may replace a solution whose end does not qualify.
//
// Exact or approximate, an escape must bring S closer to its goals (by the field's progress step), or
// the executive would replan the same non-move forever; and it must end where the field can take
// over: clear of every barrier (d_ij ≥ s̲, d_ik ≥ s̲_o with the funnel's slack), so that only the goal
// term acts and the field starts from rest without a stiff transient. Ends inside a barrier's range
// made the field's first steps so stiff that the Lyapunov monitor flagged them (Scene 1, 4 robots,
// seeds 12 and 18: a robot left 1 cm² from a stationary one got v_r ≈ 100 m/s from the barrier's
// gradient). When the solution's end is not such a point, two prefixes qualify (a prefix of a valid
// straight motion is valid; the certifier re-checks whatever is executed): the solution cut back
// along its last segments to its last such point, and the tree path to the tree's vertex nearest the
// goals that is such a point (approximate solutions end at the vertex nearest the goals, often beside
// a parked robot in a corridor, while the tree holds many others). The one nearer the goals is taken.
//
// "Nearer the goals" is the summed route distance (EscapeProblem::route_distance) when the problem
// has one that is finite at the start, else the summed Euclidean distance. An exact plan ends at the
// goals, nearest in either sense: it is judged without building the route distances.

#include "certnav/planner/escape_planner.hpp"

#include <cstddef>
#include <vector>

namespace certnav::detail {

/// \brief A joint path: path[k][m] is robot moving[m] at waypoint k.
using JointPath = std::vector<std::vector<Vec2>>;

/// \brief The goal of each moving robot, or the nearest valid point on rings around it (paper §II-B): where
/// a plan to the goals ends.
std::vector<Vec2> reachable_goals(const EscapeProblem& p);

/// \brief An exact solution's end qualifies: the summed Euclidean goal distance falls by the progress
/// step and the end is clear of every barrier (no route distances needed).
bool exact_end_accepted(const EscapeProblem& p, const std::vector<Vec2>& end, const std::vector<Vec2>& start);

/// \brief No barrier acts on the moving robots at q (d_ij ≥ s̲, d_ik ≥ s̲_o within τ of it): the field
/// takes over there without a stiff transient (the second half of exact_end_accepted).
bool clear_of_barriers(const EscapeProblem& p, const std::vector<Vec2>& q);

/// \brief The judge of every other end: progress by `metric` (route or Euclidean, chosen once at the
/// start) of at least the progress step, and clear of every barrier.
class EscapeProgress {
 public:
  /// Evaluates the route distances at `start` (when the problem has them) to choose the metric.
  EscapeProgress(const EscapeProblem& p, const std::vector<Vec2>& start);

  /// \brief The summed distance of the robots of S at q from their goals.
  [[nodiscard]] double metric(const std::vector<Vec2>& q) const;
  /// \brief The metric an end must stay below: the start's less the progress step.
  [[nodiscard]] double needed() const { return needed_; }
  /// \brief q brings S closer to its goals and is clear of every barrier.
  [[nodiscard]] bool acceptable(const std::vector<Vec2>& q) const;

 private:
  [[nodiscard]] double route_sum(const std::vector<Vec2>& q) const;

  const EscapeProblem& p_;
  bool by_route_ = false;
  double needed_ = 0.0;
};

/// \brief The solution `path` (of `m` robots) cut back along its last segments to its last acceptable
/// point (empty when there is none).
JointPath cut_back_to_acceptable(const JointPath& path, std::size_t m, const EscapeProgress& progress);

/// \brief Replaces `plan.path` (a solution whose end did not qualify) by the better of the two
/// prefixes, the one ending nearer the goals, and says so in its status; when neither qualifies, clears
/// the path and gives the reason. Returns whether a path was adopted. The plan is no longer exact.
bool adopt_best_prefix(EscapePlan& plan, JointPath cut_back, JointPath from_tree, const EscapeProgress& progress);

}  // namespace certnav::detail
