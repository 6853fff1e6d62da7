#include "certnav/planner/route_bound.hpp"

#include "certnav/planner/route_blockers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

namespace certnav {

std::vector<double> route_length_bounds(const ObstacleGeometry& geometry, const Box& workspace,
                                        const std::vector<RobotSpec>& robots, double cell_m) {
  // cos(π/8): a straight line of length L has an octile length of at most L / cos(π/8) on the grid.
  const double octile_excess = 1.0 / std::cos(std::numbers::pi / 8.0);
  std::map<double, RouteGrid> grids;  // one per radius
  std::vector<double> lengths;
  for (const RobotSpec& robot : robots) {
    auto grid = grids.find(robot.radius_m);
    if (grid == grids.end()) {
      grid = grids.try_emplace(robot.radius_m, geometry, workspace, robot.radius_m, cell_m, RouteSearch::kAStar).first;
    }
    const std::vector<Vec2> route = grid->second.route(robot.start, robot.goal, RouteObstacles{});
    if (route.empty()) {
      lengths.push_back(std::numeric_limits<double>::infinity());
      continue;
    }
    double length = 0.0;
    for (std::size_t k = 1; k < route.size(); ++k) length += (route[k] - route[k - 1]).norm();
    lengths.push_back(length / octile_excess);
  }
  return lengths;
}

double makespan_bound(const std::vector<double>& route_lengths, const std::vector<double>& top_speeds,
                      double goal_tolerance_m) {
  double bound = 0.0;
  for (std::size_t i = 0; i < route_lengths.size(); ++i) {
    const double way = route_lengths[i] - goal_tolerance_m;
    if (!(way > 0.0)) continue;  // (within the tolerance of its goal from the start)
    if (!(top_speeds[i] > 0.0) || !std::isfinite(way)) return std::numeric_limits<double>::quiet_NaN();
    bound = std::max(bound, way / top_speeds[i]);
  }
  return bound;
}

}  // namespace certnav
