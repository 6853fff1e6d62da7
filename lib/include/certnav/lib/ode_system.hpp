#pragma once
// The shape of every ODE certnav integrates or checks: ẏ = F(t, y) with one quadrature q̇ = Q(t, y) and
// root functions g(t, y). sim/'s CVODES stepper drives it; `certnav check` evaluates it on a trace.

namespace certnav {

/// \brief ẏ = F(t, y) with a quadrature q̇ = Q(t, y) and root functions g(t, y).
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  /// \brief Writes F(t, y). Returns false where F is undefined: CVODE retries the step smaller.
  virtual bool derivative(double t, const double* y, double* ydot) = 0;
  [[nodiscard]] virtual double quadrature(double t, const double* y) = 0;
  [[nodiscard]] virtual int root_count() const = 0;
  virtual void roots(double t, const double* y, double* g) = 0;
};

}  // namespace certnav
