#include "certnav/lib/deadlock_detector.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace certnav {

DeadlockDetector::DeadlockDetector(const ExecutiveParameters& parameters, std::vector<Vec2> goals)
    : p_(parameters), goals_(std::move(goals)), slow_since_(std::numeric_limits<double>::quiet_NaN()) {}

std::vector<double> DeadlockDetector::goal_distances(const std::vector<Vec2>& x) const {
  std::vector<double> d(goals_.size());
  for (std::size_t i = 0; i < goals_.size(); ++i) d[i] = (x[i] - goals_[i]).norm();
  return d;
}

double DeadlockDetector::low_speed_root(const std::vector<Vec2>& v, double delta) {
  double speed2 = 0.0;
  for (const Vec2& vi : v) speed2 = std::max(speed2, vi.squaredNorm());
  return speed2 - delta * delta;
}

double DeadlockDetector::max_speed(const std::vector<Vec2>& v) {
  double fastest = 0.0;
  for (const Vec2& vi : v) fastest = std::max(fastest, std::hypot(vi.x(), vi.y()));
  return fastest;
}

void DeadlockDetector::restart(double t, const std::vector<Vec2>& x, const std::vector<Vec2>& v) {
  slow_since_ = std::numeric_limits<double>::quiet_NaN();
  above_ = low_speed_root(v, p_.deadlock_speed_m_s) > 0.0;
  progress_.clear();
  progress_.emplace_back(t, goal_distances(x));
}

std::optional<Deadlock> DeadlockDetector::observe(double t, const std::vector<Vec2>& x, const std::vector<Vec2>& v) {
  const std::size_t n = goals_.size();
  // Rule (a)'s spell: from the row of the root's downward crossing, while every speed stays below δ.
  const bool above = low_speed_root(v, p_.deadlock_speed_m_s) > 0.0;
  if (!above && above_) slow_since_ = t;
  above_ = above;
  if (max_speed(v) >= p_.deadlock_speed_m_s) slow_since_ = std::numeric_limits<double>::quiet_NaN();
  // Rule (b): the window of goal distances, sampled every half second.
  if (t - progress_.back().first >= 0.5) progress_.emplace_back(t, goal_distances(x));
  while (progress_.size() > 1 && t - progress_[1].first >= p_.progress_window_s) progress_.pop_front();
  bool stalled = false;
  if (t - progress_.front().first >= p_.progress_window_s) {
    stalled = true;
    const std::vector<double> now = goal_distances(x);
    for (std::size_t i = 0; i < n && stalled; ++i) {
      const bool unarrived = now[i] > p_.goal_tolerance_m;
      stalled = !unarrived || progress_.front().second[i] - now[i] < p_.progress_min_m;
    }
  }
  // Rule (a): every speed below δ for the dwell time.
  const bool slow = !std::isnan(slow_since_) && t - slow_since_ >= p_.deadlock_dwell_s;
  if (!slow && !stalled) return std::nullopt;
  Deadlock d;
  for (std::size_t i = 0; i < n; ++i) {
    if ((x[i] - goals_[i]).norm() > p_.goal_tolerance_m) d.stuck.push_back(static_cast<int>(i));
  }
  d.reason = slow ? fmt::format("every speed below {} m/s since t = {}", p_.deadlock_speed_m_s, slow_since_)
                  : fmt::format("no unarrived robot got {} m closer to its goal in {} s", p_.progress_min_m,
                                p_.progress_window_s);
  return d;
}

}  // namespace certnav
