#include "certnav/sim/simulate_run.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/prepared_scene.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/sim/run_outputs.hpp"
#include "trace_text.hpp"

#include <fmt/format.h>

#include <chrono>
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
  options.seed = request.seed;
  return options;
}

Scene load_requested_scene(const RunRequest& request) {
  Scene scene = load_scene(request.scene);
  if (request.robots > 0) keep_first_robots(scene, request.robots);
  if (scene.robots.empty()) throw InputError(request.scene, "robots", "at least one robot");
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
  run.compress_trace = !request.plain_trace;
  run.caller_versions = request.caller_versions;
  run.trace_bytes = &trace_bytes;
  write_run_outputs(request.out, prepared.scene, prepared.world, result, run);
  return {prepared.scene, std::move(result)};
}

}  // namespace certnav
