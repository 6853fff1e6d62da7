#include "certnav/reports/report.hpp"

#include "certnav/analysis/bench_stats.hpp"
#include "certnav/analysis/clearance.hpp"
#include "certnav/analysis/run_check.hpp"
#include "certnav/analysis/run_record.hpp"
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
#include "svg_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace certnav {
namespace fs = std::filesystem;
namespace {

using report_parts::falsify_section;
using report_parts::Figures;
using report_parts::html;
using report_parts::run_section;
using report_parts::sample_rows;
using report_parts::verdict_badge;

using report_parts::Section;
using report_parts::SectionVerdict;

// The five numbers of a box plot: min, lower quartile, median, upper quartile, max (linear interpolation
// between order statistics, as numpy's default).
std::array<double, 5> five_numbers(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    const double position = q * static_cast<double>(v.size() - 1);
    const auto below = static_cast<std::size_t>(std::floor(position));
    const std::size_t above = std::min(below + 1, v.size() - 1);
    return v[below] + (position - static_cast<double>(below)) * (v[above] - v[below]);
  };
  return {v.front(), at(0.25), at(0.5), at(0.75), v.back()};
}

// Per configuration (a scene × robot count), a box plot per method of each run's total planning time and
// of its wall time, all runs of the sweep, solved or not (Planner Arena's per-planner box plots).
std::string bench_box_figure(const std::vector<BenchRecord>& records, const std::string& scene, std::size_t robots,
                             const std::string& name, Figures& figures) {
  std::map<std::string, std::vector<const BenchRecord*>> by_method;
  for (const BenchRecord& r : records) {
    if (r.spec.scene == scene && r.spec.robots == robots) by_method[r.spec.method].push_back(&r);
  }
  if (by_method.empty()) return {};
  std::string tics;
  std::size_t x = 0;
  for (const auto& [method, runs] : by_method)
    tics += fmt::format("{}'{} ({})' {}", tics.empty() ? "" : ", ", method, runs.size(), ++x);
  const auto panel = [&](const char* title, const char* y_label, double (*value)(const BenchRecord&)) {
    PlotSpec spec{title,
                  "",
                  y_label,
                  false,
                  true,
                  380,
                  300,
                  fmt::format("set xrange [0.4:{:.1f}]\nset xtics ({}) noenhanced\nset boxwidth 0.5\nset key off\n"
                              "set format y '%g'",
                              static_cast<double>(by_method.size()) + 0.6, tics),
                  {}};
    PlotSeries boxes{"", {}, "candlesticks whiskerbars 0.5 lw 1.5 lc rgb '#1f77b4' fs solid 0.25"};
    boxes.columns = "1:3:2:6:5";  // x, q1, min, max, q3
    PlotSeries medians{"", {}, "candlesticks lw 2.5 lc rgb '#d62728'"};
    medians.columns = "1:4:4:4:4";
    PlotSeries each{"", {}, "points pt 7 ps 0.45 lc rgb '#333333'"};
    std::size_t k = 0;
    for (const auto& [method, runs] : by_method) {
      ++k;
      std::vector<double> values;
      for (const BenchRecord* r : runs) values.push_back(std::max(value(*r), 1e-4));
      const auto f = five_numbers(values);
      const auto xk = static_cast<double>(k);
      boxes.rows.push_back({xk, f[0], f[1], f[2], f[3], f[4]});
      medians.rows.push_back({xk, f[0], f[1], f[2], f[3], f[4]});
      for (double v : values) each.points.emplace_back(xk, v);
    }
    spec.series = {boxes, medians, each};
    return spec;
  };
  const std::vector<PlotSpec> panels{
      panel("total planning time per run", "planning [s]", [](const BenchRecord& r) { return r.planning_time_s; }),
      panel("wall time per run", "wall [s]", [](const BenchRecord& r) { return r.wall_time_s; })};
  return figures.add(name,
                     gnuplot_panels_svg(fmt::format("{}, {} robots: every run, per method", scene, robots), panels, 2),
                     fmt::format("Box plots per method, {} with {} robots: every run of the sweep, solved or not (box: "
                                 "quartiles, red: median, whiskers: min and max, dots: the runs; times below 1e-4 s "
                                 "drawn at 1e-4 s)",
                                 scene, robots));
}

Section bench_section(const fs::path& dir, std::size_t index, Figures& figures) {
  const std::vector<BenchRecord> records = read_bench_records(dir / "runs.jsonl");
  const std::vector<BenchRow> rows = summarize(records);
  std::string out =
      fmt::format("<section><h2>Experiment {} — {} runs</h2>\n", html(dir.filename().string()), records.size());
  out +=
      "<table><tr><th>scene</th><th>robots</th><th>method</th><th>solved</th><th>capped</th><th>median planning "
      "[s]</th>"
      "<th>median wall [s]</th><th>median makespan [s]</th><th>max makespan [s]</th><th>median flowtime [s]</th>"
      "<th>max flowtime [s]</th><th>median makespan bound [s]</th><th>escapes</th><th>violations</th><th>check "
      "failures</th></tr>\n";
  const auto seconds = [](double v) { return std::isfinite(v) ? fmt::format("{:.2f}", v) : std::string("–"); };
  for (const BenchRow& r : rows) {
    out += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}/{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</"
        "td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
        html(r.scene), r.robots, html(r.method), r.solved, r.runs, r.capped, seconds(r.median_planning_s),
        seconds(r.median_wall_s), seconds(r.median_makespan_s), seconds(r.max_makespan_s), seconds(r.median_flowtime_s),
        seconds(r.max_flowtime_s), seconds(r.median_makespan_bound_s), r.escapes,
        verdict_badge(r.violations == 0, "0", std::to_string(r.violations)),
        verdict_badge(r.check_failures == 0, "0", std::to_string(r.check_failures)));
  }
  out += "</table>\n";
  // Cactus plots: for each scene × robots, solved runs (y) within a total planning time (x, log).
  std::map<std::pair<std::string, std::size_t>, std::vector<const BenchRow*>> panels;
  for (const BenchRow& r : rows) panels[{r.scene, r.robots}].push_back(&r);
  for (const auto& [key, group] : panels) {
    PlotSpec cactus{fmt::format("{}, {} robots", key.first, key.second),
                    "total planning time [s]",
                    "solved runs",
                    true,
                    false,
                    520,
                    300,
                    "set yrange [0:*]\nset xrange [1e-4:*]",
                    {}};
    // Whole runs on the y axis: a tick per run for a few runs, whole numbers otherwise.
    std::size_t most = 0;
    for (const BenchRow* r : group) most = std::max(most, r->solved_planning_s.size());
    if (most == 0) {  // (nothing to draw: gnuplot refuses an empty range)
      out +=
          fmt::format("<p>No run of {} with {} robots was solved: no cactus plot.</p>\n", html(key.first), key.second);
      out += bench_box_figure(records, key.first, key.second,
                              fmt::format("bench{}-box-{}-{}", index, key.first, key.second), figures);
      continue;
    }
    cactus.extra += most <= 10 ? "\nset ytics 1" : "\nset format y '%.0f'";
    for (const BenchRow* r : group) {
      PlotSeries s{fmt::format("{} ({}/{})", r->method, r->solved, r->runs), {}, "steps lw 2"};
      std::size_t k = 0;
      for (double t : r->solved_planning_s) s.points.emplace_back(std::max(t, 1e-4), static_cast<double>(++k));
      cactus.series.push_back(std::move(s));
    }
    out += figures.add(fmt::format("bench{}-cactus-{}-{}", index, key.first, key.second), gnuplot_svg(cactus),
                       fmt::format("Cactus plot: {} with {} robots", key.first, key.second));
    out += bench_box_figure(records, key.first, key.second,
                            fmt::format("bench{}-box-{}-{}", index, key.first, key.second), figures);
  }
  std::size_t runs = 0, solved = 0, check_failures = 0;
  for (const BenchRow& r : rows) {
    runs += r.runs;
    solved += r.solved;
    check_failures += r.check_failures;
  }
  return {out + "</section>\n",
          {check_failures == 0,
           fmt::format("experiment {}: {} of {} runs solved; {} check failures (from the sweep's records: its runs "
                       "were checked as they finished)",
                       dir.lexically_normal().string(), solved, runs, check_failures)}};
}

// An approx directory (certnav approx): the cover's figures and its certificate's headline numbers.
Section approx_section(const fs::path& dir, std::size_t index, Figures& figures) {
  const nlohmann::json a = parse_json_file((dir / "approx.json").string());
  std::string out = fmt::format("<section><h2>Disc cover — {}</h2>\n<p>{} ", html(dir.string()),
                                verdict_badge(a.value("coverage", nlohmann::json()) == "certified",
                                              "coverage certified", "coverage NOT certified"));
  const double bound = a.value("hausdorff_bound_m", 0.0), epsilon = a.value("epsilon_m", 0.0);
  out += verdict_badge(bound <= epsilon, fmt::format("error bound {:.4g} m <= epsilon {:.4g} m", bound, epsilon),
                       fmt::format("error bound {:.4g} m > epsilon {:.4g} m", bound, epsilon));
  out += fmt::format(
      "</p><table class=\"facts\"><tr><th>discs</th><td>{}</td><th>free area lost</th><td>{:.3g} "
      "m&sup2;</td></tr></table>\n",
      a.value("disc_count", 0L), a.value("free_area_lost_m2", 0.0));
  if (fs::exists(dir / "approx.svg")) {
    std::ifstream in(dir / "approx.svg", std::ios::binary);
    const std::string svg{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    out += figures.add(fmt::format("approx{}-cover", index), svg,
                       "The map as classified, the exact obstacles and the certified cover");
  }
  const bool certified = a.value("coverage", nlohmann::json()) == "certified" && bound <= epsilon;
  return {
      out + "</section>\n",
      {certified,
       fmt::format("disc cover {}: coverage {}, error bound {:.4g} m {} epsilon {:.4g} m (as approx.json records it)",
                   dir.lexically_normal().string(),
                   a.value("coverage", nlohmann::json()) == "certified" ? "certified" : "NOT certified", bound,
                   bound <= epsilon ? "<=" : ">", epsilon)}};
}

// Where the page's facts come from: what certnav check recomputed, and what was read as recorded.
std::string page_sources(const ReportSummary& s, std::size_t covers) {
  std::vector<std::string> parts;
  if (s.runs > 0) parts.emplace_back("runs recomputed by certnav check");
  if (s.falsifications > 0) parts.emplace_back("searches as falsify.json records them");
  if (s.benches > 0) parts.emplace_back("experiments from their sweeps' records");
  if (covers > 0) parts.emplace_back("disc covers as approx.json records them");
  return parts.empty() ? std::string() : fmt::format(" ({})", fmt::join(parts, "; "));
}

// The verdict at the top of the page, one line per section, in three colours: green when everything holds
// and every run succeeded; amber when every claim holds but some run did not reach its goals (a safe
// deadlock or timeout, e.g. the field baseline); red when a claim fails or was not checked.
std::string page_verdict(const std::vector<SectionVerdict>& verdicts, const std::string& sources) {
  const auto all_of = [&](auto pred) { return std::all_of(verdicts.begin(), verdicts.end(), pred); };
  const bool all = all_of([](const SectionVerdict& v) { return v.neutral || v.holds; });
  const bool sound = all_of([](const SectionVerdict& v) { return v.neutral || v.holds || v.claims_hold; });
  const auto unfinished = std::count_if(verdicts.begin(), verdicts.end(), [](const SectionVerdict& v) {
    return !v.neutral && !v.holds && v.claims_hold;
  });
  const std::string headline =
      all     ? "every claim holds, every run succeeded" + sources
      : sound ? fmt::format("every claim holds{}; {} run(s) did not reach their goals — see below", sources, unfinished)
              : std::string("NOT everything holds or was checked — see below");
  std::string out = fmt::format(R"(<div class="verdict {}" id="verdict"><strong>Verdict: {}</strong><ul>)",
                                all     ? "ok"
                                : sound ? "partial"
                                        : "bad",
                                html(headline));
  for (const SectionVerdict& v : verdicts) {
    const std::string badge = v.holds         ? verdict_badge(true, "holds", "")
                              : v.claims_hold ? "<span class=\"badge partial\">holds; did not succeed</span>"
                                              : verdict_badge(false, "", "does not hold");
    out += v.neutral ? fmt::format("<li><span class=\"badge\">for information</span> {}</li>", html(v.line))
                     : fmt::format("<li>{} {}</li>", badge, html(v.line));
  }
  return out + "</ul></div>\n";
}

constexpr const char* kStyle = R"(body{font-family:sans-serif;max-width:1180px;margin:1em auto;padding:0 1em;color:#222}
h1{font-size:1.6em}h2{border-bottom:2px solid #ccc;padding-bottom:.2em;margin-top:2em}
table{border-collapse:collapse;margin:.6em 0}td,th{border:1px solid #ccc;padding:.2em .5em;font-size:.9em;text-align:left}
.badge{display:inline-block;padding:.1em .5em;border-radius:.6em;background:#eee}.ok{background:#cdeccd}.bad{background:#f6c6c6}
figure{margin:1em 0}img.figure{max-width:100%;border:1px solid #ddd}figcaption{font-size:.85em;color:#555}
pre{background:#f6f6f6;padding:.6em;overflow-x:auto;font-size:.8em}
.verdict{border:2px solid #888;border-radius:.4em;padding:.5em 1em;margin:1em 0}.verdict.ok{border-color:#3a9a3a;background:#eef8ee}
.verdict.bad{border-color:#c43c3c;background:#fbeeee}.verdict.partial{border-color:#d08c00;background:#fff7e6}.partial{background:#ffe2a8}.warning{background:#fff4d6;border-left:4px solid #e0a800;padding:.3em .6em}.verdict ul{margin:.3em 0;padding-left:1.2em})";

// Marks the page as checked: every figure decoded (natural size > 0) and no script error seen.
constexpr const char* kCheckScript = R"(<script>
window.addEventListener('load', function () {
  var images = document.querySelectorAll('img.figure'), broken = 0;
  images.forEach(function (img) { if (!(img.complete && img.naturalWidth > 0)) { broken++; console.error('figure failed to load: ' + img.alt); } });
  document.body.setAttribute('data-figures', String(images.length));
  document.body.setAttribute('data-figures-broken', String(broken));
});
</script>)";

}  // namespace

ReportSummary write_report(const std::vector<fs::path>& inputs, const fs::path& out,
                           const std::function<void(const std::string&)>& progress) {
  const auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  for (const fs::path& dir : inputs) {
    if (!fs::exists(dir / "summary.json") && !fs::exists(dir / "runs.jsonl") && !fs::exists(dir / "approx.json")) {
      throw InputError(dir.string(), "(directory)",
                       "a run directory (summary.json), a bench directory (runs.jsonl), a falsify directory "
                       "(falsify.json, runs.jsonl) "
                       "or an approx directory (approx.json)");
    }
  }
  // Bad input found while the sections are made (a malformed file in a run directory) must leave nothing
  // behind: a folder this call created is removed again.
  const bool existed = fs::exists(out);
  fs::create_directories(out);
  Figures figures(out / "figures");
  ReportSummary summary;
  std::string body;
  std::vector<SectionVerdict> verdicts;
  std::size_t covers = 0;
  // Runs first, then falsifications, experiments, disc covers (the order a reader asks: did it hold, can
  // it be broken, how, on what). A falsify directory holds a runs.jsonl too: falsify.json tells it apart.
  std::vector<std::size_t> order(inputs.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  const auto rank = [&](std::size_t k) {
    if (fs::exists(inputs[k] / "summary.json")) return 0;
    if (fs::exists(inputs[k] / "falsify.json")) return 1;
    return fs::exists(inputs[k] / "runs.jsonl") ? 2 : 3;
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rank(a) < rank(b); });
  try {
    for (const std::size_t k : order) {
      Section section;
      if (rank(k) == 0) {
        section = run_section(inputs[k], k, figures, say);
        ++summary.runs;
      } else if (rank(k) == 1) {
        say("report: falsification " + inputs[k].string());
        const Section search = falsify_section(inputs[k], k, figures);
        // its worst run is an ordinary run with its own section. Its status (a deadlock, or the violation the
        // search found) is what the search's verdict is about, so in the page verdict it is information, not
        // a finding of its own; a claim of it that certnav check cannot recompute still counts.
        section = run_section(inputs[k] / "worst", k, figures, say);
        section.verdict.line = "the search's worst run: " + section.verdict.line;
        section.verdict.neutral = section.verdict.claims_hold;
        section.html = search.html + section.html;
        verdicts.push_back(search.verdict);
        ++summary.falsifications;
        ++summary.runs;
      } else if (rank(k) == 3) {
        section = approx_section(inputs[k], k, figures);
        ++covers;
      } else {
        say("report: experiment " + inputs[k].string());
        section = bench_section(inputs[k], k, figures);
        ++summary.benches;
      }
      body += section.html;
      verdicts.push_back(section.verdict);
    }
  } catch (...) {
    std::error_code ec;
    if (!existed) fs::remove_all(out, ec);
    throw;
  }
  summary.figures = figures.count();
  const std::string page = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>certnav verification report</title>"
      "<style>{}</style></head>\n<body>\n<h1>certnav verification report</h1>\n{}<p>{} run(s), {}{} experiment(s), {} "
      "figures. "
      "Everything on this page is embedded; the figures are also in "
      "<code>figures/</code>.</p>\n{}{}{}\n</body></html>\n",
      kStyle, page_verdict(verdicts, page_sources(summary, covers)), summary.runs,
      summary.falsifications > 0 ? fmt::format("{} falsification(s), ", summary.falsifications) : std::string(),
      summary.benches, summary.figures, body, summary.runs > 0 ? report_parts::glossary() : std::string(),
      kCheckScript);
  write_file_atomically(out / "index.html", page);
  return summary;
}

}  // namespace certnav
