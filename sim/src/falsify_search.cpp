// The falsification search of falsify.hpp: Latin-hypercube exploration, then Ceres' line-search solver
// (steepest descent with an Armijo search) on the margin with batched forward differences, then local samples around
// the worst point. The one translation unit that includes Ceres' solver.
#include "certnav/sim/falsify.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/scene_sampler.hpp"

#include <ceres/first_order_function.h>
#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <ceres/iteration_callback.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>

namespace certnav {
namespace {

// An unmonitored margin (+inf: no escape row, one robot) as a finite plateau for the differences.
constexpr double kPlateau = 1e3;

double finite_margin(const MarginReading& r) { return std::min(r.margin, kPlateau); }

std::size_t worst_index(const std::vector<SearchPoint>& history) {
  std::size_t w = 0;
  for (std::size_t k = 1; k < history.size(); ++k) {
    if (worse(history[k].reading, history[w].reading)) w = k;
  }
  return w;
}

// The history, the budget and a cache of the points already run (a run is deterministic, so a point the
// solver asks for again costs nothing).
class Ledger {
 public:
  Ledger(std::size_t budget, const BatchEvaluator& evaluate, const BatchListener& listen)
      : budget_(budget), evaluate_(evaluate), listen_(listen) {}

  [[nodiscard]] std::size_t remaining() const { return budget_ - result_.history.size(); }
  [[nodiscard]] bool stopped() const { return result_.first_violation.has_value() || remaining() == 0; }
  [[nodiscard]] const std::vector<SearchPoint>& history() const { return result_.history; }

  /// \brief Runs needed for `points`: those not cached, each distinct point once.
  [[nodiscard]] std::size_t cost(const std::vector<std::vector<double>>& points) const {
    std::vector<std::vector<double>> fresh;
    for (const auto& z : points) {
      if (cache_.count(z) == 0 && std::find(fresh.begin(), fresh.end(), z) == fresh.end()) fresh.push_back(z);
    }
    return fresh.size();
  }

  /// \brief The margins of `points` (phases[k] labels a new point k), running the uncached ones as one batch.
  /// \pre cost(points) <= remaining()
  std::vector<double> margins(const std::vector<std::vector<double>>& points, const std::vector<SearchPhase>& phases) {
    std::vector<std::vector<double>> fresh;
    std::vector<SearchPhase> fresh_phases;
    for (std::size_t k = 0; k < points.size(); ++k) {
      if (cache_.count(points[k]) == 0 && std::find(fresh.begin(), fresh.end(), points[k]) == fresh.end()) {
        fresh.push_back(points[k]);
        fresh_phases.push_back(phases[k]);
      }
    }
    if (fresh.size() > remaining()) throw std::logic_error("falsify: a batch beyond the budget");
    if (!fresh.empty()) run(fresh, fresh_phases);
    std::vector<double> out;
    for (const auto& z : points) out.push_back(finite_margin(result_.history[cache_.at(z)].reading));
    return out;
  }

  FalsifySearchResult finish();

 private:
  void run(const std::vector<std::vector<double>>& fresh, const std::vector<SearchPhase>& phases) {
    const std::vector<MarginReading> readings = evaluate_(fresh);
    if (readings.size() != fresh.size()) throw std::logic_error("falsify: the evaluator lost points");
    const std::size_t first_new = result_.history.size();
    for (std::size_t k = 0; k < fresh.size(); ++k) {
      cache_[fresh[k]] = result_.history.size();
      if (readings[k].violation && !result_.first_violation) result_.first_violation = result_.history.size();
      result_.history.push_back({fresh[k], phases[k], readings[k]});
    }
    if (listen_) listen_(result_.history, first_new);
  }

  std::size_t budget_;
  const BatchEvaluator& evaluate_;
  const BatchListener& listen_;
  std::map<std::vector<double>, std::size_t> cache_;
  FalsifySearchResult result_;
};

// F(z) = margin(z) / scale with ∇F by forward differences (z + h e_j, one batch of P runs): the function
// Ceres minimises. It refuses (returns false) what the budget cannot pay for and anything after a
// violation, which ends the line search and with it the solve.
class MarginFunction final : public ceres::FirstOrderFunction {
 public:
  MarginFunction(Ledger& ledger, std::size_t dimension, double step)
      : ledger_(ledger), dimension_(dimension), step_(step) {}

  bool Evaluate(const double* parameters, double* cost, double* gradient) const override {
    const std::vector<double> z(parameters, parameters + dimension_);
    std::vector<std::vector<double>> points{z};
    std::vector<SearchPhase> phases{SearchPhase::kRefine};
    if (gradient != nullptr) {
      for (std::size_t j = 0; j < dimension_; ++j) {
        points.push_back(z);
        points.back()[j] += step_;
        phases.push_back(SearchPhase::kGradient);
      }
    }
    if (ledger_.stopped() || ledger_.cost(points) > ledger_.remaining()) return false;
    const std::vector<double> m = ledger_.margins(points, phases);
    *cost = m[0] / scale_;
    if (gradient != nullptr) {
      for (std::size_t j = 0; j < dimension_; ++j) gradient[j] = (m[j + 1] - m[0]) / (step_ * scale_);
    }
    return true;
  }
  [[nodiscard]] int NumParameters() const override { return static_cast<int>(dimension_); }
  void set_scale(double scale) { scale_ = scale; }

 private:
  Ledger& ledger_;
  std::size_t dimension_;
  double step_;
  double scale_ = 1.0;
};

// Ends the solve when a violation is found or one more gradient cannot be paid for.
class BudgetCallback final : public ceres::IterationCallback {
 public:
  BudgetCallback(const Ledger& ledger, std::size_t dimension) : ledger_(ledger), dimension_(dimension) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& /*summary*/) override {
    return ledger_.stopped() || ledger_.remaining() < dimension_ + 1 ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                                                                     : ceres::SOLVER_CONTINUE;
  }

 private:
  const Ledger& ledger_;
  std::size_t dimension_;
};

// One local refinement from `start` (already run). The cost is scaled so that its gradient at the start
// has length `first_step`: the solver's first step then moves that far in z, whatever the margin's unit.
void refine(Ledger& ledger, std::vector<double> start, const FalsifySearchOptions& o) {
  const std::size_t p = start.size();
  auto* function = new MarginFunction(ledger, p, o.difference_step);  // owned by the problem
  double cost = 0.0;
  std::vector<double> gradient(p, 0.0);
  if (!function->Evaluate(start.data(), &cost, gradient.data())) {
    delete function;
    return;
  }
  const double norm = std::sqrt(std::inner_product(gradient.begin(), gradient.end(), gradient.begin(), 0.0));
  if (!(norm > 0.0) || ledger.stopped()) {  // flat here (a plateau or a saturated disturbance): next start
    delete function;
    return;
  }
  function->set_scale(norm / o.first_step);
  ceres::GradientProblem problem(function);
  ceres::GradientProblemSolver::Options options;
  options.line_search_direction_type = ceres::STEEPEST_DESCENT;  // (Ceres pairs (L-)BFGS with Wolfe searches only)
  options.line_search_type = ceres::ARMIJO;  // values only at trial steps: one run each, no gradient
  options.line_search_interpolation_type = ceres::QUADRATIC;
  options.max_num_line_search_step_size_iterations = 4;
  options.max_num_iterations = 1000;  // the budget ends it
  options.function_tolerance = 1e-9;
  options.gradient_tolerance = 1e-12;
  options.parameter_tolerance = 1e-6;
  options.logging_type = ceres::SILENT;
  BudgetCallback callback(ledger, p);
  options.callbacks.push_back(&callback);
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(options, problem, start.data(), &summary);
}

std::vector<double> uniform_point(SeededUniform& uniform, std::size_t p) {
  std::vector<double> z(p);
  for (double& v : z) v = -1.0 + 2.0 * uniform.next();
  return z;
}

// E points of [−1, 1]^P, each coordinate's E strata hit once (a random permutation per coordinate).
std::vector<std::vector<double>> latin_hypercube(SeededUniform& uniform, std::size_t e, std::size_t p) {
  std::vector<std::vector<double>> points(e, std::vector<double>(p));
  for (std::size_t d = 0; d < p; ++d) {
    std::vector<std::size_t> strata(e);
    std::iota(strata.begin(), strata.end(), 0);
    for (std::size_t k = e; k > 1; --k) {  // Fisher–Yates from the seed's stream
      const auto j = std::min(k - 1, static_cast<std::size_t>(uniform.next() * static_cast<double>(k)));
      std::swap(strata[k - 1], strata[j]);
    }
    for (std::size_t k = 0; k < e; ++k) {
      points[k][d] = -1.0 + 2.0 * (static_cast<double>(strata[k]) + uniform.next()) / static_cast<double>(e);
    }
  }
  return points;
}

// Every other point (the first, the third, …) with each block scaled to largest |coordinate| `reach`
// (falsify.hpp: FalsifySearchOptions::blocks). A robot's disturbance block has reach 1 + 2H, the number of
// vector terms (c_i, a_ik, b_ik) in h_i: then h_i(t) reaches the saturation unless its terms nearly cancel, so
// ‖f_i‖ = A‖v_i‖. No blocks: one block of all, reach 1.
void extremal_points(std::vector<std::vector<double>>& points, std::vector<CoordinateBlock> blocks) {
  if (points.empty()) return;
  if (blocks.empty()) blocks.push_back({points.front().size(), 1.0});
  for (std::size_t k = 0; k < points.size(); k += 2) {
    std::vector<double>& z = points[k];
    std::size_t start = 0;
    for (const CoordinateBlock& block : blocks) {
      const auto first = z.begin() + static_cast<long>(std::min(z.size(), start));
      const auto last = z.begin() + static_cast<long>(std::min(z.size(), start + block.size));
      double largest = 0.0;
      for (auto v = first; v != last; ++v) largest = std::max(largest, std::abs(*v));
      if (largest > 0.0) std::for_each(first, last, [&](double& v) { v *= block.reach / largest; });
      start += block.size;
    }
  }
}

// Runs `points` in batches of o.batch, stopping after the batch in which a violation appears.
void run_batches(Ledger& ledger, const std::vector<std::vector<double>>& points, SearchPhase phase, std::size_t batch) {
  for (std::size_t k = 0; k < points.size() && !ledger.stopped(); k += batch) {
    const std::size_t end = std::min({points.size(), k + batch, k + ledger.remaining()});
    std::vector<std::vector<double>> chunk(points.begin() + static_cast<long>(k),
                                           points.begin() + static_cast<long>(end));
    ledger.margins(chunk, std::vector<SearchPhase>(chunk.size(), phase));
  }
}

// What refinement leaves (too little for a gradient): samples within ±0.1 of the worst point so far.
void local_samples(Ledger& ledger, SeededUniform& uniform, std::size_t batch) {
  while (!ledger.stopped()) {
    const std::vector<double> centre = ledger.history()[worst_index(ledger.history())].z;
    std::vector<std::vector<double>> chunk;
    for (std::size_t k = 0; k < std::min(batch, ledger.remaining()); ++k) {
      std::vector<double> z = centre;
      for (double& v : z) v += 0.1 * (-1.0 + 2.0 * uniform.next());
      chunk.push_back(std::move(z));
    }
    ledger.margins(chunk, std::vector<SearchPhase>(chunk.size(), SearchPhase::kLocal));
  }
}

FalsifySearchResult Ledger::finish() {
  result_.worst = worst_index(result_.history);
  return std::move(result_);
}

}  // namespace

FalsifySearchResult falsify_search(std::size_t dimension, const FalsifySearchOptions& o, const BatchEvaluator& evaluate,
                                   const BatchListener& listen) {
  if (o.budget == 0) throw InputError("(command line)", "--budget-runs", "at least one run");
  if (dimension == 0) throw InputError("(command line)", "--robots", "at least one robot to disturb");
  Ledger ledger(o.budget, evaluate, listen);
  SeededUniform uniform(o.seed ^ 0x5deece66dULL);  // the search's own stream, apart from the runs' seed
  if (o.random_only) {
    std::vector<std::vector<double>> points;
    for (std::size_t k = 0; k < o.budget; ++k) points.push_back(uniform_point(uniform, dimension));
    run_batches(ledger, points, SearchPhase::kExplore, o.batch);
    return ledger.finish();
  }
  const auto explore = std::max<std::size_t>(
      1,
      std::min(o.budget, static_cast<std::size_t>(std::ceil(o.exploration_fraction * static_cast<double>(o.budget)))));
  std::vector<std::vector<double>> explored = latin_hypercube(uniform, explore, dimension);
  if (o.extremal_exploration) extremal_points(explored, o.blocks);
  run_batches(ledger, explored, SearchPhase::kExplore, o.batch);
  // restarts from the explored points, best first, while a gradient and a step can be paid for
  std::vector<std::size_t> starts(ledger.history().size());
  std::iota(starts.begin(), starts.end(), 0);
  std::stable_sort(starts.begin(), starts.end(), [&](std::size_t a, std::size_t b) {
    return ledger.history()[a].reading.margin < ledger.history()[b].reading.margin;
  });
  for (std::size_t s : starts) {
    if (ledger.stopped() || ledger.remaining() < dimension + 2) break;
    refine(ledger, ledger.history()[s].z, o);
  }
  local_samples(ledger, uniform, o.batch);
  return ledger.finish();
}

}  // namespace certnav
