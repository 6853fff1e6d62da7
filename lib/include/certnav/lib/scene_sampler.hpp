#pragma once
// Random valid starts and goals for a scene (`certnav scene sample`), drawn from a seed under the
// paper's separation assumptions (§II) with an extra wall margin, so that a disc cover of error ε
// still leaves every start and goal clear of the discs.

#include "certnav/lib/scene.hpp"
#include "certnav/lib/world.hpp"

#include <cstdint>
#include <random>

namespace certnav {

struct SampleOptions {
  std::size_t robots = 15;  ///< total robot count wanted (the scene's own robots are kept first)
  std::uint64_t seed = 1;
  double radius_m = 0.2;
  double wall_margin_m = 0.25;  ///< start/goal clearance to the exact obstacles > radius + margin
  double min_travel_m = 5.0;    ///< ‖goal − start‖ at least this
  long max_attempts = 2'000'000;
};

/// \brief Uniform doubles in [0, 1) from std::mt19937_64, whose output the C++ standard fixes exactly;
/// unlike std::uniform_real_distribution the mapping is ours, so the bytes are the same everywhere.
class SeededUniform {
 public:
  explicit SeededUniform(std::uint64_t seed) : engine_(seed) {}
  double next() { return static_cast<double>(engine_() >> 11U) * 0x1p-53; }

 private:
  std::mt19937_64 engine_;
};

/// \brief Appends sampled robots to `scene` until it has options.robots; InputError if the space is too
/// tight to place them within max_attempts. A start and goal that no path of the robot's disc joins
/// (ReachabilityGrid) are drawn again.
void sample_robots(Scene& scene, const World& world, const SampleOptions& options);

}  // namespace certnav
