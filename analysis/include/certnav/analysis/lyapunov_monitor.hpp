#pragma once
// Lyapunov (DESIGN §4, field phases): with V = Φ + ½Σ‖e_vi‖² and the bound of DESIGN §1.2 under the
// assumed disturbance bound ‖f_i‖ ≤ λ‖v_i‖,
//   V̇ ≤ B := −Σ_i [ ‖v_ri‖² + (k_vi/2)‖e_vi‖² − λ²‖v_i‖²/(2k_vi) ],
// the integral Q(t) = ∫B is carried by the integrator as a quadrature; every accepted step [t_a, t_b]
// must satisfy V(t_b) − V(t_a) ≤ Q(t_b) − Q(t_a) + tol, with
//   tol = 100·rtol·(|V_a| + |V_b| + |ΔQ|) + 100·atol + 100·‖∇V‖·δ,
// δ the integrator's local error (about atol + rtol|y_k| per component, CVODE's error test): the
// error moves V by ∇V·δ. ∇_v V = e_v and ∇_x V = −v_r − (∂v_r/∂x)ᵀ e_v. First the cheap bound without
// the Hessian term; where it would flag a step, the full one: ∂v_r/∂x = −∇²Φ is symmetric, so
// (∂v_r/∂x)ᵀ e_v = Dv_r[e_v], one more forward-mode AD evaluation. Beside a steep barrier that term
// dominates (Stata, 15 robots: excesses of 1e-5 against a cheap tolerance of 1e-7). The factor 100
// covers the WRMS norm of the error test (components up to √(4N) times their weight) and CVODE's error
// being an estimate.

#include "certnav/analysis/run_record.hpp"
#include "certnav/lib/field_policy.hpp"
#include "certnav/lib/parameters.hpp"

#include <optional>
#include <vector>

namespace certnav {

/// \brief V(t_b) − V(t_a) ≤ Q(t_b) − Q(t_a) + tol, step by step.
class LyapunovMonitor {
 public:
  LyapunovMonitor(const FieldPolicy& policy, const IntegratorParameters& integrator);

  /// \brief A field phase starts with V = v and Q = 0.
  void restart(double v);
  /// \brief One accepted field step: V and Q at its end, the state (x, v) and v_r there.
  void observe(double t, double v, double q, const std::vector<Vec2>& x, const std::vector<Vec2>& velocity,
               const std::vector<Vec2>& v_ref, std::vector<MonitorEvent>& events);

  /// \brief The inequality alone: ΔV − ΔQ − tol (positive: a violation), with `extra` added to tol.
  [[nodiscard]] double excess(double v_a, double q_a, double v_b, double q_b, double extra) const;

  [[nodiscard]] long violations() const { return violations_; }
  [[nodiscard]] double max_excess() const { return max_excess_; }

 private:
  /// \brief 100 ‖∇V‖·δ, the cheap form or (`full`) with the Hessian term.
  [[nodiscard]] double integration_tolerance(const std::vector<Vec2>& x, const std::vector<Vec2>& velocity,
                                             const std::vector<Vec2>& v_ref, bool full) const;

  const FieldPolicy& policy_;
  double rtol_, atol_;
  double v_prev_ = 0.0, q_prev_ = 0.0;
  long violations_ = 0;
  double max_excess_ = -1e300;
};

}  // namespace certnav
