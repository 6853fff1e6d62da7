#pragma once
// A yardstick for makespans where no plan of all robots exists to compare with (DESIGN §2): no robot can
// arrive (come within the goal tolerance) sooner than its shortest way there at the highest speed it
// reaches, so the largest of those times over the robots is a bound below on the makespan — as good as
// the top speed measured (bench takes it at the trace's rows; between them a robot may be a little
// faster). The way's length is taken on the route grid (route_blockers.hpp), no other robot in the way:
// its cheapest route's octile length, divided by 1/cos(π/8), the most an 8-neighbour grid overstates a
// straight line. It is a grid's length, so a bound below only up to the cells the grid's conservative
// blocking takes from a narrow passage.

#include "certnav/lib/obstacle_geometry.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/types.hpp"

#include <vector>

namespace certnav {

/// \brief Each robot's route length bound from its start to its goal (see above) on a grid of cells of
/// `cell_m` whose centres keep its radius from the obstacles; infinity where the grid has no route.
std::vector<double> route_length_bounds(const ObstacleGeometry& geometry, const Box& workspace,
                                        const std::vector<RobotSpec>& robots, double cell_m);

/// \brief The makespan bound: the largest over the robots of (route_lengths[i] − goal_tolerance_m) /
/// top_speeds[i] (a robot arrives within the tolerance; one already there counts 0); NaN when a robot that
/// must move never did (top speed 0) or has no route. The top speeds are the run's, as measured (bench: at
/// the trace's rows), so the bound is as good as they are.
double makespan_bound(const std::vector<double>& route_lengths, const std::vector<double>& top_speeds,
                      double goal_tolerance_m);

}  // namespace certnav
