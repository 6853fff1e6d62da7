#include "certnav/lib/scene_sampler.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/reachability.hpp"

#include <fmt/format.h>

#include <optional>

namespace certnav {

void sample_robots(Scene& scene, const World& world, const SampleOptions& options) {
  SeededUniform uniform(options.seed);
  const Box ws = world.workspace;
  const double nu = scene.parameters.assumptions.nu_m;
  const auto draw = [&] {
    return Vec2{ws.min.x() + uniform.next() * ws.size().x(), ws.min.y() + uniform.next() * ws.size().y()};
  };
  const auto clear_of_walls = [&](const Vec2& p) {
    // (the workspace's edge is no obstacle of a polygon scene; a map's window is)
    return ws.contains(p, options.radius_m) && !world.geometry.contains(p) &&
           world.geometry.distance(p).lower_m > options.radius_m + options.wall_margin_m;
  };
  // A pair the disc cannot travel between (reachability.hpp) is drawn again, so that the scene passes
  // the robot checks; the grid is built at the first pair that needs it.
  std::optional<ReachabilityGrid> reachable;
  const auto connected = [&](const Vec2& a, const Vec2& b) {
    if (!reachable)
      reachable.emplace(world.geometry, ws, options.radius_m,
                        ReachabilityGrid::reachability_cell_m(ws, options.radius_m));
    return reachable->may_connect(a, b);
  };
  long attempts = 0;
  while (scene.robots.size() < options.robots) {
    if (++attempts > options.max_attempts) {
      throw InputError(scene.file, "robots",
                       fmt::format("room for {} robots of radius {:.6g} m (placed {} in {} attempts)", options.robots,
                                   options.radius_m, scene.robots.size(), options.max_attempts));
    }
    const Vec2 start = draw();
    const Vec2 goal = draw();
    if ((goal - start).norm() < options.min_travel_m || !clear_of_walls(start) || !clear_of_walls(goal)) continue;
    bool separated = true;
    for (const RobotSpec& other : scene.robots) {
      const double gap = options.radius_m + other.radius_m + nu;
      separated = separated && (start - other.start).norm() > gap && (goal - other.goal).norm() > gap;
    }
    if (!separated || !connected(start, goal)) continue;
    scene.robots.push_back({options.radius_m, start, goal, ""});
  }
}

}  // namespace certnav
