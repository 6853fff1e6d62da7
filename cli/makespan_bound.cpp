#include "makespan_bound.hpp"

#include "certnav/analysis/run_record.hpp"
#include "certnav/analysis/run_trace.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/world.hpp"
#include "certnav/planner/route_bound.hpp"

#include <algorithm>
#include <utility>

namespace certnav::cli {

const MakespanBounds::Ways& MakespanBounds::ways(const std::filesystem::path& scene_file, std::size_t robots) {
  const std::lock_guard<std::mutex> lock(mutex_);  // (a floor plan's grid routes: a second, once)
  const auto key = std::make_pair(scene_file, robots);
  auto it = ways_.find(key);
  if (it == ways_.end()) {
    Scene scene = load_scene(scene_file.string(), parameter_defaults_);
    keep_first_robots(scene, robots);  // (the sweep's counts are the scene's, checked before it ran)
    const World world = build_world(scene);
    // (the scene's route cell; one of 0.1 m where the hybrid keeps no route grid)
    const double cell_m = scene.parameters.executive.route_cell_m > 0.0 ? scene.parameters.executive.route_cell_m : 0.1;
    Ways ways{route_length_bounds(world.geometry, world.workspace, scene.robots, cell_m),
              scene.parameters.executive.goal_tolerance_m};
    it = ways_.emplace(key, std::move(ways)).first;
  }
  return it->second;
}

double MakespanBounds::of(const std::filesystem::path& scene_file, std::size_t robots,
                          const std::filesystem::path& run_dir) {
  const Ways& w = ways(scene_file, robots);
  const RunTrace trace = read_trace(run_files::trace_in(run_dir), w.lengths.size());
  std::vector<double> top(w.lengths.size(), 0.0);
  for (const std::vector<Vec2>& row : trace.v) {
    for (std::size_t i = 0; i < top.size(); ++i) top[i] = std::max(top[i], row[i].norm());
  }
  return makespan_bound(w.lengths, top, w.goal_tolerance_m);
}

}  // namespace certnav::cli
