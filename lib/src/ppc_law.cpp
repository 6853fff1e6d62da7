#include "certnav/lib/ppc_law.hpp"

#include <cmath>
#include <limits>

namespace certnav {

PpcOutput ppc_control(double k, double k_v, double rho_m, const Vec2& x, const Vec2& v, const PpcReference& ref) {
  PpcOutput out;
  out.error = x - ref.position;
  out.funnel_margin_m = rho_m - out.error.cwiseAbs().maxCoeff();
  if (!(out.funnel_margin_m > 0.0)) {
    out.lyapunov = std::numeric_limits<double>::infinity();
    return out;
  }
  const double rho2 = rho_m * rho_m;
  const Vec2 e_dot = v - ref.velocity;
  Vec2 eps, r_eps, d_reps_eps;  // ε, r_ε, d(r_ε ε)/de (componentwise)
  for (int l = 0; l < 2; ++l) {
    const double e = out.error[l];
    const double gap = rho2 - e * e;
    eps[l] = std::log((1.0 + e / rho_m) / (1.0 - e / rho_m));
    r_eps[l] = 2.0 * rho2 / gap;
    const double r_prime = 4.0 * rho2 * e / (gap * gap);
    d_reps_eps[l] = r_prime * eps[l] + r_eps[l] * r_eps[l] / rho_m;
  }
  const Vec2 v_r = ref.velocity - k * r_eps.cwiseProduct(eps);  // eq. 7
  const Vec2 v_r_dot = ref.acceleration - k * d_reps_eps.cwiseProduct(e_dot);
  const Vec2 e_v = v - v_r;
  out.u = v_r_dot - r_eps.cwiseProduct(eps) / rho_m - k_v * e_v;  // eq. 8
  out.lyapunov = 0.5 * eps.squaredNorm() + 0.5 * e_v.squaredNorm();
  return out;
}

}  // namespace certnav
