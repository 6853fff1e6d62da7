#pragma once
// The disturbance f_i of paper eq. (1), known to the simulator only (controllers never read it).
// "sinusoidal": f_i = A_i ‖v_i‖ sin(ω_i t + φ_i) [q_i, p_i]ᵀ with q_i² + p_i² = 1, so that
// ‖f_i‖ ≤ A_i‖v_i‖ and f_i(x, 0, t) = 0 as the paper assumes; A_i ∈ [0, amplitude_max],
// ω_i ∈ [ω_min, ω_max], φ_i and the direction angle in [0, 2π), all drawn from the run's seed.
// "harmonic": f_i = ‖v_i‖ sat_A(h_i(t)), h_i(t) = Σ_k a_ik cos(ω_ik t) + b_ik sin(ω_ik t) with the scene's
// coefficients (nothing drawn), sat_A(h) = h·min(1, A/‖h‖), A = amplitude_max: ‖f_i‖ ≤ A‖v_i‖ and
// f_i(x, 0, t) = 0 whatever the coefficients, so any coefficient vector is admissible when A ≤ λ.

#include "certnav/lib/parameters.hpp"
#include "certnav/lib/types.hpp"

#include <cstdint>
#include <vector>

namespace certnav {

class Disturbance {
 public:
  Disturbance(const DisturbanceParameters& parameters, std::size_t robots, std::uint64_t seed);

  [[nodiscard]] Vec2 force(std::size_t i, double t, const Vec2& velocity) const;

  struct Constants {
    double amplitude, omega, phase, q, p;
  };
  [[nodiscard]] const std::vector<Constants>& constants() const { return constants_; }
  [[nodiscard]] bool active() const { return active_; }
  [[nodiscard]] bool harmonic() const { return harmonic_; }
  [[nodiscard]] double amplitude_max() const { return amplitude_max_; }
  [[nodiscard]] const std::vector<std::vector<DisturbanceHarmonic>>& harmonics() const { return harmonics_; }

 private:
  bool active_;
  bool harmonic_;
  double amplitude_max_;
  std::vector<Constants> constants_;
  std::vector<std::vector<DisturbanceHarmonic>> harmonics_;
};

}  // namespace certnav
