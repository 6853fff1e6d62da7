#pragma once
// Prescribed Performance path tracking (DESIGN §1.3; paper §II-A2, eqs. 7–8, correct as printed).
// Per component ℓ of the tracking error e = x − x_d(t):
//   ε_ℓ = ln((1 + e_ℓ/ρ)/(1 − e_ℓ/ρ)),   r_εℓ = 2ρ²/(ρ² − e_ℓ²)    (= ρ dε_ℓ/de_ℓ)
//   v_r = ẋ_d − k r_ε ε,   e_v = ẋ − v_r,   u = v̇_r − ρ⁻¹ r_ε ε − k_v e_v
// with V_ppc = ½‖ε‖² + ½‖e_v‖² and V̇_ppc = −kρ⁻¹‖r_ε ε‖² − k_v‖e_v‖² + e_vᵀf. The funnel |e_ℓ| < ρ is
// invariant while V_ppc stays bounded; the law is undefined outside it (the executive's root function
// stops there). v̇_r = ẍ_d − k d/dt(r_ε ε) is exact: d(r_ε ε)/de = r_ε' ε + r_ε²/ρ, with
// r_ε' = 4ρ² e/(ρ² − e²)², times ė = ẋ − ẋ_d.

#include "certnav/lib/types.hpp"

namespace certnav {

/// \brief The desired trajectory at one instant: x_d, ẋ_d, ẍ_d.
struct PpcReference {
  Vec2 position{0.0, 0.0};
  Vec2 velocity{0.0, 0.0};
  Vec2 acceleration{0.0, 0.0};
};

struct PpcOutput {
  Vec2 u{0.0, 0.0};
  Vec2 error{0.0, 0.0};        ///< e = x − x_d
  double funnel_margin_m = 0;  ///< ρ − max_ℓ |e_ℓ|: > 0 inside the funnel
  double lyapunov = 0.0;       ///< V_ppc = ½‖ε‖² + ½‖e_v‖² (+inf outside the funnel)
};

/// \brief The PPC input for a robot at (x, ẋ) tracking `reference` in a funnel of half-width ρ.
/// Outside the funnel u is zero and funnel_margin_m ≤ 0 (the caller must stop before that).
PpcOutput ppc_control(double k, double k_v, double rho_m, const Vec2& x, const Vec2& v, const PpcReference& reference);

}  // namespace certnav
