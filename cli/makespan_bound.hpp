#pragma once
// bench's makespan bound of a run (planner/route_bound.hpp): each robot's route length bound on its scene,
// computed once per scene file and robot count, over the top speed it reaches in the run's trace.

#include <cstddef>
#include <filesystem>
#include <map>
#include <mutex>
#include <utility>
#include <vector>

namespace certnav::cli {

class MakespanBounds {
 public:
  explicit MakespanBounds(int parameter_defaults) : parameter_defaults_(parameter_defaults) {}
  /// \brief The bound of the run in `run_dir` on the first `robots` robots of `scene_file`; NaN when a robot
  /// has no route or never moves. Safe to call from several threads. \throws InputError on a bad trace.
  double of(const std::filesystem::path& scene_file, std::size_t robots, const std::filesystem::path& run_dir);

 private:
  /// The route length bounds of the scene's first `robots` robots, and the scene's goal tolerance.
  struct Ways {
    std::vector<double> lengths;
    double goal_tolerance_m = 0.0;
  };
  const Ways& ways(const std::filesystem::path& scene_file, std::size_t robots);

  int parameter_defaults_;
  std::mutex mutex_;
  std::map<std::pair<std::filesystem::path, std::size_t>, Ways> ways_;
};

}  // namespace certnav::cli
