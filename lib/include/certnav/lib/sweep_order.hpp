#pragma once
// Points ordered by x (ties by index), kept from one call to the next: a sweep over that order visits,
// for each point, only the points whose x lies within a window, which is what the field's neighbour
// search and the monitors' pair clearances need. Positions move little between the evaluations of one
// run, so sorting from the previous order (insertion sort) costs O(N + displacements), not O(N log N).
// The order is the unique sorted permutation by (x, index), whatever the previous order was; positions
// that are not finite make `sort` return false (a caller then falls back to its all-pairs loop).

#include "certnav/lib/types.hpp"

#include <vector>

namespace certnav {

class SweepOrder {
 public:
  /// \brief Orders the points by (x, index) from the previous order. False when some x is not finite
  /// (the order is then unspecified).
  bool sort(const std::vector<Vec2>& x);
  /// \brief The point at each rank.
  [[nodiscard]] const std::vector<int>& order() const { return order_; }
  /// \brief The rank of each point.
  [[nodiscard]] const std::vector<int>& rank() const { return rank_; }

  /// \brief Every pair i < j whose x differ by at most `window` (possibly more, never fewer), sorted by
  /// (i, j), into `out`. Requires a successful `sort(x)`.
  void pairs_within(const std::vector<Vec2>& x, double window, std::vector<std::pair<int, int>>& out) const;
  /// \brief The points j > i whose x differ from x_i by at most `window` (possibly more, never fewer),
  /// in increasing j, into `out`. Requires a successful `sort(x)`.
  void later_within(const std::vector<Vec2>& x, int i, double window, std::vector<int>& out) const;

 private:
  std::vector<int> order_;
  std::vector<int> rank_;
};

}  // namespace certnav
