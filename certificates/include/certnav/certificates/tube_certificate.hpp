#pragma once
// Exact tube certificates of escape paths (DESIGN §1.4, §2 step 3; paper §II-B "MinClearance").
//
// An escape moves the robots of S along a joint polygonal path q_0 … q_m (all robots of S on segment k
// at the same parameter s ∈ [0, 1]); every other robot j holds station at x_j*. Tracked inside a funnel
// of half-width ρ per component, each robot deviates by less than τ = √2·ρ. The path is certified when,
// on every segment,
//   robot i ∈ S vs the exact obstacles:        dist(segment_i, O) − r_i ≥ τ
//   i ∈ S vs stationary j:                     dist(segment_i, x_j*) − r_i − r_j ≥ 2τ
//   i, j ∈ S (shared parameter s):             min_s ‖d_ij(s)‖ − r_i − r_j ≥ 2τ,
//                                              d_ij(s) = (a_i − a_j) + s((b_i − a_i) − (b_j − a_j))
//   every disc (grown by τ) inside the workspace.
// Squared distances of these segments and points are rational in the doubles of the path, so every
// comparison is decided exactly (CGAL Epeck); margins are reported as rigorous lower bounds with the
// witness (robot, obstacle segment or other robot) of the smallest one.

#include "certnav/lib/obstacle_geometry.hpp"
#include "certnav/lib/types.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace certnav {

struct EscapeRequest {
  std::vector<int> moving;                 ///< robot indices of S
  std::vector<std::vector<Vec2>> path;     ///< path[k][m]: robot moving[m] at waypoint k
  std::vector<int> stationary;             ///< robots holding station
  std::vector<Vec2> stationary_positions;  ///< x_j*, same order
  std::vector<double> radii;               ///< radius of every robot, by robot index
  double rho_m = 0.0;
  double tau_m = 0.0;
  Box workspace;
};

/// \brief The smallest margin of one check, with what attains it.
struct MarginWitness {
  double margin_m = 0.0;  ///< rigorous lower bound of (distance − requirement)
  std::string kind;       ///< "obstacle", "stationary_robot", "moving_robot", "workspace"
  int robot = -1;
  int other = -1;      ///< the other robot, or the obstacle segment index
  bool holds = false;  ///< decided exactly
};

struct SegmentCertificate {
  std::vector<MarginWitness> checks;  ///< the smallest margin of each kind on this segment
  MarginWitness worst;
  bool holds = false;
};

struct TubeCertificate {
  EscapeRequest request;
  std::vector<SegmentCertificate> segments;
  bool certified = false;
  double min_margin_m = 0.0;
  MarginWitness worst;
};

/// \brief Certifies every segment of the escape; never throws on a bad path (it is rejected instead).
TubeCertificate certify_tube(const ObstacleGeometry& geometry, const EscapeRequest& request);

/// \brief The certificate file of DESIGN §5 (vertices as decimal strings that round-trip exactly).
nlohmann::json certificate_to_json(const TubeCertificate& certificate);

/// \brief Reads a certificate file back (InputError on a malformed one).
TubeCertificate certificate_from_json(const nlohmann::json& document, const std::string& file);

/// \brief Re-verifies a certificate file independently: recomputes it from its request and compares
/// verdict and margins. Returns a description of the first disagreement, or an empty string.
std::string recheck_certificate(const ObstacleGeometry& geometry, const std::filesystem::path& file);

}  // namespace certnav
