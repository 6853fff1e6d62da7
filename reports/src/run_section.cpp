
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

namespace certnav::report_parts {
namespace {

double decimal(const nlohmann::json& j) { return j.is_string() ? std::stod(j.get<std::string>()) : j.get<double>(); }

struct Escape {
  std::string file;
  double t_start = 0.0;
  std::vector<int> moved;
  std::vector<std::vector<Vec2>> path;
  std::map<int, Vec2> stationary;
  nlohmann::json certificate;
};

// Everything a run's section shows, read once.
struct RunView {
  RunSummary summary;
  Scene scene;
  Parameters params;
  std::shared_ptr<const World> world_owner;  ///< the check's (inside its PreparedScene) or built here
  const World& world;
  std::size_t n;
  std::vector<double> radii;
  std::vector<Vec2> goals;
  DiscCover cover;
  bool has_trace;
  RunTrace trace;
  std::vector<Escape> escapes;
  RunCheckReport check;
  std::string prefix;
};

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

#define CERTNAV_RUN_VIEW                                                                                              \
  [[maybe_unused]] const auto& [summary, scene, params, world_owner, world, n, radii, goals, cover, has_trace, trace, \
                                escapes, check, prefix] = view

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
      "steps</th><td>{}</td></tr></table>\n",
      summary.sim_time_s, summary.wall_time_s, summary.planning_time_s, escapes.size(),
      summary.monitors.min_clearance_obstacle_m,
      n > 1 ? fmt::format("{:.4g} m", summary.monitors.min_clearance_robot_m) : "–",
      summary.monitors.min_funnel_margin_m < 1e299 ? fmt::format("{:.4g} m", summary.monitors.min_funnel_margin_m)
                                                   : "–",
      summary.funnel ? fmt::format("{:.4g} m / {:.4g} m", summary.funnel->rho_m, summary.funnel->tau_m) : "–",
      summary.integrator.steps);

  return out;
}

std::string scene_figure(const RunView& view, Figures& figures) {
  CERTNAV_RUN_VIEW;
  std::string out;
  // The scene.
  {
    SvgWriter svg(world.workspace, 1100.0);
    svg.set_id_prefix(prefix);
    svg.title(scene.name, fmt::format("{} robots, {} discs (epsilon {} m), {} escapes", n, cover.discs.size(),
                                      params.approx.epsilon_m, escapes.size()));
    svg.begin_world();
    if (world.geometry.map()) svg.raster(*world.geometry.map());
    svg.polygons(world.geometry.polygons(), "#3b6fb6", 0.18, "#1d3f73");
    for (std::size_t k = 0; k < cover.discs.size(); ++k) {
      const bool exact = k < cover.exact_circle_count;  // circular obstacles are their own discs
      svg.circle(cover.discs[k], exact ? "#7a7a7a" : "#f28e2b", exact ? 0.5 : 0.05, exact ? "#555555" : "#e8a065");
    }
    const double tau = summary.funnel ? summary.funnel->tau_m : 0.0;
    for (const Escape& e : escapes) {
      for (std::size_t m = 0; m < e.moved.size(); ++m) {
        std::vector<Vec2> line;
        for (const auto& q : e.path) line.push_back(q[m]);
        const auto robot = static_cast<std::size_t>(e.moved[m]);
        svg.tube(line, SvgWriter::palette(robot), 2.0 * (radii[robot] + tau), 0.18);
        svg.polyline(line, "#000000", 1.0, 0.8, true);
      }
    }
    if (has_trace) {
      const auto rows = sample_rows(trace.t.size(), 3000);
      for (std::size_t i = 0; i < n; ++i) {
        std::vector<Vec2> line;
        for (std::size_t k : rows) line.push_back(trace.x[k][i]);
        svg.polyline(line, SvgWriter::palette(i), 1.4, 0.95);
      }
    }
    // Starts (pale), where each robot ended (solid) and the goals' stars on top: an arrived robot's disc
    // covers its goal, and the star stays visible on it.
    for (std::size_t i = 0; i < n; ++i)
      svg.circle({scene.robots[i].start, radii[i]}, SvgWriter::palette(i), 0.35, "#000000");
    if (has_trace) {
      for (std::size_t i = 0; i < n; ++i)
        svg.circle({trace.x.back()[i], radii[i]}, SvgWriter::palette(i), 0.9, "#000000");
    }
    for (std::size_t i = 0; i < n; ++i) svg.star(goals[i], radii[i], SvgWriter::palette(i));
    svg.end_world();
    // Robot numbers at starts and goals, as certificates and events name them ("robot 3"), a goal's
    // marked g. Each on its own disc where it fits, else beside it, clear of the other labels and of the
    // other robots' discs (a goal is often another robot's start; on a big map goals sit side by side).
    std::vector<SvgWriter::PointLabel> labels;
    std::vector<Disc> discs;
    for (std::size_t i = 0; i < n; ++i) {
      labels.push_back({{scene.robots[i].start, radii[i]}, std::to_string(i), SvgWriter::palette(i)});
      discs.push_back({scene.robots[i].start, radii[i]});
      discs.push_back({goals[i], radii[i]});
      if (has_trace) discs.push_back({trace.x.back()[i], radii[i]});
    }
    for (std::size_t i = 0; i < n; ++i)
      labels.push_back({{goals[i], radii[i]}, "g" + std::to_string(i), SvgWriter::palette(i)});
    (void)svg.labels(labels, discs);
    svg.metre_axes();
    svg.legend({{"#3b6fb6", "exact obstacles"},
                {"#f28e2b", "cover discs"},
                {SvgWriter::kRobotColours,
                 "robot i (its colour): trajectory, pale start disc labelled i, solid disc where it ended, goal star "
                 "labelled gi (drawn on top), escape tube 2(r + tau) wide (pale, dashed centre)"}});
    out += figures.add(prefix + "scene", svg.finish(),
                       "The scene: exact obstacles, discs, trajectories, certified escape tubes");
  }

  return out;
}

// V(t) and its bound exactly as `certnav check` recomputed them (the actual disturbance, Simpson's rule
// on the interpolant between rows); the caption is the check's finding, not a fixed sentence.
std::string lyapunov_figure(const RunView& view, Figures& figures) {
  CERTNAV_RUN_VIEW;
  if (check.lyapunov.empty()) return {};
  PlotSpec lyapunov{"Lyapunov function in field phases", "t [s]", "V", false, true, 760, 340, "", {}};
  PlotSeries vs{"V(t)", {}, "lines lw 2 lc rgb '#1f77b4'"},
      bs{"V(t_a) + integral of its bound", {}, "lines lw 1.5 dt 2 lc rgb '#d62728'"};
  const auto& points = check.lyapunov;
  // Every field phase's first and last points are plotted, however short the phase, and each phase is
  // a curve of its own (its bound restarts from V at its start).
  std::vector<std::size_t> rows = sample_rows(points.size(), 2000);
  for (std::size_t k = 1; k < points.size(); ++k) {
    if (points[k].phase_start) rows.insert(rows.end(), {k - 1, k});
  }
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  // The log axis from a decade below the smallest V plotted: the bound, which falls far below V (it may go
  // negative), is cut there instead of stretching the axis down to where no V lies.
  double v_min = std::numeric_limits<double>::infinity();
  for (std::size_t k : rows) {
    if (points[k].v > 0.0) v_min = std::min(v_min, points[k].v);
  }
  const double floor = std::isfinite(v_min) ? std::pow(10.0, std::floor(std::log10(v_min)) - 1.0) : 1e-12;
  lyapunov.extra = fmt::format("set yrange [{:.3g}:*]", floor);
  for (std::size_t k : rows) {
    if (k > 0 && points[k].phase_start) {
      vs.points.emplace_back(points[k].t, std::nan(""));
      bs.points.emplace_back(points[k].t, std::nan(""));
    }
    vs.points.emplace_back(points[k].t, std::max(points[k].v, floor));
    bs.points.emplace_back(points[k].t, std::max(points[k].bound, floor));
  }
  lyapunov.series = {vs, bs};
  const auto verdict = std::find_if(check.verdicts.begin(), check.verdicts.end(),
                                    [](const ClaimVerdict& v) { return v.claim == "lyapunov"; });
  const std::string finding = verdict == check.verdicts.end()
                                  ? std::string("certnav check did not recompute it (not checked)")
                              : verdict->holds ? "it holds: " + verdict->detail
                                               : "it FAILS: " + verdict->detail;
  return figures.add(
      prefix + "lyapunov", gnuplot_svg(lyapunov),
      "V(t) against V(t_a) + the integral of its bound with the actual disturbance, as certnav check recomputed them "
      "(Simpson's rule on the interpolant between rows); " +
          finding);
}

std::string clearance_figure(const RunView& view, Figures& figures) {
  CERTNAV_RUN_VIEW;
  std::string out;
  // Minimum clearance over time (exact geometry, sampled rows).
  PlotSpec clearance{"Minimum clearance (exact geometry)", "t [s]", "clearance [m]", false, true, 760, 340, "", {}};
  PlotSeries co{"to obstacles", {}, "lines lw 2 lc rgb '#1d3f73'"},
      cr{"between robots", {}, "lines lw 1.5 lc rgb '#2ca02c'"};
  for (std::size_t k : sample_rows(trace.t.size(), 1500)) {
    const ClearanceSnapshot c = measure_clearances(world.geometry, trace.x[k], radii);
    co.points.emplace_back(trace.t[k], c.min_obstacle());
    if (n > 1) cr.points.emplace_back(trace.t[k], c.robot_m);
  }
  clearance.series = {co, cr};
  out += figures.add(prefix + "clearance", gnuplot_svg(clearance),
                     "Minimum clearance at the trace rows (the check covers every row)");

  return out;
}

// Each robot's tracking error |e|_inf = |x_i - x_d,i|_inf over rho during the escapes, log scale: the
// funnel holds while every curve stays below 1. One panel per escape, over the escape's own time: on the
// run's axis a 5 s escape of a 500 s run would be a spike.
constexpr std::size_t kMaxFunnelPanels = 12;

std::string funnel_figure(const RunView& view, Figures& figures) {
  CERTNAV_RUN_VIEW;
  const double rho = summary.funnel ? summary.funnel->rho_m : 0.0;
  if (escapes.empty() || !(rho > 0.0)) return {};
  std::vector<TimedPath> timed;
  for (const Escape& e : escapes) timed.emplace_back(e.path, params.ppc.path_speed_m_s);
  // Per escape: each moving robot's curve and the largest ratio of the robots holding station.
  struct Panel {
    std::vector<PlotSeries> per_robot;
    PlotSeries holding{"holding station (largest)", {}, "lines lw 1 lc rgb '#999999'"};
    double t_first = std::numeric_limits<double>::infinity(), t_last = -std::numeric_limits<double>::infinity();
  };
  std::vector<Panel> panels(escapes.size());
  for (std::size_t j = 0; j < escapes.size(); ++j) {
    for (const int robot : escapes[j].moved) {
      const auto i = static_cast<std::size_t>(robot);
      panels[j].per_robot.push_back(
          {fmt::format("robot {}", i), {}, fmt::format("lines lw 1.2 lc rgb '{}'", SvgWriter::palette(i))});
    }
  }
  for (std::size_t k : sample_rows(trace.t.size(), 6000)) {
    if (trace.phase[k] != trace_columns::kEscape) continue;
    std::size_t active = 0;
    for (std::size_t j = 0; j < escapes.size(); ++j) {
      if (escapes[j].t_start <= trace.t[k]) active = j;
    }
    const Escape& e = escapes[active];
    Panel& panel = panels[active];
    panel.t_first = std::min(panel.t_first, trace.t[k]);
    panel.t_last = std::max(panel.t_last, trace.t[k]);
    double hold = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto it = std::find(e.moved.begin(), e.moved.end(), static_cast<int>(i));
      const bool moving = it != e.moved.end();
      const Vec2 reference =
          moving ? timed[active].at(static_cast<std::size_t>(it - e.moved.begin()), trace.t[k] - e.t_start).position
                 : e.stationary.at(static_cast<int>(i));
      const double ratio = std::max((trace.x[k][i] - reference).cwiseAbs().maxCoeff() / rho, 1e-6);
      if (moving) {
        panel.per_robot[static_cast<std::size_t>(it - e.moved.begin())].points.emplace_back(trace.t[k], ratio);
      } else {
        hold = std::max(hold, ratio);
      }
    }
    if (n > e.moved.size()) panel.holding.points.emplace_back(trace.t[k], hold);
  }
  std::vector<PlotSpec> specs;
  for (std::size_t j = 0; j < panels.size() && specs.size() < kMaxFunnelPanels; ++j) {
    Panel& panel = panels[j];
    if (!(panel.t_first <= panel.t_last)) continue;  // (an escape the trace has no row of)
    const double pad = std::max(1e-3, 0.02 * (panel.t_last - panel.t_first));
    PlotSpec spec{fmt::format("escape {}: t = {:.4g} to {:.4g} s", j, panel.t_first, panel.t_last),
                  "t [s]",
                  "|e|_inf / rho",
                  false,
                  true,
                  380,
                  290,
                  fmt::format("set yrange [1e-6:10]\nset xrange [{:.17g}:{:.17g}]\nset xtics rotate by -30\n"
                              "set arrow from graph 0, first 1 to graph 1, first 1 nohead lw 2 lc rgb '#d62728'\n"
                              "set label 'funnel boundary' at graph 0.02, first 2.2 tc rgb '#d62728' font ',9'\n"
                              "set key below horizontal maxcols 3 width -2 font ',9' samplen 1",
                              panel.t_first - pad, panel.t_last + pad),
                  std::move(panel.per_robot)};
    if (!panel.holding.points.empty()) spec.series.push_back(std::move(panel.holding));
    specs.push_back(std::move(spec));
  }
  if (specs.empty()) return {};
  const auto verdict = std::find_if(check.verdicts.begin(), check.verdicts.end(),
                                    [](const ClaimVerdict& v) { return v.claim == "funnel"; });
  const std::string finding = verdict == check.verdicts.end() ? "certnav check did not recompute it (not checked)"
                              : verdict->holds
                                  ? "certnav check recomputed it at every row and it holds: " + verdict->detail
                                  : "certnav check recomputed it and it FAILS: " + verdict->detail;
  const std::string shown =
      specs.size() < escapes.size() ? fmt::format(" (the first {} of {} escapes)", specs.size(), escapes.size()) : "";
  return figures.add(
      prefix + "funnel",
      gnuplot_panels_svg("Tracking error relative to the funnel, one panel per escape" + shown, specs, 3),
      fmt::format("|e|_inf / rho of each escaping robot and the largest of the robots holding station, one panel per "
                  "executed escape over its own time{} (rho = {:.4g} m; the funnel boundary is 1); ",
                  shown, rho) +
          finding);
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
  std::string out = run_header(dir, view) + scene_figure(view, figures);
  if (view.has_trace) {
    out += lyapunov_figure(view, figures) + clearance_figure(view, figures);
    if (!view.escapes.empty()) out += funnel_figure(view, figures);
    out += check_table(view);
  }
  return {out + certificates_table(dir, view) + events_table(dir, view), run_verdict(dir, view)};
}

}  // namespace certnav::report_parts
