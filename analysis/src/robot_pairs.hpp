#pragma once
// The robot-pair part of a clearance snapshot, shared by measure_clearances and ClearanceCache.

#include "certnav/analysis/clearance.hpp"

namespace certnav::detail {

/// \brief min over pairs of ‖x_i − x_j‖ − r_i − r_j (a lower bound) into c.robot_m / robot_a / robot_b,
/// visiting the pairs in the sweep's (x, index) order and stopping once the x-gap alone exceeds the best.
void robot_pairs(ClearanceSnapshot& c, const std::vector<Vec2>& x, const std::vector<double>& radii, SweepOrder& sweep);

/// \brief ‖p − q‖ − s, rounded down by a relative 4 ulp: a lower bound of the exact real value.
double pair_clearance_lower(const Vec2& p, const Vec2& q, double s);

}  // namespace certnav::detail
