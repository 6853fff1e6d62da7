#pragma once
// The disturbance assumption of paper eq. (1) as certnav states it (DESIGN §1.2): ‖f_i‖ ≤ λ‖v_i‖ at
// every accepted step. A run whose disturbance leaves it proves nothing about the law.

#include "certnav/analysis/run_record.hpp"

#include <vector>

namespace certnav {

class DisturbanceMonitor {
 public:
  explicit DisturbanceMonitor(double lambda) : lambda_(lambda) {}

  /// \brief The disturbances f_i and speeds ‖v_i‖ of every robot at one accepted step.
  void observe(double t, const std::vector<Vec2>& force, const std::vector<double>& speed,
               std::vector<MonitorEvent>& events);

  [[nodiscard]] long violations() const { return violations_; }

 private:
  double lambda_;
  long violations_ = 0;
};

}  // namespace certnav
