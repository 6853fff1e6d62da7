#include "certnav/planner/subset_order.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace certnav {

SubsetOrder::SubsetOrder(const std::vector<Vec2>& positions, const std::vector<Vec2>& goals,
                         const std::vector<bool>& arrived, std::size_t k, const std::vector<int>& blockers) {
  const std::size_t n = positions.size();
  std::vector<double> score(n);
  double worst_unarrived = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!arrived[i]) worst_unarrived = std::max(worst_unarrived, (positions[i] - goals[i]).norm());
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!arrived[i]) {
      score[i] = (positions[i] - goals[i]).norm();
    } else if (const auto b = std::find(blockers.begin(), blockers.end(), static_cast<int>(i)); b != blockers.end()) {
      // After every unarrived robot, before every other arrived one: a blocker, in the given order.
      score[i] =
          1.0 + worst_unarrived + 1e-3 * static_cast<double>(b - blockers.begin() + 1) / static_cast<double>(n + 1);
    } else {
      // After every unarrived robot and every blocker: offset by the largest unarrived score, then by proximity.
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < n; ++j) {
        if (!arrived[j]) nearest = std::min(nearest, (positions[i] - positions[j]).norm());
      }
      score[i] = 1.0 + worst_unarrived + (blockers.empty() ? 0.0 : 1.0) + (std::isfinite(nearest) ? nearest : 0.0);
    }
  }
  ranked_.resize(n);
  std::iota(ranked_.begin(), ranked_.end(), 0);
  std::stable_sort(ranked_.begin(), ranked_.end(), [&](int a, int b) {
    return score[static_cast<std::size_t>(a)] < score[static_cast<std::size_t>(b)];
  });
  for (int r : ranked_) scores_.push_back(score[static_cast<std::size_t>(r)]);
  unarrived_ = static_cast<int>(std::count(arrived.begin(), arrived.end(), false));
  if (k == 0 || k > n || unarrived_ == 0) return;
  std::vector<int> first(k);
  std::iota(first.begin(), first.end(), 0);
  queue_.push({this->score(first), first});
  seen_.insert(first);
}

double SubsetOrder::score(const std::vector<int>& ranks) const {
  double s = 0.0;
  for (int r : ranks) s += scores_[static_cast<std::size_t>(r)];
  return s;
}

std::optional<std::vector<int>> SubsetOrder::next() {
  if (queue_.empty()) return std::nullopt;
  const Node node = queue_.top();
  queue_.pop();
  // Successors: move one element one rank down when that keeps the combination strictly increasing.
  const int n = static_cast<int>(ranked_.size());
  for (std::size_t p = 0; p < node.ranks.size(); ++p) {
    std::vector<int> succ = node.ranks;
    ++succ[p];
    const int limit = p + 1 < succ.size() ? succ[p + 1] : n;
    if (succ[p] >= limit) continue;
    // The unarrived robots hold the first ranks; a combination whose first rank is past them (and all
    // its successors) has no unarrived robot and could not bring S closer to its goals: never produced.
    if (succ[0] >= unarrived_) continue;
    if (seen_.insert(succ).second) queue_.push({score(succ), succ});
  }
  std::vector<int> robots;
  for (int r : node.ranks) robots.push_back(ranked_[static_cast<std::size_t>(r)]);
  std::sort(robots.begin(), robots.end());
  return robots;
}

EscapeSchedule::EscapeSchedule(std::vector<Vec2> positions, std::vector<Vec2> goals, std::vector<bool> arrived,
                               std::size_t initial_robots, double initial_timeout_s, std::size_t per_level,
                               std::function<std::vector<int>()> blockers)
    : positions_(std::move(positions)),
      goals_(std::move(goals)),
      arrived_(std::move(arrived)),
      per_level_(per_level),
      first_level_(std::max<std::size_t>(1, initial_robots)),
      level_(first_level_),
      time_limit_s_(initial_timeout_s),
      blockers_of_(std::move(blockers)) {}

std::optional<EscapeSchedule::Attempt> EscapeSchedule::next() {
  const std::size_t n = positions_.size();
  while (level_ <= n) {
    if (!order_) {
      const std::size_t k = singles_ ? 1 : level_;
      if (k > 1 && !blockers_) blockers_ = blockers_of_ ? blockers_of_() : std::vector<int>{};
      order_.emplace(positions_, goals_, arrived_, k, k > 1 ? *blockers_ : std::vector<int>{});
    }
    if (singles_ || offered_ < per_level_) {
      if (auto robots = order_->next()) {
        if (!singles_) ++offered_;
        return Attempt{std::move(*robots), time_limit_s_};
      }
    }
    order_.reset();
    if (singles_) {
      singles_ = false;  // then the subsets of exactly level_ robots
      continue;
    }
    // The next level: one more robot allowed, twice the time, the single robots first.
    ++level_;
    offered_ = 0;
    time_limit_s_ *= 2.0;
    singles_ = level_ > 1;
  }
  return std::nullopt;
}

}  // namespace certnav
