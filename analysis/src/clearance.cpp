#include "certnav/analysis/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace certnav {

double ClearanceSnapshot::min_obstacle() const {
  return obstacle_m.empty() ? std::numeric_limits<double>::infinity()
                            : *std::min_element(obstacle_m.begin(), obstacle_m.end());
}

int ClearanceSnapshot::min_obstacle_robot() const {
  return obstacle_m.empty() ? -1
                            : static_cast<int>(std::min_element(obstacle_m.begin(), obstacle_m.end()) - obstacle_m.begin());
}

namespace {
// ‖p − q‖ − s, rounded down by a relative 4 ulp: a lower bound of the exact real value.
double pair_clearance_lower(const Vec2& p, const Vec2& q, double s) {
  const double d = (p - q).norm() - s;
  return d - 4.0 * std::numeric_limits<double>::epsilon() * ((p - q).norm() + s);
}
}  // namespace

namespace {
void robot_pairs(ClearanceSnapshot& c, const std::vector<Vec2>& x, const std::vector<double>& radii);
}  // namespace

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
  robot_pairs(c, x, radii);
  return c;
}

ClearanceCache::ClearanceCache(const ObstacleGeometry& geometry, std::size_t robots, double skin_m)
    : geometry_(geometry), skin_m_(skin_m), entries_(robots) {}

ClearanceSnapshot ClearanceCache::measure(const std::vector<Vec2>& x, const std::vector<double>& radii) {
  ClearanceSnapshot c;
  c.obstacle_m.resize(x.size());
  c.obstacle_witness_segment.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    Entry& e = entries_[i];
    if (!e.valid || (x[i] - e.anchor).norm() > skin_m_) {
      // Re-anchor: D from a full query, then every segment whose box comes within D + 2m.
      const double reach = geometry_.distance(x[i]).upper_m;
      e.anchor = x[i];
      e.candidates = geometry_.segments_near({x[i], x[i]}, reach + 2.0 * skin_m_);
      e.valid = true;
    }
    DistanceBound d = geometry_.distance_among(x[i], e.candidates);
    d.lower_m = std::nextafter(d.lower_m - radii[i], -std::numeric_limits<double>::infinity());
    c.obstacle_m[i] = d.lower_m;
    c.obstacle_witness_segment[i] = d.segment;
  }
  robot_pairs(c, x, radii);
  return c;
}

namespace {
void robot_pairs(ClearanceSnapshot& c, const std::vector<Vec2>& x, const std::vector<double>& radii) {
  // Pairs by increasing x: once the x-gap alone exceeds the best clearance plus radii, stop.
  std::vector<std::size_t> order(x.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a].x() < x[b].x() || (x[a].x() == x[b].x() && a < b); });
  const double r_max = radii.empty() ? 0.0 : *std::max_element(radii.begin(), radii.end());
  for (std::size_t a = 0; a < order.size(); ++a) {
    for (std::size_t b = a + 1; b < order.size(); ++b) {
      const std::size_t i = order[a], j = order[b];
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
}  // namespace

double polynomial_reach(const std::vector<Vec2>& derivatives, double h) {
  double reach = 0.0;
  double factor = 1.0;  // hᵏ/k!
  for (std::size_t k = 0; k < derivatives.size(); ++k) {
    factor *= h / static_cast<double>(k + 1);
    reach += derivatives[k].norm() * factor;
  }
  return reach * (1.0 + 1e-12) + 1e-15;  // covers the rounding of this sum
}

BetweenSteps clearance_between(const ClearanceSnapshot& a, const ClearanceSnapshot& b,
                               const std::vector<double>& reach, const std::vector<Vec2>& x_a,
                               const std::vector<Vec2>& x_b, const std::vector<double>& radii) {
  BetweenSteps out{std::numeric_limits<double>::infinity(), -1, std::numeric_limits<double>::infinity(), -1, -1};
  const std::size_t n = reach.size();
  // ‖x(t) − x(t_b)‖ ≤ D and ‖x(t) − x(t_a)‖ ≤ 2D, clearance 1-Lipschitz in each centre.
  const auto lower_bound = [](double ca, double cb, double d) { return std::max(cb - d, ca - 2.0 * d); };
  for (std::size_t i = 0; i < n; ++i) {
    const double lower = lower_bound(a.obstacle_m[i], b.obstacle_m[i], reach[i]);
    if (lower < out.obstacle_m) {
      out.obstacle_m = lower;
      out.obstacle_robot = static_cast<int>(i);
    }
  }
  const double r_max = radii.empty() ? 0.0 : *std::max_element(radii.begin(), radii.end());
  const double t_max = reach.empty() ? 0.0 : 2.0 * *std::max_element(reach.begin(), reach.end());
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      // Skip pairs whose clearance at both ends exceeds what any travel could consume.
      if ((x_a[i] - x_a[j]).norm() - 2.0 * r_max > 2.0 * t_max + out.robot_m) continue;
      const double ca = pair_clearance_lower(x_a[i], x_a[j], radii[i] + radii[j]);
      const double cb = pair_clearance_lower(x_b[i], x_b[j], radii[i] + radii[j]);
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
