// The figures of a run's section (run_view.hpp): the scene with trajectories and certified tubes, V and its
// bound, the clearances with each robot's arrival and the makespan (the run's timeline), the funnels of the executed
// escapes.
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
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
#include "report_parts.hpp"
#include "run_view.hpp"
#include "svg_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace certnav::report_parts {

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

// The run's timeline marks: a dashed line in each robot's colour at its arrival (summary.json's arrival_t_s,
// numbered at the top), a solid one at the makespan. Robots that arrive together share one number's place, so
// only the first 24 are numbered; every one is drawn.
std::string arrival_marks(const RunSummary& summary) {
  std::string marks;
  for (std::size_t i = 0; i < summary.robots.size(); ++i) {
    const std::optional<double>& t = summary.robots[i].arrival_t_s;
    if (!t) continue;
    marks += fmt::format(
        "set arrow from first {0:.17g}, graph 0 to first {0:.17g}, graph 1 nohead dt 2 lw 1.2 "
        "lc rgb '{1}'\n",
        *t, SvgWriter::palette(i));
    if (i < 24)
      marks += fmt::format("set label '{0}' at first {1:.17g}, graph {2:.2f} center tc rgb '{3}' font ',8'\n", i, *t,
                           0.96 - 0.05 * static_cast<double>(i % 4), SvgWriter::palette(i));
  }
  if (summary.makespan_s) {
    marks += fmt::format(
        "set arrow from first {0:.17g}, graph 0 to first {0:.17g}, graph 1 nohead lw 2 lc rgb '#d62728'\n"
        "set label 'makespan' at first {0:.17g}, graph 0.06 right offset -0.5, 0 tc rgb '#d62728' font ',9'\n",
        *summary.makespan_s);
  }
  return marks;
}

std::string clearance_figure(const RunView& view, Figures& figures) {
  CERTNAV_RUN_VIEW;
  std::string out;
  // Minimum clearance over time (exact geometry, sampled rows), with the run's arrivals and makespan: the
  // run's timeline, where a clearance dip beside a robot's arrival shows it being pushed.
  PlotSpec clearance{"Minimum clearance (exact geometry), arrivals marked",
                     "t [s]",
                     "clearance [m]",
                     false,
                     true,
                     760,
                     340,
                     arrival_marks(summary),
                     {}};
  PlotSeries co{"to obstacles", {}, "lines lw 2 lc rgb '#1d3f73'"},
      cr{"between robots", {}, "lines lw 1.5 lc rgb '#2ca02c'"};
  for (std::size_t k : sample_rows(trace.t.size(), 1500)) {
    const ClearanceSnapshot c = measure_clearances(world.geometry, trace.x[k], radii);
    co.points.emplace_back(trace.t[k], c.min_obstacle());
    if (n > 1) cr.points.emplace_back(trace.t[k], c.robot_m);
  }
  clearance.series = {co, cr};
  out += figures.add(prefix + "clearance", gnuplot_svg(clearance),
                     "Minimum clearance at the trace rows (the check covers every row); dashed, in each robot's "
                     "colour and numbered: its arrival (first within its goal tolerance); solid red: the makespan "
                     "(every robot within its tolerance at once)");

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

}  // namespace certnav::report_parts
