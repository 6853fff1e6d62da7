#pragma once
// Alg. 1 line 3, "detect deadlock", with DESIGN §2's two rules: not all robots arrived and
//  (a) every speed below δ for the dwell time, or
//  (b) no unarrived robot got progress_min_m closer to its goal within progress_window_s (goal
//      distances are sampled every half second), which catches robots kept moving just above δ.
// Both rules read the states of the field rows alone, so that `certnav check` replays them on the trace
// exactly as the run applied them. Rule (a)'s spell starts at the row where the low-speed root function
// g = max_i ‖v_i‖² − δ² crossed zero downwards — the first row with g ≤ 0 after a state (a row, or the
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

struct Deadlock {
  std::vector<int> stuck;  ///< the robots not within tolerance of their goals
  std::string reason;      ///< which rule fired, for the event
};

class DeadlockDetector {
 public:
  DeadlockDetector(const ExecutiveParameters& parameters, std::vector<Vec2> goals);

  /// \brief A phase starts at t from positions x and velocities v: both rules start afresh.
  void restart(double t, const std::vector<Vec2>& x, const std::vector<Vec2>& v);
  /// \brief One field row (an accepted step or a located root); returns the deadlock when a rule fires.
  std::optional<Deadlock> observe(double t, const std::vector<Vec2>& x, const std::vector<Vec2>& v);

  /// \brief The low-speed root function g = max_i ‖v_i‖² − δ² (ClosedLoop::roots evaluates the same).
  [[nodiscard]] static double low_speed_root(const std::vector<Vec2>& v, double delta);
  /// \brief max_i ‖v_i‖, the speed the rules compare with δ and the deadlock event carries.
  [[nodiscard]] static double max_speed(const std::vector<Vec2>& v);

 private:
  [[nodiscard]] std::vector<double> goal_distances(const std::vector<Vec2>& x) const;

  ExecutiveParameters p_;
  std::vector<Vec2> goals_;
  bool above_ = false;  // the previous state (row or phase start) had g > 0
  double slow_since_;   // start of the current low-speed spell (NaN when none runs)
  std::deque<std::pair<double, std::vector<double>>> progress_;  // goal distances every half second
};

}  // namespace certnav
