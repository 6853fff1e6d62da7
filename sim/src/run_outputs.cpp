#include "certnav/sim/run_outputs.hpp"

#include "certnav/lib/atomic_file.hpp"
#include "certnav/lib/obstacle_geometry.hpp"
#include "certnav/version.hpp"

#include <Eigen/Core>
#include <fmt/format.h>
#include <sundials/sundials_config.h>

namespace certnav {

nlohmann::json library_versions() {
  return {{"certnav", kVersion},
          {"cgal", cgal_version()},
          {"sundials", SUNDIALS_VERSION},
          {"eigen", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
          {"nlohmann_json", fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR,
                                        NLOHMANN_JSON_VERSION_PATCH)},
          {"fmt", FMT_VERSION}};
}

nlohmann::json run_summary(const Scene& scene, const SimulationResult& r, const RunDescription& run) {
  nlohmann::json s;
  s["format"] = "certnav-run/1";
  s["scene"] = scene.name;
  s["status"] = r.status;
  s["method"] = run.method;
  s["planner"] = run.planner.empty() ? nlohmann::json(nullptr) : nlohmann::json(run.planner);
  s["seed"] = run.seed;
  nlohmann::json robots = nlohmann::json::array();
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotSpec& robot = scene.robots[i];
    robots.push_back({{"radius_m", robot.radius_m},
                      {"start", {robot.start.x(), robot.start.y()}},
                      {"goal", {robot.goal.x(), robot.goal.y()}},
                      {"arrived", static_cast<bool>(r.arrived[i])}});
  }
  s["robots"] = robots;
  s["sim_time_s"] = r.sim_time_s;
  s["wall_time_s"] = run.wall_time_s;
  s["integration_wall_time_s"] = r.integration_wall_s;
  s["real_time_factor"] = r.integration_wall_s > 0.0 ? r.sim_time_s / r.integration_wall_s : 0.0;
  s["planning_time_s"] = r.planning_time_s;
  s["escapes"] = r.escapes;
  s["min_clearance_obstacle_m"] = r.min_clearance_obstacle_m;
  s["min_clearance_obstacle_robot"] = r.min_clearance_obstacle_robot;
  s["min_clearance_robot_m"] = scene.robots.size() > 1 ? nlohmann::json(r.min_clearance_robot_m) : nlohmann::json(nullptr);
  s["min_clearance_robot_pair"] = {r.min_clearance_robot_pair[0], r.min_clearance_robot_pair[1]};
  s["min_clearance_obstacle_between_steps_m"] = r.min_clearance_obstacle_between_m;
  s["min_clearance_robot_between_steps_m"] =
      scene.robots.size() > 1 ? nlohmann::json(r.min_clearance_robot_between_m) : nlohmann::json(nullptr);
  s["lyapunov_violations"] = r.lyapunov_violations;
  s["lyapunov_max_excess"] = r.lyapunov_max_excess;
  s["safety_violations"] = r.safety_violations;
  s["disturbance_violations"] = r.disturbance_violations;
  s["funnel_violations"] = r.funnel_violations;
  s["min_funnel_margin"] = r.min_funnel_margin_m < 1e299 ? nlohmann::json(r.min_funnel_margin_m) : nlohmann::json(nullptr);
  nlohmann::json certificates = nlohmann::json::array();
  for (std::size_t k = 0; k < r.certificates.size(); ++k) certificates.push_back(fmt::format("certificates/escape-{:03d}.json", k));
  s["certificates"] = certificates;
  if (run.method != "field") {
    s["rho_m"] = r.rho_m;
    s["tau_m"] = r.tau_m;
    nlohmann::json calls = nlohmann::json::array();
    for (const PlannerCall& c : r.planner_calls) {
      calls.push_back({{"t", c.t}, {"robots", c.robots}, {"time_limit_s", c.time_limit_s}, {"planning_time_s", c.planning_time_s},
                       {"status", c.status},
                       {"certificate", c.certificate >= 0 ? nlohmann::json(certificates[static_cast<std::size_t>(c.certificate)]) : nlohmann::json(nullptr)},
                       {"executed", c.executed}});
    }
    s["planner_calls"] = calls;
  }
  s["integrator"] = {{"steps", r.steps},
                     {"rhs_evaluations", r.rhs_evaluations},
                     {"rhs_per_step", r.steps > 0 ? static_cast<double>(r.rhs_evaluations) / static_cast<double>(r.steps) : 0.0},
                     {"root_evaluations", r.root_evaluations},
                     {"rhs_calls", r.rhs_calls},
                     {"rhs_wall_time_s", r.rhs_wall_s},
                     {"rhs_cost_us", r.rhs_calls > 0 ? 1e6 * r.rhs_wall_s / static_cast<double>(r.rhs_calls) : 0.0},
                     {"failure", r.failure}};
  s["trace"] = {{"file", "trace.csv"}, {"rows", r.trace.size()}, {"sampling", "every accepted integrator step"}};
  if (run.cover != nullptr) {
    nlohmann::json cover{{"disc_count", run.cover->discs.size()}, {"epsilon_m", run.cover->epsilon_m}};
    if (run.cover_certificate != nullptr) {
      cover["coverage"] = run.cover_certificate->coverage_certified ? "certified" : "failed";
      cover["hausdorff_bound_m"] = run.cover_certificate->hausdorff_bound_m;
    }
    s["disc_cover"] = cover;
  }
  s["versions"] = library_versions();
  s["parameters"] = parameters_to_json(scene.parameters);
  return s;
}

void write_run_outputs(const std::filesystem::path& dir, const Scene& scene, const World& world,
                       const SimulationResult& result, const RunDescription& run) {
  // scene.resolved.json: the map referenced by an absolute path so the run can be re-checked anywhere.
  nlohmann::json resolved = scene_to_json(scene);
  if (scene.map) resolved["map"]["yaml"] = std::filesystem::absolute(scene.map->yaml_path).lexically_normal().string();
  resolved["resolved"] = world_to_json(world);
  write_file_atomically(dir / "scene.resolved.json", resolved.dump(2) + "\n");

  std::string csv = "t,phase";
  for (std::size_t i = 0; i < scene.robots.size(); ++i) csv += fmt::format(",x{0},y{0},vx{0},vy{0}", i);
  csv += '\n';
  for (const TraceRow& row : result.trace) {
    csv += fmt::format("{:.17g},{}", row.t, row.escape ? "escape" : "field");
    for (double v : row.state) csv += fmt::format(",{:.17g}", v);
    csv += '\n';
  }
  write_file_atomically(dir / "trace.csv", csv);

  std::string events;
  for (const MonitorEvent& e : result.events) {
    events += nlohmann::json{{"t", e.t}, {"type", e.type}, {"robots", e.robots}, {"size", e.size}, {"detail", e.detail}}.dump() + "\n";
  }
  write_file_atomically(dir / "events.jsonl", events);
  for (std::size_t k = 0; k < result.certificates.size(); ++k) {
    write_file_atomically(dir / "certificates" / fmt::format("escape-{:03d}.json", k), result.certificates[k].dump(2) + "\n");
  }
  write_file_atomically(dir / "summary.json", run_summary(scene, result, run).dump(2) + "\n");
}

}  // namespace certnav
