#pragma once
// A scene made concrete: its map imported, the exact obstacle geometry built, the robots checked
// against the paper's assumptions (§II): starts clear of obstacles and of each other; goals with
// dist(g_i, O) > r_i + ν_o and ‖g_i − g_j‖ > r_i + r_j + ν; every disc inside the workspace; each goal
// outside the obstacles (on a map: in the free region connected to the starts); and each goal reachable
// by its robot's disc from its start through the obstacles' free space (reachability.hpp: refused only
// when proven unreachable, other robots ignored).

#include "certnav/lib/obstacle_geometry.hpp"
#include "certnav/lib/occupancy_map.hpp"
#include "certnav/lib/scene.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace certnav {

struct World {
  Box workspace;
  ObstacleGeometry geometry;
  std::optional<RosMapHeader> map_header;
  /// What the import read but did not apply (the map header's warnings), one line each for a person.
  /// Empty for most scenes; the commands print them on stderr, the outputs record them.
  std::vector<std::string> warnings;
};

/// \brief Hears each of the world's warnings as soon as the map is read, before the robot checks: a
/// start picked in the frame RViz shows (a yawed map rotated) fails them, and the warning says why.
using WarningSink = std::function<void(const std::string&)>;

/// \brief Imports and checks; InputError on any violated assumption (naming the robot field).
/// The map's warnings are also kept in World::warnings; a polygon scene whose free space reaches the
/// workspace's edge (open_workspace_edge) is warned about through `warn` only.
World build_world(const Scene& scene, const MapLimits& limits = {}, const WarningSink& warn = {});

/// \brief Where the free space reaches the workspace box's edge: the length of the edge outside every
/// obstacle (sampled every step_m) and one such point. The field's barriers keep the robots off the
/// obstacles only (DESIGN §1), so a robot pushed there leaves the workspace.
struct OpenEdge {
  double length_m = 0.0;
  Vec2 example{0.0, 0.0};
};
OpenEdge open_workspace_edge(const World& world, double step_m);
constexpr double kOpenEdgeStep_m = 0.05;

/// \brief The robot checks alone (used again by `certnav scene sample`).
void check_robots(const Scene& scene, const World& world);

/// \brief Import figures and the map header, for scene.resolved.json and approx.json; "warnings" only
/// when there are any, so that a scene without them writes the same bytes as before they existed.
nlohmann::json world_to_json(const World& world);

}  // namespace certnav
