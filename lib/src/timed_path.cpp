#include "certnav/lib/timed_path.hpp"

#include <algorithm>
#include <stdexcept>

namespace certnav {

TimedPath::TimedPath(std::vector<std::vector<Vec2>> waypoints, double max_speed_m_s)
    : waypoints_(std::move(waypoints)) {
  if (waypoints_.empty() || waypoints_.front().empty() || !(max_speed_m_s > 0.0)) {
    throw std::invalid_argument("TimedPath: needs at least one waypoint, one robot and a positive speed");
  }
  times_.push_back(0.0);
  for (std::size_t k = 0; k + 1 < waypoints_.size(); ++k) {
    double longest = 0.0;
    for (std::size_t r = 0; r < waypoints_[k].size(); ++r)
      longest = std::max(longest, (waypoints_[k + 1][r] - waypoints_[k][r]).norm());
    times_.push_back(times_.back() + 1.875 * longest / max_speed_m_s);
  }
}

PpcReference TimedPath::at(std::size_t robot, double t) const {
  if (times_.size() == 1 || t <= 0.0) return {waypoints_.front()[robot], Vec2::Zero(), Vec2::Zero()};
  if (t >= times_.back()) return {waypoints_.back()[robot], Vec2::Zero(), Vec2::Zero()};
  const auto k = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) - 1;
  const double length = times_[k + 1] - times_[k];
  const Vec2 a = waypoints_[k][robot];
  const Vec2 delta = waypoints_[k + 1][robot] - a;
  if (!(length > 0.0)) return {a, Vec2::Zero(), Vec2::Zero()};
  const double tau = (t - times_[k]) / length;
  const double s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
  const double ds = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / length;
  const double dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (length * length);
  return {a + s * delta, ds * delta, dds * delta};
}

}  // namespace certnav
