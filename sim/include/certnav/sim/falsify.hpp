#pragma once
// Falsification (`certnav falsify`): a search over admissible disturbances for the one that minimises a
// margin of the run — the smallest exact clearance at the trace rows, the smallest funnel margin ρ − max_ℓ|e_ℓ| or the
// Lyapunov slack −max(ΔV − ∫B − tol) — where a negative margin is a violation the monitors flag.
//
// The search space (DisturbanceSpace): z ∈ R^P, P = N(2 + 4H), sets for robot i the coefficients of the
// "harmonic" disturbance (lib/disturbance.hpp) f_i = ‖v_i‖ sat_A(c_i + Σ_{k=1..H} a_ik cos(kωt) + b_ik sin(kωt)),
// each coefficient A·z. Every z is admissible when A ≤ λ: sat_A bounds ‖f_i‖ ≤ A‖v_i‖ ≤ λ‖v_i‖ at every
// instant (the paper's assumption, which the disturbance monitor checks at every step), so the optimiser
// needs no constraints. A > λ is the separately labelled stress mode.
//
// The search (falsify_search): Latin-hypercube exploration of [−1, 1]^P (every other point with each robot's
// coefficients scaled to saturation, FalsifySearchOptions::block), then local refinement from the
// best points with Ceres' line-search solver (steepest descent, Armijo: one run per trial step) on the margin with forward-difference
// gradients (each a batch of P runs, so a pool evaluates them in parallel); the margin is a min over time
// and not smooth, which the line search tolerates and a restart from the next-best point covers. Every
// simulation counts against the budget, those of the differences included; the search stops after the
// batch in which a violation appears. Deterministic in the seed: batches are fixed by the budget and the
// dimension, never by the number of workers. Ceres stays inside src/falsify_search.cpp.

#include "certnav/lib/parameters.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace certnav {

/// \brief The margin searched for its minimum.
enum class FalsifyObjective { kClearance, kFunnel, kLyapunov };

[[nodiscard]] const char* objective_name(FalsifyObjective objective);
[[nodiscard]] std::optional<FalsifyObjective> objective_from_string(const std::string& name);

/// \brief One run's result as the search sees it.
struct MarginReading {
  double margin = 0.0;       ///< the objective's margin (+inf when nothing was monitored, e.g. no escape row)
  bool violation = false;    ///< the monitors flagged the objective's kind (margin < 0 or a counted event)
  bool admissible = true;    ///< no disturbance_bound event: the input kept ‖f_i‖ ≤ λ‖v_i‖
  std::string status;        ///< summary.json's status
  /// clearance objective only: the safety monitor's smallest lower bound between steps (+inf when none was
  /// proven or monitored); reported beside the margin, not minimised
  double between_steps_bound = std::numeric_limits<double>::infinity();
};

/// \brief The order of the worst case: a flagged violation before none, then the smaller margin. (A flagged run
/// may keep a positive margin: in field phases a barrier margin d_ij reaching zero, event margin_zero, stops
/// the run as unsafe while the exact clearance is still about σ/(2(r_i + r_j)).)
[[nodiscard]] inline bool worse(const MarginReading& a, const MarginReading& b) {
  return a.violation != b.violation ? a.violation : a.margin < b.margin;
}

/// \brief Reads a run's summary.json (DESIGN §5) for `objective`.
[[nodiscard]] MarginReading read_margin(const nlohmann::json& summary, FalsifyObjective objective);

/// \brief z ↦ the harmonic disturbance's coefficients (see the header comment).
struct DisturbanceSpace {
  std::size_t robots = 1;
  std::size_t harmonics = 1;        ///< H: harmonics above the constant term
  double omega_rad_s = 1.0;         ///< ω: the fundamental frequency
  double amplitude = 0.5;           ///< A: the saturation, = λ unless stress

  [[nodiscard]] std::size_t dimension() const { return robots * (2 + 4 * harmonics); }
  /// \brief `base` with model "harmonic", amplitude_max A and the coefficients of z (|z| = dimension()).
  [[nodiscard]] DisturbanceParameters apply(const std::vector<double>& z, DisturbanceParameters base) const;
};

/// \brief How a searched point came about (runs.jsonl's `phase`).
enum class SearchPhase { kExplore, kRefine, kGradient, kLocal };
[[nodiscard]] const char* phase_name(SearchPhase phase);

struct FalsifySearchOptions {
  std::size_t budget = 30;             ///< simulations in all
  std::uint64_t seed = 1;
  bool random_only = false;            ///< uniform random search over [−1, 1]^P (the baseline)
  double exploration_fraction = 0.4;   ///< of the budget spent on the Latin hypercube (at least one run)
  /// Coordinates per disturbed robot (DisturbanceSpace: 2 + 4H), 0 for one block of all. Every other explored
  /// point has each robot's block scaled onto the surface of the box (largest |coordinate| 1): for H = 0 the
  /// push then saturates, ‖f_i‖ = A‖v_i‖, the strongest admissible input in its direction, where a bounded
  /// input's worst case usually lies; the points between keep the interior (weak or cancelling inputs) in view.
  std::size_t block = 0;
  bool extremal_exploration = true;
  std::size_t batch = 4;               ///< exploration batch: the granularity of stopping at a violation
  double difference_step = 0.05;       ///< forward-difference step in z
  double first_step = 0.5;             ///< length in z of the first refinement step (sets the cost's scale)
};

/// \brief One simulation of the search.
struct SearchPoint {
  std::vector<double> z;
  SearchPhase phase = SearchPhase::kExplore;
  MarginReading reading;
};

/// \brief Evaluates a batch of points (each one simulation), in any order or in parallel, returning the
/// readings in the points' order; it may throw (the search passes it on).
using BatchEvaluator = std::function<std::vector<MarginReading>(const std::vector<std::vector<double>>& points)>;
/// \brief Hears every evaluated batch, in order (for progress and the history file); may be empty.
using BatchListener = std::function<void(const std::vector<SearchPoint>& history, std::size_t first_new)>;

struct FalsifySearchResult {
  std::vector<SearchPoint> history;    ///< every simulation, in the order the search asked for them
  std::size_t worst = 0;               ///< index of the worst reading (`worse`; the first such)
  std::optional<std::size_t> first_violation;
};

/// \brief The search of the header comment. InputError for a budget of 0 or an empty space.
FalsifySearchResult falsify_search(std::size_t dimension, const FalsifySearchOptions& options,
                                   const BatchEvaluator& evaluate, const BatchListener& listen = {});

}  // namespace certnav
