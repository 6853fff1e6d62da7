// OMPL is included only in planner/ (DESIGN §3).
#include "certnav/planner/escape_planner.hpp"

#include "escape_solution.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/ValidStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/config.h>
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

// The joint configuration space R^{2|S|}, each robot's coordinates bounded so that its disc grown by τ
// stays in the workspace (the planner then never samples a state the validity rule must refuse for it).
std::shared_ptr<ob::RealVectorStateSpace> joint_space(const EscapeProblem& p) {
  const std::size_t m = p.moving.size();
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
  return space;
}

// The space information with the planner's own rules: the exact validity test, the continuous motion
// check and, when asked, the multi-scale near sampler (set up, so that OMPL's objects exist in a fixed order).
ob::SpaceInformationPtr space_information(const ob::StateSpacePtr& space, const EscapeProblem& p,
                                          const EscapePlannerOptions& options) {
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<Validity>(si, p));
  si->setMotionValidator(std::make_shared<Motion>(si, p));
  if (options.min_step_fraction < 1.0) {
    const double fraction = options.min_step_fraction;
    si->setValidStateSamplerAllocator(
        [fraction](const ob::SpaceInformation* s) { return std::make_shared<MultiScaleSampler>(s, fraction); });
  }
  si->setup();
  return si;
}

// EST (the paper's) or RRT-Connect, with the configured range (0 keeps OMPL's default), set up on pdef.
ob::PlannerPtr make_planner(const ob::SpaceInformationPtr& si, const ob::ProblemDefinitionPtr& pdef,
                            const EscapePlannerOptions& options) {
  ob::PlannerPtr planner;
  switch (options.algorithm) {  // (no default: -Wswitch names a new PlannerAlgorithm left without its OMPL planner)
    case PlannerAlgorithm::kEst: {
      auto est = std::make_shared<og::EST>(si);
      if (options.range_m > 0.0) est->setRange(options.range_m);
      planner = est;
      break;
    }
    case PlannerAlgorithm::kRrtConnect: {
      auto rrt = std::make_shared<og::RRTConnect>(si);
      if (options.range_m > 0.0) rrt->setRange(options.range_m);
      planner = rrt;
      break;
    }
  }
  planner->setProblemDefinition(pdef);
  planner->setup();
  return planner;
}

// Solves until a solution or the iteration budget derived from the time limit (deterministic: the same
// seed gives the same plan on any machine); the wall clock since t0 is only a far-off safety cap. Far
// enough that a loaded machine does not reach it: the study's Stata 15-robot centralized run needs its
// whole 2e5-iteration budget, 30 s idle for a 2 s MPTimeout, and a 20x cap (40 s) cut it short under a
// sweep plus a build, so its record depended on the load.
ob::PlannerStatus solve_within_budget(ob::Planner& planner, const EscapePlannerOptions& options,
                                      std::chrono::steady_clock::time_point t0) {
  const auto budget = static_cast<long>(options.time_limit_s * options.iterations_per_second);
  long iterations = 0;
  const double wall_cap = 100.0 * options.time_limit_s;
  const ob::PlannerTerminationCondition stop([&] {
    return ++iterations > budget ||
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > wall_cap;
  });
  return planner.solve(stop);
}

// The waypoints of an OMPL path of joint states of m robots.
detail::JointPath waypoints(const og::PathGeometric& path, std::size_t m) {
  detail::JointPath out;
  for (unsigned k = 0; k < static_cast<unsigned>(path.getStateCount()); ++k) out.push_back(unpack(path.getState(k), m));
  return out;
}

// The second candidate prefix: the tree path to the tree's best acceptable vertex, shortcut with the
// same simplifier as the solution (its random draws continue in sequence; it keeps both ends, so the end
// stays acceptable). Empty when no vertex qualifies.
detail::JointPath tree_prefix(const ob::SpaceInformationPtr& si, const ob::Planner& planner,
                              og::PathSimplifier& simplifier, const EscapeProblem& p,
                              const detail::EscapeProgress& progress) {
  const std::size_t m = p.moving.size();
  ob::PlannerData data(si);
  planner.getPlannerData(data);
  const auto metric = [&](const std::vector<Vec2>& q) { return progress.metric(q); };
  const auto acceptable = [&](const std::vector<Vec2>& q) { return progress.acceptable(q); };
  detail::JointPath from_tree = best_tree_path(data, p, metric, acceptable, 4096);
  if (from_tree.size() >= 2) {
    og::PathGeometric shortcut(si);
    ob::ScopedState<> state(si->getStateSpace());
    for (const auto& q : from_tree) {
      pack(q, state.get());
      shortcut.append(state.get());  // appends a copy
    }
    simplifier.simplifyMax(shortcut);  // keeps both ends
    from_tree = waypoints(shortcut, m);
  }
  return from_tree;
}

}  // namespace

bool escape_state_valid(const EscapeProblem& p, const std::vector<Vec2>& q) {
  for (std::size_t m = 0; m < p.moving.size(); ++m) {
    const auto i = static_cast<std::size_t>(p.moving[m]);
    const double r = p.radii[i];
    const double g = r + p.tau_m;
    if (!p.workspace.contains(q[m], g)) return false;
    if (!p.geometry->disc_clear(q[m], r + p.tau_m + kSlack)) return false;
    for (std::size_t j = 0; j < p.positions.size(); ++j) {
      if (j != i && stationary(p, j) && (q[m] - p.positions[j]).norm() < r + p.radii[j] + 2.0 * p.tau_m + kSlack)
        return false;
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
      if (j != i && stationary(p, j) &&
          point_segment(p.positions[j], a[m], b[m]) < r + p.radii[j] + 2.0 * p.tau_m + kSlack) {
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

namespace {
constexpr Named<PlannerAlgorithm> kPlannerNames[] = {
    {PlannerAlgorithm::kEst, "est"},
    {PlannerAlgorithm::kRrtConnect, "rrt-connect"},
};
}  // namespace

std::span<const Named<PlannerAlgorithm>> planner_names() { return kPlannerNames; }

// (every name in the table is a literal, so its view is null-terminated; name_in's "?" too)
const char* planner_name(PlannerAlgorithm algorithm) { return name_in(planner_names(), algorithm).data(); }

std::optional<PlannerAlgorithm> planner_from_name(std::string_view name) { return value_in(planner_names(), name); }

std::string ompl_version() {
  return std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
         std::to_string(OMPL_PATCH_VERSION);
}

void seed_planner(std::uint64_t seed) {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); });
  // OMPL 1.5 reseeds its seed generator on every call (after the first RNG it also logs an error, which
  // LOG_NONE silences), so the RNGs created after this get the seeds they get in a fresh process.
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed % 4294967291ULL + 1));
}

EscapePlan plan_escape(const EscapeProblem& p, const EscapePlannerOptions& options) {
  EscapePlan plan;
  const std::size_t m = p.moving.size();
  // The start must be valid; the goals are moved off obstacles and robots where needed.
  std::vector<Vec2> start;
  for (int i : p.moving) start.push_back(p.positions[static_cast<std::size_t>(i)]);
  if (!escape_state_valid(p, start)) {
    plan.status = "the deadlock configuration is not a valid start (clearance below tau)";
    return plan;
  }
  const std::vector<Vec2> goal = detail::reachable_goals(p);

  // The planning problem in R^{2|S|}, then the planner's run within its budget.
  const auto space = joint_space(p);
  const ob::SpaceInformationPtr si = space_information(space, p, options);
  ob::ScopedState<> s(space), g(space);
  pack(start, s.get());
  pack(goal, g.get());
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s, g, 1e-9);
  const ob::PlannerPtr planner = make_planner(si, pdef, options);
  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status = solve_within_budget(*planner, options, t0);
  plan.status = status.asString();
  const auto finish = [&] {
    plan.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return plan;
  };
  if (status != ob::PlannerStatus::EXACT_SOLUTION && status != ob::PlannerStatus::APPROXIMATE_SOLUTION) return finish();
  if (options.exact_only && status != ob::PlannerStatus::EXACT_SOLUTION) {
    plan.status += " (only a plan to the goals was asked for)";
    return finish();
  }
  auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  // Shortcut the path (EST's trees wander): every change goes through the motion validator, so the
  // path stays valid; the simplifier's randomness comes from OMPL's seeded generator.
  og::PathSimplifier simplifier(si);
  simplifier.simplifyMax(*path);
  plan.path = waypoints(*path, m);
  plan.exact = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (plan.path.front() != start) {
    // RRT-Connect's approximate solution may be a path of its goal tree, which does not start where
    // the robots stand (executed, the funnel's first error would be metres): only the start tree's
    // vertices can serve.
    plan.exact = false;
    const detail::EscapeProgress progress(p, start);
    plan.found = detail::adopt_best_prefix(plan, {}, tree_prefix(si, *planner, simplifier, p, progress), progress);
    return finish();
  }

  // Accept the solution when its end makes progress and is clear of every barrier; otherwise take the
  // better of two prefixes that do (escape_solution.hpp gives the reasons).
  if (plan.exact && detail::exact_end_accepted(p, plan.path.back(), start)) {
    plan.found = true;
    return finish();
  }
  const detail::EscapeProgress progress(p, start);
  if (!plan.exact && progress.acceptable(plan.path.back())) {
    plan.found = true;
    return finish();
  }
  detail::JointPath cut_back = detail::cut_back_to_acceptable(plan.path, m, progress);
  detail::JointPath from_tree = tree_prefix(si, *planner, simplifier, p, progress);
  plan.found = detail::adopt_best_prefix(plan, std::move(cut_back), std::move(from_tree), progress);
  return finish();
}

}  // namespace certnav
