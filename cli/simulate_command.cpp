// `certnav simulate SCENE --method field` and `certnav check DIR` (issue 3).
#include "commands.hpp"
#include "simulate_command.hpp"

#include "certnav/analysis/run_check.hpp"
#include "certnav/lib/disc_cover.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/world.hpp"
#include "certnav/sim/field_simulation.hpp"
#include "certnav/sim/run_outputs.hpp"

#include <fmt/format.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <optional>

namespace certnav::cli {

int run_simulate(const SimulateRequest& request) {
  const SimulateRequest* opt = &request;
  const auto t0 = std::chrono::steady_clock::now();
  Scene scene = load_scene(opt->scene);
  if (opt->robots > 0) keep_first_robots(scene, opt->robots);
  if (scene.robots.empty()) throw InputError(opt->scene, "robots", "at least one robot");
  if (opt->timeout_s) {
    if (!(*opt->timeout_s > 0.0)) throw InputError("(command line)", "--timeout", "a number > 0 seconds");
    scene.parameters.executive.timeout_s = *opt->timeout_s;
  }
  if (opt->planning_budget_s) {
    if (!(*opt->planning_budget_s > 0.0)) throw InputError("(command line)", "--planning-budget", "a number > 0 seconds");
    scene.parameters.executive.planning_budget_s = *opt->planning_budget_s;
  }
  progress("importing " + opt->scene);
  const World world = build_world(scene);
  progress("certified disc cover (epsilon = " + fmt::format("{}", scene.parameters.approx.epsilon_m) + " m)");
  const DiscCover cover = build_disc_cover(world.geometry, {scene.parameters.approx.epsilon_m, scene.parameters.approx.max_disc_depth_m});
  const CoverCertificate certificate = certify_disc_cover(world.geometry, cover);
  if (!certificate.coverage_certified || certificate.hausdorff_bound_m > cover.epsilon_m) {
    throw std::runtime_error("the disc cover could not be certified; run `certnav approx` for the witness");
  }
  check_field_start(scene, cover);
  progress(fmt::format("simulating {} robots, method {} ({} law), seed {}", scene.robots.size(), opt->method, opt->law, opt->seed));
  const PlannerAlgorithm planner = opt->planner == "est" ? PlannerAlgorithm::kEst : PlannerAlgorithm::kRrtConnect;
  SimulationOptions options{opt->law == "printed" ? ControlLaw::kPrinted : ControlLaw::kCorrected, opt->seed, opt->method,
                            planner, {}};
  options.progress = [](const std::string& line) { progress(line); };
  const SimulationResult result = simulate_field(scene, world, cover, options);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_run_outputs(opt->out, scene, world, result, {opt->method, opt->method == "field" ? "" : (opt->method == "hybrid" ? "est" : opt->planner), opt->seed, wall, &cover, &certificate});
  std::size_t arrived = 0;
  for (bool a : result.arrived) arrived += a ? 1 : 0;
  std::cout << fmt::format(
      "{}: {} after {:.2f} s simulated in {:.3f} s ({:.0f}x real time; {} steps, {:.1f} RHS/step); {}/{} arrived; min clearance {:.4g} m to obstacles, "
      "{} to robots; {} Lyapunov, {} safety, {} disturbance, {} funnel violations; {} escapes, {:.3f} s planning; wrote {}\n",
      scene.name, result.status, result.sim_time_s, result.integration_wall_s,
      result.integration_wall_s > 0.0 ? result.sim_time_s / result.integration_wall_s : 0.0, result.steps,
      result.steps > 0 ? static_cast<double>(result.rhs_evaluations) / static_cast<double>(result.steps) : 0.0, arrived,
      scene.robots.size(), result.min_clearance_obstacle_m,
      scene.robots.size() > 1 ? fmt::format("{:.4g} m", result.min_clearance_robot_m) : std::string("-"),
      result.lyapunov_violations, result.safety_violations, result.disturbance_violations, result.funnel_violations,
      result.escapes, result.planning_time_s, opt->out);
  if (result.status == "integrator_failure") return 3;
  const bool clean = result.lyapunov_violations == 0 && result.safety_violations == 0 &&
                     result.disturbance_violations == 0 && result.funnel_violations == 0;
  return result.status == "success" && clean ? 0 : 1;
}

Runner add_simulate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("simulate", "One closed-loop run with monitors: the field policy, the hybrid method or the centralized baseline");
  auto opt = std::make_shared<SimulateRequest>();
  cmd->add_option("SCENE", opt->scene, "Scene .json")->required();
  cmd->add_option("--method", opt->method,
                  "field (the policy alone), hybrid (the paper: certified escapes on deadlock) or centralized (one certified "
                  "plan for all robots from the start, executive.planning_budget_s as its cap)")
      ->capture_default_str()
      ->check(CLI::IsMember({"field", "hybrid", "centralized"}));
  cmd->add_option("--planner", opt->planner, "The centralized baseline's planner: est or rrt-connect (escapes always use EST)")
      ->capture_default_str()
      ->check(CLI::IsMember({"est", "rrt-connect"}));
  cmd->add_option("--robots", opt->robots, "Use the scene's first N robots");
  cmd->add_option("--seed", opt->seed, "Seed of the disturbance constants")->capture_default_str();
  cmd->add_option("--timeout", opt->timeout_s, "Simulated-time budget [s] (default: the scene's executive.timeout_s)");
  cmd->add_option("--planning-budget", opt->planning_budget_s,
                  "Planning time a run may spend [s] (default: executive.planning_budget_s); the centralized baseline's cap");
  cmd->add_option("--out", opt->out, "Run directory (created if missing)")->capture_default_str();
  cmd->add_option("--law", opt->law, "corrected (DESIGN 1.2) or printed (the paper's eq. 3, to see it flagged)")
      ->capture_default_str()
      ->check(CLI::IsMember({"corrected", "printed"}));
  return [opt]() -> int { return run_simulate(*opt); };
}

Runner add_check_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("check", "Re-check a run directory offline: exact clearances, claims, events");
  auto dir = std::make_shared<std::string>();
  cmd->add_option("DIR", *dir, "A run directory written by certnav simulate")->required();
  return [dir]() -> int {
    const RunCheckReport report = check_run(*dir);
    for (const ClaimVerdict& v : report.verdicts) {
      std::cout << fmt::format("{:<40} {}  {}\n", v.claim, v.holds ? "holds" : "FAILS", v.detail);
    }
    std::cout << (report.all_hold() ? "check: every claim holds\n" : "check: VIOLATION or MISMATCH\n");
    return report.all_hold() ? 0 : 1;
  };
}

}  // namespace certnav::cli
