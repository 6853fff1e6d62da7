// Which summary.json keys are claims that `certnav check` recomputes (and the verdict that does), which are
// measurements or costs (run_summary.hpp's summary_keys), and the summary with its costs dropped.
#include "certnav/analysis/run_summary.hpp"

#include <string>
#include <string_view>

namespace certnav {

std::span<const SummaryKey> summary_keys() {
  using R = SummaryKeyRole;
  static constexpr SummaryKey kKeys[] = {
      {"format", R::kSchema, ""},
      {"scene", R::kClaim, "summary.scene"},
      {"status", R::kClaim, "status"},
      {"method", R::kClaim, "invocation"},
      {"planner", R::kClaim, "invocation"},
      {"seed", R::kClaim, "invocation"},
      {"robots", R::kClaim, "summary.robots"},
      {"robots[].radius_m", R::kClaim, "summary.robots"},
      {"robots[].start", R::kClaim, "summary.robots"},
      {"robots[].goal", R::kClaim, "summary.robots"},
      {"robots[].arrived", R::kClaim, "summary.robots"},
      {"robots[].arrival_t_s", R::kClaim, "summary.arrival_t_s"},
      {"sim_time_s", R::kClaim, "summary.sim_time_s"},
      {"makespan_s", R::kClaim, "summary.makespan_s"},
      {"flowtime_s", R::kClaim, "summary.flowtime_s"},
      {"wall_time_s", R::kCost, ""},
      {"integration_wall_time_s", R::kCost, ""},
      {"real_time_factor", R::kCost, ""},
      {"planning_time_s", R::kCost, ""},
      {"escapes", R::kClaim, "escapes.executed"},
      {"min_clearance_obstacle_m", R::kClaim, "summary.min_clearance_obstacle_m"},
      {"min_clearance_obstacle_robot", R::kClaim, "summary.min_clearance_obstacle_m"},
      {"min_clearance_robot_m", R::kClaim, "summary.min_clearance_robot_m"},
      {"min_clearance_robot_pair", R::kClaim, "summary.min_clearance_robot_m"},
      // (the run's own bounds along its integrator's polynomial, which the check does not have: it proves its
      // own along the rows' interpolant, safety.*, and holds the run's only to positive and at most the rows')
      {"min_clearance_obstacle_between_steps_m", R::kMeasurement, ""},
      {"min_clearance_robot_between_steps_m", R::kMeasurement, ""},
      {"lyapunov_violations", R::kClaim, "summary.lyapunov_violations"},
      {"lyapunov_max_excess", R::kClaim, "summary.lyapunov_max_excess"},
      {"safety_violations", R::kClaim, "summary.safety_violations"},
      {"disturbance_violations", R::kClaim, "summary.disturbance_violations"},
      {"funnel_violations", R::kClaim, "summary.funnel_violations"},
      {"min_funnel_margin", R::kClaim, "summary.min_funnel_margin"},
      {"certificates", R::kClaim, "certificates.tied"},
      {"rho_m", R::kClaim, "funnel.size"},
      {"tau_m", R::kClaim, "funnel.size"},
      {"planner_calls", R::kClaim, "certificates.tied"},
      {"planner_calls[].t", R::kClaim, "certificates.tied"},
      {"planner_calls[].robots", R::kClaim, "certificates.tied"},
      {"planner_calls[].certificate", R::kClaim, "certificates.tied"},
      {"planner_calls[].executed", R::kClaim, "escapes.executed"},
      {"planner_calls[].time_limit_s", R::kMeasurement, ""},
      {"planner_calls[].planning_time_s", R::kCost, ""},
      {"planner_calls[].status", R::kMeasurement, ""},
      {"planner_calls[].planner", R::kMeasurement, ""},
      {"integrator", R::kMeasurement, ""},
      {"integrator.steps", R::kMeasurement, ""},
      {"integrator.rhs_evaluations", R::kMeasurement, ""},
      {"integrator.rhs_per_step", R::kMeasurement, ""},
      {"integrator.root_evaluations", R::kMeasurement, ""},
      {"integrator.rhs_calls", R::kCost, ""},
      {"integrator.rhs_wall_time_s", R::kCost, ""},
      {"integrator.rhs_cost_us", R::kCost, ""},
      {"integrator.failure", R::kMeasurement, ""},
      {"trace", R::kClaim, "trace.rows"},
      {"trace.file", R::kMeasurement, ""},
      {"trace.rows", R::kClaim, "trace.rows"},
      {"trace.sampling", R::kMeasurement, ""},
      {"disc_cover", R::kClaim, "summary.disc_cover"},
      {"disc_cover.disc_count", R::kClaim, "scene.disc_cover"},
      {"disc_cover.epsilon_m", R::kClaim, "summary.disc_cover"},
      {"disc_cover.coverage", R::kClaim, "summary.disc_cover"},
      {"disc_cover.hausdorff_bound_m", R::kClaim, "summary.disc_cover"},
      {"versions", R::kMeasurement, ""},
      {"parameters", R::kClaim, "summary.parameters"},
      {"warnings", R::kClaim, "summary.warnings"},
  };
  return kKeys;
}

namespace {

// Erases `path` ("a", "a.b", "a[].b") from `j` wherever it is.
void erase_path(nlohmann::json& j, std::string_view path) {
  if (!j.is_object()) return;
  const auto dot = path.find('.');
  if (dot == std::string_view::npos) {
    j.erase(std::string(path));
    return;
  }
  std::string head(path.substr(0, dot));
  const bool each = head.ends_with("[]");
  if (each) head.resize(head.size() - 2);
  if (!j.contains(head)) return;
  nlohmann::json& child = j[head];
  if (each && child.is_array()) {
    for (nlohmann::json& element : child) erase_path(element, path.substr(dot + 1));
  } else if (!each) {
    erase_path(child, path.substr(dot + 1));
  }
}

}  // namespace

nlohmann::json summary_without_costs(nlohmann::json summary) {
  for (const SummaryKey& key : summary_keys()) {
    if (key.role == SummaryKeyRole::kCost) erase_path(summary, key.path);
  }
  return summary;
}

}  // namespace certnav
