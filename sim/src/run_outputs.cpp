#include "certnav/sim/run_outputs.hpp"

#include "certnav/analysis/run_record.hpp"
#include "certnav/analysis/run_summary.hpp"
#include "certnav/lib/atomic_file.hpp"
#include "certnav/lib/field_policy.hpp"
#include "certnav/lib/file_digest.hpp"
#include "certnav/lib/gzip_file.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/obstacle_geometry.hpp"
#include "certnav/planner/escape_planner.hpp"
#include "certnav/version.hpp"
#include "trace_text.hpp"

#include <fmt/format.h>
#include <sundials/sundials_config.h>
#include <Eigen/Core>

#include <iterator>

namespace certnav {
namespace {

PlannerCallRecord call_record(const PlannerCall& c, const std::vector<std::string>& certificates) {
  PlannerCallRecord r;
  r.t = c.t;
  r.robots = c.robots;
  r.time_limit_s = c.time_limit_s;
  r.planning_time_s = c.planning_time_s;
  r.status = c.status;
  if (c.certificate >= 0) r.certificate = certificates.at(static_cast<std::size_t>(c.certificate));
  r.executed = c.executed;
  r.planner = c.planner;
  return r;
}

IntegratorRecord integrator_record(const IntegratorStats& s) {
  IntegratorRecord r;
  r.steps = s.steps;
  r.rhs_evaluations = s.rhs_evaluations;
  r.rhs_per_step = s.steps > 0 ? static_cast<double>(s.rhs_evaluations) / static_cast<double>(s.steps) : 0.0;
  r.root_evaluations = s.root_evaluations;
  r.rhs_calls = s.rhs_calls;
  r.rhs_wall_time_s = s.rhs_wall_s;
  r.rhs_cost_us = s.rhs_calls > 0 ? 1e6 * s.rhs_wall_s / static_cast<double>(s.rhs_calls) : 0.0;
  r.failure = s.failure;
  return r;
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

RunSummary run_summary(const Scene& scene, const World& world, const SimulationResult& r, const RunDescription& run) {
  RunSummary s;
  s.scene = scene.name;
  s.status = r.status;
  s.method = run.method;
  s.planner = run.planner;
  s.seed = run.seed;
  const std::vector<std::optional<double>> arrivals = arrival_times(r.events, scene.robots.size());
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotSpec& robot = scene.robots[i];
    s.robots.push_back({robot.radius_m, robot.start, robot.goal, static_cast<bool>(r.arrived[i]), arrivals[i]});
  }
  s.sim_time_s = r.sim_time_s;
  // (a success ends the run at the row where every robot is within its tolerance: sim_time_s is that row's t)
  const MakespanFlowtime times = makespan_and_flowtime(r.status, r.sim_time_s, arrivals);
  s.makespan_s = times.makespan_s;
  s.flowtime_s = times.flowtime_s;
  s.wall_time_s = run.wall_time_s;
  s.integration_wall_time_s = r.integrator.integration_wall_s;
  s.real_time_factor = s.integration_wall_time_s > 0.0 ? r.sim_time_s / s.integration_wall_time_s : 0.0;
  s.planning_time_s = r.executive.planning_time_s;
  s.escapes = r.executive.escapes;
  s.monitors = r.monitors;
  for (std::size_t k = 0; k < r.executive.certificates.size(); ++k) s.certificates.push_back(run_files::certificate(k));
  if (run.method != Method::kField) {
    s.funnel = FunnelRecord{r.executive.funnel.rho_m, r.executive.funnel.tau_m};
    s.planner_calls.emplace();
    for (const PlannerCall& c : r.executive.planner_calls) s.planner_calls->push_back(call_record(c, s.certificates));
  }
  s.integrator = integrator_record(r.integrator);
  s.trace = {run.trace_file(), r.trace.size(), "every accepted integrator step and every root located within one"};
  if (run.cover != nullptr) {
    DiscCoverRecord cover;
    cover.disc_count = run.cover->discs.size();
    cover.epsilon_m = run.cover->epsilon_m;
    if (run.cover_certificate != nullptr) {
      cover.coverage_certified = run.cover_certificate->coverage_certified;
      cover.hausdorff_bound_m = run.cover_certificate->hausdorff_bound_m;
    }
    s.disc_cover = cover;
  }
  s.versions = library_versions();
  for (const auto& [name, version] : run.caller_versions.items()) s.versions[name] = version;
  s.parameters = scene.parameters;
  s.warnings = world.warnings;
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
  Invocation& call = m.invocation;
  call.method = run.method;
  call.law = run.law;
  // The hybrid's planner is written when it is not the paper's EST (whose runs wrote none before the
  // hybrid had a choice, and `check --rerun` reads none as EST).
  if (run.method == Method::kCentralized || (run.method == Method::kHybrid && run.planner != PlannerChoice::kEst))
    call.planner = run.planner;
  call.seed = run.seed;
  call.robots = run.robots;
  call.timeout_s = run.timeout_s;
  call.planning_budget_s = run.planning_budget_s;
  call.parameter_defaults = run.parameter_defaults;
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

  write(run.trace_file(), run.trace_bytes != nullptr
                              ? *run.trace_bytes
                              : trace_text(scene.robots.size(), result.trace, run.compress_trace));

  std::string events;
  for (const MonitorEvent& e : result.events) events += event_to_json(e).dump() + "\n";
  write(run_files::kEvents, events);
  for (std::size_t k = 0; k < result.executive.certificates.size(); ++k) {
    write(run_files::certificate(k), certificate_to_json(result.executive.certificates[k]).dump(2) + "\n");
  }
  write(run_files::kSummary, to_json(run_summary(scene, world, result, run)).dump(2) + "\n");
  // Last: a directory with a manifest is complete.
  write_file_atomically(dir / run_files::kManifest, manifest_to_json(manifest).dump(2) + "\n");
}

}  // namespace certnav
