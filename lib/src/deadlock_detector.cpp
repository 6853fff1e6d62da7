#include "certnav/lib/deadlock_detector.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace certnav {

DeadlockDetector::DeadlockDetector(const ExecutiveParameters& parameters, std::vector<Vec2> goals, DeadlockRules rules)
    : p_(parameters),
      goals_(std::move(goals)),
      predict_(rules == DeadlockRules::kWithStallPrediction && parameters.stall_window_s > 0.0),
      slow_since_(std::numeric_limits<double>::quiet_NaN()) {}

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

namespace {

// The ratio of one third's approach to the one before it: a decay seen once (1 when the earlier third
// did not approach: no decay is known).
double third_ratio(double earlier, double later) { return earlier > 0.0 ? later / earlier : 1.0; }

}  // namespace

// q = the slower of the two decays seen in a row, within [0, 1]; Σ_{j=1..m} q^j = q (1 − q^m) / (1 − q),
// written q · expm1(m ln q) / expm1(ln q) so that it keeps its digits as q → 1 (where it tends to m: the
// last third's approach continued linearly).
double DeadlockDetector::predicted_approach(double delta1, double delta2, double delta3, double thirds) {
  if (!(delta3 > 0.0)) return 0.0;
  const double q = std::clamp(std::max(third_ratio(delta1, delta2), third_ratio(delta2, delta3)), 0.0, 1.0);
  if (q == 1.0) return delta3 * thirds;
  if (q == 0.0) return 0.0;
  const double log_q = std::log(q);
  return delta3 * q * (std::expm1(thirds * log_q) / std::expm1(log_q));
}

// Rule (c) at the row (t, now): the distances at t − W, t − 2W/3 and t − W/3 interpolated linearly between
// the samples (and the current row after the last of them); every unarrived robot's P below progress_min_m.
bool DeadlockDetector::stall_predicted(double t, const std::vector<double>& now) const {
  const double window = p_.stall_window_s;
  if (stall_.empty() || t - stall_.front().first < window) return false;  // (a phase shorter than W)
  const auto distance_at = [&](double tau, std::size_t i) {
    std::size_t k = 0;
    while (k + 1 < stall_.size() && stall_[k + 1].first <= tau) ++k;
    const double t0 = stall_[k].first;
    const double d0 = stall_[k].second[i];
    const bool last = k + 1 == stall_.size();
    const double t1 = last ? t : stall_[k + 1].first;
    const double d1 = last ? now[i] : stall_[k + 1].second[i];
    if (!(t1 > t0)) return d0;
    return d0 + (d1 - d0) * ((tau - t0) / (t1 - t0));
  };
  const double thirds = 3.0 * p_.progress_window_s / window;
  for (std::size_t i = 0; i < goals_.size(); ++i) {
    if (now[i] <= p_.goal_tolerance_m) continue;
    const double d0 = distance_at(t - window, i);
    const double d1 = distance_at(t - window * (2.0 / 3.0), i);
    const double d2 = distance_at(t - window / 3.0, i);
    if (predicted_approach(d0 - d1, d1 - d2, d2 - now[i], thirds) >= p_.progress_min_m) return false;
  }
  return true;
}

void DeadlockDetector::restart(double t, const std::vector<Vec2>& x, const std::vector<Vec2>& v) {
  slow_since_ = std::numeric_limits<double>::quiet_NaN();
  above_ = low_speed_root(v, p_.deadlock_speed_m_s) > 0.0;
  progress_.clear();
  progress_.emplace_back(t, goal_distances(x));
  stall_.clear();
  if (predict_) stall_.emplace_back(progress_.back());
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
  // Rule (c): rule (b) predicted from the last W (its samples kept from the latest W or more before t).
  bool predicted = false;
  if (predict_) {
    const std::vector<double> now = goal_distances(x);
    predicted = stall_predicted(t, now);
    if (t - stall_.back().first >= 0.5) stall_.emplace_back(t, now);
    while (stall_.size() > 1 && t - stall_[1].first >= p_.stall_window_s) stall_.pop_front();
  }
  // Rule (a): every speed below δ for the dwell time.
  const bool slow = !std::isnan(slow_since_) && t - slow_since_ >= p_.deadlock_dwell_s;
  if (!slow && !stalled && !predicted) return std::nullopt;
  Deadlock d;
  for (std::size_t i = 0; i < n; ++i) {
    if ((x[i] - goals_[i]).norm() > p_.goal_tolerance_m) d.stuck.push_back(static_cast<int>(i));
  }
  if (slow) {
    d.reason = fmt::format("every speed below {} m/s since t = {}", p_.deadlock_speed_m_s, slow_since_);
  } else if (stalled) {
    d.reason =
        fmt::format("no unarrived robot got {} m closer to its goal in {} s", p_.progress_min_m, p_.progress_window_s);
  } else {
    d.reason = fmt::format(
        "no unarrived robot's approach to its goal over the last {} s, continued geometrically, reaches {} m in {} s",
        p_.stall_window_s, p_.progress_min_m, p_.progress_window_s);
  }
  return d;
}

}  // namespace certnav
