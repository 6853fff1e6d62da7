#include "certnav/analysis/run_check.hpp"
#include "certnav/analysis/run_trace.hpp"

#include "certnav/analysis/clearance.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/certificates/tube_certificate.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/world.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace certnav {
namespace {

bool same(double a, double b) { return std::fabs(a - b) <= 1e-12 * (1.0 + std::fabs(a)); }

}  // namespace

bool RunCheckReport::all_hold() const {
  return std::all_of(verdicts.begin(), verdicts.end(), [](const ClaimVerdict& v) { return v.holds; });
}

RunCheckReport check_run(const std::filesystem::path& dir) {
  RunCheckReport report;
  const auto add = [&](std::string claim, bool holds, std::string detail) {
    report.verdicts.push_back({std::move(claim), holds, std::move(detail)});
  };
  const nlohmann::json summary = parse_json_file((dir / run_files::kSummary).string());
  const Scene scene = load_resolved_scene(dir);
  const World world = build_world(scene);
  const std::size_t n = scene.robots.size();
  std::vector<double> radii;
  for (const RobotSpec& r : scene.robots) radii.push_back(r.radius_m);
  const RunTrace trace = read_trace(dir / run_files::kTrace, n);

  const auto claimed = [&](const char* key) -> std::optional<double> {
    if (!summary.contains(key) || !summary[key].is_number()) return std::nullopt;
    return summary[key].get<double>();
  };

  add("trace.rows", summary.contains("trace") && summary["trace"].value("rows", -1L) == static_cast<long>(trace.t.size()),
      fmt::format("{} rows", trace.t.size()));
  bool increasing = true;
  for (std::size_t k = 1; k < trace.t.size(); ++k) increasing = increasing && trace.t[k] > trace.t[k - 1];
  add("trace.time_increasing", increasing, "");

  // Exact clearances at every row.
  double min_obstacle = std::numeric_limits<double>::infinity();
  double min_robot = std::numeric_limits<double>::infinity();
  std::string first_obstacle_violation, first_robot_violation;
  for (std::size_t k = 0; k < trace.t.size(); ++k) {
    const ClearanceSnapshot c = measure_clearances(world.geometry, trace.x[k], radii);
    if (c.min_obstacle() < min_obstacle) min_obstacle = c.min_obstacle();
    if (c.robot_m < min_robot) min_robot = c.robot_m;
    if (!(c.min_obstacle() > 0.0) && first_obstacle_violation.empty()) {
      first_obstacle_violation = fmt::format("robot {} at t = {} has clearance {:.6g} m", c.min_obstacle_robot(), trace.t[k], c.min_obstacle());
    }
    if (n > 1 && !(c.robot_m > 0.0) && first_robot_violation.empty()) {
      first_robot_violation = fmt::format("robots {} and {} at t = {} have clearance {:.6g} m", c.robot_a, c.robot_b, trace.t[k], c.robot_m);
    }
  }
  add("safety.obstacles", first_obstacle_violation.empty(),
      first_obstacle_violation.empty() ? fmt::format("every row clear, min {:.6g} m", min_obstacle) : first_obstacle_violation);
  if (n > 1) {
    add("safety.robots", first_robot_violation.empty(),
        first_robot_violation.empty() ? fmt::format("every row clear, min {:.6g} m", min_robot) : first_robot_violation);
  }
  const auto claim_obstacle = claimed("min_clearance_obstacle_m");
  add("summary.min_clearance_obstacle_m", claim_obstacle && same(*claim_obstacle, min_obstacle),
      fmt::format("claimed {}, recomputed {:.17g}", claim_obstacle ? fmt::format("{:.17g}", *claim_obstacle) : "nothing", min_obstacle));
  if (n > 1) {
    const auto claim_robot = claimed("min_clearance_robot_m");
    add("summary.min_clearance_robot_m", claim_robot && same(*claim_robot, min_robot),
        fmt::format("claimed {}, recomputed {:.17g}", claim_robot ? fmt::format("{:.17g}", *claim_robot) : "nothing", min_robot));
  }

  // The status against the final row.
  const std::string status = summary.value("status", "");
  if (!trace.t.empty()) {
    std::size_t arrived = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if ((trace.x.back()[i] - scene.robots[i].goal).norm() <= scene.parameters.executive.goal_tolerance_m) ++arrived;
    }
    if (status == "success") {
      add("summary.status", arrived == n, fmt::format("success claimed; {} of {} robots within tolerance at the last row", arrived, n));
    } else {
      add("summary.status", arrived < n || status == "unsafe", fmt::format("'{}' claimed; {} of {} robots at their goals", status, arrived, n));
    }
  }

  // Safety events against the claimed count and against the recomputation.
  long safety_events = 0;
  for (const MonitorEvent& e : read_events(dir / run_files::kEvents)) safety_events += is_safety_event(e.type) ? 1 : 0;
  const long claimed_safety = summary.value("safety_violations", -1L);
  add("summary.safety_violations", claimed_safety == safety_events,
      fmt::format("claimed {}, {} safety events in events.jsonl", claimed_safety, safety_events));
  const bool recomputed_safe = first_obstacle_violation.empty() && first_robot_violation.empty();
  add("summary.safety_consistent", !(claimed_safety == 0 && !recomputed_safe),
      claimed_safety == 0 ? "no violation claimed" : "violations claimed");
  // Every certificate, re-verified from its own file against the exact obstacles; every executed escape
  // must have been certified.
  if (summary.contains("certificates") && summary["certificates"].is_array()) {
    for (const auto& name : summary["certificates"]) {
      const std::filesystem::path file = dir / name.get<std::string>();
      const std::string disagreement = recheck_certificate(world.geometry, file);
      add("certificate " + name.get<std::string>(), disagreement.empty(), disagreement.empty() ? "re-verified" : disagreement);
    }
  }
  if (summary.contains("planner_calls")) {
    long executed = 0, executed_certified = 0;
    for (const auto& call : summary["planner_calls"]) {
      if (!call.value("executed", false)) continue;
      ++executed;
      const nlohmann::json certificate = parse_json_file((dir / call["certificate"].get<std::string>()).string());
      if (certificate.value("verdict", "") == "certified") ++executed_certified;
    }
    add("escapes.certified", executed == executed_certified && executed == summary.value("escapes", -1L),
        fmt::format("{} escapes executed, {} with a certified certificate", executed, executed_certified));
  }
  const long claimed_funnel = summary.value("funnel_violations", 0L);
  add("summary.funnel_violations", claimed_funnel == 0, fmt::format("{} claimed by the run's funnel monitor", claimed_funnel));
  const long claimed_lyapunov = summary.value("lyapunov_violations", -1L);
  add("summary.lyapunov_violations", claimed_lyapunov == 0,
      fmt::format("{} claimed by the run's monitor (V and its bound's quadrature are not in the trace: not recomputed)", claimed_lyapunov));
  return report;
}

}  // namespace certnav
