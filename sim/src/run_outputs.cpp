#include "certnav/sim/run_outputs.hpp"

#include "certnav/analysis/run_record.hpp"
#include "certnav/lib/atomic_file.hpp"
#include "certnav/lib/file_digest.hpp"
#include "certnav/lib/gzip_file.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/field_policy.hpp"
#include "certnav/lib/obstacle_geometry.hpp"
#include "certnav/planner/escape_planner.hpp"
#include "certnav/version.hpp"
#include "trace_text.hpp"

#include <Eigen/Core>
#include <fmt/format.h>
#include <sundials/sundials_config.h>

#include <iterator>

namespace certnav {
namespace {

nlohmann::json planner_calls_json(const ExecutiveRecord& e, const nlohmann::json& certificates) {
  nlohmann::json calls = nlohmann::json::array();
  for (const PlannerCall& c : e.planner_calls) {
    calls.push_back({{"t", c.t}, {"robots", c.robots}, {"time_limit_s", c.time_limit_s}, {"planning_time_s", c.planning_time_s},
                     {"status", c.status},
                     {"certificate", c.certificate >= 0 ? nlohmann::json(certificates[static_cast<std::size_t>(c.certificate)]) : nlohmann::json(nullptr)},
                     {"executed", c.executed}});
    if (!c.planner.empty()) calls.back()["planner"] = c.planner;
  }
  return calls;
}

nlohmann::json integrator_json(const IntegratorStats& r) {
  return {{"steps", r.steps},
          {"rhs_evaluations", r.rhs_evaluations},
          {"rhs_per_step", r.steps > 0 ? static_cast<double>(r.rhs_evaluations) / static_cast<double>(r.steps) : 0.0},
          {"root_evaluations", r.root_evaluations},
          {"rhs_calls", r.rhs_calls},
          {"rhs_wall_time_s", r.rhs_wall_s},
          {"rhs_cost_us", r.rhs_calls > 0 ? 1e6 * r.rhs_wall_s / static_cast<double>(r.rhs_calls) : 0.0},
          {"failure", r.failure}};
}

void add_monitors(nlohmann::json& s, const MonitorSummary& m, bool pairs) {
  namespace f = summary_fields;
  s[f::kMinClearanceObstacle] = m.min_clearance_obstacle_m;
  s[f::kMinClearanceObstacleRobot] = m.min_clearance_obstacle_robot;
  s[f::kMinClearanceRobot] = pairs ? nlohmann::json(m.min_clearance_robot_m) : nlohmann::json(nullptr);
  s[f::kMinClearanceRobotPair] = {m.min_clearance_robot_pair[0], m.min_clearance_robot_pair[1]};
  s[f::kMinClearanceObstacleBetween] = m.min_clearance_obstacle_between_m;
  s[f::kMinClearanceRobotBetween] = pairs ? nlohmann::json(m.min_clearance_robot_between_m) : nlohmann::json(nullptr);
  s[f::kLyapunovViolations] = m.lyapunov_violations;
  s[f::kLyapunovMaxExcess] = m.lyapunov_max_excess;
  s[f::kSafetyViolations] = m.safety_violations;
  s[f::kDisturbanceViolations] = m.disturbance_violations;
  s[f::kFunnelViolations] = m.funnel_violations;
  s[f::kMinFunnelMargin] = m.min_funnel_margin_m < 1e299 ? nlohmann::json(m.min_funnel_margin_m) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json library_versions() {
  return {{"certnav", kVersion},
          {"cgal", cgal_version()},
          {"sundials", SUNDIALS_VERSION},
          {"eigen", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
          {"nlohmann_json", fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR,
                                        NLOHMANN_JSON_VERSION_PATCH)},
          {"fmt", fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100)},
          {"ompl", ompl_version()},
          {"ceres", ceres_version()}};
}

nlohmann::json run_summary(const Scene& scene, const World& world, const SimulationResult& r,
                           const RunDescription& run) {
  namespace f = summary_fields;
  nlohmann::json s;
  s[f::kFormat] = f::kFormatVersion;
  s[f::kScene] = scene.name;
  s[f::kStatus] = std::string(to_string(r.status));
  s[f::kMethod] = std::string(to_string(run.method));
  s[f::kPlanner] = run.planner.empty() ? nlohmann::json(nullptr) : nlohmann::json(run.planner);
  s[f::kSeed] = run.seed;
  nlohmann::json robots = nlohmann::json::array();
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotSpec& robot = scene.robots[i];
    robots.push_back({{"radius_m", robot.radius_m},
                      {"start", {robot.start.x(), robot.start.y()}},
                      {"goal", {robot.goal.x(), robot.goal.y()}},
                      {"arrived", static_cast<bool>(r.arrived[i])}});
  }
  s[f::kRobots] = robots;
  s[f::kSimTime] = r.sim_time_s;
  s[f::kWallTime] = run.wall_time_s;
  const double integration_wall = r.integrator.integration_wall_s;
  s[f::kIntegrationWallTime] = integration_wall;
  s[f::kRealTimeFactor] = integration_wall > 0.0 ? r.sim_time_s / integration_wall : 0.0;
  s[f::kPlanningTime] = r.executive.planning_time_s;
  s[f::kEscapes] = r.executive.escapes;
  add_monitors(s, r.monitors, scene.robots.size() > 1);
  nlohmann::json certificates = nlohmann::json::array();
  for (std::size_t k = 0; k < r.executive.certificates.size(); ++k) certificates.push_back(run_files::certificate(k));
  s[f::kCertificates] = certificates;
  if (run.method != Method::kField) {
    s[f::kRho] = r.executive.funnel.rho_m;
    s[f::kTau] = r.executive.funnel.tau_m;
    s[f::kPlannerCalls] = planner_calls_json(r.executive, certificates);
  }
  s[f::kIntegrator] = integrator_json(r.integrator);
  s[f::kTrace] = {{"file", run.trace_file()}, {"rows", r.trace.size()}, {"sampling", "every accepted integrator step and every root located within one"}};
  if (run.cover != nullptr) {
    nlohmann::json cover{{"disc_count", run.cover->discs.size()}, {"epsilon_m", run.cover->epsilon_m}};
    if (run.cover_certificate != nullptr) {
      cover["coverage"] = run.cover_certificate->coverage_certified ? "certified" : "failed";
      cover["hausdorff_bound_m"] = run.cover_certificate->hausdorff_bound_m;
    }
    s[f::kDiscCover] = cover;
  }
  s[f::kVersions] = library_versions();
  for (const auto& [name, version] : run.caller_versions.items()) s[f::kVersions][name] = version;
  s[f::kParameters] = parameters_to_json(scene.parameters);
  // Only when there are any: a run without warnings keeps the summary it always had, byte for byte.
  if (!world.warnings.empty()) s[f::kWarnings] = world.warnings;
  return s;
}

RunManifest run_manifest(const Scene& scene, const World& world, const RunDescription& run) {
  RunManifest m;
  m.certnav_version = kVersion;
  const auto input = [&](const char* role, const std::string& path) {
    const std::string absolute = std::filesystem::absolute(path).lexically_normal().string();
    const auto digest = file_sha256(absolute);
    if (digest) m.inputs.push_back({role, absolute, *digest});
  };
  if (!scene.file.empty()) input("scene", scene.file);
  if (scene.map) input("map_yaml", scene.map->yaml_path);
  if (world.map_header) input("map_image", world.map_header->image_file);
  m.method = run.method;
  m.law = run.law == ControlLaw::kPrinted ? "printed" : "corrected";
  // The hybrid's planner is written when it is not the paper's EST (whose runs wrote none before the
  // hybrid had a choice, and `check --rerun` reads none as EST).
  m.planner = run.method == Method::kCentralized || (run.method == Method::kHybrid && run.planner != "est") ? run.planner : "";
  m.seed = run.seed;
  m.robots = run.robots;
  m.timeout_s = run.timeout_s;
  m.planning_budget_s = run.planning_budget_s;
  return m;
}

namespace {

// Every file below `dir`, relative to it; the first that is not a run's file, if any.
std::optional<std::string> foreign_file(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return std::nullopt;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string name = std::filesystem::relative(entry.path(), dir).generic_string();
    if (entry.is_directory() ? name != "certificates" : !run_files::is_run_file(name)) return name;
  }
  return std::nullopt;
}

}  // namespace

void check_output_directory(const std::filesystem::path& dir) {
  if (std::filesystem::exists(dir) && !std::filesystem::is_directory(dir)) {
    throw InputError(dir.string(), "--out", "a directory (or a path to create)", "an existing file");
  }
  if (const auto name = foreign_file(dir)) {
    throw InputError(dir.string(), "--out", "an empty directory or a previous run directory", "it holds " + *name);
  }
}

void write_run_outputs(const std::filesystem::path& dir, const Scene& scene, const World& world,
                       const SimulationResult& result, const RunDescription& run) {
  check_output_directory(dir);
  if (std::filesystem::exists(dir)) {
    // The previous run goes, manifest first: a directory without one is not a complete run.
    std::filesystem::remove(dir / run_files::kManifest);
    std::filesystem::remove_all(dir / "certificates");
    for (const auto& entry : std::filesystem::directory_iterator(dir)) std::filesystem::remove(entry.path());
  }
  RunManifest manifest = run_manifest(scene, world, run);
  const auto write = [&](const std::string& name, const std::string& content) {
    write_file_atomically(dir / name, content);
    manifest.outputs.emplace_back(name, sha256_hex(content));
  };
  // scene.resolved.json: the map referenced by an absolute path so the run can be re-checked anywhere.
  nlohmann::json resolved = resolved_scene_json(scene);
  resolved["resolved"] = world_to_json(world);
  write(run_files::kResolvedScene, resolved.dump(2) + "\n");

  write(run.trace_file(), run.trace_bytes != nullptr ? *run.trace_bytes : trace_text(scene.robots.size(), result.trace, run.compress_trace));

  std::string events;
  for (const MonitorEvent& e : result.events) events += event_to_json(e).dump() + "\n";
  write(run_files::kEvents, events);
  for (std::size_t k = 0; k < result.executive.certificates.size(); ++k) {
    write(run_files::certificate(k), certificate_to_json(result.executive.certificates[k]).dump(2) + "\n");
  }
  write(run_files::kSummary, run_summary(scene, world, result, run).dump(2) + "\n");
  // Last: a directory with a manifest is complete.
  write_file_atomically(dir / run_files::kManifest, manifest_to_json(manifest).dump(2) + "\n");
}

}  // namespace certnav
