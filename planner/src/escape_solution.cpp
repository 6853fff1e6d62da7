// Post-processing of the escape planner's solutions (see escape_solution.hpp). No OMPL here.
#include "escape_solution.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

namespace certnav::detail {
namespace {

double goal_distance(const EscapeProblem& p, const std::vector<Vec2>& q) {
  double sum = 0.0;
  for (std::size_t m = 0; m < p.moving.size(); ++m)
    sum += (q[m] - p.goals[static_cast<std::size_t>(p.moving[m])]).norm();
  return sum;
}

// d_ij > 0 and d_ik > 0 for every point within τ of q (the field can take over after the funnel).
// With `clear_of_barriers`, d_ij ≥ s̲ and d_ik ≥ s̲_o instead: no barrier acts on the robots of S there, so
// v_r = −k γ and the field takes over without a stiff transient.
bool field_safe(const EscapeProblem& p, const std::vector<Vec2>& q, bool clear_of_barriers = false) {
  const double lower_o = clear_of_barriers ? p.field.sensing_obstacle_m2 : 0.0;
  const double lower = clear_of_barriers ? p.field.sensing_m2 : 0.0;
  for (std::size_t m = 0; m < p.moving.size(); ++m) {
    const auto i = static_cast<std::size_t>(p.moving[m]);
    const double r = p.radii[i];
    if (p.field_discs != nullptr) {
      for (const Disc& d : *p.field_discs) {
        const double s = r + d.radius_m;
        if ((q[m] - d.center).norm() - p.tau_m <= std::sqrt(s * s + p.field.sigma_o_m2 + lower_o)) return false;
      }
    }
    for (std::size_t j = 0; j < p.positions.size(); ++j) {
      if (j == i) continue;
      const auto it = std::find(p.moving.begin(), p.moving.end(), static_cast<int>(j));
      const Vec2 other = it == p.moving.end() ? p.positions[j] : q[static_cast<std::size_t>(it - p.moving.begin())];
      const double s = r + p.radii[j];
      if ((q[m] - other).norm() - 2.0 * p.tau_m <= std::sqrt(s * s + p.field.sigma_m2 + lower)) return false;
    }
  }
  return true;
}

// The last acceptable point of segment k−1 → k of `path`, and the path up to it (empty when the
// segment has none). Walks back in 1/32 steps from the segment's end (excluded: already refused), then
// bisects between the acceptable step and the refused one after it, so that a long segment does not
// give up up to 1/32 of its length.
JointPath cut_back_on_segment(const JointPath& path, std::size_t k, std::size_t m, const EscapeProgress& progress) {
  const auto at = [&](double f) {
    std::vector<Vec2> q(m);
    for (std::size_t r = 0; r < m; ++r) q[r] = path[k - 1][r] + f * (path[k][r] - path[k - 1][r]);
    return q;
  };
  JointPath cut_back;
  for (int step = 31; step >= 0 && cut_back.empty(); --step) {
    double good = step / 32.0, bad = (step + 1) / 32.0;
    if (!progress.acceptable(at(good))) continue;
    for (int halving = 0; halving < 20; ++halving) {
      const double mid = 0.5 * (good + bad);
      (progress.acceptable(at(mid)) ? good : bad) = mid;
    }
    cut_back.assign(path.begin(), path.begin() + static_cast<std::ptrdiff_t>(k));
    if (good > 0.0) cut_back.push_back(at(good));
  }
  return cut_back;
}

}  // namespace

bool exact_end_accepted(const EscapeProblem& p, const std::vector<Vec2>& end, const std::vector<Vec2>& start) {
  return goal_distance(p, end) < goal_distance(p, start) - p.min_progress_m && field_safe(p, end, true);
}

bool clear_of_barriers(const EscapeProblem& p, const std::vector<Vec2>& q) { return field_safe(p, q, true); }

EscapeProgress::EscapeProgress(const EscapeProblem& p, const std::vector<Vec2>& start) : p_(p) {
  // The route metric only when the route distances know the way from the start.
  by_route_ = p_.route_distance && std::isfinite(route_sum(start));
  needed_ = metric(start) - p_.min_progress_m;
}

double EscapeProgress::route_sum(const std::vector<Vec2>& q) const {
  double sum = 0.0;
  for (std::size_t k = 0; k < p_.moving.size(); ++k) sum += p_.route_distance(k, q[k]);
  return sum;
}

double EscapeProgress::metric(const std::vector<Vec2>& q) const {
  return by_route_ ? route_sum(q) : goal_distance(p_, q);
}

bool EscapeProgress::acceptable(const std::vector<Vec2>& q) const {
  return metric(q) < needed_ && field_safe(p_, q, true);
}

JointPath cut_back_to_acceptable(const JointPath& path, std::size_t m, const EscapeProgress& progress) {
  // The last segment first: the latest acceptable point is the one nearest the solution's end.
  JointPath cut_back;
  for (std::size_t k = path.size() - 1; k >= 1 && cut_back.empty(); --k) {
    cut_back = cut_back_on_segment(path, k, m, progress);
  }
  return cut_back;
}

bool adopt_best_prefix(EscapePlan& plan, JointPath cut_back, JointPath from_tree, const EscapeProgress& progress) {
  // A candidate's end distance, infinite when it is no path (fewer than two waypoints).
  const auto end_distance = [&](const JointPath& candidate) {
    return candidate.size() >= 2 ? progress.metric(candidate.back()) : std::numeric_limits<double>::infinity();
  };
  plan.exact = false;
  if (std::isfinite(end_distance(cut_back)) && end_distance(cut_back) <= end_distance(from_tree)) {
    plan.path = std::move(cut_back);
    plan.status += " (cut back to a point clear of every barrier)";
    return true;
  }
  if (std::isfinite(end_distance(from_tree))) {
    plan.path = std::move(from_tree);
    plan.status += " (the tree's vertex nearest the goals clear of every barrier)";
    return true;
  }
  plan.status = progress.metric(plan.path.back()) < progress.needed()
                    ? "the plan ends within a barrier's range and no point of the plan or the tree with progress is "
                      "clear of every barrier"
                    : "the path does not bring the robots closer to their goals, and no point of the tree with "
                      "progress is clear of every barrier";
  plan.path.clear();
  return false;
}

// The goal of each moving robot, or the nearest valid point on rings around it (paper §II-B).
std::vector<Vec2> reachable_goals(const EscapeProblem& p) {
  std::vector<Vec2> q;
  for (int i : p.moving) q.push_back(p.goals[static_cast<std::size_t>(i)]);
  if (escape_state_valid(p, q)) return q;
  for (std::size_t m = 0; m < q.size(); ++m) {
    const Vec2 g = p.goals[static_cast<std::size_t>(p.moving[m])];
    EscapeProblem single = p;
    single.moving = {p.moving[m]};
    if (escape_state_valid(single, {g})) continue;
    bool moved = false;
    for (double ring = p.tau_m; ring <= 1.0 && !moved; ring += std::max(p.tau_m, 0.02)) {
      for (int a = 0; a < 32 && !moved; ++a) {
        const Vec2 c = g + ring * Vec2(std::cos(a * M_PI / 16.0), std::sin(a * M_PI / 16.0));
        if (escape_state_valid(single, {c})) {
          q[m] = c;
          moved = true;
        }
      }
    }
  }
  return q;
}

}  // namespace certnav::detail
