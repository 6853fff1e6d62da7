#include "certnav/lib/world.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/map_ranges.hpp"
#include "certnav/lib/reachability.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace certnav {
namespace {

std::string robot_field(std::size_t i, const char* what) { return fmt::format("robots[{}].{}", i, what); }

void check_inside_workspace(const Scene& scene, const Box& ws, std::size_t i, const char* what, const Vec2& p,
                            double r) {
  if (!ws.contains(p, r)) {
    throw InputError(scene.file, robot_field(i, what),
                     fmt::format("a disc of radius {} inside the workspace [{}, {}] x [{}, {}]", r, ws.min.x(),
                                 ws.max.x(), ws.min.y(), ws.max.y()),
                     fmt::format("[{}, {}]", p.x(), p.y()));
  }
}

}  // namespace

void check_robots(const Scene& scene, const World& world) {
  const auto& robots = scene.robots;
  const double nu = scene.parameters.assumptions.nu_m;
  const double nu_o = scene.parameters.assumptions.nu_o_m;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const RobotSpec& r = robots[i];
    check_inside_workspace(scene, world.workspace, i, "start", r.start, r.radius_m);
    check_inside_workspace(scene, world.workspace, i, "goal", r.goal, r.radius_m);
    const DistanceBound start = world.geometry.disc_clearance({r.start, r.radius_m});
    if (!(start.lower_m > 0.0)) {
      throw InputError(scene.file, robot_field(i, "start"),
                       fmt::format("a disc of radius {:.6g} m clear of every obstacle", r.radius_m),
                       fmt::format("[{}, {}] with clearance {:.4g} m (inside or touching an obstacle)", r.start.x(),
                                   r.start.y(), start.upper_m));
    }
    if (world.geometry.contains(r.goal)) {  // (on a map, free pockets no start reaches are obstacle)
      throw InputError(
          scene.file, robot_field(i, "goal"), "a point in the free space connected to the robots' starts",
          fmt::format("[{}, {}] lies in an obstacle or in a free pocket no start can reach", r.goal.x(), r.goal.y()));
    }
    const DistanceBound goal = world.geometry.distance(r.goal);
    if (!(goal.lower_m > r.radius_m + nu_o)) {
      throw InputError(scene.file, robot_field(i, "goal"),
                       fmt::format("dist(goal, obstacles) > r + nu_o = {:.6g} m (paper §II)", r.radius_m + nu_o),
                       fmt::format("[{}, {}] at {:.4g} m", r.goal.x(), r.goal.y(), goal.upper_m));
    }
    for (std::size_t j = 0; j < i; ++j) {
      const RobotSpec& o = robots[j];
      const double starts = (r.start - o.start).norm();
      if (!(starts > r.radius_m + o.radius_m)) {
        throw InputError(
            scene.file, robot_field(i, "start"),
            fmt::format("a start not overlapping robot {} (distance > {:.6g} m)", j, r.radius_m + o.radius_m),
            fmt::format("distance {:.4g} m", starts));
      }
      const double goals = (r.goal - o.goal).norm();
      if (!(goals > r.radius_m + o.radius_m + nu)) {
        throw InputError(scene.file, robot_field(i, "goal"),
                         fmt::format("a goal farther than r_i + r_j + nu = {:.6g} m from robot {}'s goal (paper §II)",
                                     r.radius_m + o.radius_m + nu, j),
                         fmt::format("distance {:.4g} m", goals));
      }
    }
  }
  // Last, once every start and goal is known to be a valid centre: each goal reachable by its disc.
  check_goals_reachable(scene, world);
}

constexpr double kMaxEdgeSamples = 20000.0;

OpenEdge open_workspace_edge(const World& world, double step_m) {
  OpenEdge open;
  const Box& w = world.workspace;
  const Vec2 corners[] = {w.min, {w.max.x(), w.min.y()}, w.max, {w.min.x(), w.max.y()}};
  for (int side = 0; side < 4; ++side) {
    const Vec2 a = corners[side], b = corners[(side + 1) % 4];
    // (at most kMaxEdgeSamples a side: a kilometre-wide workspace is sampled coarser, not for minutes)
    const int samples = static_cast<int>(std::clamp(std::ceil((b - a).norm() / step_m), 1.0, kMaxEdgeSamples));
    const double piece = (b - a).norm() / samples;
    for (int k = 0; k < samples; ++k) {
      const Vec2 p = a + ((k + 0.5) / samples) * (b - a);
      if (world.geometry.contains(p)) continue;
      if (open.length_m == 0.0) open.example = p;
      open.length_m += piece;
    }
  }
  return open;
}

World build_world(const Scene& scene, const MapLimits& limits, const WarningSink& warn) {
  std::optional<MapObstacles> map_obstacles;
  std::optional<RosMapHeader> header;
  Box workspace;
  if (scene.map) {
    const OccupancyMap map = load_ros_map(scene.map->yaml_path, limits);
    // (before any pixel reaches the cover: outside this range its work per pixel is unbounded)
    check_map_cell_for_cover(map.header, scene.parameters.approx.epsilon_m);
    header = map.header;
    if (warn) {
      for (const std::string& warning : header->warnings) warn(warning);
    }
    std::vector<MapSeed> seeds;
    for (std::size_t i = 0; i < scene.robots.size(); ++i)
      seeds.push_back({scene.robots[i].start, robot_field(i, "start")});
    if (scene.map->seed_point) seeds.push_back({*scene.map->seed_point, "map.seed_point"});
    map_obstacles = extract_map_obstacles(map, scene.map->crop, seeds, scene.file);
    workspace = map_obstacles->mask.bounds();
    if (scene.workspace) {
      workspace.min = workspace.min.cwiseMax(scene.workspace->min);
      workspace.max = workspace.max.cwiseMin(scene.workspace->max);
    }
  } else {
    workspace = *scene.workspace;
  }
  World world{workspace, ObstacleGeometry(scene.polygons, scene.circles, std::move(map_obstacles)), header, {}};
  if (header) world.warnings = header->warnings;
  check_robots(scene, world);
  // Said, not recorded (world.warnings): a run's outputs keep the bytes they had before the check existed.
  if (warn && !scene.map) {
    if (const OpenEdge open = open_workspace_edge(world, kOpenEdgeStep_m); open.length_m > 0.0) {
      warn(fmt::format(
          "{}: the free space reaches the workspace's edge along {:.3g} m (e.g. at ({:.4g}, {:.4g})), where no "
          "barrier holds a robot in (\"workspace\": {{\"walls\": true}} makes the edges walls)",
          scene.file.empty() ? scene.name : scene.file, open.length_m, open.example.x(), open.example.y()));
    }
  }
  return world;
}

nlohmann::json world_to_json(const World& world) {
  nlohmann::json out;
  out["workspace"] = {{"min", {world.workspace.min.x(), world.workspace.min.y()}},
                      {"max", {world.workspace.max.x(), world.workspace.max.y()}}};
  out["boundary_segments"] = world.geometry.segments().size();
  if (!world.warnings.empty()) out["warnings"] = world.warnings;
  if (world.map_header) {
    const RosMapHeader& h = *world.map_header;
    // (absolute, as scene.resolved.json's top-level map.yaml: a run re-run from elsewhere writes the same bytes)
    out["map"] = {{"yaml", std::filesystem::absolute(h.yaml_file).lexically_normal().string()},
                  {"image", h.image_field},
                  {"resolution_m", h.resolution_m},
                  {"origin", {h.origin.x(), h.origin.y(), h.origin_yaw_rad}},
                  {"origin_yaw_applied", false},
                  {"negate", h.negate},
                  {"occupied_thresh", h.occupied_thresh},
                  {"free_thresh", h.free_thresh},
                  {"mode", h.mode},
                  {"unknown_cells", "obstacle"}};
    const MapImportStats& s = world.geometry.map()->stats;
    out["import"] = {
        {"window_cells", {s.window_col0, s.window_row0, s.window_width, s.window_height}},
        {"cells_free", s.cells_free},
        {"cells_occupied", s.cells_occupied},
        {"cells_unknown", s.cells_unknown},
        {"free_region_cells", s.free_region_cells},
        {"free_cells_dropped", s.free_cells_dropped},
        {"free_area_m2", s.free_area_m2},
        {"boundary_unit_edges", s.boundary_unit_edges},
        {"boundary_segments", s.boundary_segments},
        {"boundary_loops", s.boundary_loops},
        {"simplification", "none (collinear pixel edges merged; lossless)"},
        {"simplification_bound_m", 0.0},
        {"coordinate_rounding", "grid lines are origin + i*resolution rounded once to the nearest double (fma)"}};
  }
  return out;
}

}  // namespace certnav
