// The section of a falsification directory (certnav falsify): its verdict in words, the search's
// convergence, the worst runs, then the worst run's own section (an ordinary run directory).
// reports/ reads outputs only (it does not link sim), so falsify.json and runs.jsonl are read here by
// their field names.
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

constexpr double kNoMargin = std::numeric_limits<double>::infinity();  // nothing was monitored (null)

struct FalsifyRun {
  std::size_t index = 0;
  std::string phase;
  double margin = kNoMargin;
  bool violation = false;
  bool admissible = true;
  std::string status;
  std::size_t workspace_exits = 0;  ///< robots pushed out of the workspace box (a clearance violation)
  std::string scene;
};

struct Falsification {
  std::string objective, method, law, search, mode, scene;
  std::size_t robots = 0, budget = 0, runs = 0, seed = 0;
  double lambda = 0.0, amplitude = 0.0, omega = 0.0;
  double funnel_factor = 1.0;  ///< the law's funnel over the certified one (stress when > 1)
  double start_radius_m = 0.0, gain_mismatch = 0.0;  ///< the optional coordinates (0: not searched)
  std::size_t harmonics = 0, dimension = 0;
  bool violation = false;
  std::optional<std::size_t> first_violation;
  std::size_t worst = 0;
  std::vector<FalsifyRun> history;
  [[nodiscard]] bool stress() const { return mode == "stress"; }
  /// the searched inputs reach beyond λ (the first stress mode)
  [[nodiscard]] bool beyond_lambda() const { return lambda > 0.0 && amplitude > lambda * (1.0 + 1e-12); }
};

constexpr long kMaxCount = std::numeric_limits<long>::max();

std::size_t count(JsonObjectReader& in, const std::string& key) { return static_cast<std::size_t>(in.integer_in(key, 0, kMaxCount)); }

// runs.jsonl: one object per run, in the order the search ran them; a bad line is named by its number.
std::vector<FalsifyRun> read_history(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "(file)", "the search's runs, one JSON object per line, as certnav falsify writes them");
  std::vector<FalsifyRun> runs;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::string where = fmt::format("{}:{}", file.string(), number);
    const nlohmann::json j = parse_json_text(line, where, DocumentLimits::kMaxLineBytes);
    JsonObjectReader r(j, where, "");
    FalsifyRun run;
    run.index = count(r, "run");
    if (run.index != runs.size()) throw InputError(where, "run", fmt::format("{} (runs numbered in order from 0)", runs.size()), std::to_string(run.index));
    run.phase = r.string("phase");
    run.margin = r.null("margin") ? kNoMargin : r.number("margin");
    run.violation = r.boolean("violation");
    run.admissible = r.boolean("admissible");
    run.status = r.string("status");
    run.workspace_exits = r.has("left_workspace") ? count(r, "left_workspace") : 0;  // absent before exits were counted
    run.scene = r.string("scene");
    runs.push_back(std::move(run));
  }
  return runs;
}

Falsification read_falsification(const fs::path& dir) {
  const std::string file = (dir / "falsify.json").string();
  const nlohmann::json j = parse_json_file(file);
  JsonObjectReader in(j, file, "");
  Falsification f;
  f.scene = in.string("scene");
  f.method = in.string("method");
  f.law = in.string("law");
  f.robots = count(in, "robots");
  f.seed = count(in, "seed");
  f.objective = in.string("objective");
  f.search = in.string("search");
  f.budget = count(in, "budget_runs");
  f.runs = count(in, "runs");
  f.mode = in.string("mode");
  if (f.mode != "admissible" && f.mode != "stress") throw InputError(file, "mode", "\"admissible\" or \"stress\"", f.mode);
  JsonObjectReader space = in.object("space");
  f.harmonics = count(space, "harmonics");
  f.omega = space.number("omega_rad_s");
  f.amplitude = space.number("amplitude");
  f.lambda = space.number("lambda");
  f.dimension = count(space, "dimension");
  // (searches written before these options name none of them)
  if (space.has("start_radius_m")) f.start_radius_m = space.number("start_radius_m");
  if (space.has("gain_mismatch")) f.gain_mismatch = space.number("gain_mismatch");
  if (in.has("stress")) {
    JsonObjectReader stress = in.object("stress");
    f.funnel_factor = stress.number("funnel_factor");
  }
  f.violation = in.boolean("violation");
  if (!in.null("first_violation_run")) f.first_violation = count(in, "first_violation_run");
  JsonObjectReader worst = in.object("worst");
  f.worst = count(worst, "run");
  f.history = read_history(dir / "runs.jsonl");
  // The two files are written by one search: they must agree on what ran.
  if (f.history.size() != f.runs) throw InputError(file, "runs", fmt::format("{} (the lines of runs.jsonl)", f.history.size()), std::to_string(f.runs));
  if (f.worst >= f.runs) throw InputError(file, "worst.run", fmt::format("a run below {}", f.runs), std::to_string(f.worst));
  if (f.first_violation && *f.first_violation >= f.runs) {
    throw InputError(file, "first_violation_run", fmt::format("a run below {}", f.runs), std::to_string(*f.first_violation));
  }
  if (f.violation != f.first_violation.has_value()) throw InputError(file, "violation", "true exactly when first_violation_run is set");
  return f;
}

std::string margin_text(double m) { return std::isfinite(m) ? fmt::format("{:.4g}", m) : std::string("none (nothing monitored)"); }

// The verdict in words: what was found, then under which assumption, then what it means.
std::string verdict_sentence(const Falsification& f) {
  if (f.first_violation) {
    const FalsifyRun& v = f.history[*f.first_violation];
    const std::string how = v.margin < 0.0 ? fmt::format("{} margin {} &lt; 0", html(f.objective), margin_text(v.margin))
                            : v.workspace_exits > 0
                                ? fmt::format("{} robot{} pushed out of the workspace box (its {} margin {})", v.workspace_exits,
                                              v.workspace_exits == 1 ? " was" : "s were", html(f.objective), margin_text(v.margin))
                                : fmt::format("the monitors flagged it although its {} margin, {}, is not below 0 (a margin "
                                                         "they watch, e.g. a barrier margin d<sub>ij</sub>, reached zero first)",
                                                         html(f.objective), margin_text(v.margin));
    return fmt::format("Violation found at run {}: {} (status {}).", v.index, how, html(v.status));
  }
  const FalsifyRun& w = f.history[f.worst];
  return fmt::format("No violation in {} runs, worst {} margin {} (run {}, status {}).", f.runs, html(f.objective), margin_text(w.margin),
                     w.index, html(w.status));
}

// What put the search outside the certified setting, in words ("" when nothing did).
std::string stress_causes(const Falsification& f) {
  std::vector<std::string> causes;
  if (f.beyond_lambda()) causes.push_back(fmt::format("A = {:.3g}λ", f.amplitude / f.lambda));
  if (f.funnel_factor > 1.0) causes.push_back(fmt::format("the law's funnel {:.4g} × the certified one", f.funnel_factor));
  return fmt::format("{}", fmt::join(causes, "; "));
}

std::string mode_sentence(const Falsification& f) {
  const std::string gains = f.gain_mismatch > 0.0
                                ? fmt::format(" The plant's input gains were searched within 1 &plusmn; {:.3g}, a model error the paper's "
                                              "assumption does not cover.", f.gain_mismatch)
                                : "";
  if (f.stress()) {
    std::string what;
    if (f.beyond_lambda()) {
      what += fmt::format(" disturbances up to A = {:.4g} 1/s = {:.3g}&lambda;, OUTSIDE the assumption &Vert;f<sub>i</sub>&Vert; &le; "
                          "&lambda;&Vert;v<sub>i</sub>&Vert; (&lambda; = {:.4g} 1/s) the certificates rest on;",
                          f.amplitude, f.amplitude / f.lambda, f.lambda);
    }
    if (f.funnel_factor > 1.0) {
      what += fmt::format(" a law tracking in a funnel {:.4g} &times; wider than the certified one (the certificate and the funnel monitor "
                          "keep the certified width), a deliberately unsound controller;", f.funnel_factor);
    }
    return fmt::format("Mode STRESS:{} a violation here shows where the margin runs out, it does not refute a certified claim.{}", what, gains);
  }
  return fmt::format("Mode ADMISSIBLE: every input keeps &Vert;f<sub>i</sub>&Vert; &le; &lambda;&Vert;v<sub>i</sub>&Vert; (&lambda; = {:.4g} 1/s), "
                     "the assumption the certificates rest on, so {}{}",
                     f.lambda,
                     f.violation ? "the violation is a failure of the controller under an input it claims to tolerate."
                                 : "a violation would be a failure of the controller. A search finds counterexamples; it does not prove "
                                   "there are none (the certificates do).",
                     gains);
}

// The searched coordinates in words: the disturbance's, then the optional starts and gains.
std::string space_text(const Falsification& f) {
  std::string out = fmt::format("{} coordinates: {} robot{} &times; (2 + 4&middot;{} harmonics)", f.dimension, f.robots, f.robots == 1 ? "" : "s",
                                f.harmonics);
  if (f.start_radius_m > 0.0) out += fmt::format(", a start offset within {:.4g} m each", f.start_radius_m);
  if (f.gain_mismatch > 0.0) out += fmt::format(", a plant gain within 1 &plusmn; {:.3g} each", f.gain_mismatch);
  return out + ", each in [&minus;1, 1]";
}

std::string facts_table(const Falsification& f) {
  return fmt::format(
      "<table class=\"facts\"><tr><th>objective</th><td>{} margin</td><th>mode</th><td>{}</td><th>&lambda;</th><td>{:.4g} 1/s; searched up to A = {:.4g} 1/s</td></tr>"
      "<tr><th>search</th><td>{}, {} of {} runs{}, seed {}</td><th>search space</th><td>{}</td><th>&omega;</th><td>{:.4g} rad/s</td></tr>"
      "<tr><th>scene</th><td>{}</td><th>method</th><td>{} ({} law)</td><th>worst run</th><td><code>worst/</code> = run {}</td></tr></table>\n",
      html(f.objective), f.stress() ? "STRESS" : "ADMISSIBLE", f.lambda, f.amplitude, html(f.search), f.runs, f.budget,
      f.violation && f.runs < f.budget ? " (it stops after the batch of the first violation)" : "", f.seed, space_text(f), f.omega, html(f.scene), html(f.method), html(f.law), f.worst);
}

// Convergence: every run's margin (a point coloured by its phase), the best margin so far (a step line)
// and 0, below which a margin is a violation. Linear: margins can be negative, and a log axis cannot.
std::string convergence_figure(const Falsification& f, std::size_t index, Figures& figures) {
  static const std::map<std::string, std::string> kPhaseColour{
      {"explore", "#1f77b4"}, {"refine", "#2ca02c"}, {"gradient", "#ff7f0e"}, {"local", "#9467bd"}};
  PlotSpec plot{fmt::format("{} margin of each run", f.objective), "run (as numbered in runs.jsonl)", fmt::format("{} margin", f.objective),
                false, false, 900, 340, "", {}};
  std::vector<PlotSeries> phases;  // in the order the search entered them (the legend's order)
  PlotSeries best{"smallest so far", {}, "steps lw 2 lc rgb '#333333'"};
  PlotSeries flagged{"flagged by the monitors", {}, "points pt 6 ps 1.8 lw 2 lc rgb '#c43c3c'"};
  double lowest = kNoMargin, highest = -kNoMargin;
  for (const FalsifyRun& r : f.history) {
    const auto x = static_cast<double>(r.index);
    if (r.violation) flagged.points.emplace_back(x, std::isfinite(r.margin) ? r.margin : 0.0);
    if (!std::isfinite(r.margin)) continue;
    auto s = std::find_if(phases.begin(), phases.end(), [&](const PlotSeries& p) { return p.title == r.phase; });
    if (s == phases.end()) {
      const auto colour = kPhaseColour.find(r.phase);
      phases.push_back({r.phase, {}, fmt::format("points pt 7 ps 0.9 lc rgb '{}'", colour != kPhaseColour.end() ? colour->second : "#7f7f7f")});
      s = phases.end() - 1;
    }
    s->points.emplace_back(x, r.margin);
    lowest = std::min(lowest, r.margin);
    highest = std::max(highest, r.margin);
    best.points.emplace_back(x, lowest);
  }
  if (!best.points.empty()) best.points.emplace_back(best.points.back().first + 0.5, lowest);  // the last step drawn to its end
  // 0 always inside the y range with room below it, so the violation line is seen, never on the axis
  const double top = std::max(highest, 0.0), bottom = std::min(std::isfinite(lowest) ? lowest : 0.0, 0.0);
  const double pad = 0.08 * std::max(top - bottom, 1e-9);
  const std::size_t step = std::max<std::size_t>(1, (f.history.size() + 9) / 10);  // whole runs on the x axis
  plot.extra = fmt::format("set xrange [-0.5:{}]\nset xtics 0,{}\nset yrange [{:.17g}:{:.17g}]", static_cast<double>(f.history.size()) - 0.5, step,
                           bottom - pad, top + pad);
  for (PlotSeries& s : phases) plot.series.push_back(std::move(s));
  plot.series.push_back(std::move(best));
  if (!flagged.points.empty()) plot.series.push_back(std::move(flagged));
  const double last = static_cast<double>(f.history.size()) - 0.5;
  plot.series.push_back({"0: below is a violation", {{-0.5, 0.0}, {last, 0.0}}, "lines dt 2 lw 2 lc rgb '#c43c3c'"});
  return figures.add(fmt::format("falsify{}-convergence", index), gnuplot_svg(plot),
                     fmt::format("Convergence: the {} margin of each run by phase, the smallest so far, and 0", f.objective));
}

// The worst runs in the search's own order of the worst case: a flagged violation first, then the
// smaller margin (runs with nothing monitored last).
std::string worst_table(const Falsification& f) {
  std::vector<const FalsifyRun*> order;
  for (const FalsifyRun& r : f.history) order.push_back(&r);
  std::stable_sort(order.begin(), order.end(), [](const FalsifyRun* a, const FalsifyRun* b) {
    return a->violation != b->violation ? a->violation : a->margin < b->margin;
  });
  constexpr std::size_t kShown = 8;
  std::string out = fmt::format("<p>The {} worst of {} runs (each scene file re-runs with <code>certnav simulate</code>):</p>\n",
                                std::min(kShown, order.size()), order.size());
  out += "<table><tr><th>run</th><th>phase</th><th>margin</th><th>flagged</th><th>admissible</th><th>status</th><th>scene</th></tr>\n";
  for (std::size_t k = 0; k < order.size() && k < kShown; ++k) {
    const FalsifyRun& r = *order[k];
    out += fmt::format("<tr><td>{}{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td><code>{}</code></td></tr>\n", r.index,
                       r.index == f.worst ? " (worst/)" : "", html(r.phase), std::isfinite(r.margin) ? fmt::format("{:.4g}", r.margin) : "–",
                       r.violation ? verdict_badge(false, "", "violation") : "no", r.admissible ? "yes" : verdict_badge(false, "", "no"),
                       html(r.status) + (r.workspace_exits > 0 ? fmt::format(", {} left the workspace", r.workspace_exits) : ""),
                       html(r.scene));
  }
  return out + "</table>\n";
}

SectionVerdict falsify_verdict(const fs::path& dir, const Falsification& f) {
  const std::string label = f.stress() ? fmt::format("STRESS, outside the certified setting ({}): ", stress_causes(f)) : "";
  const std::string name = dir.lexically_normal().string();
  if (f.first_violation) {
    const FalsifyRun& v = f.history[*f.first_violation];
    return {false, fmt::format("{}falsification {}: VIOLATION found at run {} ({} margin {}, status {}){}", label, name, v.index, f.objective,
                               margin_text(v.margin), v.status,
                               f.stress() ? "" : f.gain_mismatch > 0.0 ? ": the controller fails under an admissible disturbance and a plant gain mismatch"
                                                                       : ": the controller fails under an admissible disturbance")};
  }
  return {true, fmt::format("{}falsification {}: no violation in {} runs, worst {} margin {} (a search, not a proof)", label, name, f.runs,
                            f.objective, margin_text(f.history[f.worst].margin))};
}

}  // namespace

Section falsify_section(const fs::path& dir, std::size_t index, Figures& figures) {
  const Falsification f = read_falsification(dir);
  std::string out = fmt::format("<section><h2>Falsification {} — {} margin, {} runs</h2>\n", html(dir.lexically_normal().string()),
                                html(f.objective), f.runs);
  out += fmt::format("<p class=\"verdict {}\"><strong>{}</strong></p>\n<p>{}</p>\n", f.violation ? "bad" : "ok", verdict_sentence(f), mode_sentence(f));
  out += facts_table(f) + convergence_figure(f, index, figures) + worst_table(f);
  out += "<p>The worst run follows as an ordinary run directory (<code>worst/</code>): certnav check recomputes its claims "
         "with the disturbance rebuilt from its recorded coefficients.</p>\n</section>\n";
  return {out, falsify_verdict(dir, f)};
}

}  // namespace certnav::report_parts
