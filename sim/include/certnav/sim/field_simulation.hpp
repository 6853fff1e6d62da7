#pragma once
// Closed-loop simulation of the field policy (issue 3; paper Alg. 1 without the planner): SUNDIALS
// CVODES integrates ẍ_i = u_i + f_i with error control (BDF, dense or SPGMR linear solver, or Adams),
// the Lyapunov bound as a quadrature, and root functions for arrival, low speed (deadlock) and any
// margin d_ij, d_ik reaching zero. The monitors of analysis/ run at every accepted step.

#include "certnav/analysis/monitors.hpp"
#include "certnav/lib/disc_cover.hpp"
#include "certnav/lib/field_policy.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/world.hpp"
#include "certnav/planner/escape_planner.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace certnav {

struct SimulationOptions {
  ControlLaw law = ControlLaw::kCorrected;
  std::uint64_t seed = 1;
  std::string method = "field";  ///< "field" (no planner), "hybrid" (paper Alg. 1) or "centralized" (one plan for all)
  PlannerAlgorithm planner = PlannerAlgorithm::kEst;  ///< the centralized baseline's planner (escapes use EST)
  /// Progress lines for a person watching (deadlocks, escapes, every 100 s simulated); may be empty.
  std::function<void(const std::string&)> progress;
};

/// \brief One accepted integrator step: time and the state [x0, y0, vx0, vy0, x1, ...].
struct TraceRow {
  double t = 0.0;
  std::vector<double> state;
  bool escape = false;  ///< phase: an escape (PPC) or the field
};

/// \brief One call of the escape planner (Alg. 2 line 8) and what became of its path.
struct PlannerCall {
  double t = 0.0;
  std::vector<int> robots;
  double time_limit_s = 0.0;
  double planning_time_s = 0.0;
  std::string status;
  int certificate = -1;  ///< index into SimulationResult::certificates, when a path was certified or rejected
  bool executed = false;
};

struct SimulationResult {
  std::string status;  ///< success, deadlock, timeout, unsafe, integrator_failure
  std::string failure; ///< CVODE's message on integrator_failure
  double sim_time_s = 0.0;
  double integration_wall_s = 0.0;  ///< wall time of the integration loop with its monitors (varies run to run)
  std::vector<bool> arrived;
  long steps = 0;
  long rhs_evaluations = 0;
  long rhs_calls = 0;               ///< every call of the right-hand side (with the linear solver's)
  double rhs_wall_s = 0.0;          ///< wall time spent in them (varies run to run)
  long root_evaluations = 0;
  double min_clearance_obstacle_m = 1e300;
  int min_clearance_obstacle_robot = -1;
  double min_clearance_robot_m = 1e300;
  int min_clearance_robot_pair[2] = {-1, -1};
  double min_clearance_obstacle_between_m = 1e300;
  double min_clearance_robot_between_m = 1e300;
  long lyapunov_violations = 0;
  double lyapunov_max_excess = 0.0;
  long safety_violations = 0;
  long disturbance_violations = 0;
  // The hybrid executive (empty for method "field").
  double rho_m = 0.0;
  double tau_m = 0.0;
  long escapes = 0;
  double planning_time_s = 0.0;
  std::vector<PlannerCall> planner_calls;
  std::vector<nlohmann::json> certificates;  ///< every certification, in order (certificate file bodies)
  long funnel_violations = 0;
  double min_funnel_margin_m = 1e300;
  std::vector<MonitorEvent> events;
  std::vector<TraceRow> trace;
};

/// \brief Runs the field policy from the scene's starts until success, deadlock, timeout or failure.
/// \pre every start satisfies d_ij > 0, d_ik > 0 (check_field_start throws InputError otherwise).
SimulationResult simulate_field(const Scene& scene, const World& world, const DiscCover& cover,
                                const SimulationOptions& options);

/// \brief The paper's start condition (§II-A1): every margin d_ij, d_ik positive at t = 0.
void check_field_start(const Scene& scene, const DiscCover& cover);

/// \brief MinClearance τ and the funnel half-width ρ = τ/√2 (DESIGN §1.4): τ < σ̃_o and 2τ < σ̃, with
/// ppc.rho_m when given (a funnel wider than that is an InputError), else rho_safety_factor × the limit.
std::pair<double, double> choose_funnel(const Scene& scene, const DiscCover& cover);

}  // namespace certnav
