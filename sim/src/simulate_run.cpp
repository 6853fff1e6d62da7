#include "certnav/sim/simulate_run.hpp"

#include "certnav/analysis/run_record.hpp"
#include "certnav/lib/atomic_file.hpp"
#include "certnav/lib/file_digest.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"
#include "certnav/lib/prepared_scene.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/sim/run_outputs.hpp"
#include "trace_text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <utility>

namespace certnav {

namespace {

void say(const LineSink& sink, const std::string& line) {
  if (sink) sink(line);
}

// The planner a request names, or its method's default (none for the field, which plans nothing).
std::optional<PlannerChoice> planner_of(const RunRequest& request) {
  if (request.method == Method::kField) return std::nullopt;
  return request.planner ? request.planner : default_planner(request.method);
}

// The sampling planner a choice runs: its own, or (the portfolio) the one of Alg. 2's subsets after the
// portfolio's attempts, the paper's EST.
PlannerAlgorithm sampling_planner(PlannerChoice choice) {
  switch (choice) {
    case PlannerChoice::kRrtConnect:
      return PlannerAlgorithm::kRrtConnect;
    case PlannerChoice::kEst:
    case PlannerChoice::kPortfolio:
      return PlannerAlgorithm::kEst;
  }
  return PlannerAlgorithm::kEst;
}

// The request's choices, checked before any work (the command line admits only these already).
SimulationOptions options_of(const RunRequest& request) {
  SimulationOptions options;
  options.method = request.method;
  options.law = request.law;
  const std::optional<PlannerChoice> planner = planner_of(request);
  if (planner == PlannerChoice::kPortfolio && options.method == Method::kCentralized) {
    throw InputError("(request)", "planner",
                     "est or rrt-connect for the centralized baseline (portfolio is the hybrid's), got \"portfolio\"");
  }
  options.planner = sampling_planner(planner.value_or(PlannerChoice::kEst));
  options.clusters_first = planner == PlannerChoice::kPortfolio;
  options.deadlock_rules = deadlock_rules_of(options.method, planner);
  options.seed = request.seed;
  return options;
}

// The bytes of a scene in memory's copy, after checking that writing them to request.scene replaces only
// what is this run's to replace: nothing, the same bytes, or the scene input of the run directory this run
// replaces (its previous copy). Anything else is someone's file, refused before any work like an --out
// holding other files; a copy inside the run directory would be a file a run does not write.
std::string scene_copy(const RunRequest& request) {
  namespace fs = std::filesystem;
  // (every value written: the copy is an input, read again at the edition the run, or its re-run, asks for)
  const std::string bytes = resolved_scene_json(*request.scene_value, NeutralValues::kWritten).dump(2) + "\n";
  const fs::path copy = fs::absolute(request.scene).lexically_normal();
  const fs::path out = fs::absolute(request.out).lexically_normal();
  if (std::mismatch(out.begin(), out.end(), copy.begin(), copy.end()).first == out.end()) {
    throw InputError(copy.string(), "scene copy", "a path outside the run directory " + out.string());
  }
  std::error_code error;
  const fs::file_status status = fs::symlink_status(copy, error);
  if (!fs::exists(status)) return bytes;
  if (!fs::is_regular_file(status)) {
    throw InputError(copy.string(), "scene copy", "a regular file or a path to create", "something else is there");
  }
  if (file_sha256(copy) == sha256_hex(bytes)) return bytes;
  const fs::path manifest = out / run_files::kManifest;
  if (fs::is_regular_file(manifest)) {
    try {
      for (const RunManifest::Input& input :
           manifest_from_json(parse_json_file(manifest.string()), manifest.string()).inputs) {
        if (input.role == "scene" && fs::path(input.path) == copy) return bytes;
      }
    } catch (const InputError&) {
      // (an unreadable manifest names no copy: the file is not this run's to replace)
    }
  }
  throw InputError(copy.string(), "scene copy", "a new file, or the scene copy of the run directory it replaces",
                   "another file is there");
}

// The scene a request runs: its file read, or a scene in memory as its copy reads back (the map by absolute
// path, as the copy names it), so that the run is the one `certnav simulate COPY` makes, byte for byte; its
// messages name the file the scene in memory came from (the copy is written only with the outputs).
Scene requested_scene(const RunRequest& request) {
  const int edition = checked_parameter_defaults(request.parameter_defaults, "(command line)", "--parameter-defaults");
  if (!request.scene_value) return load_scene(request.scene, edition);
  Scene scene = scene_from_json(resolved_scene_json(*request.scene_value, NeutralValues::kWritten), request.scene,
                                kRecordDefaults);
  scene.file = request.scene_value->file;
  return scene;
}

Scene load_requested_scene(const RunRequest& request) {
  Scene scene = requested_scene(request);
  if (request.robots > 0) keep_first_robots(scene, request.robots);
  if (scene.robots.empty()) throw InputError(scene.file, "robots", "at least one robot");
  if (request.timeout_s) {
    if (!(*request.timeout_s > 0.0)) throw InputError("(command line)", "--timeout", "a number > 0 seconds");
    scene.parameters.executive.timeout_s = *request.timeout_s;
  }
  if (request.planning_budget_s) {
    if (!(*request.planning_budget_s > 0.0))
      throw InputError("(command line)", "--planning-budget", "a number > 0 seconds");
    scene.parameters.executive.planning_budget_s = *request.planning_budget_s;
  }
  return scene;
}

}  // namespace

int CompletedRun::exit_code() const {
  if (result.status == RunStatus::kIntegratorFailure) return 3;
  return result.status == RunStatus::kSuccess && result.monitors.clean() ? 0 : 1;
}

CompletedRun simulate_run(const RunRequest& request, const LineSink& progress, const LineSink& warn) {
  const auto t0 = std::chrono::steady_clock::now();
  SimulationOptions options = options_of(request);
  check_output_directory(request.out);  // before any work
  const std::string copy_bytes = request.scene_value ? scene_copy(request) : std::string();
  const PreparedScene prepared = prepare_scene(load_requested_scene(request), progress, {}, warn);
  say(progress, fmt::format("simulating {} robots, method {} ({} law), seed {}", prepared.scene.robots.size(),
                            to_string(request.method), to_string(request.law), request.seed));
  options.progress = progress;
  TraceText trace(prepared.scene.robots.size(), !request.plain_trace);  // written while the run goes
  options.rows_recorded = [&trace](const std::vector<TraceRow>& rows) { trace.take(rows); };
  SimulationResult result = simulate(prepared, options);
  const std::string trace_bytes = trace.finish(result.trace);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RunDescription run;
  run.method = options.method;
  run.law = options.law;
  run.planner = planner_of(request);
  run.seed = request.seed;
  run.wall_time_s = wall;
  run.cover = &prepared.cover;
  run.cover_certificate = &prepared.cover_certificate;
  run.robots = request.robots;
  run.timeout_s = request.timeout_s;
  run.planning_budget_s = request.planning_budget_s;
  run.parameter_defaults = request.parameter_defaults;
  run.compress_trace = !request.plain_trace;
  run.caller_versions = request.caller_versions;
  run.trace_bytes = &trace_bytes;
  if (!request.scene_value) {
    write_run_outputs(request.out, prepared.scene, prepared.world, result, run);
    return {prepared.scene, std::move(result)};
  }
  // A scene in memory is recorded as its copy, written now that the previous run is being replaced (a request
  // refused before this leaves the previous run and its copy as they were); its messages above named the file
  // it was read from.
  Scene recorded = prepared.scene;
  recorded.file = request.scene;
  write_file_atomically(request.scene, copy_bytes);
  write_run_outputs(request.out, recorded, prepared.world, result, run);
  return {recorded, std::move(result)};
}

}  // namespace certnav
