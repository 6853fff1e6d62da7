#include "certnav/analysis/clearance.hpp"
#include "robot_pairs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace certnav {

double ClearanceSnapshot::min_obstacle() const {
  return obstacle_m.empty() ? std::numeric_limits<double>::infinity()
                            : *std::min_element(obstacle_m.begin(), obstacle_m.end());
}

int ClearanceSnapshot::min_obstacle_robot() const {
  return obstacle_m.empty()
             ? -1
             : static_cast<int>(std::min_element(obstacle_m.begin(), obstacle_m.end()) - obstacle_m.begin());
}

namespace detail {

double pair_clearance_lower(const Vec2& p, const Vec2& q, double s) {
  const double d = (p - q).norm() - s;
  return d - 4.0 * std::numeric_limits<double>::epsilon() * ((p - q).norm() + s);
}

void robot_pairs(ClearanceSnapshot& c, const std::vector<Vec2>& x, const std::vector<double>& radii,
                 SweepOrder& sweep) {
  // Pairs by increasing x: once the x-gap alone exceeds the best clearance plus radii, stop.
  std::vector<int> sorted;
  if (!sweep.sort(x)) {  // (positions that are not finite: the order std::sort gave before the sweep)
    sorted.resize(x.size());
    for (std::size_t i = 0; i < sorted.size(); ++i) sorted[i] = static_cast<int>(i);
    std::sort(sorted.begin(), sorted.end(), [&](int a, int b) {
      const double xa = x[static_cast<std::size_t>(a)].x(), xb = x[static_cast<std::size_t>(b)].x();
      return xa < xb || (xa == xb && a < b);
    });
  }
  const std::vector<int>& order = sorted.empty() ? sweep.order() : sorted;
  const double r_max = radii.empty() ? 0.0 : *std::max_element(radii.begin(), radii.end());
  for (std::size_t a = 0; a < order.size(); ++a) {
    for (std::size_t b = a + 1; b < order.size(); ++b) {
      const auto i = static_cast<std::size_t>(order[a]), j = static_cast<std::size_t>(order[b]);
      if (x[j].x() - x[i].x() - 2.0 * r_max > c.robot_m) break;
      const double d = pair_clearance_lower(x[i], x[j], radii[i] + radii[j]);
      if (d < c.robot_m) {
        c.robot_m = d;
        c.robot_a = static_cast<int>(std::min(i, j));
        c.robot_b = static_cast<int>(std::max(i, j));
      }
    }
  }
}

}  // namespace detail

ClearanceSnapshot measure_clearances(const ObstacleGeometry& geometry, const std::vector<Vec2>& x,
                                     const std::vector<double>& radii) {
  ClearanceSnapshot c;
  c.obstacle_m.resize(x.size());
  c.obstacle_witness_segment.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const DistanceBound d = geometry.disc_clearance({x[i], radii[i]});
    c.obstacle_m[i] = d.lower_m;
    c.obstacle_witness_segment[i] = d.segment;
  }
  SweepOrder sweep;
  detail::robot_pairs(c, x, radii, sweep);
  return c;
}

double polynomial_reach(const std::vector<Vec2>& derivatives, double h) {
  double reach = 0.0;
  double factor = 1.0;  // hᵏ/k!
  for (std::size_t k = 0; k < derivatives.size(); ++k) {
    factor *= h / static_cast<double>(k + 1);
    reach += derivatives[k].norm() * factor;
  }
  return reach * (1.0 + 1e-12) + 1e-15;  // covers the rounding of this sum
}

namespace {

// ‖x(t) − x(t_b)‖ ≤ D and ‖x(t) − x(t_a)‖ ≤ 2D, clearance 1-Lipschitz in each centre.
double lower_bound(double ca, double cb, double d) { return std::max(cb - d, ca - 2.0 * d); }

BetweenSteps obstacles_between(const ClearanceSnapshot& a, const ClearanceSnapshot& b,
                               const std::vector<double>& reach) {
  BetweenSteps out{std::numeric_limits<double>::infinity(), -1, std::numeric_limits<double>::infinity(), -1, -1};
  for (std::size_t i = 0; i < reach.size(); ++i) {
    const double lower = lower_bound(a.obstacle_m[i], b.obstacle_m[i], reach[i]);
    if (lower < out.obstacle_m) {
      out.obstacle_m = lower;
      out.obstacle_robot = static_cast<int>(i);
    }
  }
  return out;
}

// The x-window outside which a pair certainly fails the test `‖x_i − x_j‖ − 2 r_max > 2 t_max + best`
// (its norm is at least its x-gap; the slack, a relative 1e-9, is far above the test's rounding);
// infinite when no finite window holds every pair the test keeps (best infinite, or NaN).
double pair_window(double r_max, double t_max, double best) {
  const double window = 2.0 * r_max + 2.0 * t_max + best + 1e-9 * (1.0 + 2.0 * r_max + 2.0 * t_max + std::fabs(best));
  return window < std::numeric_limits<double>::infinity() ? window : std::numeric_limits<double>::infinity();
}

}  // namespace

BetweenSteps clearance_between(const ClearanceSnapshot& a, const ClearanceSnapshot& b, const std::vector<double>& reach,
                               const std::vector<Vec2>& x_a, const std::vector<Vec2>& x_b,
                               const std::vector<double>& radii) {
  SweepOrder sweep;
  return clearance_between(a, b, reach, x_a, x_b, radii, sweep);
}

// Pairs (i, j), i < j, in that order, as a double loop over every pair would visit them, skipping each
// pair whose clearance at both ends exceeds what any travel could consume; the sweep leaves out only
// pairs that skip would drop at their turn (the best so far only decreases), so the bounds, the pair
// named and the order of the comparisons are those of the double loop.
BetweenSteps clearance_between(const ClearanceSnapshot& a, const ClearanceSnapshot& b, const std::vector<double>& reach,
                               const std::vector<Vec2>& x_a, const std::vector<Vec2>& x_b,
                               const std::vector<double>& radii, SweepOrder& sweep) {
  BetweenSteps out = obstacles_between(a, b, reach);
  const std::size_t n = reach.size();
  const double r_max = radii.empty() ? 0.0 : *std::max_element(radii.begin(), radii.end());
  const double t_max = reach.empty() ? 0.0 : 2.0 * *std::max_element(reach.begin(), reach.end());
  const bool swept = sweep.sort(x_a);
  std::vector<int> later;
  for (std::size_t i = 0; i < n; ++i) {
    const double window = pair_window(r_max, t_max, out.robot_m);
    if (swept && window < std::numeric_limits<double>::infinity()) {
      sweep.later_within(x_a, static_cast<int>(i), window, later);
    } else {
      later.clear();
      for (std::size_t j = i + 1; j < n; ++j) later.push_back(static_cast<int>(j));
    }
    for (const int jj : later) {
      const auto j = static_cast<std::size_t>(jj);
      if ((x_a[i] - x_a[j]).norm() - 2.0 * r_max > 2.0 * t_max + out.robot_m) continue;
      const double ca = detail::pair_clearance_lower(x_a[i], x_a[j], radii[i] + radii[j]);
      const double cb = detail::pair_clearance_lower(x_b[i], x_b[j], radii[i] + radii[j]);
      const double lower = lower_bound(ca, cb, reach[i] + reach[j]);
      if (lower < out.robot_m) {
        out.robot_m = lower;
        out.robot_a = static_cast<int>(i);
        out.robot_b = static_cast<int>(j);
      }
    }
  }
  return out;
}

}  // namespace certnav
