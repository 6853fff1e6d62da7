#pragma once
// The workspace (DESIGN §1, §4): every robot disc inside the workspace box, B(x_i, r_i) ⊂ W, at every
// accepted step. The field's barriers see only the obstacles, so where the free space reaches the box's
// edge (a polygon scene without walls there) robots can be pushed out of it. Each robot's first exit is
// an event `left_workspace`; later steps outside are counted but not repeated as events. Like the
// Lyapunov and disturbance findings it does not stop the run.

#include "certnav/analysis/run_record.hpp"
#include "certnav/lib/types.hpp"

#include <optional>
#include <vector>

namespace certnav {

/// \brief Where and when a robot's disc was first found outside the workspace.
struct WorkspaceExit {
  double t = 0.0;
  int robot = -1;
  Vec2 position{0.0, 0.0};
};

class WorkspaceMonitor {
 public:
  WorkspaceMonitor(const Box& workspace, std::vector<double> radii);

  /// \brief The positions x at time t (the first state or an accepted step): an event for each robot
  /// found outside for the first time, in robot order.
  void observe(double t, const std::vector<Vec2>& x, std::vector<MonitorEvent>& events);

  /// \brief Every (step, robot) with the disc outside the box, first exits and the steps after them.
  [[nodiscard]] long violations() const { return violations_; }
  /// \brief The robots that have left the box (one `left_workspace` event each).
  [[nodiscard]] long robots_left() const { return robots_left_; }
  /// \brief The earliest exit (the lowest robot among those of its step), none while every disc is inside.
  [[nodiscard]] const std::optional<WorkspaceExit>& first_exit() const { return first_exit_; }

 private:
  Box workspace_;
  std::vector<double> radii_;
  std::vector<bool> left_;  // robot i's disc was found outside at some step
  long violations_ = 0;
  long robots_left_ = 0;
  std::optional<WorkspaceExit> first_exit_;
};

}  // namespace certnav
