#pragma once
// Alg. 1 line 3, "detect deadlock", with DESIGN §2's rules: not all robots arrived and
//  (a) every speed below δ for the dwell time, or
//  (b) no unarrived robot got progress_min_m closer to its goal within progress_window_s (goal
//      distances are sampled every half second), which catches robots kept moving just above δ, or —
//      with `DeadlockRules::kWithStallPrediction`, the hybrid's portfolio — when
//  (c) rule (b) is predicted from the last stall_window_s = W alone: for every unarrived robot, with its
//      goal distance d at t − W, t − 2W/3, t − W/3 and t (linear between the half-second samples) and its
//      approaches over the three thirds Δ₁, Δ₂, Δ₃ (Δ₁ = d(t − W) − d(t − 2W/3), ...), the last third's
//      approach continued geometrically, each third q times the one before, q the slower of the two decays
//      seen in a row, q = min(1, max(Δ₂/Δ₁, Δ₃/Δ₂)) (a ratio is 1 when its earlier third did not approach;
//      a field converging to an equilibrium, d = d∞ + A e^{−λt}, gives both ratios e^{−λW/3} exactly, while
//      a robot turned aside for a moment — a post it slides round — shows its decay once), reaches less than
//      progress_min_m within the next progress_window_s = T:
//          P = max(Δ₃, 0) · Σ_{j=1..m} q^j = max(Δ₃, 0) · q (1 − q^m) / (1 − q) < progress_min_m,  m = 3T/W.
//      A robot at rest in a local minimum after an escape (P ≈ 0) is declared W after the escape instead of
//      T; a creep into an equilibrium once what is left of it is under progress_min_m, however fast the
//      robots still move. The goals' own pull, d = d₀ e^{−k t}, predicts d (1 − e^{−kT}), which is what
//      rule (b) then measures: (c) declares a free approach where (b) will, T sooner.
// Every rule reads the states of the field rows alone, so that `certnav check` replays them on the trace
// exactly as the run applied them; which rules a run applies follows from its method and planner
// (analysis' `deadlock_rules_of`), as its summary records them. Rule (a)'s spell starts at the row where the low-speed
// root function g = max_i ‖v_i‖² − δ² crossed zero downwards — the first row with g ≤ 0 after a state (a row, or the
// phase's start) with g > 0: CVODE locates a row at every such crossing — and lasts while every speed
// ‖v_i‖ stays below δ (a row at or above δ, the crossing row itself included, ends it). A phase that starts
// slow, like the start at rest, has no spell until the robots have been faster.

#include "certnav/lib/parameters.hpp"
#include "certnav/lib/types.hpp"

#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace certnav {

/// \brief Which of the rules above apply: (a) and (b), the paper's configuration (the field alone, the
/// centralized baseline, the hybrid with `--planner est` or `rrt-connect`), or (a), (b) and (c), the
/// hybrid's portfolio (with executive.stall_window_s = 0 it applies (a) and (b) alone).
enum class DeadlockRules { kSpeedAndProgress, kWithStallPrediction };

struct Deadlock {
  std::vector<int> stuck;  ///< the robots not within tolerance of their goals
  std::string reason;      ///< which rule fired, for the event
};

class DeadlockDetector {
 public:
  DeadlockDetector(const ExecutiveParameters& parameters, std::vector<Vec2> goals,
                   DeadlockRules rules = DeadlockRules::kSpeedAndProgress);

  /// \brief A phase starts at t from positions x and velocities v: every rule starts afresh.
  void restart(double t, const std::vector<Vec2>& x, const std::vector<Vec2>& v);
  /// \brief One field row (an accepted step or a located root); returns the deadlock when a rule fires.
  std::optional<Deadlock> observe(double t, const std::vector<Vec2>& x, const std::vector<Vec2>& v);

  /// \brief The low-speed root function g = max_i ‖v_i‖² − δ² (ClosedLoop::roots evaluates the same).
  [[nodiscard]] static double low_speed_root(const std::vector<Vec2>& v, double delta);
  /// \brief max_i ‖v_i‖, the speed the rules compare with δ and the deadlock event carries.
  [[nodiscard]] static double max_speed(const std::vector<Vec2>& v);
  /// \brief Rule (c)'s P for one robot: the approach Δ₃ over the last third of the window continued
  /// geometrically at q = min(1, max(Δ₂/Δ₁, Δ₃/Δ₂)) a third (a ratio 1 where its earlier third did not
  /// approach), over m = 3T/W thirds.
  [[nodiscard]] static double predicted_approach(double delta1, double delta2, double delta3, double thirds);

 private:
  using Samples = std::deque<std::pair<double, std::vector<double>>>;  // (t, goal distances)
  [[nodiscard]] std::vector<double> goal_distances(const std::vector<Vec2>& x) const;
  [[nodiscard]] bool stall_predicted(double t, const std::vector<double>& now) const;

  ExecutiveParameters p_;
  std::vector<Vec2> goals_;
  bool predict_;        // rule (c) applies
  bool above_ = false;  // the previous state (row or phase start) had g > 0
  double slow_since_;   // start of the current low-speed spell (NaN when none runs)
  Samples progress_;    // rule (b): goal distances every half second, back to the window's start
  Samples stall_;       // rule (c): the same, back to W before the current row
};

}  // namespace certnav
