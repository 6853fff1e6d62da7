#pragma once
// `certnav approx INPUT`: import, exact obstacles, certified disc cover (DESIGN §1.5, §5).

#include <optional>
#include <string>

namespace certnav::cli {

struct ApproxRequest {
  std::string input;                     ///< a scene .json or a ROS map .yaml
  std::optional<double> epsilon_m;       ///< overrides the scene's parameters.approx.epsilon_m
  std::optional<double> robot_radius_m;  ///< for σ̃_o; defaults to the scene's largest robot
  std::optional<double> max_depth_m;
  std::string out_dir;
};

/// \brief Writes approx.json, approx.svg and scene.resolved.json; returns 0 when the cover is
/// certified with bound ≤ ε, 1 otherwise.
int run_approx(const ApproxRequest& request);

}  // namespace certnav::cli
