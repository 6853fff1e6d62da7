// `certnav simulate SCENE`: one closed-loop run with its monitors, written as a run directory.
#include "simulate_command.hpp"
#include "commands.hpp"
#include "warnings.hpp"

#include "certnav/lib/scene.hpp"
#include "certnav/sim/simulation.hpp"

#include <fmt/format.h>
#include <oneapi/tbb/version.h>

#include <iostream>
#include <memory>

namespace certnav::cli {

namespace {

// One line for a person: what ended the run, how fast, what the monitors found.
void print_run_line(const Scene& scene, const SimulationResult& result, const std::string& out) {
  std::size_t arrived = 0;
  for (bool a : result.arrived) arrived += a ? 1 : 0;
  const IntegratorStats& integ = result.integrator;
  const MonitorSummary& m = result.monitors;
  std::cout << fmt::format(
      "{}: {} after {:.2f} s simulated in {:.3f} s ({:.0f}x real time; {} steps, {:.1f} RHS/step); {}/{} arrived; min "
      "clearance {:.4g} m to obstacles, "
      "{} to robots; {} Lyapunov, {} safety, {} disturbance, {} funnel violations; {} escapes, {:.3f} s planning; "
      "wrote {}\n",
      scene.name, to_string(result.status), result.sim_time_s, integ.integration_wall_s,
      integ.integration_wall_s > 0.0 ? result.sim_time_s / integ.integration_wall_s : 0.0, integ.steps,
      integ.steps > 0 ? static_cast<double>(integ.rhs_evaluations) / static_cast<double>(integ.steps) : 0.0, arrived,
      scene.robots.size(), m.min_clearance_obstacle_m,
      scene.robots.size() > 1 ? fmt::format("{:.4g} m", m.min_clearance_robot_m) : std::string("-"),
      m.lyapunov_violations, m.safety_violations, m.disturbance_violations, m.funnel_violations,
      result.executive.escapes, result.executive.planning_time_s, out);
}

}  // namespace

int run_simulate(const SimulateRequest& request) {
  SimulateRequest with_versions = request;
  with_versions.caller_versions = {{"tbb", TBB_VERSION_STRING}};  // (the bench's thread pool: certnav links it)
  const CompletedRun run = simulate_run(
      with_versions, [](const std::string& line) { progress(line); }, print_warning);
  print_run_line(run.scene, run.result, request.out);
  return run.exit_code();
}

Runner add_simulate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "simulate", "One closed-loop run with monitors: the field policy, the hybrid method or the centralized baseline");
  auto opt = std::make_shared<SimulateRequest>();
  cmd->add_option("SCENE", opt->scene, "Scene .json or a bundled scene's name")->required();
  add_named_option(
      cmd, "--method", opt->method, method_names(),
      "field (the policy alone), hybrid (the paper: certified escapes on deadlock) or centralized (one certified "
      "plan for all robots from the start, executive.planning_budget_s as its cap)")
      ->default_str(std::string(to_string(opt->method)));
  add_named_option(
      cmd, "--planner", opt->planner, planner_choice_names(),
      "Escape planner. hybrid: portfolio (default; in order: a stuck robot's grid route straightened, make-way "
      "plans for the robots on a route, side-steps, each robot alone at a glance with EST, RRT-Connect on the "
      "clusters of robots in each other's way, then the paper's subsets), est (the paper's Alg. 2 alone) or "
      "rrt-connect (Alg. 2's subsets with RRT-Connect); centralized: est (default, the paper's baseline) or "
      "rrt-connect");
  cmd->add_option("--robots", opt->robots, "Use the scene's first N robots (default: all)")->check(at_least_one());
  cmd->add_option("--seed", opt->seed, "Seed of the disturbance constants")->capture_default_str();
  cmd->add_option("--timeout", opt->timeout_s, "Simulated-time budget [s] (default: the scene's executive.timeout_s)");
  cmd->add_option("--planning-budget", opt->planning_budget_s,
                  "Planning time a run may spend [s] (default: executive.planning_budget_s): the hybrid's total over "
                  "its escapes, the "
                  "centralized baseline's one plan");
  cmd->add_option("--out", opt->out,
                  "Run directory: created if missing; a previous run in it is replaced, anything else refused")
      ->capture_default_str();
  cmd->add_option("--parameter-defaults", opt->parameter_defaults,
                  "Edition of the parameters' defaults that the scene's absent fields take: 3 (the current: "
                  "integrator.rtol 1e-9, field.k_goal 0.3 with the goal pull bounded at 0.5 m/s), 2 (rtol 1e-9, the "
                  "paper's k_goal 0.01, unbounded) or 1 (rtol 1e-8 and the paper's gains: how runs before editions "
                  "were made, the committed study's among them)")
      ->capture_default_str();
  cmd->add_flag("--plain-trace", opt->plain_trace, "Write trace.csv uncompressed (default: trace.csv.gz, gzip)");
  add_named_option<ControlLaw>(cmd, "--law", opt->law, kControlLawNames,
                               "corrected (DESIGN 1.2) or printed (the paper's eq. 3, to see it flagged)")
      ->default_str(std::string(to_string(opt->law)));
  return [opt]() -> int {
    opt->scene = scene_argument_as_given(opt->scene);  // (a path, else a bundled scene's name)
    return run_simulate(*opt);
  };
}

}  // namespace certnav::cli
