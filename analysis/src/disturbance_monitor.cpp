#include "certnav/analysis/disturbance_monitor.hpp"

namespace certnav {

void DisturbanceMonitor::observe(double t, const std::vector<Vec2>& force, const std::vector<double>& speed,
                                 std::vector<MonitorEvent>& events) {
  for (std::size_t i = 0; i < force.size(); ++i) {
    // (a relative 1e-9 and 1e-12 m/s² absolute: below that the comparison is rounding, not physics)
    if (force[i].norm() > lambda_ * speed[i] * (1.0 + 1e-9) + 1e-12) {
      ++violations_;
      events.push_back({t,
                        EventType::kDisturbanceBound,
                        {static_cast<int>(i)},
                        force[i].norm() - lambda_ * speed[i],
                        "||f_i|| exceeds lambda ||v_i||"});
    }
  }
}

}  // namespace certnav
