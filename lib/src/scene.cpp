#include "certnav/lib/scene.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"
#include "certnav/lib/obstacle_geometry.hpp"
#include "certnav/lib/world_limits.hpp"

#include <fmt/format.h>

#include <filesystem>

namespace certnav {
namespace {

nlohmann::json to_json(const Vec2& p) { return nlohmann::json::array({p.x(), p.y()}); }
nlohmann::json to_json(const Box& b) { return {{"min", to_json(b.min)}, {"max", to_json(b.max)}}; }
nlohmann::json to_json(const Ring& ring) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : ring) out.push_back(to_json(p));
  return out;
}

Ring read_simple_ring(JsonObjectReader& reader, const std::string& key) {
  Ring ring = reader.ring(key);
  if (!ring_is_simple(ring)) {
    throw InputError(reader.file(), reader.field(key),
                     "a simple polygon ring (no self-intersections, no repeated vertices)");
  }
  return ring;
}

void read_obstacles(JsonObjectReader& reader, Scene& scene) {
  if (reader.has("polygons")) {
    const auto& polygons = reader.array("polygons");
    for (std::size_t i = 0; i < polygons.size(); ++i) {
      JsonObjectReader p(polygons[i], reader.file(), reader.element_path("polygons", i));
      Polygon polygon;
      polygon.outer = read_simple_ring(p, "outer");
      if (p.has("holes")) {
        const auto& holes = p.array("holes");
        for (std::size_t h = 0; h < holes.size(); ++h) {
          const std::string field = p.element_path("holes", h);
          if (!holes[h].is_array() || holes[h].size() < 3) {
            throw InputError(reader.file(), field, "a ring of at least 3 points [x, y]");
          }
          Ring ring;
          for (std::size_t k = 0; k < holes[h].size(); ++k) {
            ring.push_back(
                JsonObjectReader::to_position(holes[h][k], reader.file(), field + "[" + std::to_string(k) + "]"));
          }
          if (!ring_is_simple(ring)) throw InputError(reader.file(), field, "a simple polygon ring");
          polygon.holes.push_back(std::move(ring));
        }
      }
      p.finish();
      scene.polygons.push_back(std::move(polygon));
    }
  }
  if (reader.has("circles")) {
    const auto& circles = reader.array("circles");
    for (std::size_t i = 0; i < circles.size(); ++i) {
      JsonObjectReader c(circles[i], reader.file(), reader.element_path("circles", i));
      // (the radius within the coordinates' range too: the disc's squared margins stay finite)
      Disc disc{c.position("center"), c.positive("radius_m")};
      if (disc.radius_m > WorldLimits::kMaxCoordinate_m) {
        throw InputError(reader.file(), c.field("radius_m"),
                         fmt::format("a radius of at most {} m", WorldLimits::kMaxCoordinate_m),
                         fmt::format("{}", disc.radius_m));
      }
      c.finish();
      scene.circles.push_back(disc);
    }
  }
  reader.finish();
}

}  // namespace

Polygon workspace_walls(const Box& workspace) {
  const Vec2 lo = workspace.min, hi = workspace.max, t(kWorkspaceWall_m, kWorkspaceWall_m);
  const Vec2 a = lo - t, b = hi + t;
  // outer counter-clockwise, the hole (the workspace itself) clockwise
  return Polygon{{{a.x(), a.y()}, {b.x(), a.y()}, {b.x(), b.y()}, {a.x(), b.y()}},
                 {{{lo.x(), lo.y()}, {lo.x(), hi.y()}, {hi.x(), hi.y()}, {hi.x(), lo.y()}}}};
}

Scene scene_from_json(const nlohmann::json& document, const std::string& file, int parameter_defaults) {
  JsonObjectReader root(document, file, "");
  Scene scene;
  scene.file = file;
  scene.parameters = default_parameters(parameter_defaults);
  if (root.has("format")) {
    const std::string format = root.string("format");
    if (format != "certnav-scene/1") throw InputError(file, "format", "\"certnav-scene/1\"", "\"" + format + "\"");
  }
  scene.name = root.has("name") ? root.string("name") : std::filesystem::path(file).stem().string();
  if (root.has("description")) scene.description = root.string("description");
  bool walls = false;
  if (root.has("workspace")) {
    JsonObjectReader w = root.object("workspace");
    walls = w.has("walls") && w.boolean("walls");
    scene.workspace = w.as_box();
  }
  if (root.has("obstacles")) {
    JsonObjectReader obstacles = root.object("obstacles");
    read_obstacles(obstacles, scene);
  }
  // (written out as the polygon it is: a resolved scene re-read has the same obstacles, no second frame)
  if (walls) scene.polygons.push_back(workspace_walls(*scene.workspace));
  if (root.has("map")) {
    JsonObjectReader m = root.object("map");
    MapReference ref;
    ref.yaml = m.string("yaml");
    const std::filesystem::path yaml(ref.yaml);
    ref.yaml_path = yaml.is_absolute() ? yaml.string() : (std::filesystem::path(file).parent_path() / yaml).string();
    if (m.has("crop")) ref.crop = m.box("crop");
    if (m.has("seed_point")) ref.seed_point = m.position("seed_point");
    m.finish();
    scene.map = ref;
  }
  if (!scene.map && !scene.workspace) {
    root.missing("workspace", "a workspace box {\"min\": [x, y], \"max\": [x, y]} (required without a map)");
  }
  if (root.has("robots")) {
    const auto& robots = root.array("robots");
    for (std::size_t i = 0; i < robots.size(); ++i) {
      JsonObjectReader r(robots[i], file, root.element_path("robots", i));
      RobotSpec robot;
      robot.radius_m = r.positive("radius_m");
      robot.start = r.position("start");
      robot.goal = r.position("goal");
      if (r.has("label")) robot.label = r.string("label");
      r.finish();
      scene.robots.push_back(robot);
    }
  }
  if (root.has("parameters")) {
    JsonObjectReader p = root.object("parameters");
    scene.parameters = parameters_from_json(p, scene.parameters);
  }
  // A goal tolerance as large as a robot would let a robot "arrive" without reaching its goal's disc, which
  // empties the claim of success: refused.
  const double tolerance = scene.parameters.executive.goal_tolerance_m;
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    if (!(tolerance < scene.robots[i].radius_m)) {
      throw InputError(
          file, "parameters.executive.goal_tolerance_m",
          fmt::format("a tolerance below every robot's radius (robot {}: {} m)", i, scene.robots[i].radius_m),
          fmt::format("{}", tolerance));
    }
  }
  // A scene.resolved.json (of a run or of approx) is a scene too: its "resolved" member holds the
  // import's figures for readers, recomputed from the rest whenever the scene is prepared.
  if (root.has("resolved")) (void)root.object("resolved");
  root.finish();
  return scene;
}

Scene load_scene(const std::string& path, int parameter_defaults) {
  return scene_from_json(parse_json_file(path), path, parameter_defaults);
}

Scene scene_from_ros_map(const std::string& yaml_path) {
  Scene scene;
  scene.file = yaml_path;
  scene.name = std::filesystem::path(yaml_path).stem().string();
  MapReference ref;
  ref.yaml = yaml_path;
  ref.yaml_path = yaml_path;
  scene.map = ref;
  return scene;
}

nlohmann::json scene_to_json(const Scene& scene, NeutralValues neutral) {
  nlohmann::json out;
  out["format"] = "certnav-scene/1";
  out["name"] = scene.name;
  out["description"] = scene.description;
  if (scene.workspace) out["workspace"] = to_json(*scene.workspace);
  nlohmann::json polygons = nlohmann::json::array();
  for (const Polygon& p : scene.polygons) {
    nlohmann::json holes = nlohmann::json::array();
    for (const Ring& h : p.holes) holes.push_back(to_json(h));
    polygons.push_back({{"outer", to_json(p.outer)}, {"holes", holes}});
  }
  nlohmann::json circles = nlohmann::json::array();
  for (const Disc& c : scene.circles) circles.push_back({{"center", to_json(c.center)}, {"radius_m", c.radius_m}});
  out["obstacles"] = {{"polygons", polygons}, {"circles", circles}};
  if (scene.map) {
    nlohmann::json m{{"yaml", scene.map->yaml}};
    if (scene.map->crop) m["crop"] = to_json(*scene.map->crop);
    if (scene.map->seed_point) m["seed_point"] = to_json(*scene.map->seed_point);
    out["map"] = m;
  }
  out["robots"] = robots_to_json(scene.robots);
  out["parameters"] = parameters_to_json(scene.parameters, neutral);
  return out;
}

nlohmann::json robots_to_json(const std::vector<RobotSpec>& robots) {
  nlohmann::json out = nlohmann::json::array();
  for (const RobotSpec& r : robots) {
    nlohmann::json robot{{"radius_m", r.radius_m}, {"start", to_json(r.start)}, {"goal", to_json(r.goal)}};
    if (!r.label.empty()) robot["label"] = r.label;
    out.push_back(robot);
  }
  return out;
}

void keep_first_robots(Scene& scene, std::size_t n) {
  if (n == 0 || n > scene.robots.size()) {
    throw InputError(scene.file, "--robots", "a count in [1, " + std::to_string(scene.robots.size()) + "]",
                     std::to_string(n));
  }
  scene.robots.resize(n);
}

}  // namespace certnav
