#include "certnav/lib/disturbance.hpp"

#include "certnav/lib/scene_sampler.hpp"

#include <cmath>

namespace certnav {

Disturbance::Disturbance(const DisturbanceParameters& parameters, std::size_t robots, std::uint64_t seed)
    : active_(parameters.model != "none"),
      harmonic_(parameters.model == "harmonic"),
      amplitude_max_(parameters.amplitude_max),
      harmonics_(harmonic_ ? parameters.harmonics : std::vector<std::vector<DisturbanceHarmonic>>{}) {
  // A generator of its own, derived from the run's seed, so that the robots' draws never shift.
  SeededUniform uniform(seed ^ 0x9e3779b97f4a7c15ULL);
  for (std::size_t i = 0; i < robots; ++i) {
    Constants c{};
    c.amplitude = parameters.amplitude_max * uniform.next();
    c.omega = parameters.omega_min_rad_s + (parameters.omega_max_rad_s - parameters.omega_min_rad_s) * uniform.next();
    c.phase = 2.0 * M_PI * uniform.next();
    const double direction = 2.0 * M_PI * uniform.next();
    c.q = std::cos(direction);
    c.p = std::sin(direction);
    constants_.push_back(c);
  }
}

Vec2 Disturbance::force(std::size_t i, double t, const Vec2& velocity) const {
  if (!active_) return Vec2::Zero();
  if (harmonic_) {
    if (i >= harmonics_.size()) return Vec2::Zero();
    Vec2 h = Vec2::Zero();
    for (const DisturbanceHarmonic& term : harmonics_[i]) {
      const double c = std::cos(term.omega_rad_s * t), s = std::sin(term.omega_rad_s * t);
      h += c * Vec2(term.a_x, term.a_y) + s * Vec2(term.b_x, term.b_y);
    }
    // sat_A: h itself inside the disc of radius A, else its direction at length A (the division only there,
    // so ‖sat_A(h)‖ ≤ A up to one rounding, far inside the monitor's relative 1e-9).
    const double norm = h.norm();
    if (norm > amplitude_max_) h *= amplitude_max_ / norm;
    return velocity.norm() * h;
  }
  const Constants& c = constants_[i];
  return c.amplitude * velocity.norm() * std::sin(c.omega * t + c.phase) * Vec2(c.q, c.p);
}

}  // namespace certnav
