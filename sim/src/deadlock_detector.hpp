#pragma once
// Alg. 1 line 3, "detect deadlock", with DESIGN §2's two rules: not all robots arrived and
//  (a) every speed below δ (the low-speed root) for the dwell time, or
//  (b) no unarrived robot got progress_min_m closer to its goal within progress_window_s (goal
//      distances are sampled every half second), which catches robots kept moving just above δ.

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

  /// \brief A phase starts at t from positions x: both rules start afresh.
  void restart(double t, const std::vector<Vec2>& x);
  /// \brief The low-speed root fired at t: every speed fell below δ.
  void speeds_fell_below_threshold(double t) { slow_since_ = t; }
  /// \brief One accepted field step; returns the deadlock when a rule fires.
  std::optional<Deadlock> observe(double t, const std::vector<Vec2>& x, double max_speed);

 private:
  [[nodiscard]] std::vector<double> goal_distances(const std::vector<Vec2>& x) const;

  ExecutiveParameters p_;
  std::vector<Vec2> goals_;
  double slow_since_;  // start of the current low-speed spell (NaN when none runs)
  std::deque<std::pair<double, std::vector<double>>> progress_;  // goal distances every half second
};

}  // namespace certnav
