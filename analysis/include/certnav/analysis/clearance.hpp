#pragma once
// Clearance tools of the safety monitor and of `certnav check` (DESIGN §4): exact clearances of the
// robot discs at one instant, a Verlet-list cache for robots that move a little between calls, and
// rigorous lower bounds between two steps.
//
// Between steps t_a < t_b: a lower bound from the clearances at the ends and a proven bound
// D_i ≥ sup_{t∈[t_a,t_b]} ‖x_i(t) − x_i(t_b)‖ on the integrator's own trajectory (its interpolating
// polynomial, from its derivatives at t_b: D_i = Σ_{k≥1} ‖x_i^(k)(t_b)‖ hᵏ/k!). Clearance is
// 1-Lipschitz in each centre, so c(t) ≥ max(c_b − D, c_a − 2D) with D = D_i (obstacles) or
// D_i + D_j (pairs).

#include "certnav/lib/obstacle_geometry.hpp"
#include "certnav/lib/sweep_order.hpp"
#include "certnav/lib/types.hpp"

#include <vector>

namespace certnav {

/// \brief Exact clearances of every robot at one instant.
struct ClearanceSnapshot {
  std::vector<double> obstacle_m;  ///< per robot: rigorous lower bound of dist(A_i, O)
  std::vector<int> obstacle_witness_segment;
  double robot_m = 1e300;  ///< min over pairs of ‖x_i − x_j‖ − r_i − r_j (lower bound)
  int robot_a = -1, robot_b = -1;
  [[nodiscard]] double min_obstacle() const;
  [[nodiscard]] int min_obstacle_robot() const;
};

/// \brief Clearances of the robot discs (centres x, radii r) at one instant, with exact geometry.
ClearanceSnapshot measure_clearances(const ObstacleGeometry& geometry, const std::vector<Vec2>& x,
                                     const std::vector<double>& radii);

/// \brief The same clearances for robots that move a little between calls (one per accepted step):
/// per robot, a list of the segments within D + 2m of an anchor point p₀, where D bounds dist(p₀, O).
/// While the robot stays within m of p₀, every segment within dist(p, O) ≤ D + m of p is within
/// D + 2m of p₀, so the list is complete and the distance over it is exact (a Verlet list).
/// The list is kept sorted by each segment's box distance b_k from p₀, and a call evaluates only the
/// segments of its prefix b_k ≤ U + ‖p − p₀‖ + 2μ whose box is within U + 2μ of p, U the double-precision
/// distance to the last call's nearest segment and μ = 1e-6 (1 + coordinate scale), far above every
/// rounding: any other segment is farther from p than that one by more than its enclosure's width, so
/// it can set neither end of the minimum nor be the witness. Those segments, in segment order, give
/// the bits the whole list gives.
class ClearanceCache {
 public:
  ClearanceCache(const ObstacleGeometry& geometry, std::size_t robots, double skin_m = 0.1);
  ClearanceSnapshot measure(const std::vector<Vec2>& x, const std::vector<double>& radii);

 private:
  struct Entry {
    bool valid = false;
    Vec2 anchor{0.0, 0.0};
    std::vector<std::pair<double, int>> by_reach;  ///< (b_k, segment k), ascending
    double scale = 0.0;                            ///< bounds |coordinates| of p, p₀ and the segments
    int witness = -1;                              ///< the nearest segment at the last call, or −1
  };
  void anchor(Entry& e, const Vec2& p) const;
  void shortlist(const Entry& e, const Vec2& p);

  const ObstacleGeometry& geometry_;
  double skin_m_;
  std::vector<Entry> entries_;
  std::vector<int> shortlist_;  // scratch: the segments one call evaluates
  SweepOrder sweep_;            // the robots by x, for the pairs
};

/// \brief sup over τ ∈ [−h, 0] of ‖p(t_b + τ) − p(t_b)‖ for the polynomial p with derivatives
/// `derivatives[k-1]` = p^(k)(t_b), k = 1..q: Σ_k ‖p^(k)‖ hᵏ/k!, rounded up.
double polynomial_reach(const std::vector<Vec2>& derivatives, double h);

/// \brief Lower bounds on the clearances between two steps (min over robots; min over pairs).
struct BetweenSteps {
  double obstacle_m;
  int obstacle_robot;
  double robot_m;
  int robot_a, robot_b;
};
/// \param reach per robot, D_i ≥ sup over the step of ‖x_i(t) − x_i(t_b)‖.
BetweenSteps clearance_between(const ClearanceSnapshot& a, const ClearanceSnapshot& b, const std::vector<double>& reach,
                               const std::vector<Vec2>& x_a, const std::vector<Vec2>& x_b,
                               const std::vector<double>& radii);
/// \brief The same bounds, bit for bit, visiting only the pairs an x-sweep of x_a (`sweep`, kept by the
/// caller across calls) cannot rule out.
BetweenSteps clearance_between(const ClearanceSnapshot& a, const ClearanceSnapshot& b, const std::vector<double>& reach,
                               const std::vector<Vec2>& x_a, const std::vector<Vec2>& x_b,
                               const std::vector<double>& radii, SweepOrder& sweep);

}  // namespace certnav
