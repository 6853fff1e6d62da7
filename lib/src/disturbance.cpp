#include "certnav/lib/disturbance.hpp"

#include "certnav/lib/scene_sampler.hpp"

#include <cmath>

namespace certnav {

Disturbance::Disturbance(const DisturbanceParameters& parameters, std::size_t robots, std::uint64_t seed)
    : active_(parameters.model == "sinusoidal") {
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
  const Constants& c = constants_[i];
  return c.amplitude * velocity.norm() * std::sin(c.omega * t + c.phase) * Vec2(c.q, c.p);
}

}  // namespace certnav
