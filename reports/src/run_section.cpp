
#include "certnav/analysis/bench_stats.hpp"
#include "certnav/analysis/clearance.hpp"
#include "certnav/analysis/run_check.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/analysis/run_summary.hpp"
#include "certnav/analysis/run_trace.hpp"
#include "certnav/lib/atomic_file.hpp"
#include "certnav/lib/disc_cover.hpp"
#include "certnav/lib/field_policy.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/timed_path.hpp"
#include "certnav/lib/world.hpp"
#include "gnuplot.hpp"
#include "svg_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "report_parts.hpp"
#include "run_view.hpp"

namespace certnav::report_parts {
namespace {

// A simulated time of the summary, "–" when it has none (no arrival, no success).
std::string seconds_or_dash(const std::optional<double>& t) { return t ? fmt::format("{:.3f} s", *t) : "–"; }

double decimal(const nlohmann::json& j) { return j.is_string() ? std::stod(j.get<std::string>()) : j.get<double>(); }

RunView load_run(const fs::path& dir, std::size_t index, const std::function<void(const std::string&)>& say) {
  RunSummary summary = read_run_summary(dir);
  Scene scene = load_resolved_scene(dir);
  const Parameters params = scene.parameters;
  const bool has_trace = fs::exists(run_files::trace_in(dir));
  // The check first: it rebuilds the world and the certified cover from scene.resolved.json, and the
  // figures are drawn on what it rebuilt (built here only when it did not get that far).
  RunCheckReport check;
  if (has_trace) check = check_run(dir);
  const std::shared_ptr<const World> world = check.prepared
                                                 ? std::shared_ptr<const World>(check.prepared, &check.prepared->world)
                                                 : std::make_shared<const World>(build_world(scene));
  const std::size_t n = scene.robots.size();
  std::vector<double> radii;
  std::vector<Vec2> goals;
  for (const RobotSpec& r : scene.robots) {
    radii.push_back(r.radius_m);
    goals.push_back(r.goal);
  }
  say(fmt::format("report: {} ({} robots)", dir.string(), n));
  DiscCover cover = check.prepared
                        ? check.prepared->cover
                        : build_disc_cover(world->geometry, {params.approx.epsilon_m, params.approx.max_disc_depth_m});
  RunTrace trace;
  if (check.trace) {
    trace = *check.trace;
  } else if (has_trace) {
    trace = read_trace(run_files::trace_in(dir), n);
  }

  // Escapes: certificate files and when each started (the executed planner calls).
  std::vector<Escape> escapes;
  {
    for (const PlannerCallRecord* call : summary.executed_calls()) {
      if (!call->certificate) continue;
      Escape e;
      e.file = *call->certificate;
      e.t_start = call->t;
      e.certificate = parse_json_file((dir / e.file).string());
      for (const auto& r : e.certificate["robots_moved"]) e.moved.push_back(r.get<int>());
      for (const auto& waypoint : e.certificate["path"]) {
        std::vector<Vec2> q;
        for (const auto& p : waypoint) q.emplace_back(decimal(p[0]), decimal(p[1]));
        e.path.push_back(std::move(q));
      }
      for (const auto& s : e.certificate["stationary"]) {
        e.stationary[s["robot"].get<int>()] = {decimal(s["position"][0]), decimal(s["position"][1])};
      }
      escapes.push_back(std::move(e));
    }
  }
  return {std::move(summary),
          std::move(scene),
          params,
          world,
          *world,
          n,
          std::move(radii),
          std::move(goals),
          std::move(cover),
          has_trace,
          std::move(trace),
          std::move(escapes),
          std::move(check),
          fmt::format("run{}-", index)};
}

std::string run_header(const fs::path& dir, const RunView& view) {
  CERTNAV_RUN_VIEW;
  std::string out;
  const std::string status(to_string(summary.status));
  const long violations = summary.monitors.violations();
  out += fmt::format("<section><h2>Run {} — {} ({} robots, method {}, seed {})</h2>\n",
                     html(dir.lexically_normal().string()), html(scene.name), n,
                     html(std::string(to_string(summary.method))), summary.seed);
  out += "<p>" + verdict_badge(status == "success", "solved", "status: " + status) + " " +
         verdict_badge(violations == 0, "no monitor violation", fmt::format("{} monitor violations", violations)) +
         " " +
         (has_trace ? verdict_badge(check.all_hold(), "certnav check: every claim recomputed and holds",
                                    "certnav check: a claim FAILS or is not checked")
                    : std::string(R"(<span class="badge">trace not kept: offline check not re-run</span>)")) +
         "</p>\n";
  // What the import had to say (e.g. a map yaw it ignored), where a reader sees it.
  for (const std::string& w : summary.warnings) out += "<p class=\"warning\">warning: " + html(w) + "</p>\n";
  out += fmt::format(
      "<table class=\"facts\"><tr><th>simulated</th><td>{:.1f} s</td><th>wall</th><td>{:.2f} "
      "s</td><th>planning</th><td>{:.3f} s</td></tr>"
      "<tr><th>escapes</th><td>{}</td><th>min clearance to obstacles</th><td>{:.4g} m</td><th>min clearance between "
      "robots</th><td>{}</td></tr>"
      "<tr><th>min funnel margin</th><td>{}</td><th>&rho; / &tau;</th><td>{}</td><th>integrator "
      "steps</th><td>{}</td></tr>"
      "<tr><th>makespan</th><td>{}</td><th>flowtime</th><td>{}</td><th>robots arrived</th><td>{} of {}</td></tr>"
      "</table>\n",
      summary.sim_time_s, summary.wall_time_s, summary.planning_time_s, escapes.size(),
      summary.monitors.min_clearance_obstacle_m,
      n > 1 ? fmt::format("{:.4g} m", summary.monitors.min_clearance_robot_m) : "–",
      summary.monitors.min_funnel_margin_m < 1e299 ? fmt::format("{:.4g} m", summary.monitors.min_funnel_margin_m)
                                                   : "–",
      summary.funnel ? fmt::format("{:.4g} m / {:.4g} m", summary.funnel->rho_m, summary.funnel->tau_m) : "–",
      summary.integrator.steps, seconds_or_dash(summary.makespan_s), seconds_or_dash(summary.flowtime_s),
      std::count_if(summary.robots.begin(), summary.robots.end(),
                    [](const RobotOutcome& r) { return r.arrival_t_s.has_value(); }),
      summary.robots.size());

  return out;
}

// Each robot's arrival as summary.json claims it (and certnav check recomputes it from the events): when it
// first came within its goal tolerance, and whether it was within it at the end. Open for a few robots.
std::string robots_table(const RunView& view) {
  CERTNAV_RUN_VIEW;
  std::string rows;
  for (std::size_t i = 0; i < summary.robots.size(); ++i) {
    const RobotOutcome& r = summary.robots[i];
    rows += fmt::format("<tr><td>{}</td><td>{}</td><td>{:.4g} m</td><td>{}</td></tr>\n", i,
                        seconds_or_dash(r.arrival_t_s), r.radius_m, r.arrived ? "yes" : "no");
  }
  return fmt::format(
      "<details{}><summary>Robots: arrival times (makespan {}, flowtime {})</summary><table><tr><th>robot</th>"
      "<th>arrival [s]</th><th>radius</th><th>within its goal at the end</th></tr>\n{}</table></details>\n",
      summary.robots.size() <= 20 ? " open" : "", seconds_or_dash(summary.makespan_s),
      seconds_or_dash(summary.flowtime_s), rows);
}

std::string check_table(const RunView& view) {
  CERTNAV_RUN_VIEW;
  std::string out;
  out +=
      "<h3>Offline check (certnav check)</h3><table><tr><th>claim</th><th>verdict</th><th>witness / detail</th></tr>\n";
  for (const ClaimVerdict& v : check.verdicts) {
    out += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td></tr>\n", html(v.claim),
                       verdict_badge(v.holds, "holds", "FAILS"), html(v.detail));
  }
  out += "</table>\n";
  return out;
}

std::string certificates_table(const fs::path& dir, const RunView& view) {
  CERTNAV_RUN_VIEW;
  std::string out;
  out += "<h3>Certificates</h3>";
  if (summary.certificates.empty())
    out += "<p>No escape was planned.</p>";
  else {
    out +=
        "<table><tr><th>file</th><th>robots moved</th><th>waypoints</th><th>verdict</th><th>executed</th><th>min "
        "margin [m]</th><th>witness</th></tr>\n";
    // Executed: the certificates the run tracked (the certified ones of its executed calls; the others were
    // rejected, or certified parts of a concurrent escape whose joint path ran instead).
    std::set<std::string> executed;
    if (summary.planner_calls) {
      for (const PlannerCallRecord& call : *summary.planner_calls) {
        if (call.executed && call.certificate) executed.insert(*call.certificate);
      }
    }
    for (const std::string& name : summary.certificates) {
      const nlohmann::json c = parse_json_file((dir / name).string());
      const auto& w = c["witness"];
      // (the witness: the robot whose margin is least and what it is least to — a wall segment of the exact
      // obstacles, a moving or a stationary robot; nothing else for the workspace, whose "other" is -1)
      const long other = w.value("other", -1L);
      out += fmt::format(
          "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.6g}</td><td>{} (robot {}{})</td></tr>\n",
          html(name), html(c["robots_moved"].dump()), c["path"].size(),
          verdict_badge(c["verdict"] == "certified", "certified", c["verdict"].get<std::string>()),
          executed.count(name) != 0 ? "yes" : "no", c.value("min_margin_m", 0.0), html(w.value("kind", "")),
          w.value("robot", -1),
          other >= 0 ? fmt::format(", {} {}", w.value("kind", "") == "obstacle" ? "wall segment" : "robot", other)
                     : std::string());
    }
    out += "</table>\n";
  }
  return out;
}

std::string events_table(const fs::path& dir, const RunView& view) {
  CERTNAV_RUN_VIEW;
  std::string out;
  // Events (the first 200).
  {
    std::size_t count = 0;
    std::string rows;
    for (const MonitorEvent& e : read_events(dir / run_files::kEvents)) {
      if (++count > 200) continue;
      rows += fmt::format("<tr><td>{:.3f}</td><td>{}</td><td>{}</td><td>{:.6g}</td><td>{}</td></tr>\n", e.t,
                          html(std::string(to_string(e.type))), html(nlohmann::json(e.robots).dump()), e.size,
                          html(e.detail));
    }
    out += fmt::format(
        "<details><summary>Events ({}{})</summary><table><tr><th>t [s]</th><th>type</th><th>robots</th><th>size</th>"
        "<th>detail</th></tr>\n{}</table></details>\n",
        count, count > 200 ? ", the first 200 shown" : "", rows);
  }
  out += "<details><summary>Parameters and versions</summary><pre>" +
         html(parameters_to_json(summary.parameters).dump(2)) + "\n" + html(summary.versions.dump(2)) +
         "</pre></details>\n</section>\n";
  return out;
}

}  // namespace

// The run's line of the page-level verdict: what certnav check recomputed, and the status.
SectionVerdict run_verdict(const fs::path& dir, const RunView& view) {
  const std::string name = "run " + dir.lexically_normal().string();
  if (!view.has_trace)
    return {false,
            name + ": its trace is not in the directory, so it was not checked (certnav check --rerun regenerates it)"};
  std::string failing, unchecked;
  for (const ClaimVerdict& v : view.check.verdicts) {
    if (!v.checked)
      unchecked += (unchecked.empty() ? "" : ", ") + v.claim;
    else if (!v.holds)
      failing += (failing.empty() ? "" : ", ") + v.claim;
  }
  const std::string status = view.check.status ? std::string(to_string(*view.check.status)) : "unknown";
  std::string line = name + ": status " + status + "; ";
  if (failing.empty() && unchecked.empty())
    line += fmt::format("every one of {} claims recomputed and holds", view.check.verdicts.size());
  if (!failing.empty()) line += "claims that FAIL: " + failing;
  if (!unchecked.empty()) line += (failing.empty() ? "" : "; ") + std::string("not checked: ") + unchecked;
  return {view.check.passed(), line, failing.empty() && unchecked.empty()};
}

Section run_section(const fs::path& dir, std::size_t index, Figures& figures,
                    const std::function<void(const std::string&)>& say) {
  const RunView view = load_run(dir, index, say);
  std::string out = run_header(dir, view) + robots_table(view) + scene_figure(view, figures);
  if (view.has_trace) {
    out += lyapunov_figure(view, figures) + clearance_figure(view, figures);
    if (!view.escapes.empty()) out += funnel_figure(view, figures);
    out += check_table(view);
  }
  return {out + certificates_table(dir, view) + events_table(dir, view), run_verdict(dir, view)};
}

}  // namespace certnav::report_parts
