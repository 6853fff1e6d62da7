#pragma once
// Funnel invariance (DESIGN §1.3, §4; escape phases): every robot's tracking error e = x − x_d(t)
// stays inside |e_ℓ| < ρ. The margin ρ − max_ℓ|e_ℓ| is measured at every accepted step; the boundary
// itself is a root function of the integrator, so a crossing inside a step is located too.

#include "certnav/analysis/run_record.hpp"

#include <vector>

namespace certnav {

class FunnelMonitor {
 public:
  explicit FunnelMonitor(double rho_m) : rho_m_(rho_m) {}

  /// \brief One accepted escape step: positions x, references x_d, and whether a funnel boundary root
  /// fired in the step. Returns true when a robot left its funnel (a violation, recorded).
  bool observe(double t, const std::vector<Vec2>& x, const std::vector<Vec2>& x_d, bool boundary_root,
               std::vector<MonitorEvent>& events);

  [[nodiscard]] long violations() const { return violations_; }
  [[nodiscard]] double min_margin_m() const { return min_margin_m_; }
  /// \brief The margin at the last observed step.
  [[nodiscard]] double last_margin_m() const { return last_margin_m_; }

 private:
  double rho_m_;
  long violations_ = 0;
  double min_margin_m_ = 1e300;
  double last_margin_m_ = 1e300;
};

}  // namespace certnav
