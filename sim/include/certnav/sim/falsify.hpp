#pragma once
// Falsification (`certnav falsify`): a search over admissible disturbances for the one that minimises a
// margin of the run — the smallest exact clearance at the trace rows, the smallest funnel margin ρ − max_ℓ|e_ℓ| or the
// Lyapunov slack −max(ΔV − ∫B − tol) — where a negative margin is a violation the monitors flag. For the
// clearance objective a robot leaving the workspace box (event left_workspace) is a violation too: the field
// does not see the box, and `certnav check` fails such a run's workspace claim.
//
// The search space (FalsifySpace): z ∈ R^P, P = N(2 + 4H), sets for robot i the coefficients of the
// "harmonic" disturbance (lib/disturbance.hpp) f_i = ‖v_i‖ sat_A(c_i + Σ_{k=1..H} a_ik cos(kωt) + b_ik sin(kωt)),
// each coefficient A·z. Every z is admissible when A ≤ λ: sat_A bounds ‖f_i‖ ≤ A‖v_i‖ ≤ λ‖v_i‖ at every
// instant (the paper's assumption, which the disturbance monitor checks at every step), so the optimiser
// needs no constraints. As options, 2N more coordinates move the starts inside discs of radius R (every
// point of which keeps the start conditions, check_start_radius) and N more set the plant's input gains
// within 1 ± γ (a model error outside the paper's assumption, so labelled in the verdict). Two stress
// modes, labelled so: A > λ (inadmissible inputs) and a law tracking in a funnel wider than the certified
// one (parameters.ppc.stress_funnel_factor: a deliberately unsound controller).
//
// The search (falsify_search): Latin-hypercube exploration of [−1, 1]^P (every other point with each robot's
// coefficients scaled to saturation, FalsifySearchOptions::blocks), then local refinement from the
// best points with Ceres' line-search solver (steepest descent, Armijo: one run per trial step) on the margin with
// forward-difference gradients (each a batch of P runs, so a pool evaluates them in parallel); the margin is a min over
// time and not smooth, which the line search tolerates and a restart from the next-best point covers. Every simulation
// counts against the budget, those of the differences included; the search stops after the batch in which a violation
// appears. Deterministic in the seed: batches are fixed by the budget and the dimension, never by the number of
// workers. Ceres stays inside src/falsify_search.cpp.

#include "certnav/analysis/run_summary.hpp"
#include "certnav/lib/parameters.hpp"
#include "certnav/lib/prepared_scene.hpp"
#include "certnav/lib/scene.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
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
  double margin = 0.0;     ///< the objective's margin (+inf when nothing was monitored, e.g. no escape row)
  bool violation = false;  ///< the monitors flagged the objective's kind (margin < 0 or a counted event)
  bool admissible = true;  ///< no disturbance_bound event: the input kept ‖f_i‖ ≤ λ‖v_i‖
  std::string status;      ///< summary.json's status
  /// clearance objective only: the safety monitor's smallest lower bound between steps (+inf when none was
  /// proven or monitored); reported beside the margin, not minimised
  double between_steps_bound = std::numeric_limits<double>::infinity();
  /// clearance objective only: the robots whose disc left the workspace box (left_workspace events, one per
  /// robot); any is a violation, whatever the margin
  std::size_t workspace_exits = 0;
};

/// \brief The order of the worst case: a flagged violation before none, then the smaller margin. (A flagged run
/// may keep a positive margin: in field phases a barrier margin d_ij reaching zero, event margin_zero, stops
/// the run as unsafe while the exact clearance is still about σ/(2(r_i + r_j)).)
[[nodiscard]] inline bool worse(const MarginReading& a, const MarginReading& b) {
  return a.violation != b.violation ? a.violation : a.margin < b.margin;
}

/// \brief A run's summary (DESIGN §5) read for `objective`.
[[nodiscard]] MarginReading read_margin(const RunSummary& summary, FalsifyObjective objective);
/// \brief The reading of a run directory: its summary.json (read_margin) and, for the clearance objective, the
/// left_workspace events of its events.jsonl.
[[nodiscard]] MarginReading read_run_margin(const std::filesystem::path& run_dir, FalsifyObjective objective);

/// \brief A run of consecutive coordinates of z that exploration scales together onto the surface of the box
/// (FalsifySearchOptions::blocks): its largest |coordinate| becomes `reach`.
struct CoordinateBlock {
  std::size_t size = 1;
  double reach = 1.0;
};

/// \brief z ↦ a searched point (see the header comment): per robot the harmonic disturbance's coefficients;
/// optionally (start_radius_m > 0) its start moved inside the disc of that radius around the scene's, and
/// (gain_mismatch > 0) its plant's input gain g_i ∈ [1 − γ, 1 + γ] (parameters.plant.input_gain).
/// Layout: the N disturbance blocks of 2 + 4H coordinates, then 2N start offsets, then N gains.
struct FalsifySpace {
  std::size_t robots = 1;
  std::size_t harmonics = 1;    ///< H: harmonics above the constant term
  double omega_rad_s = 1.0;     ///< ω: the fundamental frequency
  double amplitude = 0.5;       ///< A: the saturation, = λ unless stress
  double start_radius_m = 0.0;  ///< R: how far a start may move (0: the scene's starts)
  double gain_mismatch = 0.0;   ///< γ in [0, 1): the plant's input gain within 1 ± γ (0: the model's plant)

  [[nodiscard]] std::size_t disturbance_block() const { return 2 + 4 * harmonics; }
  [[nodiscard]] std::size_t dimension() const;
  /// \brief Exploration's blocks: each robot's disturbance (reach 1 + 2H, so h_i reaches the saturation),
  /// each robot's start offset (reach 1: the rim of its disc), each gain (reach 1: 1 ± γ).
  [[nodiscard]] std::vector<CoordinateBlock> blocks() const;
  /// \brief `base` with model "harmonic", amplitude_max A and the coefficients of z (|z| = dimension()).
  [[nodiscard]] DisturbanceParameters disturbance(const std::vector<double>& z, DisturbanceParameters base) const;
  /// \brief The scene of the point z: its disturbance, its starts (offset R·w·min(1, 1/‖w‖), w the robot's two
  /// coordinates) and its plant gains (1 + γ·clamp(z, −1, 1)).
  [[nodiscard]] Scene apply(const std::vector<double>& z, Scene base) const;
};

/// \brief Refuses (InputError naming `field` and the robot) a start radius R for which some point of a robot's
/// start disc would break the start conditions the scene's starts satisfy (lib/world.hpp, check_field_start):
/// the disc of radius r_i + R clear of the workspace's edge and of the obstacles, d_ik > 0 for every cover disc
/// and d_ij > 0 for every pair however both move.
void check_start_radius(const PreparedScene& prepared, double start_radius_m, const std::string& field);

/// \brief How a searched point came about (runs.jsonl's `phase`).
enum class SearchPhase { kExplore, kRefine, kGradient, kLocal };
[[nodiscard]] const char* phase_name(SearchPhase phase);

struct FalsifySearchOptions {
  std::size_t budget = 30;  ///< simulations in all
  std::uint64_t seed = 1;
  bool random_only = false;           ///< uniform random search over [−1, 1]^P (the baseline)
  double exploration_fraction = 0.4;  ///< of the budget spent on the Latin hypercube (at least one run)
  /// The partition of z into blocks (FalsifySpace::blocks), empty for one block of all with reach 1. Every
  /// other explored point has each block scaled onto the surface of the box: for H = 0 a robot's push then
  /// saturates, ‖f_i‖ = A‖v_i‖, the strongest admissible input in its direction, where a bounded input's
  /// worst case usually lies (a start on its disc's rim, a gain at 1 ± γ likewise); the points between keep
  /// the interior (weak or cancelling inputs) in view.
  std::vector<CoordinateBlock> blocks;
  bool extremal_exploration = true;
  std::size_t batch = 4;          ///< exploration batch: the granularity of stopping at a violation
  double difference_step = 0.05;  ///< forward-difference step in z
  double first_step = 0.5;        ///< length in z of the first refinement step (sets the cost's scale)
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
  std::vector<SearchPoint> history;  ///< every simulation, in the order the search asked for them
  std::size_t worst = 0;             ///< index of the worst reading (`worse`; the first such)
  std::optional<std::size_t> first_violation;
};

/// \brief The search of the header comment. InputError for a budget of 0 or an empty space.
FalsifySearchResult falsify_search(std::size_t dimension, const FalsifySearchOptions& options,
                                   const BatchEvaluator& evaluate, const BatchListener& listen = {});

}  // namespace certnav
