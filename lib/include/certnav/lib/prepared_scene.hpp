#pragma once
// A scene ready to run: its world (map imported, exact obstacles built, robots checked), the certified
// disc cover the field policy uses, the paper's start condition checked, and the PPC funnel of
// DESIGN §1.4. Every command that runs or re-checks a scene prepares it here, the same way.

#include "certnav/lib/disc_cover.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/world.hpp"

#include <functional>
#include <string>

namespace certnav {

/// \brief The PPC funnel: half-width ρ per component, so the Euclidean deviation stays below the
/// MinClearance τ = √2·ρ (DESIGN §1.4).
struct Funnel {
  double tau_m = 0.0;
  double rho_m = 0.0;
};

struct PreparedScene {
  Scene scene;
  World world;
  DiscCover cover;
  CoverCertificate cover_certificate;
  /// \brief Radii and goals of the robots, in scene order.
  [[nodiscard]] std::vector<double> radii() const;
  [[nodiscard]] std::vector<Vec2> goals() const;
};

/// \brief Scene → world → disc cover (built with the scene's approx parameters and certified) → the
/// start condition. InputError for a scene that violates an assumption; std::runtime_error when the
/// cover cannot be certified (an internal failure: `certnav approx` shows the witness).
/// `progress` (may be empty) hears a line before each of the two slow stages, `warn` (may be empty)
/// the world's warnings as build_world finds them.
PreparedScene prepare_scene(Scene scene, const std::function<void(const std::string&)>& progress = {},
                            const MapLimits& limits = {}, const WarningSink& warn = {});

/// \brief The paper's start condition (§II-A1): every margin d_ij, d_ik positive at t = 0.
void check_field_start(const Scene& scene, const DiscCover& cover);

/// \brief MinClearance τ and the funnel half-width ρ = τ/√2 (DESIGN §1.4): τ < σ̃_o and 2τ < σ̃, with
/// ppc.rho_m when given (a funnel wider than that is an InputError), else rho_safety_factor × the limit.
Funnel choose_funnel(const Scene& scene, const DiscCover& cover);

}  // namespace certnav
