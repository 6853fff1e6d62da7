#include "certnav/lib/prepared_scene.hpp"

#include "certnav/lib/input_error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace certnav {

std::vector<double> PreparedScene::radii() const {
  std::vector<double> r;
  for (const RobotSpec& robot : scene.robots) r.push_back(robot.radius_m);
  return r;
}

std::vector<Vec2> PreparedScene::goals() const {
  std::vector<Vec2> g;
  for (const RobotSpec& robot : scene.robots) g.push_back(robot.goal);
  return g;
}

PreparedScene prepare_scene(Scene scene, const std::function<void(const std::string&)>& progress,
                            const MapLimits& limits, const WarningSink& warn) {
  const auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  say("importing " + scene.file);
  World world = build_world(scene, limits, warn);
  say(fmt::format("certified disc cover (epsilon = {} m)", scene.parameters.approx.epsilon_m));
  DiscCover cover =
      build_disc_cover(world.geometry, {scene.parameters.approx.epsilon_m, scene.parameters.approx.max_disc_depth_m});
  CoverCertificate certificate = certify_disc_cover(world.geometry, cover);
  if (!certificate.coverage_certified || certificate.hausdorff_bound_m > cover.epsilon_m) {
    throw std::runtime_error("the disc cover could not be certified; run `certnav approx` for the witness");
  }
  check_field_start(scene, cover);
  return {std::move(scene), std::move(world), std::move(cover), std::move(certificate)};
}

Funnel choose_funnel(const Scene& scene, const DiscCover& cover) {
  const FieldParameters& f = scene.parameters.field;
  double sigma_tilde = std::numeric_limits<double>::infinity();  // σ̃ over robot pairs
  double sigma_tilde_o_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    const double ri = scene.robots[i].radius_m;
    sigma_tilde_o_min = std::min(sigma_tilde_o_min, sigma_tilde_o(cover, ri, f.sigma_o_m2));
    for (std::size_t j = 0; j < i; ++j) {
      const double s = ri + scene.robots[j].radius_m;
      sigma_tilde = std::min(sigma_tilde, f.sigma_m2 / (std::sqrt(s * s + f.sigma_m2) + s));
    }
  }
  const double limit = std::min(sigma_tilde_o_min, 0.5 * sigma_tilde);  // τ < σ̃_o and 2τ < σ̃
  const PpcParameters& p = scene.parameters.ppc;
  if (p.rho_m > 0.0) {
    const double tau = std::sqrt(2.0) * p.rho_m;
    if (!(tau < limit)) {
      throw InputError(
          scene.file, "parameters.ppc.rho_m",
          fmt::format("a funnel with tau = sqrt(2) rho < min(sigma~_o, sigma~/2) = {:.6g} m (DESIGN 1.4)", limit),
          fmt::format("rho = {} m, tau = {:.6g} m", p.rho_m, tau));
    }
    return {tau, p.rho_m};
  }
  const double tau = p.rho_safety_factor * limit;
  return {tau, tau / std::sqrt(2.0)};
}

void check_field_start(const Scene& scene, const DiscCover& cover) {
  const FieldParameters& p = scene.parameters.field;
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotSpec& r = scene.robots[i];
    for (std::size_t k = 0; k < cover.discs.size(); ++k) {
      const Disc& d = cover.discs[k];
      const double s = r.radius_m + d.radius_m;
      const double margin = (r.start - d.center).squaredNorm() - s * s - p.sigma_o_m2;
      if (!(margin > 0.0)) {
        throw InputError(scene.file, fmt::format("robots[{}].start", i),
                         fmt::format("d_ik > 0 for every obstacle disc (paper §II-A1, sigma_o = {} m2)", p.sigma_o_m2),
                         fmt::format("d = {:.4g} m2 for disc {} at [{:.4g}, {:.4g}] r {:.4g}", margin, k, d.center.x(),
                                     d.center.y(), d.radius_m));
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      const double s = r.radius_m + scene.robots[j].radius_m;
      const double margin = (r.start - scene.robots[j].start).squaredNorm() - s * s - p.sigma_m2;
      if (!(margin > 0.0)) {
        throw InputError(scene.file, fmt::format("robots[{}].start", i),
                         fmt::format("d_ij > 0 with robot {} (sigma = {} m2)", j, p.sigma_m2),
                         fmt::format("{:.4g} m2", margin));
      }
    }
  }
}

}  // namespace certnav
