#pragma once
// The scene model (docs/scene-format.md): workspace, obstacles (polygons with holes, circles, a ROS
// map with crop window), robots and every parameter. load_scene checks syntax, types and ranges;
// build_world (world.hpp) checks the geometry (starts and goals clear of obstacles and each other).

#include "certnav/lib/parameters.hpp"
#include "certnav/lib/types.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace certnav {

struct RobotSpec {
  double radius_m = 0.0;
  Vec2 start{0.0, 0.0};
  Vec2 goal{0.0, 0.0};
  std::string label;  ///< optional note, e.g. "hand-chosen: crosses door d3_404"
};

struct MapReference {
  std::string yaml;       ///< as written in the scene (relative to the scene file's folder)
  std::string yaml_path;  ///< resolved path
  std::optional<Box> crop;
  std::optional<Vec2> seed_point;
};

struct Scene {
  std::string file;  ///< where it was read from (for messages); empty for built-in scenes
  std::string name;
  std::string description;
  std::optional<Box> workspace;  ///< required without a map; with a map, the crop window is used
  std::vector<Polygon> polygons;
  std::vector<Disc> circles;
  std::optional<MapReference> map;
  std::vector<RobotSpec> robots;
  Parameters parameters;
};

/// \brief The walls a scene's `"workspace": {..., "walls": true}` adds: a frame of kWorkspaceWall_m
/// outside the box, so that the field's barriers keep the robots inside it (they see only obstacles).
constexpr double kWorkspaceWall_m = 0.2;
Polygon workspace_walls(const Box& workspace);

/// \brief Reads and checks a scene JSON file (exit code 2 material on any problem); absent parameters take
/// the defaults of edition `parameter_defaults` (parameters.hpp).
Scene load_scene(const std::string& path, int parameter_defaults = kParameterDefaults);

/// \brief Parses a scene from JSON already in memory; `file` names it in messages and anchors
/// relative map paths.
Scene scene_from_json(const nlohmann::json& document, const std::string& file,
                      int parameter_defaults = kParameterDefaults);

/// \brief A scene that is just a ROS map (for `certnav approx map.yaml`): no robots, no crop.
Scene scene_from_ros_map(const std::string& yaml_path);

/// \brief The scene as JSON, every value explicit (the body of scene.resolved.json).
nlohmann::json scene_to_json(const Scene& scene, NeutralValues neutral = NeutralValues::kOmitted);

/// \brief The "robots" array of a scene file.
nlohmann::json robots_to_json(const std::vector<RobotSpec>& robots);

/// \brief Keeps the first n robots (`--robots N`); n larger than the scene's count is an error.
void keep_first_robots(Scene& scene, std::size_t n);

}  // namespace certnav
