#pragma once
// The robots of a deadlock that are in each other's way (the portfolio's first escape attempt,
// DESIGN §2): Alg. 2 grows its subsets one robot at a time and pays a whole planner budget for each
// subset that cannot move, and in a door, a junction or a corridor every subset smaller than the group
// that holds it is such a subset (four robots crossing a junction: eight single-robot EST calls, 29 s,
// before the pair that went). A centralized planner over that group alone solves these in milliseconds.
//
// A cluster grows from an unarrived robot: it takes in every robot whose disc lies on a member's
// cheapest route to its goal (the caller's `route_passes`, e.g. RouteGrid::blockers around all other
// robots) and every robot standing closer to a member than a robot's diameter could pass between
// them (gap < r_i + r_j), until no more join or it holds `max_size` robots. Seeds are the unarrived
// robots nearest their goals first; each robot joins at most one cluster. The cluster is a heuristic
// for which robots to plan together, never part of a certificate.

#include "certnav/lib/types.hpp"

#include <cstddef>
#include <functional>
#include <vector>

namespace certnav {

struct ClusterQuery {
  std::vector<Vec2> positions;
  std::vector<Vec2> goals;
  std::vector<double> radii;
  std::vector<bool> arrived;
  /// The other robots on robot i's cheapest route to its goal, in order (may be empty; unset: none).
  std::function<std::vector<int>(std::size_t i)> route_passes;
};

/// \brief Disjoint clusters of at least two robots with an unarrived robot each (robot indices,
/// ascending), in the order of their seeds; at most `max_clusters` of at most `max_size` robots.
std::vector<std::vector<int>> deadlock_clusters(const ClusterQuery& query, std::size_t max_size,
                                                std::size_t max_clusters);

}  // namespace certnav
