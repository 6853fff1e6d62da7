#include "certnav/analysis/funnel_monitor.hpp"

#include <algorithm>

namespace certnav {

bool FunnelMonitor::observe(double t, const std::vector<Vec2>& x, const std::vector<Vec2>& x_d, bool boundary_root,
                            std::vector<MonitorEvent>& events) {
  double margin = 1e300;
  for (std::size_t i = 0; i < x.size(); ++i) margin = std::min(margin, rho_m_ - (x[i] - x_d[i]).cwiseAbs().maxCoeff());
  min_margin_m_ = std::min(min_margin_m_, margin);
  last_margin_m_ = margin;
  const bool exited = !(margin > 0.0) || boundary_root;
  if (exited) {
    ++violations_;
    events.push_back({t, EventType::kFunnelViolation, {}, margin, "a tracking error reached the funnel boundary rho"});
  }
  return exited;
}

}  // namespace certnav
