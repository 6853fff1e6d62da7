#include "certnav/lib/sweep_order.hpp"

#include <algorithm>
#include <cmath>

namespace certnav {

bool SweepOrder::sort(const std::vector<Vec2>& x) {
  const int n = static_cast<int>(x.size());
  if (static_cast<int>(order_.size()) != n) {
    order_.resize(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) order_[static_cast<std::size_t>(k)] = k;
  }
  for (const Vec2& p : x) {
    if (!std::isfinite(p.x())) return false;
  }
  const auto before = [&](int a, int b) {
    const double xa = x[static_cast<std::size_t>(a)].x(), xb = x[static_cast<std::size_t>(b)].x();
    return xa < xb || (xa == xb && a < b);
  };
  // Insertion sort: (x, index) is a strict total order on finite x, so the result is the sorted permutation.
  for (std::size_t k = 1; k < order_.size(); ++k) {
    const int moving = order_[k];
    std::size_t slot = k;
    for (; slot > 0 && before(moving, order_[slot - 1]); --slot) order_[slot] = order_[slot - 1];
    order_[slot] = moving;
  }
  rank_.resize(order_.size());
  for (std::size_t r = 0; r < order_.size(); ++r) rank_[static_cast<std::size_t>(order_[r])] = static_cast<int>(r);
  return true;
}

void SweepOrder::pairs_within(const std::vector<Vec2>& x, double window, std::vector<std::pair<int, int>>& out) const {
  out.clear();
  for (std::size_t a = 0; a < order_.size(); ++a) {
    const int i = order_[a];
    const double xi = x[static_cast<std::size_t>(i)].x();
    for (std::size_t b = a + 1; b < order_.size() && x[static_cast<std::size_t>(order_[b])].x() - xi <= window; ++b) {
      const int j = order_[b];
      out.emplace_back(std::min(i, j), std::max(i, j));
    }
  }
  std::sort(out.begin(), out.end());
}

void SweepOrder::later_within(const std::vector<Vec2>& x, int i, double window, std::vector<int>& out) const {
  out.clear();
  const double xi = x[static_cast<std::size_t>(i)].x();
  const auto r = static_cast<std::size_t>(rank_[static_cast<std::size_t>(i)]);
  for (std::size_t b = r + 1; b < order_.size() && x[static_cast<std::size_t>(order_[b])].x() - xi <= window; ++b) {
    if (order_[b] > i) out.push_back(order_[b]);
  }
  for (std::size_t b = r; b-- > 0 && xi - x[static_cast<std::size_t>(order_[b])].x() <= window;) {
    if (order_[b] > i) out.push_back(order_[b]);
  }
  std::sort(out.begin(), out.end());
}

}  // namespace certnav
