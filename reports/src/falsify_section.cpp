// The section of a falsification directory (certnav falsify): its verdict in words, the search's
// convergence, the worst runs, then the worst run's own section (an ordinary run directory).
// reports/ reads outputs only (it does not link sim): falsify.json and runs.jsonl through the run record's
// typed records (analysis/falsify_record.hpp), the ones `certnav falsify` writes with.
#include "certnav/analysis/falsify_record.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"
#include "gnuplot.hpp"
#include "report_parts.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <optional>

namespace certnav::report_parts {
namespace {

// The margin axis with its unit: clearance and funnel margins are lengths; the Lyapunov margin is minus the
// largest excess of V over its bound, in V's own units.
std::string margin_axis_label(const std::string& objective) {
  if (objective == "clearance" || objective == "funnel") return objective + " margin [m]";
  if (objective == "lyapunov") return "Lyapunov margin (-max excess of V over its bound)";
  return objective + " margin";
}

// The search as this section shows it: falsify.json's record and runs.jsonl's, read as the run record's
// typed records (analysis/falsify_record.hpp).
struct Falsification : FalsifyRecord {
  std::vector<FalsifyRunRecord> history;
  /// the searched inputs reach beyond λ (the first stress mode)
  [[nodiscard]] bool beyond_lambda() const {
    return space.lambda > 0.0 && space.amplitude > space.lambda * (1.0 + 1e-12);
  }
};

Falsification read_falsification(const fs::path& dir) {
  const std::string file = (dir / "falsify.json").string();
  Falsification f;
  static_cast<FalsifyRecord&>(f) = falsify_record_from_json(parse_json_file(file), file);
  f.history = read_falsify_runs(dir / "runs.jsonl");
  // The two files are written by one search: they must agree on what ran.
  if (f.history.size() != f.runs) {
    throw InputError(file, "runs", fmt::format("{} (the lines of runs.jsonl)", f.history.size()),
                     std::to_string(f.runs));
  }
  return f;
}

std::string margin_text(double m) {
  return std::isfinite(m) ? fmt::format("{:.4g}", m) : std::string("none (nothing monitored)");
}

// The verdict in words: what was found, then under which assumption, then what it means.
std::string verdict_sentence(const Falsification& f) {
  if (f.first_violation_run) {
    const FalsifyRunRecord& v = f.history[*f.first_violation_run];
    const std::string how =
        v.margin < 0.0 ? fmt::format("{} margin {} &lt; 0", html(f.objective), margin_text(v.margin))
        : v.left_workspace > 0
            ? fmt::format("{} robot{} pushed out of the workspace box (its {} margin {})", v.left_workspace,
                          v.left_workspace == 1 ? " was" : "s were", html(f.objective), margin_text(v.margin))
            : fmt::format(
                  "the monitors flagged it although its {} margin, {}, is not below 0 (a margin "
                  "they watch, e.g. a barrier margin d<sub>ij</sub>, reached zero first)",
                  html(f.objective), margin_text(v.margin));
    return fmt::format("Violation found at run {}: {} (status {}).", v.run, how, html(v.status));
  }
  const FalsifyRunRecord& w = f.history[f.worst.run];
  return fmt::format("No violation in {} runs, worst {} margin {} (run {}, status {}).", f.runs, html(f.objective),
                     margin_text(w.margin), w.run, html(w.status));
}

// What put the search outside the certified setting, in words ("" when nothing did).
std::string stress_causes(const Falsification& f) {
  std::vector<std::string> causes;
  if (f.beyond_lambda()) causes.push_back(fmt::format("A = {:.3g}λ", f.space.amplitude / f.space.lambda));
  if (f.stress_funnel_factor > 1.0)
    causes.push_back(fmt::format("the law's funnel {:.4g} × the certified one", f.stress_funnel_factor));
  return fmt::format("{}", fmt::join(causes, "; "));
}

std::string mode_sentence(const Falsification& f) {
  const std::string gains =
      f.space.gain_mismatch > 0.0
          ? fmt::format(
                " The plant's input gains were searched within 1 &plusmn; {:.3g}, a model error the paper's "
                "assumption does not cover.",
                f.space.gain_mismatch)
          : "";
  if (f.stress) {
    std::string what;
    if (f.beyond_lambda()) {
      what += fmt::format(
          " disturbances up to A = {:.4g} 1/s = {:.3g}&lambda;, OUTSIDE the assumption &Vert;f<sub>i</sub>&Vert; &le; "
          "&lambda;&Vert;v<sub>i</sub>&Vert; (&lambda; = {:.4g} 1/s) the certificates rest on;",
          f.space.amplitude, f.space.amplitude / f.space.lambda, f.space.lambda);
    }
    if (f.stress_funnel_factor > 1.0) {
      what += fmt::format(
          " a law tracking in a funnel {:.4g} &times; wider than the certified one (the certificate and the funnel "
          "monitor "
          "keep the certified width), a deliberately unsound controller;",
          f.stress_funnel_factor);
    }
    return fmt::format(
        "Mode STRESS:{} a violation here shows where the margin runs out, it does not refute a certified claim.{}",
        what, gains);
  }
  return fmt::format(
      "Mode ADMISSIBLE: every input keeps &Vert;f<sub>i</sub>&Vert; &le; &lambda;&Vert;v<sub>i</sub>&Vert; (&lambda; = "
      "{:.4g} 1/s), "
      "the assumption the certificates rest on, so {}{}",
      f.space.lambda,
      f.violation()
          ? "the violation is a failure of the controller under an input it claims to tolerate."
          : "a violation would be a failure of the controller. A search finds counterexamples; it does not prove "
            "there are none (the certificates do).",
      gains);
}

// The searched coordinates in words: the disturbance's, then the optional starts and gains.
std::string space_text(const Falsification& f) {
  std::string out = fmt::format("{} coordinates: {} robot{} &times; (2 + 4&middot;{} harmonics)", f.space.dimension,
                                f.robots, f.robots == 1 ? "" : "s", f.space.harmonics);
  if (f.space.start_radius_m > 0.0) out += fmt::format(", a start offset within {:.4g} m each", f.space.start_radius_m);
  if (f.space.gain_mismatch > 0.0)
    out += fmt::format(", a plant gain within 1 &plusmn; {:.3g} each", f.space.gain_mismatch);
  return out + ", each in [&minus;1, 1]";
}

std::string facts_table(const Falsification& f) {
  return fmt::format(
      "<table class=\"facts\"><tr><th>objective</th><td>{} "
      "margin</td><th>mode</th><td>{}</td><th>&lambda;</th><td>{:.4g} 1/s; searched up to A = {:.4g} 1/s</td></tr>"
      "<tr><th>search</th><td>{}, {} of {} runs{}, seed {}</td><th>search "
      "space</th><td>{}</td><th>&omega;</th><td>{:.4g} rad/s</td></tr>"
      "<tr><th>scene</th><td>{}</td><th>method</th><td>{} ({} law)</td><th>worst run</th><td><code>worst/</code> = run "
      "{}</td></tr></table>\n",
      html(f.objective), f.stress ? "STRESS" : "ADMISSIBLE", f.space.lambda, f.space.amplitude, html(f.search), f.runs,
      f.budget_runs,
      f.violation() && f.runs < f.budget_runs ? " (it stops after the batch of the first violation)" : "", f.seed,
      space_text(f), f.space.omega_rad_s, html(f.scene), html(std::string(to_string(f.method))),
      html(std::string(to_string(f.law))), f.worst.run);
}

// Convergence: every run's margin (a point coloured by its phase), the best margin so far (a step line)
// and 0, below which a margin is a violation. Linear: margins can be negative, and a log axis cannot.
std::string convergence_figure(const Falsification& f, std::size_t index, Figures& figures) {
  static const std::map<std::string, std::string> kPhaseColour{
      {"explore", "#1f77b4"}, {"refine", "#2ca02c"}, {"gradient", "#ff7f0e"}, {"local", "#9467bd"}};
  PlotSpec plot{fmt::format("{} margin of each run", f.objective),
                "run (as numbered in runs.jsonl)",
                margin_axis_label(f.objective),
                false,
                false,
                900,
                340,
                "",
                {}};
  std::vector<PlotSeries> phases;  // in the order the search entered them (the legend's order)
  PlotSeries best{"smallest so far", {}, "steps lw 2 lc rgb '#333333'"};
  PlotSeries flagged{"flagged by the monitors", {}, "points pt 6 ps 1.8 lw 2 lc rgb '#c43c3c'"};
  double lowest = kNoMargin, highest = -kNoMargin;
  for (const FalsifyRunRecord& r : f.history) {
    const auto x = static_cast<double>(r.run);
    if (r.violation) flagged.points.emplace_back(x, std::isfinite(r.margin) ? r.margin : 0.0);
    if (!std::isfinite(r.margin)) continue;
    auto s = std::find_if(phases.begin(), phases.end(), [&](const PlotSeries& p) { return p.title == r.phase; });
    if (s == phases.end()) {
      const auto colour = kPhaseColour.find(r.phase);
      phases.push_back(
          {r.phase,
           {},
           fmt::format("points pt 7 ps 0.9 lc rgb '{}'", colour != kPhaseColour.end() ? colour->second : "#7f7f7f")});
      s = phases.end() - 1;
    }
    s->points.emplace_back(x, r.margin);
    lowest = std::min(lowest, r.margin);
    highest = std::max(highest, r.margin);
    best.points.emplace_back(x, lowest);
  }
  if (!best.points.empty())
    best.points.emplace_back(best.points.back().first + 0.5, lowest);  // the last step drawn to its end
  // 0 always inside the y range with room below it, so the violation line is seen, never on the axis
  const double top = std::max(highest, 0.0), bottom = std::min(std::isfinite(lowest) ? lowest : 0.0, 0.0);
  const double pad = 0.08 * std::max(top - bottom, 1e-9);
  const std::size_t step = std::max<std::size_t>(1, (f.history.size() + 9) / 10);  // whole runs on the x axis
  plot.extra = fmt::format("set xrange [-0.5:{}]\nset xtics 0,{}\nset yrange [{:.17g}:{:.17g}]",
                           static_cast<double>(f.history.size()) - 0.5, step, bottom - pad, top + pad);
  for (PlotSeries& s : phases) plot.series.push_back(std::move(s));
  plot.series.push_back(std::move(best));
  if (!flagged.points.empty()) plot.series.push_back(std::move(flagged));
  const double last = static_cast<double>(f.history.size()) - 0.5;
  plot.series.push_back({"0: below is a violation", {{-0.5, 0.0}, {last, 0.0}}, "lines dt 2 lw 2 lc rgb '#c43c3c'"});
  return figures.add(
      fmt::format("falsify{}-convergence", index), gnuplot_svg(plot),
      fmt::format("Convergence: the {} margin of each run by phase, the smallest so far, and 0", f.objective));
}

// The worst runs in the search's own order of the worst case: a flagged violation first, then the
// smaller margin (runs with nothing monitored last).
std::string worst_table(const Falsification& f) {
  std::vector<const FalsifyRunRecord*> order;
  for (const FalsifyRunRecord& r : f.history) order.push_back(&r);
  std::stable_sort(order.begin(), order.end(), [](const FalsifyRunRecord* a, const FalsifyRunRecord* b) {
    return a->violation != b->violation ? a->violation : a->margin < b->margin;
  });
  constexpr std::size_t kShown = 8;
  std::string out =
      fmt::format("<p>The {} worst of {} runs (each scene file re-runs with <code>certnav simulate</code>):</p>\n",
                  std::min(kShown, order.size()), order.size());
  out +=
      "<table><tr><th>run</th><th>phase</th><th>margin</th><th>flagged</th><th>admissible</th><th>status</"
      "th><th>scene</th></tr>\n";
  for (std::size_t k = 0; k < order.size() && k < kShown; ++k) {
    const FalsifyRunRecord& r = *order[k];
    out += fmt::format(
        "<tr><td>{}{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td><code>{}</code></td></tr>\n",
        r.run, r.run == f.worst.run ? " (worst/)" : "", html(r.phase),
        std::isfinite(r.margin) ? fmt::format("{:.4g}", r.margin) : "–",
        r.violation ? verdict_badge(false, "", "violation") : "no",
        r.admissible ? "yes" : verdict_badge(false, "", "no"),
        html(r.status) + (r.left_workspace > 0 ? fmt::format(", {} left the workspace", r.left_workspace) : ""),
        html(r.scene));
  }
  return out + "</table>\n";
}

SectionVerdict falsify_verdict(const fs::path& dir, const Falsification& f) {
  const std::string label =
      f.stress ? fmt::format("STRESS, outside the certified setting ({}): ", stress_causes(f)) : "";
  const std::string name = dir.lexically_normal().string();
  if (f.first_violation_run) {
    const FalsifyRunRecord& v = f.history[*f.first_violation_run];
    return {false, fmt::format("{}falsification {}: VIOLATION found at run {} ({} margin {}, status {}){}", label, name,
                               v.run, f.objective, margin_text(v.margin), v.status,
                               f.stress ? ""
                               : f.space.gain_mismatch > 0.0
                                   ? ": the controller fails under an admissible disturbance and a plant gain mismatch"
                                   : ": the controller fails under an admissible disturbance")};
  }
  return {true, fmt::format("{}falsification {}: no violation in {} runs, worst {} margin {} (a search, not a proof)",
                            label, name, f.runs, f.objective, margin_text(f.history[f.worst.run].margin))};
}

}  // namespace

Section falsify_section(const fs::path& dir, std::size_t index, Figures& figures) {
  const Falsification f = read_falsification(dir);
  std::string out = fmt::format("<section><h2>Falsification {} — {} margin, {} runs</h2>\n",
                                html(dir.lexically_normal().string()), html(f.objective), f.runs);
  out += fmt::format("<p class=\"verdict {}\"><strong>{}</strong></p>\n<p>{}</p>\n", f.violation() ? "bad" : "ok",
                     verdict_sentence(f), mode_sentence(f));
  out += facts_table(f) + convergence_figure(f, index, figures) + worst_table(f);
  out +=
      "<p>The worst run follows as an ordinary run directory (<code>worst/</code>): certnav check recomputes its "
      "claims "
      "with the disturbance rebuilt from its recorded coefficients.</p>\n</section>\n";
  return {out, falsify_verdict(dir, f)};
}

}  // namespace certnav::report_parts
