#include "certnav/analysis/workspace_monitor.hpp"

#include <fmt/format.h>

#include <string>
#include <utility>

namespace certnav {

WorkspaceMonitor::WorkspaceMonitor(const Box& workspace, std::vector<double> radii)
    : workspace_(workspace), radii_(std::move(radii)), left_(radii_.size(), false) {}

void WorkspaceMonitor::observe(double t, const std::vector<Vec2>& x, std::vector<MonitorEvent>& events) {
  const Box& box = workspace_;
  for (std::size_t i = 0; i < radii_.size(); ++i) {
    if (box.contains(x[i], radii_[i])) continue;  // (touching the box's edge counts as inside)
    ++violations_;
    if (left_[i]) continue;
    left_[i] = true;
    ++robots_left_;
    if (!first_exit_) first_exit_ = WorkspaceExit{t, static_cast<int>(i), x[i]};
    std::string where =
        fmt::format("robot {} at [{:.6g}, {:.6g}] leaves the workspace [{:g}, {:g}] x [{:g}, {:g}] (radius {:g} m)", i,
                    x[i].x(), x[i].y(), box.min.x(), box.max.x(), box.min.y(), box.max.y(), radii_[i]);
    events.push_back({t, EventType::kLeftWorkspace, {static_cast<int>(i)}, 0.0, std::move(where)});
  }
}

}  // namespace certnav
