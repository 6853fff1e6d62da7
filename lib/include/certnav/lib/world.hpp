#pragma once
// A scene made concrete: its map imported, the exact obstacle geometry built, the robots checked
// against the paper's assumptions (§II): starts clear of obstacles and of each other; goals with
// dist(g_i, O) > r_i + ν_o and ‖g_i − g_j‖ > r_i + r_j + ν; every disc inside the workspace; each goal
// in the free region its start is in.

#include "certnav/lib/obstacle_geometry.hpp"
#include "certnav/lib/occupancy_map.hpp"
#include "certnav/lib/scene.hpp"

#include <optional>

namespace certnav {

struct World {
  Box workspace;
  ObstacleGeometry geometry;
  std::optional<RosMapHeader> map_header;
};

/// \brief Imports and checks; InputError on any violated assumption (naming the robot field).
World build_world(const Scene& scene, const MapLimits& limits = {});

/// \brief The robot checks alone (used again by `certnav scene sample`).
void check_robots(const Scene& scene, const World& world);

/// \brief Import figures and the map header, for scene.resolved.json and approx.json.
nlohmann::json world_to_json(const World& world);

}  // namespace certnav
