#pragma once
// Time parameterization of escape paths (DESIGN §1.3): every segment of a joint path q_0 … q_m (one
// 2-D point per moving robot) is traversed rest to rest with the quintic s(τ) = 10τ³ − 15τ⁴ + 6τ⁵,
// τ = (t − t_k)/T_k (s, ṡ, s̈ = 0 at both ends), so x_d is C² and the robots sweep exactly the straight
// segments that were certified. T_k = (15/8)·L_k/v_max, L_k the longest robot displacement of the
// segment, so no robot exceeds v_max (the quintic's peak speed is 15/8 · L/T).

#include "certnav/lib/ppc_law.hpp"
#include "certnav/lib/types.hpp"

#include <vector>

namespace certnav {

class TimedPath {
 public:
  /// \param waypoints joint configurations, each holding one point per moving robot.
  /// \param max_speed_m_s v_max (> 0).
  TimedPath(std::vector<std::vector<Vec2>> waypoints, double max_speed_m_s);

  [[nodiscard]] double duration_s() const { return times_.back(); }
  [[nodiscard]] std::size_t robots() const { return waypoints_.front().size(); }
  [[nodiscard]] const std::vector<std::vector<Vec2>>& waypoints() const { return waypoints_; }
  /// \brief The segments' boundaries in time: segment k spans [times[k], times[k + 1]], times[0] = 0.
  [[nodiscard]] const std::vector<double>& segment_times() const { return times_; }
  /// \brief x_d, ẋ_d, ẍ_d of robot r at time t ∈ [0, duration] (clamped outside).
  [[nodiscard]] PpcReference at(std::size_t robot, double t) const;

 private:
  std::vector<std::vector<Vec2>> waypoints_;
  std::vector<double> times_;  // segment boundaries, times_[0] = 0
};

}  // namespace certnav
