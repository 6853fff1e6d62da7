// OMPL is included only in planner/ (DESIGN §3).
#include "certnav/planner/escape_planner.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/ValidStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

namespace certnav {
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

constexpr double kSlack = 1e-9;  // the planner's own checks keep a nanometre in hand; the certifier is exact

std::vector<Vec2> unpack(const ob::State* s, std::size_t m) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  std::vector<Vec2> q(m);
  for (std::size_t k = 0; k < m; ++k) q[k] = {v->values[2 * k], v->values[2 * k + 1]};
  return q;
}

// The inverse of unpack: the joint state of the positions q in R^{2|q|}.
void pack(const std::vector<Vec2>& q, ob::State* s) {
  auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  for (std::size_t k = 0; k < q.size(); ++k) {
    v->values[2 * k] = q[k].x();
    v->values[2 * k + 1] = q[k].y();
  }
}

// min over s ∈ [0, 1] of ‖d0 + s(d1 − d0)‖ (two robots moving on the shared parameter).
double closest_approach(const Vec2& d0, const Vec2& d1) {
  const Vec2 d = d1 - d0;
  const double len2 = d.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp(-d0.dot(d) / len2, 0.0, 1.0) : 0.0;
  return (d0 + s * d).norm();
}

double point_segment(const Vec2& p, const Vec2& a, const Vec2& b) { return closest_approach(a - p, b - p); }

bool stationary(const EscapeProblem& p, std::size_t robot) {
  return std::find(p.moving.begin(), p.moving.end(), static_cast<int>(robot)) == p.moving.end();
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

// EST grows its tree by sampling a valid state near a tree node, within its range (sampleNear). With
// one fixed range the planner is either good at long detours through a building (3 m) or at threading
// the few-centimetre gaps beside parked robots (1 m: Willow Garage's five hand-chosen robots planned
// 10–30× faster), not both. This sampler draws the radius of each near sample log-uniformly between
// `min_fraction` × range and the range, so every scale is tried; its randomness is OMPL's seeded RNG.
class MultiScaleSampler : public ob::ValidStateSampler {
 public:
  MultiScaleSampler(const ob::SpaceInformation* si, double min_fraction)
      : ob::ValidStateSampler(si), sampler_(si->allocStateSampler()), min_fraction_(min_fraction) {
    name_ = "multi-scale uniform";
  }
  bool sample(ob::State* state) override {
    for (unsigned k = 0; k < attempts_; ++k) {
      sampler_->sampleUniform(state);
      if (si_->isValid(state)) return true;
    }
    return false;
  }
  bool sampleNear(ob::State* state, const ob::State* near, double distance) override {
    for (unsigned k = 0; k < attempts_; ++k) {
      sampler_->sampleUniformNear(state, near, distance * std::pow(min_fraction_, rng_.uniform01()));
      if (si_->isValid(state)) return true;
    }
    return false;
  }

 private:
  ob::StateSamplerPtr sampler_;
  ompl::RNG rng_;
  double min_fraction_;
};

class Validity : public ob::StateValidityChecker {
 public:
  Validity(const ob::SpaceInformationPtr& si, const EscapeProblem& p) : ob::StateValidityChecker(si), p_(p) {}
  bool isValid(const ob::State* s) const override { return escape_state_valid(p_, unpack(s, p_.moving.size())); }

 private:
  const EscapeProblem& p_;
};

class Motion : public ob::MotionValidator {
 public:
  Motion(const ob::SpaceInformationPtr& si, const EscapeProblem& p) : ob::MotionValidator(si), p_(p) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const bool ok = escape_motion_valid(p_, unpack(a, p_.moving.size()), unpack(b, p_.moving.size()));
    if (ok) {
      ++valid_;
    } else {
      ++invalid_;
    }
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last) const override {
    // Continuous check of the whole motion; on failure report the start as the last valid state.
    if (checkMotion(a, b)) return true;
    if (last.first != nullptr) si_->copyState(last.first, a);
    last.second = 0.0;
    return false;
  }

 private:
  const EscapeProblem& p_;
};

double goal_distance(const EscapeProblem& p, const std::vector<Vec2>& q) {
  double sum = 0.0;
  for (std::size_t m = 0; m < p.moving.size(); ++m) sum += (q[m] - p.goals[static_cast<std::size_t>(p.moving[m])]).norm();
  return sum;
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

// The planner's tree as a path source: among the vertices reachable from the start along the tree's
// edges (each one a motion the validator accepted), the one nearest the goals by `metric` that
// `acceptable` admits, and the tree path to it (empty when none). At most `max_checks` candidates are tested, in
// order of goal distance, because `acceptable` scans every disc of the field.
template <class Metric, class Acceptable>
std::vector<std::vector<Vec2>> best_tree_path(const ob::PlannerData& data, const EscapeProblem& p, const Metric& metric,
                                              const Acceptable& acceptable, std::size_t max_checks) {
  const std::size_t m = p.moving.size();
  const unsigned count = data.numVertices();
  if (count == 0 || data.numStartVertices() == 0) return {};
  constexpr unsigned kNone = std::numeric_limits<unsigned>::max();
  std::vector<unsigned> parent(count, kNone);
  std::vector<unsigned> order{data.getStartIndex(0)};
  parent[order.front()] = order.front();
  std::vector<unsigned> out;
  for (std::size_t head = 0; head < order.size(); ++head) {
    data.getEdges(order[head], out);
    for (unsigned next : out) {
      if (parent[next] == kNone) {
        parent[next] = order[head];
        order.push_back(next);
      }
    }
  }
  std::vector<std::pair<double, unsigned>> candidates;
  for (unsigned v : order) candidates.emplace_back(metric(unpack(data.getVertex(v).getState(), m)), v);
  std::sort(candidates.begin(), candidates.end());
  for (std::size_t k = 0; k < candidates.size() && k < max_checks; ++k) {
    const unsigned v = candidates[k].second;
    if (!acceptable(unpack(data.getVertex(v).getState(), m))) continue;
    std::vector<std::vector<Vec2>> path;
    for (unsigned u = v;; u = parent[u]) {
      path.push_back(unpack(data.getVertex(u).getState(), m));
      if (parent[u] == u) break;
    }
    std::reverse(path.begin(), path.end());
    return path;
  }
  return {};
}

}  // namespace

bool escape_state_valid(const EscapeProblem& p, const std::vector<Vec2>& q) {
  for (std::size_t m = 0; m < p.moving.size(); ++m) {
    const auto i = static_cast<std::size_t>(p.moving[m]);
    const double r = p.radii[i];
    const double g = r + p.tau_m;
    if (q[m].x() - g < p.workspace.min.x() || q[m].x() + g > p.workspace.max.x() || q[m].y() - g < p.workspace.min.y() ||
        q[m].y() + g > p.workspace.max.y()) {
      return false;
    }
    if (!p.geometry->disc_clear(q[m], r + p.tau_m + kSlack)) return false;
    for (std::size_t j = 0; j < p.positions.size(); ++j) {
      if (j != i && stationary(p, j) && (q[m] - p.positions[j]).norm() < r + p.radii[j] + 2.0 * p.tau_m + kSlack) return false;
    }
    for (std::size_t n = m + 1; n < p.moving.size(); ++n) {
      const double s = r + p.radii[static_cast<std::size_t>(p.moving[n])];
      if ((q[m] - q[n]).norm() < s + 2.0 * p.tau_m + kSlack) return false;
    }
  }
  return true;
}

bool escape_motion_valid(const EscapeProblem& p, const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  // The workspace box is convex: the end discs inside means the whole swept disc is.
  if (!escape_state_valid(p, a) || !escape_state_valid(p, b)) return false;
  for (std::size_t m = 0; m < p.moving.size(); ++m) {
    const auto i = static_cast<std::size_t>(p.moving[m]);
    const double r = p.radii[i];
    // Most long motions cross a wall: reject those with a cheap test before the rigorous one.
    if (p.geometry->quick_crossing(a[m], b[m])) return false;
    if (!p.geometry->swept_clear(a[m], b[m], r + p.tau_m + kSlack)) return false;
    for (std::size_t j = 0; j < p.positions.size(); ++j) {
      if (j != i && stationary(p, j) && point_segment(p.positions[j], a[m], b[m]) < r + p.radii[j] + 2.0 * p.tau_m + kSlack) {
        return false;
      }
    }
    for (std::size_t n = m + 1; n < p.moving.size(); ++n) {
      const double s = r + p.radii[static_cast<std::size_t>(p.moving[n])];
      if (closest_approach(a[m] - a[n], b[m] - b[n]) < s + 2.0 * p.tau_m + kSlack) return false;
    }
  }
  return true;
}

const char* planner_name(PlannerAlgorithm algorithm) { return algorithm == PlannerAlgorithm::kEst ? "est" : "rrt-connect"; }

void seed_planner(std::uint64_t seed) {
  static std::once_flag once;
  std::call_once(once, [seed] {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed % 4294967291ULL + 1));
  });
}

EscapePlan plan_escape(const EscapeProblem& p, const EscapePlannerOptions& options) {
  EscapePlan plan;
  const std::size_t m = p.moving.size();
  std::vector<Vec2> start;
  for (int i : p.moving) start.push_back(p.positions[static_cast<std::size_t>(i)]);
  if (!escape_state_valid(p, start)) {
    plan.status = "the deadlock configuration is not a valid start (clearance below tau)";
    return plan;
  }
  const std::vector<Vec2> goal = reachable_goals(p);

  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(2 * m));
  ob::RealVectorBounds bounds(static_cast<unsigned>(2 * m));
  for (std::size_t k = 0; k < m; ++k) {
    const double g = p.radii[static_cast<std::size_t>(p.moving[k])] + p.tau_m;
    bounds.setLow(static_cast<unsigned>(2 * k), p.workspace.min.x() + g);
    bounds.setHigh(static_cast<unsigned>(2 * k), p.workspace.max.x() - g);
    bounds.setLow(static_cast<unsigned>(2 * k + 1), p.workspace.min.y() + g);
    bounds.setHigh(static_cast<unsigned>(2 * k + 1), p.workspace.max.y() - g);
  }
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<Validity>(si, p));
  si->setMotionValidator(std::make_shared<Motion>(si, p));
  if (options.min_step_fraction < 1.0) {
    const double fraction = options.min_step_fraction;
    si->setValidStateSamplerAllocator(
        [fraction](const ob::SpaceInformation* s) { return std::make_shared<MultiScaleSampler>(s, fraction); });
  }
  si->setup();
  ob::ScopedState<> s(space), g(space);
  pack(start, s.get());
  pack(goal, g.get());
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s, g, 1e-9);
  ob::PlannerPtr planner;
  if (options.algorithm == PlannerAlgorithm::kEst) {
    auto est = std::make_shared<og::EST>(si);
    if (options.range_m > 0.0) est->setRange(options.range_m);
    planner = est;
  } else {
    auto rrt = std::make_shared<og::RRTConnect>(si);
    if (options.range_m > 0.0) rrt->setRange(options.range_m);
    planner = rrt;
  }
  planner->setProblemDefinition(pdef);
  planner->setup();

  const auto budget = static_cast<long>(options.time_limit_s * options.iterations_per_second);
  long iterations = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const double wall_cap = 20.0 * options.time_limit_s;
  const ob::PlannerTerminationCondition stop([&] {
    return ++iterations > budget ||
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > wall_cap;
  });
  const ob::PlannerStatus status = planner->solve(stop);
  plan.status = status.asString();
  const auto finish = [&] {
    plan.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return plan;
  };
  if (status != ob::PlannerStatus::EXACT_SOLUTION && status != ob::PlannerStatus::APPROXIMATE_SOLUTION) return finish();
  auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  // Shortcut the path (EST's trees wander): every change goes through the motion validator, so the
  // path stays valid; the simplifier's randomness comes from OMPL's seeded generator.
  og::PathSimplifier simplifier(si);
  simplifier.simplifyMax(*path);
  for (unsigned k = 0; k < static_cast<unsigned>(path->getStateCount()); ++k) plan.path.push_back(unpack(path->getState(k), m));
  plan.exact = status == ob::PlannerStatus::EXACT_SOLUTION;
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
  if (plan.exact && goal_distance(p, plan.path.back()) < goal_distance(p, start) - p.min_progress_m &&
      field_safe(p, plan.path.back(), true)) {
    plan.found = true;
    return finish();
  }
  const auto route_sum = [&](const std::vector<Vec2>& q) {
    double sum = 0.0;
    for (std::size_t k = 0; k < m; ++k) sum += p.route_distance(k, q[k]);
    return sum;
  };
  const bool by_route = p.route_distance && std::isfinite(route_sum(start));
  const auto metric = [&](const std::vector<Vec2>& q) { return by_route ? route_sum(q) : goal_distance(p, q); };
  const double needed = metric(start) - p.min_progress_m;
  const auto acceptable = [&](const std::vector<Vec2>& q) { return metric(q) < needed && field_safe(p, q, true); };
  if (!plan.exact && acceptable(plan.path.back())) {
    plan.found = true;
    return finish();
  }
  std::vector<std::vector<Vec2>> cut_back;
  for (std::size_t k = plan.path.size() - 1; k >= 1 && cut_back.empty(); --k) {
    // Walk back along segment k−1 → k in 1/32 steps, from its end (excluded: already refused); then
    // bisect between the acceptable step and the refused one after it, so that a long segment does
    // not give up up to 1/32 of its length.
    const auto at = [&](double f) {
      std::vector<Vec2> q(m);
      for (std::size_t r = 0; r < m; ++r) q[r] = plan.path[k - 1][r] + f * (plan.path[k][r] - plan.path[k - 1][r]);
      return q;
    };
    for (int step = 31; step >= 0 && cut_back.empty(); --step) {
      double good = step / 32.0, bad = (step + 1) / 32.0;
      if (!acceptable(at(good))) continue;
      for (int halving = 0; halving < 20; ++halving) {
        const double mid = 0.5 * (good + bad);
        (acceptable(at(mid)) ? good : bad) = mid;
      }
      cut_back.assign(plan.path.begin(), plan.path.begin() + static_cast<std::ptrdiff_t>(k));
      if (good > 0.0) cut_back.push_back(at(good));
    }
  }
  ob::PlannerData data(si);
  planner->getPlannerData(data);
  std::vector<std::vector<Vec2>> from_tree = best_tree_path(data, p, metric, acceptable, 4096);
  if (from_tree.size() >= 2) {
    og::PathGeometric shortcut(si);
    ob::ScopedState<> state(space);
    for (const auto& q : from_tree) {
      pack(q, state.get());
      shortcut.append(state.get());  // appends a copy
    }
    simplifier.simplifyMax(shortcut);  // keeps both ends
    from_tree.clear();
    for (unsigned k = 0; k < static_cast<unsigned>(shortcut.getStateCount()); ++k) from_tree.push_back(unpack(shortcut.getState(k), m));
  }
  const auto end_distance = [&](const std::vector<std::vector<Vec2>>& candidate) {
    return candidate.size() >= 2 ? metric(candidate.back()) : std::numeric_limits<double>::infinity();
  };
  plan.exact = false;
  if (std::isfinite(end_distance(cut_back)) && end_distance(cut_back) <= end_distance(from_tree)) {
    plan.path = std::move(cut_back);
    plan.status += " (cut back to a point clear of every barrier)";
  } else if (std::isfinite(end_distance(from_tree))) {
    plan.path = std::move(from_tree);
    plan.status += " (the tree's vertex nearest the goals clear of every barrier)";
  } else {
    plan.status = metric(plan.path.back()) < needed
                      ? "the plan ends within a barrier's range and no point of the plan or the tree with progress is clear of every barrier"
                      : "the path does not bring the robots closer to their goals, and no point of the tree with progress is clear of every barrier";
    plan.path.clear();
    return finish();
  }
  plan.found = true;
  return finish();
}

}  // namespace certnav
